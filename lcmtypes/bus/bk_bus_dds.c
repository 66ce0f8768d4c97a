/* bk_bus_dds.c - the bus over Cyclone DDS 0.10. Types come from the IDL that
 * tools/lcm2idl.py generates from the .lcm contract (idlc output in build/gen/dds/); samples are
 * converted field by field to and from the lcm-gen structs, so handlers see the same struct
 * on both transports. QoS: best effort, keep last 1 for the 50 Hz topics (a late frame is
 * worth nothing); reliable, keep last 8 for kick requests (one lost request is a lost kick).
 * Cyclone validates the CDR itself; what reaches us decoded still passes the finite check. */
#define _POSIX_C_SOURCE 200809L
#include "bk_bus_impl.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dds/dds.h>

#include "bk_bus_dds_conv.h"

/* Samples taken per reader per bk_bus_wait at most (bounded work per call). */
#define BK_BUS_DDS_MAX_BATCH 64
#define BK_BUS_DDS_REQUEST_DEPTH 8
/* Reader history of the 50 Hz topics: keep-last 1 on the writers (a late frame is worth
 * nothing), a few more on the readers, so a burst of other samples between two waits cannot
 * overwrite the frame of this cycle unseen; losses are counted (bk_bus_queue_drops). */
#define BK_BUS_DDS_READER_DEPTH 16

static const char *const topic_names[BK_BUS_NUM_CHANNELS] = {
    "rt/bezkick/sensors", "rt/bezkick/joint_command", "rt/bezkick/kick_request",
    "rt/bezkick/status"};

static const dds_topic_descriptor_t *const topic_desc[BK_BUS_NUM_CHANNELS] = {
    &bezkick_msgs_msg_dds__SensorFrame__desc, &bezkick_msgs_msg_dds__JointCommand__desc,
    &bezkick_msgs_msg_dds__KickRequest__desc, &bezkick_msgs_msg_dds__EngineStatus__desc};

typedef union {
    bezkick_msgs_msg_dds__SensorFrame_ sensors;
    bezkick_msgs_msg_dds__JointCommand_ command;
    bezkick_msgs_msg_dds__KickRequest_ kick_request;
    bezkick_msgs_msg_dds__EngineStatus_ status;
} dds_msg;

struct bk_bus_dds {
    dds_entity_t participant;
    dds_entity_t waitset;
    dds_entity_t topic[BK_BUS_NUM_CHANNELS];
    dds_entity_t writer[BK_BUS_NUM_CHANNELS];
    dds_entity_t reader[BK_BUS_NUM_CHANNELS];
};

static void to_dds(int channel, dds_msg *d, const void *m)
{
    switch (channel) {
    case BK_BUS_SENSORS: bk_dds_from_lcm_sensor_frame_t(&d->sensors, m); break;
    case BK_BUS_COMMAND: bk_dds_from_lcm_joint_command_t(&d->command, m); break;
    case BK_BUS_KICK_REQUEST: bk_dds_from_lcm_kick_request_t(&d->kick_request, m); break;
    case BK_BUS_STATUS: bk_dds_from_lcm_engine_status_t(&d->status, m); break;
    default: break;
    }
}

static void to_lcm(int channel, bk_bus_msg *m, const dds_msg *d)
{
    switch (channel) {
    case BK_BUS_SENSORS: bk_lcm_from_dds_sensor_frame_t(&m->sensors, &d->sensors); break;
    case BK_BUS_COMMAND: bk_lcm_from_dds_joint_command_t(&m->command, &d->command); break;
    case BK_BUS_KICK_REQUEST:
        bk_lcm_from_dds_kick_request_t(&m->kick_request, &d->kick_request);
        break;
    case BK_BUS_STATUS: bk_lcm_from_dds_engine_status_t(&m->status, &d->status); break;
    default: break;
    }
}

static dds_qos_t *channel_qos(int channel)
{
    dds_qos_t *q = dds_create_qos();
    if (!q)
        return NULL;
    if (channel == BK_BUS_KICK_REQUEST) {
        dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
        dds_qset_history(q, DDS_HISTORY_KEEP_LAST, BK_BUS_DDS_REQUEST_DEPTH);
    } else {
        dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
        dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
    }
    return q;
}

int bk_bus_dds_open(bk_bus *b, const bk_bus_config *cfg, char *err, size_t errlen)
{
    struct bk_bus_dds *d;
    int ch;
    if (cfg->dds_domain < 0 || cfg->dds_domain > 232) {
        snprintf(err, errlen, "dds: domain id %d out of range 0..232", cfg->dds_domain);
        return -1;
    }
    d = calloc(1, sizeof *d);
    if (!d) {
        snprintf(err, errlen, "dds: out of memory");
        return -1;
    }
    b->dds = d;
    d->participant = dds_create_participant((dds_domainid_t)cfg->dds_domain, NULL, NULL);
    if (d->participant < 0) {
        snprintf(err, errlen, "dds: cannot create participant in domain %d: %s",
                 cfg->dds_domain, dds_strretcode(d->participant));
        free(d);
        b->dds = NULL;
        return -1;
    }
    d->waitset = dds_create_waitset(d->participant);
    if (d->waitset < 0) {
        snprintf(err, errlen, "dds: waitset: %s", dds_strretcode(d->waitset));
        bk_bus_dds_close(b);
        return -1;
    }
    for (ch = 0; ch < BK_BUS_NUM_CHANNELS; ++ch) {
        dds_qos_t *q = channel_qos(ch);
        dds_entity_t rc;
        if (!q) {
            snprintf(err, errlen, "dds: out of memory");
            bk_bus_dds_close(b);
            return -1;
        }
        d->topic[ch] = dds_create_topic(d->participant, topic_desc[ch], topic_names[ch], q, NULL);
        rc = d->topic[ch];
        if (rc >= 0) {
            d->writer[ch] = dds_create_writer(d->participant, d->topic[ch], q, NULL);
            rc = d->writer[ch];
        }
        if (rc >= 0 && bk_bus_wants(b, ch)) {
            if (ch != BK_BUS_KICK_REQUEST)
                dds_qset_history(q, DDS_HISTORY_KEEP_LAST, BK_BUS_DDS_READER_DEPTH);
            d->reader[ch] = dds_create_reader(d->participant, d->topic[ch], q, NULL);
            rc = d->reader[ch];
            if (rc >= 0) {
                rc = dds_set_status_mask(d->reader[ch], DDS_DATA_AVAILABLE_STATUS);
                if (rc >= 0)
                    rc = dds_waitset_attach(d->waitset, d->reader[ch], (dds_attach_t)ch);
            }
        }
        dds_delete_qos(q);
        if (rc < 0) {
            snprintf(err, errlen, "dds: topic %s: %s", topic_names[ch], dds_strretcode(rc));
            bk_bus_dds_close(b);
            return -1;
        }
    }
    return 0;
}

void bk_bus_dds_close(bk_bus *b)
{
    struct bk_bus_dds *d = b->dds;
    if (!d)
        return;
    if (d->participant > 0)
        dds_delete(d->participant); /* deletes its readers, writers, topics, waitset */
    free(d);
    b->dds = NULL;
}

int bk_bus_dds_publish(bk_bus *b, int channel, const void *m)
{
    dds_msg d;
    dds_return_t rc;
    if (channel < 0 || channel >= BK_BUS_NUM_CHANNELS) {
        errno = EINVAL;
        return -1;
    }
    memset(&d, 0, sizeof d);
    to_dds(channel, &d, m);
    rc = dds_write(b->dds->writer[channel], &d);
    if (rc < 0) {
        errno = EIO;
        return -1;
    }
    return 0;
}

/* Take everything queued on one reader, bounded. */
static int take_all(bk_bus *b, int channel)
{
    struct bk_bus_dds *d = b->dds;
    int i;
    for (i = 0; i < BK_BUS_DDS_MAX_BATCH; ++i) {
        dds_msg s;
        void *buf[1];
        dds_sample_info_t info;
        dds_return_t n;
        bk_bus_msg m;
        buf[0] = &s;
        n = dds_take(d->reader[channel], buf, &info, 1, 1);
        if (n < 0)
            return -1;
        if (n == 0)
            break;
        if (!info.valid_data)
            continue; /* disposal or liveliness change of a writer, not a message */
        memset(&m, 0, sizeof m);
        to_lcm(channel, &m, &s);
        bk_bus_deliver(b, channel, &m);
    }
    return 0;
}

int bk_bus_dds_wait(bk_bus *b, int timeout_ms)
{
    struct bk_bus_dds *d = b->dds;
    dds_attach_t xs[BK_BUS_NUM_CHANNELS];
    dds_return_t n;
    int ch;
    b->handled = 0;
    n = dds_waitset_wait(d->waitset, xs, BK_BUS_NUM_CHANNELS, DDS_MSECS(timeout_ms));
    if (n < 0) {
        errno = EIO;
        return -1;
    }
    if (n == 0)
        return 0;
    /* Channels in a fixed order (sensors first), whichever triggered. */
    for (ch = 0; ch < BK_BUS_NUM_CHANNELS; ++ch)
        if (d->reader[ch] > 0 && take_all(b, ch) < 0) {
            errno = EIO;
            return -1;
        }
    return b->handled;
}

uint64_t bk_bus_dds_queue_drops(bk_bus *b)
{
    struct bk_bus_dds *d = b->dds;
    uint64_t total = 0;
    int ch;
    for (ch = 0; ch < BK_BUS_NUM_CHANNELS; ++ch) {
        dds_sample_lost_status_t lost;
        dds_sample_rejected_status_t rej;
        if (d->reader[ch] <= 0)
            continue;
        if (dds_get_sample_lost_status(d->reader[ch], &lost) == DDS_RETCODE_OK)
            total += lost.total_count;
        if (dds_get_sample_rejected_status(d->reader[ch], &rej) == DDS_RETCODE_OK)
            total += rej.total_count;
    }
    return total;
}
