/* bk_bus_impl.h - what the transport files of the bus share (not installed, not for users).
 * bk_bus.c owns the common part (handlers, the finite check, counting); bk_bus_lcm.c and
 * bk_bus_dds.c each move bytes or samples and hand decoded messages to bk_bus_deliver. */
#ifndef BK_BUS_IMPL_H
#define BK_BUS_IMPL_H

#include "bk_bus.h"

struct bk_bus_lcm;
struct bk_bus_dds;

struct bk_bus {
    bk_bus_transport transport;
    bk_bus_handlers h;
    int handled; /* messages (drops included) dispatched during the current bk_bus_wait */
    struct bk_bus_lcm *lcm;
    struct bk_bus_dds *dds;
    int64_t own_instance; /* bk_bus_skip_own (0: off) */
    uint64_t own_echoes;
};


/* One decoded message of any channel, as the lcm-gen struct. */
typedef union {
    bezkick_sensor_frame_t sensors;
    bezkick_joint_command_t command;
    bezkick_kick_request_t kick_request;
    bezkick_engine_status_t status;
} bk_bus_msg;

/* Is this decoded COMMAND / STATUS one of our own (bk_bus_skip_own)? Counts it. */
int bk_bus_is_own(bk_bus *b, int channel, const bk_bus_msg *m);
/* Is the channel subscribed (a handler set)? */
int bk_bus_wants(const bk_bus *b, int channel);
/* A decoded message: dropped as non-finite or handed to its handler. Counts as handled. */
void bk_bus_deliver(bk_bus *b, int channel, const bk_bus_msg *m);
/* A packet that never became a message. Counts as handled. */
void bk_bus_drop(bk_bus *b, int channel, int reason);

int bk_bus_lcm_open(bk_bus *b, const bk_bus_config *cfg, char *err, size_t errlen);
void bk_bus_lcm_close(bk_bus *b);
/* m points to the lcm-gen struct of the channel. */
int bk_bus_lcm_publish(bk_bus *b, int channel, const void *m);
int bk_bus_lcm_wait(bk_bus *b, int timeout_ms);
uint64_t bk_bus_lcm_queue_drops(bk_bus *b);
/* One received LCM packet of a channel: the size, fingerprint and finite checks, then the
 * handler or on_drop. What every packet from the network goes through (and the fuzzer). */
void bk_bus_lcm_accept(bk_bus *b, int channel, const void *data, uint32_t len);

int bk_bus_dds_open(bk_bus *b, const bk_bus_config *cfg, char *err, size_t errlen);
void bk_bus_dds_close(bk_bus *b);
int bk_bus_dds_publish(bk_bus *b, int channel, const void *m);
int bk_bus_dds_wait(bk_bus *b, int timeout_ms);
uint64_t bk_bus_dds_queue_drops(bk_bus *b);

#endif /* BK_BUS_IMPL_H */
