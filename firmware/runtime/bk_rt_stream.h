/* bk_rt_stream.h - which sensor frames bezkickd accepts, and the dt of the step each one runs
 * (docs/runtime.md "Sensor stream"). Pure logic on the frame's sequence number and robot
 * timestamp, both of which any sender on the bus controls; every input is safe (no signed
 * overflow for any value, tests/runtime/test_rt_stream.c under UBSan).
 *
 * Acceptance:
 * - the very first frame: accepted (there is nothing to compare it with);
 * - then: a sequence number after the last accepted one by 1..BK_RT_MAX_SEQ_JUMP (the skipped
 *   numbers are counted as gaps), also as the first frame after a watchdog trip (a stall of
 *   the same robot side: the stream goes on where it stopped);
 * - anything else (repeated, older, or further ahead than BK_RT_MAX_SEQ_JUMP) is dropped and
 *   counted in out_of_order, and starts or continues a candidate run. A run of
 *   BK_RT_RESYNC_RUN frames with consecutive sequence numbers is accepted as the new stream
 *   (resync, counted; the last frame of the run is the first accepted): a robot side that
 *   restarted its counter, or jumped, is followed after BK_RT_RESYNC_RUN - 1 lost frames, while
 *   one or two forged frames (say sequence + 10^12) are dropped and change nothing - also
 *   while the stream is stale (before issue 22 any frame after a watchdog trip was taken, so
 *   one forged full-length frame took the stream over). A normal accept forgets the run, so
 *   forged frames interleaved with the real stream never confirm each other.
 *
 * dt of the step (what the robot's cycle can be): the robot-clock difference to the last
 * accepted frame, clamped to [BK_RT_DT_MIN_US, BK_RT_DT_MAX_US]; the nominal 20 ms when the
 * difference is <= 0 or beyond the watchdog (a stall, a clock jump, a resync, the first frame).
 * So no sender's timestamps can make a step longer than 24 ms: the joint speed limit per step
 * and the motion's speed stay those of the robot's 20 ms cycle (+20 % jitter). */
#ifndef BK_RT_STREAM_H
#define BK_RT_STREAM_H

#include <stdint.h>

#define BK_RT_FRAME_US 20000
#define BK_RT_WATCHDOG_US (3 * BK_RT_FRAME_US)
/* 1 s of frames: a larger forward step is treated as implausible until confirmed. */
#define BK_RT_MAX_SEQ_JUMP 50
/* Consecutive frames outside the stream that make a new stream (60 ms of a real one). */
#define BK_RT_RESYNC_RUN 3
/* The Nao's DCM runs at 100 Hz, LoLA at 83 Hz; this bus at 50 Hz with up to 20 % jitter. */
#define BK_RT_DT_MIN_US 10000
#define BK_RT_DT_MAX_US 24000

typedef struct {
    int have;            /* a frame was accepted */
    int64_t last_seq;    /* of the last accepted frame */
    int64_t last_ts_us;  /* its robot timestamp */
    int have_candidate;  /* last dropped frame, a possible new stream */
    int64_t candidate;
    int candidate_run;   /* consecutive sequence numbers ending at candidate */
    uint32_t gaps, out_of_order, resyncs;
} bk_rt_stream;

enum {
    BK_RT_FRAME_DROP = 0,  /* not accepted */
    BK_RT_FRAME_NEXT,      /* continues the stream */
    BK_RT_FRAME_FIRST,     /* first frame, or first after a watchdog trip */
    BK_RT_FRAME_RESYNC     /* confirmed new stream (a run of BK_RT_RESYNC_RUN frames) */
};

void bk_rt_stream_init(bk_rt_stream *s);
/* A new robot side (another robot_session): its next frame is taken as the first; the
 * counters are kept. */
void bk_rt_stream_forget(bk_rt_stream *s);
/* Decide about a frame; restart != 0 after a watchdog trip. Updates the counters, and for an
 * accepted frame last_seq. Returns BK_RT_FRAME_*. */
int bk_rt_stream_accept(bk_rt_stream *s, int64_t seq, int restart);
/* dt (us) for an accepted frame with robot timestamp ts_us, given what bk_rt_stream_accept
 * returned; then records ts_us. */
int64_t bk_rt_stream_dt_us(bk_rt_stream *s, int kind, int64_t ts_us);

#endif /* BK_RT_STREAM_H */
