/* bk_bus.c - the transport-independent half of the bus: open/close, publish and wait route
 * to LCM or DDS; every decoded message passes one finite check here, so both transports drop
 * NaN/inf the same way and count it with the same reason. */
#include "bk_bus_impl.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bk_bus_fields.h"

static void set_err(char *err, size_t errlen, const char *msg)
{
    if (err && errlen > 0)
        snprintf(err, errlen, "%s", msg);
}

bk_bus *bk_bus_open(const bk_bus_config *cfg, const bk_bus_handlers *h, char *err, size_t errlen)
{
    bk_bus *b;
    int rc;
    if (!cfg) {
        set_err(err, errlen, "bk_bus_open: no configuration");
        return NULL;
    }
    if (cfg->transport != BK_BUS_LCM && cfg->transport != BK_BUS_DDS) {
        set_err(err, errlen, "bk_bus_open: unknown transport");
        return NULL;
    }
    b = calloc(1, sizeof *b);
    if (!b) {
        set_err(err, errlen, "bk_bus_open: out of memory");
        return NULL;
    }
    b->transport = cfg->transport;
    if (h)
        b->h = *h;
    rc = cfg->transport == BK_BUS_LCM ? bk_bus_lcm_open(b, cfg, err, errlen)
                                      : bk_bus_dds_open(b, cfg, err, errlen);
    if (rc != 0) {
        free(b);
        return NULL;
    }
    return b;
}

void bk_bus_close(bk_bus *b)
{
    if (!b)
        return;
    if (b->transport == BK_BUS_LCM)
        bk_bus_lcm_close(b);
    else
        bk_bus_dds_close(b);
    free(b);
}

int bk_bus_wants(const bk_bus *b, int channel)
{
    switch (channel) {
    case BK_BUS_SENSORS: return b->h.on_sensors != NULL;
    case BK_BUS_COMMAND: return b->h.on_command != NULL;
    case BK_BUS_KICK_REQUEST: return b->h.on_kick_request != NULL;
    case BK_BUS_STATUS: return b->h.on_status != NULL;
    default: return 0;
    }
}

void bk_bus_drop(bk_bus *b, int channel, int reason)
{
    b->handled++;
    if (b->h.on_drop)
        b->h.on_drop(b->h.ctx, channel, reason);
}

static int msg_finite(int channel, const bk_bus_msg *m)
{
    switch (channel) {
    case BK_BUS_SENSORS: return bk_bus_sensor_frame_t_finite(&m->sensors);
    case BK_BUS_COMMAND: return bk_bus_joint_command_t_finite(&m->command);
    case BK_BUS_KICK_REQUEST: return bk_bus_kick_request_t_finite(&m->kick_request);
    case BK_BUS_STATUS: return bk_bus_engine_status_t_finite(&m->status);
    default: return 0;
    }
}

void bk_bus_skip_own(bk_bus *b, int64_t instance_id)
{
    if (b != NULL)
        b->own_instance = instance_id;
}

uint64_t bk_bus_own_echoes(const bk_bus *b) { return b != NULL ? b->own_echoes : 0; }

int bk_bus_is_own(bk_bus *b, int channel, const bk_bus_msg *m)
{
    int64_t id;
    if (b->own_instance == 0)
        return 0;
    if (channel == BK_BUS_COMMAND)
        id = m->command.instance_id;
    else if (channel == BK_BUS_STATUS)
        id = m->status.instance_id;
    else
        return 0;
    if (id != b->own_instance)
        return 0;
    b->own_echoes++;
    b->handled++;
    return 1;
}

void bk_bus_deliver(bk_bus *b, int channel, const bk_bus_msg *m)
{
    if (bk_bus_is_own(b, channel, m))
        return; /* our own echo (DDS; LCM skips it before decoding) */
    /* Sensor frames pass with NaN / inf values: the engine judges each sensor on its own
     * (firmware/engine/bk_sensor_health.h), so one bad gyro value does not cost the frame's
     * 25 good encoders. Every other channel is dropped here. */
    if (channel != BK_BUS_SENSORS && !msg_finite(channel, m)) {
        if (channel == BK_BUS_KICK_REQUEST && b->h.on_bad_kick_request) {
            b->handled++;
            b->h.on_bad_kick_request(b->h.ctx, m->kick_request.request_id,
                                     m->kick_request.firmware_instance);
            return;
        }
        bk_bus_drop(b, channel, BK_BUS_DROP_NON_FINITE);
        return;
    }
    b->handled++;
    switch (channel) {
    case BK_BUS_SENSORS:
        if (b->h.on_sensors) b->h.on_sensors(b->h.ctx, &m->sensors);
        break;
    case BK_BUS_COMMAND:
        if (b->h.on_command) b->h.on_command(b->h.ctx, &m->command);
        break;
    case BK_BUS_KICK_REQUEST:
        if (b->h.on_kick_request) b->h.on_kick_request(b->h.ctx, &m->kick_request);
        break;
    case BK_BUS_STATUS:
        if (b->h.on_status) b->h.on_status(b->h.ctx, &m->status);
        break;
    default:
        break;
    }
}

/* Publishing does not judge the content: a receiver drops and counts what it cannot use, so
 * the same code can be used to test that. */
static int publish(bk_bus *b, int channel, const void *m)
{
    if (!b || !m) {
        errno = EINVAL;
        return -1;
    }
    return b->transport == BK_BUS_LCM ? bk_bus_lcm_publish(b, channel, m)
                                      : bk_bus_dds_publish(b, channel, m);
}

int bk_bus_publish_sensors(bk_bus *b, const bezkick_sensor_frame_t *m)
{
    return publish(b, BK_BUS_SENSORS, m);
}

int bk_bus_publish_command(bk_bus *b, const bezkick_joint_command_t *m)
{
    return publish(b, BK_BUS_COMMAND, m);
}

int bk_bus_publish_kick_request(bk_bus *b, const bezkick_kick_request_t *m)
{
    return publish(b, BK_BUS_KICK_REQUEST, m);
}

int bk_bus_publish_status(bk_bus *b, const bezkick_engine_status_t *m)
{
    return publish(b, BK_BUS_STATUS, m);
}

int bk_bus_wait(bk_bus *b, int timeout_ms)
{
    if (!b || timeout_ms < 0) {
        errno = EINVAL;
        return -1;
    }
    return b->transport == BK_BUS_LCM ? bk_bus_lcm_wait(b, timeout_ms)
                                      : bk_bus_dds_wait(b, timeout_ms);
}

uint64_t bk_bus_queue_drops(bk_bus *b)
{
    if (!b)
        return 0;
    return b->transport == BK_BUS_LCM ? bk_bus_lcm_queue_drops(b) : bk_bus_dds_queue_drops(b);
}
