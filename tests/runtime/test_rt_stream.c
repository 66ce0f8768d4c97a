/* test_rt_stream.c - bezkickd's sensor-stream policy (bk_rt_stream.h) and the overflow-free
 * arithmetic on peer-controlled values (bk_rt_arith.h), built with ASan+UBSan and
 * -fno-sanitize-recover: any signed overflow on any input aborts the test. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "bk_rt_arith.h"
#include "bk_rt_stream.h"

static const int64_t extremes[] = {INT64_MIN, INT64_MIN + 1, -1000000000000LL, -1, 0, 1,
                                   BK_RT_MAX_SEQ_JUMP, 1000000000000LL, INT64_MAX - 1, INT64_MAX};
#define NX (sizeof extremes / sizeof extremes[0])

static void test_sub_sat(void **state)
{
    size_t i, j;
    (void)state;
    assert_true(bk_rt_sub_sat(INT64_MAX, INT64_MIN) == INT64_MAX);
    assert_true(bk_rt_sub_sat(INT64_MIN, INT64_MAX) == INT64_MIN);
    assert_true(bk_rt_sub_sat(INT64_MIN, 1) == INT64_MIN);
    assert_true(bk_rt_sub_sat(INT64_MAX, -1) == INT64_MAX);
    assert_true(bk_rt_sub_sat(5, 7) == -2);
    for (i = 0; i < NX; ++i)
        for (j = 0; j < NX; ++j) {
            int64_t d = bk_rt_sub_sat(extremes[i], extremes[j]);
            /* the sign is always right */
            if (extremes[i] > extremes[j]) assert_true(d > 0);
            else if (extremes[i] < extremes[j]) assert_true(d < 0);
            else assert_true(d == 0);
        }
}

static void test_distance_and_counts(void **state)
{
    (void)state;
    assert_true(bk_rt_distance(INT64_MAX, INT64_MIN) == UINT64_MAX);
    assert_true(bk_rt_distance(1, -1) == 2u);
    assert_true(bk_rt_add_sat_u32(UINT32_MAX - 1, 5) == UINT32_MAX);
    assert_true(bk_rt_add_sat_u32(UINT32_MAX, UINT64_MAX) == UINT32_MAX);
    assert_true(bk_rt_add_sat_u32(3, 4) == 7u);
}

/* Every pair of extreme sequence numbers and timestamps: defined, dt always in range. */
static void test_stream_extremes(void **state)
{
    size_t i, j, k, l;
    (void)state;
    for (i = 0; i < NX; ++i)
        for (j = 0; j < NX; ++j)
            for (k = 0; k < NX; ++k)
                for (l = 0; l < NX; ++l) {
                    bk_rt_stream s;
                    int kind;
                    int64_t dt;
                    bk_rt_stream_init(&s);
                    kind = bk_rt_stream_accept(&s, extremes[i], 0);
                    assert_int_equal(kind, BK_RT_FRAME_FIRST);
                    (void)bk_rt_stream_dt_us(&s, kind, extremes[k]);
                    kind = bk_rt_stream_accept(&s, extremes[j], (int)(l & 1));
                    dt = bk_rt_stream_dt_us(&s, kind, extremes[l]);
                    assert_true(dt >= BK_RT_DT_MIN_US && dt <= BK_RT_DT_MAX_US);
                    /* two more frames continuing the second: a run of three, accepted by
                     * the last at the latest; never a crash */
                    if (extremes[j] < INT64_MAX - 1) {
                        (void)bk_rt_stream_accept(&s, extremes[j] + 1, 0);
                        assert_int_not_equal(bk_rt_stream_accept(&s, extremes[j] + 2, 0), BK_RT_FRAME_DROP);
                    }
                }
}

/* One forged far-future frame among real ones: dropped, nothing else changes. */
static void test_forged_frame_dropped(void **state)
{
    bk_rt_stream s;
    int64_t seq;
    (void)state;
    bk_rt_stream_init(&s);
    assert_int_equal(bk_rt_stream_accept(&s, 100, 0), BK_RT_FRAME_FIRST);
    for (seq = 101; seq < 200; ++seq) {
        assert_int_equal(bk_rt_stream_accept(&s, seq, 0), BK_RT_FRAME_NEXT);
        if (seq % 3 == 0) /* a forged frame each third real one, consecutive forgeries */
            assert_int_equal(bk_rt_stream_accept(&s, seq + 1000000000000LL, 0), BK_RT_FRAME_DROP);
    }
    assert_int_equal(s.out_of_order, 33);
    assert_int_equal(s.gaps, 0);
    assert_int_equal(s.resyncs, 0);
    assert_true(s.last_seq == 199);
}

/* A robot side that restarts its counter is followed after a run of BK_RT_RESYNC_RUN frames. */
static void test_restart_followed(void **state)
{
    bk_rt_stream s;
    (void)state;
    assert_int_equal(BK_RT_RESYNC_RUN, 3);
    bk_rt_stream_init(&s);
    assert_int_equal(bk_rt_stream_accept(&s, 5000, 0), BK_RT_FRAME_FIRST);
    assert_int_equal(bk_rt_stream_accept(&s, 5001, 0), BK_RT_FRAME_NEXT);
    assert_int_equal(bk_rt_stream_accept(&s, 0, 0), BK_RT_FRAME_DROP);
    assert_int_equal(bk_rt_stream_accept(&s, 1, 0), BK_RT_FRAME_DROP);
    assert_int_equal(bk_rt_stream_accept(&s, 2, 0), BK_RT_FRAME_RESYNC);
    assert_int_equal(bk_rt_stream_accept(&s, 3, 0), BK_RT_FRAME_NEXT);
    assert_int_equal(s.resyncs, 1);
    /* a forward jump past the limit: confirmed by the run */
    assert_int_equal(bk_rt_stream_accept(&s, 3 + BK_RT_MAX_SEQ_JUMP + 1, 0), BK_RT_FRAME_DROP);
    assert_int_equal(bk_rt_stream_accept(&s, 3 + BK_RT_MAX_SEQ_JUMP + 2, 0), BK_RT_FRAME_DROP);
    assert_int_equal(bk_rt_stream_accept(&s, 3 + BK_RT_MAX_SEQ_JUMP + 3, 0), BK_RT_FRAME_RESYNC);
    /* a jump within the limit counts its gap */
    assert_int_equal(bk_rt_stream_accept(&s, 3 + BK_RT_MAX_SEQ_JUMP + 3 + 4, 0), BK_RT_FRAME_NEXT);
    assert_int_equal(s.gaps, 3);
    /* repeated frame: dropped */
    assert_int_equal(bk_rt_stream_accept(&s, s.last_seq, 0), BK_RT_FRAME_DROP);
}

/* Issue 22: while the stream is stale (a watchdog trip) one forged full-length frame, or two
 * consecutive ones, do not take the stream over; the real robot side, continuing its
 * sequence, is taken back at once. Before, any frame after a trip was accepted. */
static void test_forged_frame_while_stale(void **state)
{
    bk_rt_stream s;
    int64_t seq;
    (void)state;
    bk_rt_stream_init(&s);
    for (seq = 100; seq <= 150; ++seq)
        assert_int_not_equal(bk_rt_stream_accept(&s, seq, 0), BK_RT_FRAME_DROP);
    /* watchdog tripped: restart = 1 until a frame is accepted */
    assert_int_equal(bk_rt_stream_accept(&s, 1000000000000LL, 1), BK_RT_FRAME_DROP);
    assert_true(s.last_seq == 150);
    assert_int_equal(bk_rt_stream_accept(&s, 7, 1), BK_RT_FRAME_DROP);
    assert_int_equal(bk_rt_stream_accept(&s, 8, 1), BK_RT_FRAME_DROP);
    assert_true(s.last_seq == 150);
    assert_int_equal(s.resyncs, 0);
    /* the real robot side comes back 10 frames on */
    assert_int_equal(bk_rt_stream_accept(&s, 161, 1), BK_RT_FRAME_FIRST);
    assert_int_equal(bk_rt_stream_accept(&s, 162, 0), BK_RT_FRAME_NEXT);
    assert_int_equal(s.gaps, 10);
    /* the forgeries that followed 8 do not confirm each other across real frames */
    assert_int_equal(bk_rt_stream_accept(&s, 9, 0), BK_RT_FRAME_DROP);
    assert_int_equal(bk_rt_stream_accept(&s, 163, 0), BK_RT_FRAME_NEXT);
    assert_int_equal(bk_rt_stream_accept(&s, 10, 0), BK_RT_FRAME_DROP);
    assert_true(s.last_seq == 163);
    assert_int_equal(s.resyncs, 0);
    /* a restarted robot side (counter from 0) while stale: followed after its run of three */
    assert_int_equal(bk_rt_stream_accept(&s, 0, 1), BK_RT_FRAME_DROP);
    assert_int_equal(bk_rt_stream_accept(&s, 1, 1), BK_RT_FRAME_DROP);
    assert_int_equal(bk_rt_stream_accept(&s, 2, 1), BK_RT_FRAME_RESYNC);
    assert_int_equal(s.resyncs, 1);
}

/* dt: the robot's cycle, never a sender's choice. */
static void test_dt_bounded(void **state)
{
    bk_rt_stream s;
    int kind;
    (void)state;
    bk_rt_stream_init(&s);
    kind = bk_rt_stream_accept(&s, 1, 0);
    assert_int_equal(bk_rt_stream_dt_us(&s, kind, 1000), BK_RT_FRAME_US); /* first */
    kind = bk_rt_stream_accept(&s, 2, 0);
    assert_int_equal(bk_rt_stream_dt_us(&s, kind, 21000), 20000);
    kind = bk_rt_stream_accept(&s, 3, 0);
    assert_int_equal(bk_rt_stream_dt_us(&s, kind, 81000), BK_RT_DT_MAX_US); /* 60 ms apart */
    kind = bk_rt_stream_accept(&s, 4, 0);
    assert_int_equal(bk_rt_stream_dt_us(&s, kind, 82000), BK_RT_DT_MIN_US); /* 1 ms apart */
    kind = bk_rt_stream_accept(&s, 5, 0);
    assert_int_equal(bk_rt_stream_dt_us(&s, kind, 82000 + 61000), BK_RT_FRAME_US); /* stall */
    kind = bk_rt_stream_accept(&s, 6, 0);
    assert_int_equal(bk_rt_stream_dt_us(&s, kind, 0), BK_RT_FRAME_US); /* clock went back */
    kind = bk_rt_stream_accept(&s, 7, 0);
    assert_int_equal(bk_rt_stream_dt_us(&s, kind, INT64_MIN), BK_RT_FRAME_US);
    kind = bk_rt_stream_accept(&s, 8, 0);
    assert_int_equal(bk_rt_stream_dt_us(&s, kind, INT64_MAX), BK_RT_FRAME_US);
    kind = bk_rt_stream_accept(&s, 9, 1); /* after a watchdog trip, the stream goes on */
    assert_int_equal(kind, BK_RT_FRAME_FIRST);
    assert_int_equal(bk_rt_stream_dt_us(&s, kind, INT64_MAX), BK_RT_FRAME_US);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sub_sat),
        cmocka_unit_test(test_distance_and_counts),
        cmocka_unit_test(test_stream_extremes),
        cmocka_unit_test(test_forged_frame_dropped),
        cmocka_unit_test(test_restart_followed),
        cmocka_unit_test(test_forged_frame_while_stale),
        cmocka_unit_test(test_dt_bounded),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
