/* bk_rt_daemon.h - the core of bezkickd: sensor frame in -> one engine step -> joint command
 * and status out, kick requests, the watchdog, motion reloads and the counters. Transport and
 * process concerns (options, signals, the wait loop) stay in bezkickd.c.
 *
 * Sensor stream (docs/runtime.md): which frames are accepted and the dt of their step are
 * bk_rt_stream.h's policy (forged far-future sequence numbers cannot lock the robot out; dt
 * is bounded to the robot's cycle). Every accepted frame runs one bk_engine_step and is
 * answered by one joint command with its sequence number, then one status.
 * One firmware per robot: every instance has a random id (status, commands). Hearing another
 * instance's command or status counts it and sets FLAG_FOREIGN_FIRMWARE; an instance that
 * hears the status of another active one that has answered more frames (equal: the smaller
 * id wins) stops commanding for good (state PASSIVE, its running request ABORTED with
 * ABORT_FOREIGN_FIRMWARE, requests refused BUSY), says so in its log and in a status once a
 * second: the older firmware keeps the robot.
 * Request lifecycle (request_state of request_id): ACCEPTED (the answer), UPDATED, RUNNING,
 * DONE, ABORTED + abort_reason; a refusal is last_request_id + last_request_result < 0.
 * Watchdog: no accepted frame for BK_RT_WATCHDOG_US (3 frames, 60 ms) -> state HOLD, flag
 * STALE_SENSORS, watchdog_trips + 1, a status every 20 ms while stale. No command is sent: a
 * command answers a frame, and the robot side (the DCM) keeps the last one it got, which is
 * the hold. The engine is not stepped; the next frame resumes it where it stopped.
 * Kick requests are refused (REQUEST_BUSY, "no sensor stream") before the first frame and
 * while stale: a kick starts from the measured pose.
 * Request ownership (issue 22): while a motion runs, only a request with the running
 * request's id AND this instance's id in firmware_instance may update it; any other request
 * is refused REQUEST_BUSY (REASON_BUSY) under its own id and does not touch the engine. Every
 * answer (accepted or refused, also a request with a NaN field) is a status whose
 * last_request_id is that request, with reason_code and the whole reason text (256 bytes;
 * last_error keeps the first 95), and a log line with the id.
 * Robot-side restart: a frame with a new robot_session (when the stream is stale or none
 * was accepted yet), or a stream taken over by a resync to an earlier sequence number or an
 * earlier timestamp, is a restarted robot side: the running request is ABORTED
 * (ABORT_ROBOT_RESTART), the engine and its sensor health start afresh as at start
 * (bk_engine_init), the clock and the sensor-age baseline too; FLAG_ROBOT_RESTARTED on that
 * frame, robot_restarts + 1. A new robot_session while the stream is live is dropped.
 * Sensor age: offset = our clock at reception - the frame's robot timestamp; the baseline is
 * the smallest offset seen, let to creep up by BK_RT_AGE_DRIFT_US per frame (clock drift);
 * the age is offset - baseline, FLAG_SENSOR_DELAYED above BK_RT_SENSOR_AGE_LIMIT_US. The age
 * is a report, not a gate: the frame is still used (the balancers run on the newest data
 * there is). */
#ifndef BK_RT_DAEMON_H
#define BK_RT_DAEMON_H

#include <stddef.h>
#include <stdint.h>

#include "bk_bus.h"
#include "bk_engine.h"
#include "bk_motion_loader.h"
#include "bk_rt_latency.h"
#include "bk_rt_stream.h"

#define BK_RT_ERR_LEN 96
#define BK_RT_REASON_LEN 256
/* Sensor age (us): the bound of FLAG_SENSOR_DELAYED (3/4 of a frame: a 30 ms delay is seen,
 * loopback jitter of a few ms is not), and how fast the baseline may creep up per frame
 * (100 ppm of 20 ms: quartz drift between the two clocks). */
#define BK_RT_SENSOR_AGE_LIMIT_US 15000
#define BK_RT_AGE_DRIFT_US 2

/* 2048 s: a whole number of Q16.16 LSB (2^27), so the fixed build's dt stays exact across
 * the wrap (bk_rt_on_sensors). */
#define BK_RT_ENGINE_CLOCK_WRAP_US INT64_C(2048000000)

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
    bk_rt_stream stream;    /* acceptance and dt policy, the gap / out-of-order counters */
    int have_frame;         /* a frame was accepted since start */
    int64_t last_seq;
    int64_t first_ts_us;
    int64_t engine_clock_us; /* sum of the dt given to the engine, mod BK_RT_ENGINE_CLOCK_WRAP_US */
    int64_t last_rx_us;     /* our monotonic clock at the last accepted frame */
    int stale;              /* watchdog tripped, no frame since */
    int64_t last_beat_us;   /* last heartbeat status while stale / before the first frame */
    int64_t last_drops_us;  /* last look at the bus's queue drops */

    /* One firmware per robot. */
    int64_t instance_id;    /* random at start, never 0 */
    int passive;            /* another instance commands the robot: no commands from us */
    int64_t foreign_instance;
    uint32_t foreign_packets;
    int request_state;      /* REQ_* of request_id */
    int abort_reason;       /* ABORT_* */

    /* What the status reports. */
    char motion[32];
    int kicking_foot;
    int64_t request_id;
    int64_t last_request_id; /* last request received, accepted or refused */
    int last_request_result;
    int request_rejected;   /* FLAG_REQUEST_REJECTED sticky until the next accepted request */
    char last_error[BK_RT_ERR_LEN];
    char reason[BK_RT_REASON_LEN]; /* the whole text of last_error */
    int reason_code;        /* REASON_* */
    int other_foot_refused; /* the last request was motion "kick" for a direction the other foot
                               kicks (no plan made): status plan_refusal PLAN_OTHER_FOOT */

    /* Robot side (issue 22). */
    int64_t robot_session;  /* of the stream followed, 0 when not given */
    uint32_t robot_restarts, session_drops;
    int restarted_frame;    /* FLAG_ROBOT_RESTARTED on this frame's status */
    int have_age;
    int64_t age_base_us;    /* smallest (reception - robot timestamp), creeping */
    int64_t age_us, age_max_us;
    uint32_t delayed_frames;
    bk_engine_status est;   /* engine status of the last step */
    int engine_state;       /* as reported: STAND / RUNNING / DONE */

    /* Counters (status fields). */
    uint32_t sensor_frames, dropped_packets, rejected_frames_bus, rejected_requests,
        watchdog_trips, queue_drops;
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
/* A kick request with a NaN / inf field: refused under its own id (REASON_NON_FINITE). */
void bk_rt_on_bad_request(bk_rt *rt, int64_t request_id, int64_t firmware_instance);
/* Commands and statuses heard on the bus (our own echo is ignored). */
void bk_rt_on_command(bk_rt *rt, const bezkick_joint_command_t *m);
void bk_rt_on_status(bk_rt *rt, const bezkick_engine_status_t *m);
/* A random instance id, never 0 (/dev/urandom; the clock and pid where it cannot be read). */
int64_t bk_rt_random_instance(void);
/* Watchdog and heartbeat; call at least every few ms. */
void bk_rt_tick(bk_rt *rt, int64_t now_us);
/* Milliseconds until bk_rt_tick has something to do (0..20). */
int bk_rt_next_timeout_ms(const bk_rt *rt, int64_t now_us);
/* Reload the motion directory; 0 ok, -1 kept the old set (logged, in status). */
int bk_rt_reload(bk_rt *rt);
/* The current status (as published). */
void bk_rt_fill_status(const bk_rt *rt, int64_t sequence, bezkick_engine_status_t *st);

#endif /* BK_RT_DAEMON_H */
