/* bk_rt_daemon.h - the core of bezkickd: sensor frame in -> one engine step -> joint command
 * and status out, kick requests, the watchdog, motion reloads and the counters. Transport and
 * process concerns (options, signals, the wait loop) stay in bezkickd.c.
 *
 * Sensor stream (docs/runtime.md):
 * - A frame is accepted when its sequence number is larger than the last accepted one (gaps
 *   are counted), or when it is the first, or the first after a watchdog trip, or after
 *   BK_RT_RESYNC_FRAMES consecutive stale ones (the robot side restarted its counter).
 *   Other frames (repeated, older) are dropped, counted in out_of_order, and not answered.
 * - Every accepted frame runs one bk_engine_step and is answered by one joint command with
 *   its sequence number, then one status.
 * - dt of the step: the difference of the robot's timestamps when it lies in (0, 60 ms];
 *   otherwise (first frame, after a stall, clock jump) the nominal 20 ms. The robot owns the
 *   clock; a stall is not time the motion skips through.
 * Watchdog: no accepted frame for BK_RT_WATCHDOG_US (3 frames, 60 ms) -> state HOLD, flag
 * STALE_SENSORS, watchdog_trips + 1, a status every 20 ms while stale. No command is sent: a
 * command answers a frame, and the robot side (the DCM) keeps the last one it got, which is
 * the hold. The engine is not stepped; the next frame resumes it where it stopped.
 * Kick requests are refused (REQUEST_BUSY, "no sensor stream") before the first frame and
 * while stale: a kick starts from the measured pose. */
#ifndef BK_RT_DAEMON_H
#define BK_RT_DAEMON_H

#include <stddef.h>
#include <stdint.h>

#include "bk_bus.h"
#include "bk_engine.h"
#include "bk_motion_loader.h"
#include "bk_rt_latency.h"

#define BK_RT_FRAME_US 20000
#define BK_RT_WATCHDOG_US (3 * BK_RT_FRAME_US)
#define BK_RT_RESYNC_FRAMES 10
#define BK_RT_ERR_LEN 96

typedef struct {
    bk_bus *bus;
    const bk_robot_model *rm;
    const char *motions_dir;

    /* Two motion sets: a reload fills the inactive one and then swaps (atomic for requests). */
    bk_motion_set sets[2];
    int active;
    int reload_failed;

    bk_engine engine;

    /* Sensor stream. */
    int have_frame;         /* a frame was accepted since start */
    int64_t last_seq;
    int64_t last_ts_us;     /* robot timestamp of the last accepted frame */
    int64_t first_ts_us;
    int64_t last_rx_us;     /* our monotonic clock at the last accepted frame */
    int stale;              /* watchdog tripped, no frame since */
    int stale_run;          /* consecutive out-of-order frames */
    int64_t last_beat_us;   /* last heartbeat status while stale / before the first frame */

    /* What the status reports. */
    char motion[32];
    int kicking_foot;
    int64_t request_id;
    int64_t last_request_id; /* last request received, accepted or refused */
    int last_request_result;
    int request_rejected;   /* FLAG_REQUEST_REJECTED sticky until the next accepted request */
    char last_error[BK_RT_ERR_LEN];
    bk_engine_status est;   /* engine status of the last step */
    int engine_state;       /* as reported: STAND / RUNNING / DONE */

    /* Counters (status fields). */
    uint32_t sensor_frames, dropped_packets, rejected_frames_bus, sequence_gaps, out_of_order,
        rejected_requests, watchdog_trips;
    uint32_t publish_errors;
    uint64_t commands;      /* joint commands published */

    bk_latency latency;
} bk_rt;

/* Monotonic clock, us. */
int64_t bk_rt_now_us(void);

/* Load the motions (err names the file on failure), init the engine. rt->bus stays NULL
 * until bk_rt_attach. 0 ok, -1 error. */
int bk_rt_init(bk_rt *rt, const bk_robot_model *rm, const char *motions_dir, char *err,
               size_t errlen);
void bk_rt_attach(bk_rt *rt, bk_bus *bus);
/* Handlers for bk_bus_open (sensors, kick requests, drops). */
bk_bus_handlers bk_rt_handlers(bk_rt *rt);

void bk_rt_on_sensors(bk_rt *rt, const bezkick_sensor_frame_t *m);
void bk_rt_on_kick_request(bk_rt *rt, const bezkick_kick_request_t *m);
void bk_rt_on_drop(bk_rt *rt, int channel, int reason);
/* Watchdog and heartbeat; call at least every few ms. */
void bk_rt_tick(bk_rt *rt, int64_t now_us);
/* Milliseconds until bk_rt_tick has something to do (0..20). */
int bk_rt_next_timeout_ms(const bk_rt *rt, int64_t now_us);
/* Reload the motion directory; 0 ok, -1 kept the old set (logged, in status). */
int bk_rt_reload(bk_rt *rt);
/* The current status (as published). */
void bk_rt_fill_status(const bk_rt *rt, int64_t sequence, bezkick_engine_status_t *st);

#endif /* BK_RT_DAEMON_H */
