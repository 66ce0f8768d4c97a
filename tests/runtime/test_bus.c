#define _DEFAULT_SOURCE /* setitimer */
/* test_bus.c - the transport library on its own: every message type round-trips bit for bit
 * over LCM and over DDS, garbage of every kind is dropped and counted exactly, the LCM and DDS
 * types are the same field by field, waits time out and report EINTR, bad arguments fail
 * cleanly. Runs inside tools/netns-run.sh (loopback only). */
#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/time.h>
#include <time.h>

#include <cmocka.h>
#include <lcm/lcm.h>

#include "bk_bus.h"
#include "bk_bus_dds_conv.h"

typedef struct {
    int got[BK_BUS_NUM_CHANNELS];
    int drops[BK_BUS_NUM_CHANNELS][BK_BUS_NUM_DROP_REASONS];
    bezkick_sensor_frame_t sensors;
    bezkick_joint_command_t command;
    bezkick_kick_request_t request;
    bezkick_engine_status_t status;
} rx;

static void on_sensors(void *c, const bezkick_sensor_frame_t *m)
{
    rx *r = c;
    r->got[BK_BUS_SENSORS]++;
    r->sensors = *m;
}
static void on_command(void *c, const bezkick_joint_command_t *m)
{
    rx *r = c;
    r->got[BK_BUS_COMMAND]++;
    r->command = *m;
}
static void on_request(void *c, const bezkick_kick_request_t *m)
{
    rx *r = c;
    r->got[BK_BUS_KICK_REQUEST]++;
    r->request = *m;
}
static void on_status(void *c, const bezkick_engine_status_t *m)
{
    rx *r = c;
    r->got[BK_BUS_STATUS]++;
    r->status = *m;
}
static void on_drop(void *c, int channel, int reason)
{
    rx *r = c;
    assert_true(channel >= 0 && channel < BK_BUS_NUM_CHANNELS);
    assert_true(reason >= 0 && reason < BK_BUS_NUM_DROP_REASONS);
    r->drops[channel][reason]++;
}

static bk_bus *open_all(bk_bus_transport t, rx *r)
{
    bk_bus_config cfg;
    bk_bus_handlers h;
    char err[256] = "";
    bk_bus *b;
    memset(&cfg, 0, sizeof cfg);
    cfg.transport = t;
    cfg.dds_domain = 7;
    memset(&h, 0, sizeof h);
    h.ctx = r;
    h.on_sensors = on_sensors;
    h.on_command = on_command;
    h.on_kick_request = on_request;
    h.on_status = on_status;
    h.on_drop = on_drop;
    b = bk_bus_open(&cfg, &h, err, sizeof err);
    if (!b)
        fail_msg("bk_bus_open: %s", err);
    return b;
}

static int64_t now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000 + ts.tv_nsec / 1000000;
}

static int total(const rx *r)
{
    int n = 0, c, k;
    for (c = 0; c < BK_BUS_NUM_CHANNELS; ++c) {
        n += r->got[c];
        for (k = 0; k < BK_BUS_NUM_DROP_REASONS; ++k)
            n += r->drops[c][k];
    }
    return n;
}

/* Dispatch until `want` events (messages + drops) in total or 3 s passed. */
static void pump_until(bk_bus *b, rx *r, int want)
{
    int64_t end = now_ms() + 3000;
    while (total(r) < want && now_ms() < end)
        assert_true(bk_bus_wait(b, 20) >= 0);
}

/* Deterministic filler: every byte position gets a different, finite value. */
static uint32_t rng = 12345u;
static uint32_t next_u32(void)
{
    rng = rng * 1664525u + 1013904223u;
    return rng;
}
static float next_f(void) { return (float)(int32_t)next_u32() / 65536.0f; }
static int8_t next_i8(void) { return (int8_t)(next_u32() >> 24); }
static int64_t next_i64(void) { return (int64_t)(((uint64_t)next_u32() << 32) | next_u32()); }

static void fill_floats(float *p, size_t n)
{
    size_t i;
    for (i = 0; i < n; ++i)
        p[i] = next_f();
}
static void fill_i8(int8_t *p, size_t n)
{
    size_t i;
    for (i = 0; i < n; ++i)
        p[i] = next_i8();
}

/* NUL-padded text (the contract's text fields: bounded strings on DDS, where the bytes after
 * the terminator do not travel): printable bytes, then zeros to the end. */
static void fill_text(int8_t *p, size_t n)
{
    size_t i, len = (size_t)(next_u32() % n);
    for (i = 0; i < n; ++i)
        p[i] = i < len ? (int8_t)(0x21 + next_u32() % 94) : 0;
}

static void fill_sensors(bezkick_sensor_frame_t *m)
{
    memset(m, 0, sizeof *m);
    m->timestamp_us = next_i64();
    m->sequence = next_i64();
    fill_floats(m->joint_position, 25);
    fill_floats(m->joint_current, 25);
    fill_floats(m->joint_stiffness, 25);
    fill_floats(m->gyro, 3);
    fill_floats(m->accel, 3);
    fill_floats(m->torso_angle, 2);
    fill_floats(m->fsr, 8);
}
static void fill_command(bezkick_joint_command_t *m)
{
    memset(m, 0, sizeof *m);
    m->timestamp_us = next_i64();
    m->sequence = next_i64();
    fill_floats(m->joint_position, 25);
    fill_floats(m->joint_stiffness, 25);
}
static void fill_request(bezkick_kick_request_t *m)
{
    memset(m, 0, sizeof *m);
    m->request_id = next_i64();
    fill_text(m->motion, 32); /* text: at most 31 bytes (a bounded string<31> on DDS) */
    m->kicking_foot = next_i8();
    fill_floats(m->ball_position, 3);
    m->target_direction = next_f();
    m->use_ball = 1; /* boolean: 0/1 is what DDS can carry */
    m->com_balance = 0;
    m->gyro_balance = 1;
    m->num_points = next_i8();
    fill_i8(m->point_phase, 16);
    fill_i8(m->point_limb, 16);
    fill_floats(&m->point_target[0][0], 48);
    fill_floats(m->point_direction, 16);
}
static void fill_status(bezkick_engine_status_t *m)
{
    memset(m, 0, sizeof *m);
    m->timestamp_us = next_i64();
    m->sequence = next_i64();
    m->state = next_i8();
    fill_text(m->motion, 32);
    m->kicking_foot = next_i8();
    m->request_id = next_i64();
    m->last_request_result = next_i8();
    m->phase = next_i8();
    m->phase_time = next_f();
    m->motion_time = next_f();
    fill_floats(m->com_error, 3);
    fill_floats(m->com_tilt, 2);
    fill_floats(m->gyro_offset, 2);
    m->yaw_residual = next_f();
    m->flags = (int32_t)next_u32();
    m->sensor_frames = (int32_t)next_u32();
    m->dropped_packets = (int32_t)next_u32();
    m->rejected_frames = (int32_t)next_u32();
    m->sequence_gaps = (int32_t)next_u32();
    m->out_of_order = (int32_t)next_u32();
    m->rejected_requests = (int32_t)next_u32();
    m->watchdog_trips = (int32_t)next_u32();
    m->latency_median = next_f();
    m->latency_p99 = next_f();
    m->latency_max = next_f();
    fill_text(m->last_error, 96);
}

/* Publish one of each type, receive each back (the bus hears itself, as LCM multicast and
 * DDS local delivery both do), compare the bytes. DDS needs discovery first: publish until
 * the first sample arrives, then compare a fresh one. */
static void roundtrip(bk_bus_transport t)
{
    rx *r = calloc(1, sizeof *r);
    bk_bus *b = open_all(t, r);
    bezkick_sensor_frame_t s;
    bezkick_joint_command_t c;
    bezkick_kick_request_t q;
    bezkick_engine_status_t st;
    int64_t end = now_ms() + 5000;
    int round;
    assert_non_null(r);
    while (r->got[BK_BUS_SENSORS] == 0 && now_ms() < end) {
        fill_sensors(&s);
        assert_int_equal(bk_bus_publish_sensors(b, &s), 0);
        bk_bus_wait(b, 50);
    }
    assert_true(r->got[BK_BUS_SENSORS] > 0);
    for (round = 0; round < 5; ++round) {
        int before;
        memset(r, 0, sizeof *r);
        fill_sensors(&s);
        fill_command(&c);
        fill_request(&q);
        fill_status(&st);
        assert_int_equal(bk_bus_publish_sensors(b, &s), 0);
        assert_int_equal(bk_bus_publish_command(b, &c), 0);
        assert_int_equal(bk_bus_publish_kick_request(b, &q), 0);
        assert_int_equal(bk_bus_publish_status(b, &st), 0);
        before = total(r);
        pump_until(b, r, before + 4);
        assert_int_equal(r->got[BK_BUS_SENSORS], 1);
        assert_int_equal(r->got[BK_BUS_COMMAND], 1);
        assert_int_equal(r->got[BK_BUS_KICK_REQUEST], 1);
        assert_int_equal(r->got[BK_BUS_STATUS], 1);
        assert_memory_equal(&r->sensors, &s, sizeof s);
        assert_memory_equal(&r->command, &c, sizeof c);
        assert_memory_equal(&r->request, &q, sizeof q);
        assert_memory_equal(&r->status, &st, sizeof st);
    }
    bk_bus_close(b);
    free(r);
}

static void test_roundtrip_lcm(void **state)
{
    (void)state;
    roundtrip(BK_BUS_LCM);
}

static void test_roundtrip_dds(void **state)
{
    (void)state;
    roundtrip(BK_BUS_DDS);
}

/* NaN / inf in any float field: dropped with BK_BUS_DROP_NON_FINITE on both transports, but
 * for sensor frames, which are delivered (the engine judges each sensor on its own). */
static void non_finite(bk_bus_transport t)
{
    rx *r = calloc(1, sizeof *r);
    bk_bus *b = open_all(t, r);
    bezkick_sensor_frame_t s;
    bezkick_kick_request_t q;
    bezkick_joint_command_t c;
    bezkick_engine_status_t st;
    int64_t end = now_ms() + 5000;
    int i, sent = 0;
    assert_non_null(r);
    /* Discovery (DDS): wait until a good frame gets through. */
    while (r->got[BK_BUS_SENSORS] == 0 && now_ms() < end) {
        fill_sensors(&s);
        bk_bus_publish_sensors(b, &s);
        bk_bus_wait(b, 50);
    }
    memset(r, 0, sizeof *r);
    for (i = 0; i < 40; ++i) {
        int base = total(r);
        fill_sensors(&s);
        fill_request(&q);
        fill_command(&c);
        fill_status(&st);
        s.fsr[i % 8] = (i & 1) ? NAN : INFINITY;
        q.point_target[i % 16][i % 3] = (i & 1) ? -INFINITY : NAN;
        c.joint_stiffness[i % 25] = NAN;
        st.latency_max = INFINITY;
        bk_bus_publish_sensors(b, &s);
        bk_bus_publish_kick_request(b, &q);
        bk_bus_publish_command(b, &c);
        bk_bus_publish_status(b, &st);
        sent += 4;
        pump_until(b, r, base + 4);
    }
    for (i = 0; i < BK_BUS_NUM_CHANNELS; ++i) {
        assert_int_equal(r->got[i], i == BK_BUS_SENSORS ? 40 : 0);
        assert_int_equal(r->drops[i][BK_BUS_DROP_NON_FINITE], i == BK_BUS_SENSORS ? 0 : 40);
    }
    assert_int_equal(total(r), sent);
    bk_bus_close(b);
    free(r);
}

static void test_non_finite_lcm(void **state)
{
    (void)state;
    non_finite(BK_BUS_LCM);
}

static void test_non_finite_dds(void **state)
{
    (void)state;
    non_finite(BK_BUS_DDS);
}

/* bk_bus_skip_own (issue 25): a firmware's own command and status echoes (its instance_id)
 * reach no handler and are counted; another instance's, and an id of 0, still arrive. On LCM
 * the own packets are told from their bytes, never decoded; on DDS after Cyclone's decode. */
static void own_echoes(bk_bus_transport t)
{
    rx *r = calloc(1, sizeof *r);
    bk_bus *b = open_all(t, r);
    bezkick_joint_command_t c;
    bezkick_engine_status_t st;
    const int64_t self = (int64_t)0x1122334455667788LL, other = self + 1;
    int64_t end = now_ms() + 5000;
    int i;
    assert_non_null(r);
    /* Discovery (DDS): wait until a command gets through. */
    while (r->got[BK_BUS_COMMAND] == 0 && now_ms() < end) {
        fill_command(&c);
        bk_bus_publish_command(b, &c);
        bk_bus_wait(b, 50);
    }
    end = now_ms() + 300; /* drain the discovery repeats still in flight */
    while (now_ms() < end)
        assert_true(bk_bus_wait(b, 20) >= 0);
    memset(r, 0, sizeof *r);
    bk_bus_skip_own(b, self);
    assert_int_equal(bk_bus_own_echoes(b), 0);
    for (i = 0; i < 20; ++i) {
        int64_t sent_before = (int64_t)bk_bus_own_echoes(b) + total(r);
        fill_command(&c);
        fill_status(&st);
        c.instance_id = (i % 3 == 0) ? other : self;
        st.instance_id = (i % 3 == 1) ? 0 : self;
        bk_bus_publish_command(b, &c);
        bk_bus_publish_status(b, &st);
        end = now_ms() + 3000;
        while ((int64_t)bk_bus_own_echoes(b) + total(r) < sent_before + 2 && now_ms() < end)
            assert_true(bk_bus_wait(b, 20) >= 0);
    }
    /* commands: 7 of 20 from the other instance; statuses: 7 with id 0 */
    assert_int_equal(r->got[BK_BUS_COMMAND], 7);
    assert_int_equal(r->got[BK_BUS_STATUS], 7);
    assert_int_equal(bk_bus_own_echoes(b), 26);
    assert_true(r->command.instance_id == other);
    assert_true(r->status.instance_id == 0);
    bk_bus_skip_own(b, 0); /* off: every packet arrives again */
    fill_command(&c);
    c.instance_id = self;
    bk_bus_publish_command(b, &c);
    end = now_ms() + 3000;
    while (r->got[BK_BUS_COMMAND] < 8 && now_ms() < end)
        assert_true(bk_bus_wait(b, 20) >= 0);
    assert_int_equal(r->got[BK_BUS_COMMAND], 8);
    assert_int_equal(bk_bus_own_echoes(b), 26);
    bk_bus_close(b);
    free(r);
}

static void test_own_echoes_lcm(void **state)
{
    (void)state;
    own_echoes(BK_BUS_LCM);
}

static void test_own_echoes_dds(void **state)
{
    (void)state;
    own_echoes(BK_BUS_DDS);
}

static const char *const lcm_channels[BK_BUS_NUM_CHANNELS] = {
    "BEZKICK_SENSORS", "BEZKICK_COMMAND", "BEZKICK_KICK_REQUEST", "BEZKICK_STATUS"};

static int encode_valid(int ch, uint8_t *buf, int len)
{
    bezkick_sensor_frame_t s;
    bezkick_joint_command_t c;
    bezkick_kick_request_t q;
    bezkick_engine_status_t st;
    switch (ch) {
    case BK_BUS_SENSORS: fill_sensors(&s); return bezkick_sensor_frame_t_encode(buf, 0, len, &s);
    case BK_BUS_COMMAND: fill_command(&c); return bezkick_joint_command_t_encode(buf, 0, len, &c);
    case BK_BUS_KICK_REQUEST:
        fill_request(&q);
        return bezkick_kick_request_t_encode(buf, 0, len, &q);
    default: fill_status(&st); return bezkick_engine_status_t_encode(buf, 0, len, &st);
    }
}

/* Thousands of bad packets from a second, raw LCM instance: random bytes of random length,
 * valid encodings cut short, valid encodings with a wrong fingerprint, valid encodings with
 * trailing bytes, huge packets (LCM fragments them), and good packets in between. Every one is
 * accounted for by reason; nothing else reaches a handler. */
static void test_garbage_lcm(void **state)
{
    rx *r = calloc(1, sizeof *r);
    bk_bus *b = open_all(BK_BUS_LCM, r);
    lcm_t *raw = lcm_create(NULL);
    static uint8_t buf[70000];
    int expect_drop[BK_BUS_NUM_CHANNELS][BK_BUS_NUM_DROP_REASONS];
    int expect_got[BK_BUS_NUM_CHANNELS];
    int i, sent = 0, size[BK_BUS_NUM_CHANNELS];
    (void)state;
    assert_non_null(r);
    assert_non_null(raw);
    memset(expect_drop, 0, sizeof expect_drop);
    memset(expect_got, 0, sizeof expect_got);
    for (i = 0; i < BK_BUS_NUM_CHANNELS; ++i)
        size[i] = encode_valid(i, buf, (int)sizeof buf);
    for (i = 0; i < 4000; ++i) {
        int ch = i % BK_BUS_NUM_CHANNELS;
        int kind = (i / BK_BUS_NUM_CHANNELS) % 6;
        int len = 0, reason = -1, k, huge = 0;
        switch (kind) {
        case 0: /* random bytes, random length (0 .. twice the valid size) */
            len = (int)(next_u32() % (uint32_t)(2 * size[ch] + 1));
            for (k = 0; k < len; ++k)
                buf[k] = (uint8_t)next_u32();
            /* a random 8-byte prefix matches the fingerprint with probability 2^-64 */
            reason = len > size[ch] ? BK_BUS_DROP_OVERSIZED : BK_BUS_DROP_UNDECODABLE;
            break;
        case 1: /* truncated valid message */
            len = encode_valid(ch, buf, (int)sizeof buf);
            len = (int)(next_u32() % (uint32_t)len);
            reason = BK_BUS_DROP_UNDECODABLE;
            break;
        case 2: /* right size, foreign fingerprint */
            len = encode_valid(ch, buf, (int)sizeof buf);
            buf[next_u32() % 8] ^= (uint8_t)(1u + next_u32() % 255u);
            reason = BK_BUS_DROP_UNDECODABLE;
            break;
        case 3: /* another type's valid encoding on this channel */
            len = encode_valid((ch + 1) % BK_BUS_NUM_CHANNELS, buf, (int)sizeof buf);
            reason = len > size[ch] ? BK_BUS_DROP_OVERSIZED : BK_BUS_DROP_UNDECODABLE;
            break;
        case 4: /* valid message with trailing bytes, or a huge one */
            len = encode_valid(ch, buf, (int)sizeof buf);
            huge = i % 40 == 16 + ch;
            len = huge ? (i % 120 == 16 + ch ? 65000 : 9000) : len + 1 + (int)(next_u32() % 64u);
            reason = BK_BUS_DROP_OVERSIZED;
            break;
        default: /* a good one */
            len = encode_valid(ch, buf, (int)sizeof buf);
            reason = -1;
            break;
        }
        /* A huge packet goes alone: a 64 KiB datagram fills most of the loopback socket
         * buffer by itself, and the kernel would drop what follows. */
        if (huge)
            pump_until(b, r, sent);
        assert_int_equal(lcm_publish(raw, lcm_channels[ch], buf, (unsigned)len), 0);
        sent++;
        if (huge)
            pump_until(b, r, sent);
        if (reason < 0)
            expect_got[ch]++;
        else
            expect_drop[ch][reason]++;
        /* Drain in small batches: LCM queues at most 30 packets per subscription. */
        if (sent % 16 == 0)
            pump_until(b, r, sent);
    }
    pump_until(b, r, sent);
    for (i = 0; i < BK_BUS_NUM_CHANNELS; ++i) {
        int k;
        print_message("channel %d: got %d/%d drops %d/%d %d/%d %d/%d\n", i, r->got[i],
                      expect_got[i], r->drops[i][0], expect_drop[i][0], r->drops[i][1],
                      expect_drop[i][1], r->drops[i][2], expect_drop[i][2]);
        (void)k;
    }
    assert_int_equal(total(r), sent);
    for (i = 0; i < BK_BUS_NUM_CHANNELS; ++i) {
        int k;
        assert_int_equal(r->got[i], expect_got[i]);
        for (k = 0; k < BK_BUS_NUM_DROP_REASONS; ++k)
            assert_int_equal(r->drops[i][k], expect_drop[i][k]);
    }
    assert_true(expect_drop[0][BK_BUS_DROP_OVERSIZED] > 0);
    assert_true(expect_drop[0][BK_BUS_DROP_UNDECODABLE] > 0);
    lcm_destroy(raw);
    bk_bus_close(b);
    free(r);
}

/* The DDS types are the LCM types behind a std_msgs/Header (ROS 2 conventions, issue 23):
 * after a conversion the body is the LCM struct's bytes (text fields as bounded strings of the
 * same size), the header carries the wall clock and the robot frame, and the way back restores
 * the original. */
#define BODY_EQUAL(d, l) assert_memory_equal((const char *)(d) + sizeof (d)->header, (l), sizeof *(l))
static void check_header(const std_msgs_msg_dds__Header_ *h, int64_t t0_s)
{
    assert_string_equal(h->frame_id, "base_link");
    assert_true((int64_t)h->stamp.sec >= t0_s && (int64_t)h->stamp.sec <= t0_s + 5);
    assert_true(h->stamp.nanosec < 1000000000u);
}

static void test_dds_types_equal_lcm(void **state)
{
    int round;
    struct timespec wall;
    (void)state;
    clock_gettime(CLOCK_REALTIME, &wall);
    /* Header first, then the LCM struct's layout unchanged. */
    assert_int_equal(sizeof(bezkick_msgs_msg_dds__SensorFrame_) - sizeof(std_msgs_msg_dds__Header_),
                     sizeof(bezkick_sensor_frame_t));
    assert_int_equal(sizeof(bezkick_msgs_msg_dds__JointCommand_) - sizeof(std_msgs_msg_dds__Header_),
                     sizeof(bezkick_joint_command_t));
    assert_int_equal(sizeof(bezkick_msgs_msg_dds__KickRequest_) - sizeof(std_msgs_msg_dds__Header_),
                     sizeof(bezkick_kick_request_t));
    assert_int_equal(sizeof(bezkick_msgs_msg_dds__EngineStatus_) - sizeof(std_msgs_msg_dds__Header_),
                     sizeof(bezkick_engine_status_t));
    for (round = 0; round < 20; ++round) {
        bezkick_sensor_frame_t s, s2;
        bezkick_joint_command_t c, c2;
        bezkick_kick_request_t q, q2;
        bezkick_engine_status_t st, st2;
        bezkick_msgs_msg_dds__SensorFrame_ ds;
        bezkick_msgs_msg_dds__JointCommand_ dc;
        bezkick_msgs_msg_dds__KickRequest_ dq;
        bezkick_msgs_msg_dds__EngineStatus_ dst;
        memset(&ds, 0, sizeof ds);
        memset(&dc, 0, sizeof dc);
        memset(&dq, 0, sizeof dq);
        memset(&dst, 0, sizeof dst);
        memset(&s2, 0, sizeof s2);
        memset(&c2, 0, sizeof c2);
        memset(&q2, 0, sizeof q2);
        memset(&st2, 0, sizeof st2);
        fill_sensors(&s);
        fill_command(&c);
        fill_request(&q);
        q.use_ball = (int8_t)(round & 1);
        q.com_balance = (int8_t)((round >> 1) & 1);
        fill_status(&st);
        bk_dds_from_lcm_sensor_frame_t(&ds, &s);
        bk_dds_from_lcm_joint_command_t(&dc, &c);
        bk_dds_from_lcm_kick_request_t(&dq, &q);
        bk_dds_from_lcm_engine_status_t(&dst, &st);
        BODY_EQUAL(&ds, &s);
        BODY_EQUAL(&dc, &c);
        BODY_EQUAL(&dq, &q);
        BODY_EQUAL(&dst, &st);
        check_header(&ds.header, (int64_t)wall.tv_sec);
        check_header(&dst.header, (int64_t)wall.tv_sec);
        bk_lcm_from_dds_sensor_frame_t(&s2, &ds);
        bk_lcm_from_dds_joint_command_t(&c2, &dc);
        bk_lcm_from_dds_kick_request_t(&q2, &dq);
        bk_lcm_from_dds_engine_status_t(&st2, &dst);
        assert_memory_equal(&s2, &s, sizeof s);
        assert_memory_equal(&c2, &c, sizeof c);
        assert_memory_equal(&q2, &q, sizeof q);
        assert_memory_equal(&st2, &st, sizeof st);
    }
}

static void test_wait_timeout(void **state)
{
    rx *r = calloc(1, sizeof *r);
    bk_bus *b = open_all(BK_BUS_LCM, r);
    int64_t t0 = now_ms();
    (void)state;
    assert_int_equal(bk_bus_wait(b, 60), 0);
    assert_true(now_ms() - t0 >= 50);
    assert_int_equal(bk_bus_wait(b, 0), 0);
    assert_int_equal(total(r), 0);
    bk_bus_close(b);
    free(r);
}

static void on_alarm(int sig) { (void)sig; }

static void test_wait_eintr(void **state)
{
    rx *r = calloc(1, sizeof *r);
    bk_bus *b = open_all(BK_BUS_LCM, r);
    struct sigaction sa, old;
    struct itimerval it;
    int64_t t0;
    int rc;
    (void)state;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_alarm; /* no SA_RESTART: poll must return EINTR */
    sigemptyset(&sa.sa_mask);
    assert_int_equal(sigaction(SIGALRM, &sa, &old), 0);
    memset(&it, 0, sizeof it);
    it.it_value.tv_usec = 50000;
    t0 = now_ms();
    assert_int_equal(setitimer(ITIMER_REAL, &it, NULL), 0);
    errno = 0;
    rc = bk_bus_wait(b, 3000);
    assert_int_equal(rc, -1);
    assert_int_equal(errno, EINTR);
    assert_true(now_ms() - t0 < 2000);
    sigaction(SIGALRM, &old, NULL);
    bk_bus_close(b);
    free(r);
}

static void test_bad_arguments(void **state)
{
    bk_bus_config cfg;
    char err[128];
    bezkick_sensor_frame_t s;
    (void)state;
    memset(&s, 0, sizeof s);
    err[0] = 0;
    assert_null(bk_bus_open(NULL, NULL, err, sizeof err));
    assert_true(strlen(err) > 0);
    memset(&cfg, 0, sizeof cfg);
    cfg.transport = (bk_bus_transport)7;
    err[0] = 0;
    assert_null(bk_bus_open(&cfg, NULL, err, sizeof err));
    assert_non_null(strstr(err, "transport"));
    cfg.transport = BK_BUS_LCM;
    cfg.lcm_url = "nosuchprovider://x";
    err[0] = 0;
    assert_null(bk_bus_open(&cfg, NULL, err, sizeof err));
    assert_non_null(strstr(err, "nosuchprovider"));
    cfg.transport = BK_BUS_DDS;
    cfg.lcm_url = NULL;
    cfg.dds_domain = -1;
    assert_null(bk_bus_open(&cfg, NULL, err, sizeof err));
    assert_non_null(strstr(err, "domain"));
    cfg.dds_domain = 1000;
    assert_null(bk_bus_open(&cfg, NULL, err, sizeof err));
    /* err may be NULL */
    assert_null(bk_bus_open(&cfg, NULL, NULL, 0));
    assert_int_equal(bk_bus_publish_sensors(NULL, &s), -1);
    assert_int_equal(bk_bus_wait(NULL, 0), -1);
    bk_bus_close(NULL);
    /* A bus with no handlers publishes and waits fine. */
    cfg.transport = BK_BUS_LCM;
    {
        bk_bus *b = bk_bus_open(&cfg, NULL, err, sizeof err);
        assert_non_null(b);
        assert_int_equal(bk_bus_publish_sensors(b, &s), 0);
        assert_int_equal(bk_bus_publish_sensors(b, NULL), -1);
        assert_true(bk_bus_wait(b, 10) >= 0);
        assert_int_equal(bk_bus_wait(b, -5), -1);
        bk_bus_close(b);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dds_types_equal_lcm),
        cmocka_unit_test(test_bad_arguments),
        cmocka_unit_test(test_wait_timeout),
        cmocka_unit_test(test_wait_eintr),
        cmocka_unit_test(test_roundtrip_lcm),
        cmocka_unit_test(test_non_finite_lcm),
        cmocka_unit_test(test_garbage_lcm),
        cmocka_unit_test(test_own_echoes_lcm),
        cmocka_unit_test(test_own_echoes_dds),
        cmocka_unit_test(test_roundtrip_dds),
        cmocka_unit_test(test_non_finite_dds),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
