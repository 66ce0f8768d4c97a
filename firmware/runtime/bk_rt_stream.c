/* bk_rt_stream.c - see bk_rt_stream.h for the policy. */
#include "bk_rt_stream.h"

#include <string.h>

#include "bk_rt_arith.h"

void bk_rt_stream_init(bk_rt_stream *s)
{
    memset(s, 0, sizeof *s);
    s->last_seq = -1;
}

void bk_rt_stream_forget(bk_rt_stream *s)
{
    s->have = 0;
    s->have_candidate = 0;
    s->candidate_run = 0;
}

/* A frame outside the stream: one more of the candidate run when it continues it (the next
 * sequence number), else the start of a new run. A run of BK_RT_RESYNC_RUN frames is taken as
 * the new stream. */
static int candidate_frame(bk_rt_stream *s, int64_t seq)
{
    if (s->have_candidate && s->candidate != INT64_MAX && seq == s->candidate + 1)
        s->candidate_run++;
    else
        s->candidate_run = 1;
    s->have_candidate = 1;
    s->candidate = seq;
    if (s->candidate_run >= BK_RT_RESYNC_RUN) {
        s->resyncs = bk_rt_add_sat_u32(s->resyncs, 1);
        s->have_candidate = 0;
        s->candidate_run = 0;
        s->last_seq = seq;
        return BK_RT_FRAME_RESYNC;
    }
    s->out_of_order = bk_rt_add_sat_u32(s->out_of_order, 1);
    return BK_RT_FRAME_DROP;
}

int bk_rt_stream_accept(bk_rt_stream *s, int64_t seq, int restart)
{
    if (!s->have) {
        s->have = 1;
        s->have_candidate = 0;
        s->candidate_run = 0;
        s->last_seq = seq;
        return BK_RT_FRAME_FIRST;
    }
    if (seq > s->last_seq && bk_rt_distance(seq, s->last_seq) <= BK_RT_MAX_SEQ_JUMP) {
        s->gaps = bk_rt_add_sat_u32(s->gaps, bk_rt_distance(seq, s->last_seq) - 1u);
        s->have_candidate = 0;
        s->candidate_run = 0;
        s->last_seq = seq;
        /* after a watchdog trip the stream goes on where it stopped: nominal dt */
        return restart ? BK_RT_FRAME_FIRST : BK_RT_FRAME_NEXT;
    }
    return candidate_frame(s, seq);
}

int64_t bk_rt_stream_dt_us(bk_rt_stream *s, int kind, int64_t ts_us)
{
    int64_t dt = BK_RT_FRAME_US;
    if (kind == BK_RT_FRAME_NEXT) {
        int64_t d = bk_rt_sub_sat(ts_us, s->last_ts_us);
        if (d > 0 && d <= BK_RT_WATCHDOG_US)
            dt = d < BK_RT_DT_MIN_US ? BK_RT_DT_MIN_US : (d > BK_RT_DT_MAX_US ? BK_RT_DT_MAX_US : d);
    }
    s->last_ts_us = ts_us;
    return dt;
}
