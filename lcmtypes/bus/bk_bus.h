/* bk_bus.h - the wire contract's transport: the four bezkick messages over LCM or Cyclone DDS
 * with one API, used by bezkickd (firmware/runtime), nao_sim (sim_host) and the tools.
 *
 * In memory every message is the lcm-gen struct (bezkick_*_t); over DDS it is converted field
 * by field to the IDL type generated from the same .lcm files.
 * LCM channels: BEZKICK_SENSORS, BEZKICK_COMMAND, BEZKICK_KICK_REQUEST, BEZKICK_STATUS.
 * DDS topics (ROS 2 naming): rt/bezkick/sensors, rt/bezkick/joint_command,
 * rt/bezkick/kick_request, rt/bezkick/status; types bezkick::msg::dds_::<Name>_.
 * 50 Hz topics (sensors, command, status) are best-effort, keep-last-1. */
#ifndef BK_BUS_H
#define BK_BUS_H

#include <stddef.h>
#include <stdint.h>

#include "bezkick_engine_status_t.h"
#include "bezkick_joint_command_t.h"
#include "bezkick_kick_request_t.h"
#include "bezkick_sensor_frame_t.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { BK_BUS_LCM = 0, BK_BUS_DDS = 1 } bk_bus_transport;

enum bk_bus_channel {
    BK_BUS_SENSORS = 0,
    BK_BUS_COMMAND,
    BK_BUS_KICK_REQUEST,
    BK_BUS_STATUS,
    BK_BUS_NUM_CHANNELS
};

/* Why a packet was dropped before it reached a handler. */
enum bk_bus_drop_reason {
    BK_BUS_DROP_UNDECODABLE = 0, /* truncated, wrong fingerprint, garbage */
    BK_BUS_DROP_OVERSIZED,       /* larger than the type's fixed encoded size */
    BK_BUS_DROP_NON_FINITE,      /* decoded, but a float field is NaN or inf */
    BK_BUS_NUM_DROP_REASONS
};

typedef struct {
    bk_bus_transport transport;
    const char *lcm_url;  /* NULL: LCM_DEFAULT_URL or LCM's default */
    int dds_domain;       /* DDS domain id */
} bk_bus_config;

typedef struct {
    void *ctx;
    /* Any may be NULL (not subscribed). Called from bk_bus_wait on the caller's thread. */
    void (*on_sensors)(void *ctx, const bezkick_sensor_frame_t *m);
    void (*on_command)(void *ctx, const bezkick_joint_command_t *m);
    void (*on_kick_request)(void *ctx, const bezkick_kick_request_t *m);
    void (*on_status)(void *ctx, const bezkick_engine_status_t *m);
    void (*on_drop)(void *ctx, int channel, int reason);
    /* Optional: a kick request that decoded but has a NaN / inf field. When set it is called
     * (with only the fields a refusal needs) instead of on_drop, so the firmware can refuse
     * that request under its own id (issue 22); when NULL the request is dropped as before. */
    void (*on_bad_kick_request)(void *ctx, int64_t request_id, int64_t firmware_instance);
} bk_bus_handlers;

typedef struct bk_bus bk_bus;

/* Open the transport; on failure return NULL and write a reason into err. */
bk_bus *bk_bus_open(const bk_bus_config *cfg, const bk_bus_handlers *h, char *err, size_t errlen);
void bk_bus_close(bk_bus *b);

int bk_bus_publish_sensors(bk_bus *b, const bezkick_sensor_frame_t *m);
int bk_bus_publish_command(bk_bus *b, const bezkick_joint_command_t *m);
int bk_bus_publish_kick_request(bk_bus *b, const bezkick_kick_request_t *m);
int bk_bus_publish_status(bk_bus *b, const bezkick_engine_status_t *m);

/* Wait up to timeout_ms (0: poll) for traffic and dispatch it to the handlers. Returns the
 * number of messages handled (drops included), 0 on timeout, < 0 on a transport error or
 * when interrupted by a signal (errno EINTR). */
int bk_bus_wait(bk_bus *b, int timeout_ms);

/* Skip this firmware's own echoes: BEZKICK_COMMAND and BEZKICK_STATUS packets whose
 * instance_id is instance_id (not 0) are counted and not handed to a handler. A firmware
 * listens on its own output channels only to notice another instance there (issue 25:
 * decoding its own command and status echoes cost 1.75k instructions a frame). LCM compares
 * the id's bytes in the packet and never decodes it; DDS (Cyclone has already deserialised the
 * sample) skips the checks and the handler. 0 switches the skipping off. */
void bk_bus_skip_own(bk_bus *b, int64_t instance_id);
/* Own echoes skipped since the bus was opened. */
uint64_t bk_bus_own_echoes(const bk_bus *b);

/* Messages lost before they could be decoded, since the bus was opened: LCM, what the kernel
 * dropped on this process's UDP sockets (receive buffer full); DDS, samples lost or rejected
 * by the readers (history full). Reads /proc on LCM: call it about once a second. */
uint64_t bk_bus_queue_drops(bk_bus *b);

#ifdef __cplusplus
}
#endif

#endif /* BK_BUS_H */
