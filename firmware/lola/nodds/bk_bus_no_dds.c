/* bk_bus_no_dds.c - the DDS half of the bus for a build without Cyclone DDS: the V6 bundle's
 * bezkick-lola (mk/runtime_lola.mk), so the bridge on LCM loads neither libddsc nor, through it,
 * libstdc++ and iceoryx. Opening DDS fails with a clear reason; the other calls are unreachable
 * (bk_bus.c routes to them only for a bus DDS opened). */
#include "bk_bus_impl.h"

#include <stdio.h>

int bk_bus_dds_open(bk_bus *b, const bk_bus_config *cfg, char *err, size_t errlen)
{
    (void)b;
    (void)cfg;
    if (err && errlen > 0)
        snprintf(err, errlen, "this build has no DDS (the V6 bundle's bezkick-lola is LCM only; build/bin/bezkick-lola has both)");
    return -1;
}

void bk_bus_dds_close(bk_bus *b) { (void)b; }

int bk_bus_dds_publish(bk_bus *b, int channel, const void *m)
{
    (void)b;
    (void)channel;
    (void)m;
    return -1;
}

int bk_bus_dds_wait(bk_bus *b, int timeout_ms)
{
    (void)b;
    (void)timeout_ms;
    return -1;
}

uint64_t bk_bus_dds_queue_drops(bk_bus *b)
{
    (void)b;
    return 0;
}
