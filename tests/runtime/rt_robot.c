/* rt_robot.c - a scripted, perfect robot for the bezkickd tests: it publishes sensor frames
 * built from the last joint command it got (the joints are where they were commanded),
 * checks that every frame is answered by exactly one command with its sequence number, and
 * then runs the engine library offline on the same frames and requests and demands the same
 * commands bit for bit. Options select the scenario:
 *   --frames N          frames to send (default 200)
 *   --kick-at K         send a kick request before frame K (0: none); --ball X,Y,Z --dir RAD
 *                       --foot left|right --motion NAME
 *   --stall-at F --stall-ms MS   stop sending after frame F for MS ms (watchdog scenario)
 *   --garbage           interleave thousands of bad packets on all channels and check the
 *                       counters bezkickd reports against what was sent
 *   --record FILE       write "seq pos[25] stiff[25]" of every command (hex floats) to FILE
 *   --wait-only         only wait until bezkickd is heard (for the log replay scenario)
 *   --period-ms P       pause P ms between frames (lcm-logger keeps up; default 0: lockstep
 *                       as fast as bezkickd answers)
 *   --no-offline        skip the offline comparison (a kick sent by another process)
 *   --hup-at F --hup-pid PID   send SIGHUP to bezkickd after frame F and expect the reload
 *                       to fail (FLAG_RELOAD_FAILED, last_error set) without disturbing
 *                       the running kick
 *   --flood N           N junk packets on BEZKICK_SENSORS before every frame: every frame
 *                       must still be answered and every junk packet counted, none lost
 *   --spoof             forged frames between the real ones: sequence + 10^12 with a far
 *                       timestamp, INT64_MAX / INT64_MIN sequence and timestamp, the next
 *                       sequence from another robot_session: all dropped
 *                       and counted, no real frame lost, no watchdog trip, no resync
 *   --spam RATE         while the kick runs, RATE kick requests per second (use with
 *                       --period-ms 20) from other senders: other ids, half of them addressed
 *                       to bezkickd's instance, a nearby ball, every 10th with a NaN ball. Each
 *                       must be answered by a status naming its own id (REQUEST_BUSY /
 *                       REASON_BUSY, NaN: REQUEST_INVALID / REASON_NON_FINITE) and none may
 *                       change the kick (the commands equal the offline engine, which never
 *                       sees them; the kick's request ends DONE)
 *   --rtt FILE          write "frames median p99 max" of the robot-side round trip (us, from
 *                       the sensor frame's publish to its command's arrival here) to FILE
 *   --transport lcm|dds, --motions DIR, --robot NAME
 * Exit 0 when every check passed, 1 otherwise (the reason on stderr). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <signal.h>
#include <sys/types.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <lcm/lcm.h>

#include "bk_bus.h"
#include "bk_engine.h"
#include "bk_motion_loader.h"
#include "bk_rt_stream.h"

#define MAX_FRAMES 12000
#define SPAM_BASE 700000
#define SPAM_MAX 20000
enum { SPAM_BUSY = 1, SPAM_NAN = 2 };

typedef struct {
    /* received */
    int n_cmd;
    bezkick_joint_command_t last_cmd;
    int new_cmd;
    bezkick_engine_status_t st;
    int new_status, any_status;
    int drops[BK_BUS_NUM_CHANNELS][BK_BUS_NUM_DROP_REASONS];
    int extra_commands; /* commands that answer nothing we sent, or a second answer */
    int64_t expect_seq;
    /* --spam: answers seen, by id (SPAM_BASE + k) */
    unsigned char spam_answer[SPAM_MAX];
    int spam_bad_answers;
    int64_t cmd_at_us; /* CLOCK_MONOTONIC when the awaited command arrived */
} robot;

static int64_t now_us(void);

static void on_command(void *c, const bezkick_joint_command_t *m)
{
    robot *r = c;
    if (m->sequence != r->expect_seq || r->new_cmd) {
        r->extra_commands++;
        fprintf(stderr, "rt_robot: unexpected command for sequence %lld (waiting for %lld)\n",
                (long long)m->sequence, (long long)r->expect_seq);
        return;
    }
    r->last_cmd = *m;
    r->cmd_at_us = now_us();
    r->new_cmd = 1;
    r->n_cmd++;
}

static void on_status(void *c, const bezkick_engine_status_t *m)
{
    robot *r = c;
    if (m->last_request_id >= SPAM_BASE && m->last_request_id < SPAM_BASE + SPAM_MAX) {
        const int k = (int)(m->last_request_id - SPAM_BASE);
        char want[40];
        snprintf(want, sizeof want, "request %lld: ", (long long)m->last_request_id);
        if (m->last_request_result == BEZKICK_ENGINE_STATUS_T_REQUEST_BUSY &&
            m->reason_code == BEZKICK_ENGINE_STATUS_T_REASON_BUSY &&
            strncmp((const char *)m->reason, want, strlen(want)) == 0)
            r->spam_answer[k] |= SPAM_BUSY;
        else if (m->last_request_result == BEZKICK_ENGINE_STATUS_T_REQUEST_INVALID &&
                 m->reason_code == BEZKICK_ENGINE_STATUS_T_REASON_NON_FINITE &&
                 strncmp((const char *)m->reason, want, strlen(want)) == 0)
            r->spam_answer[k] |= SPAM_NAN;
        else if (r->spam_bad_answers++ < 3)
            fprintf(stderr, "rt_robot: spam request %lld answered with result %d reason %d '%.80s'\n",
                    (long long)m->last_request_id, m->last_request_result, m->reason_code,
                    (const char *)m->reason);
    }
    r->st = *m;
    r->new_status = 1;
    r->any_status = 1;
}

static void on_drop(void *c, int ch, int reason)
{
    robot *r = c;
    r->drops[ch][reason]++;
}

static int cmp_i64(const void *a, const void *b)
{
    const int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
    return (x > y) - (x < y);
}

static int64_t now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

#if defined(__GNUC__)
__attribute__((format(printf, 1, 2)))
#endif
static int fail(const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "rt_robot: FAIL: ");
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\n");
    return 1;
}

/* Pump until cond (checked after each dispatch) or timeout; 1 when cond became true. */
#define PUMP_UNTIL(bus, cond, timeout_ms)                                                       \
    do {                                                                                       \
        int64_t end_ = now_us() + (int64_t)(timeout_ms) * 1000;                                \
        while (!(cond) && now_us() < end_)                                                     \
            bk_bus_wait((bus), 5);                                                             \
    } while (0)

/* This robot side's robot_session (sensor_frame_t): one per process, as a real robot side
 * draws one per start, so bezkickd recognises each run as a new robot side. */
static int64_t g_session = 1;

/* Frame k from the last command (or the start pose), robot timestamp ts. */
static void build_frame(bezkick_sensor_frame_t *f, int64_t seq, int64_t ts,
                        const bezkick_joint_command_t *cmd)
{
    int i;
    memset(f, 0, sizeof *f);
    f->timestamp_us = ts;
    f->sequence = seq;
    f->robot_session = g_session;
    for (i = 0; i < 25; ++i) {
        f->joint_position[i] = cmd ? cmd->joint_position[i] : 0.0f;
        f->joint_stiffness[i] = cmd ? cmd->joint_stiffness[i] : 0.0f;
    }
    f->accel[2] = 9.81f;
    for (i = 0; i < 8; ++i)
        f->fsr[i] = 0.6f;
}

/* ---------------------------------------------------------------- garbage */
static uint32_t rng = 99u;
static uint32_t rnd(void)
{
    rng = rng * 1664525u + 1013904223u;
    return rng >> 8;
}

static const char *const chan[4] = {"BEZKICK_SENSORS", "BEZKICK_COMMAND", "BEZKICK_KICK_REQUEST",
                                    "BEZKICK_STATUS"};

typedef struct {
    int dropped;        /* what bezkickd must count in dropped_packets (all four channels) */
    int robot_drops;    /* what our bus must count on COMMAND / STATUS */
    int rejected_frames;
    int rejected_requests;
    int out_of_order;
    int gaps;
    int sent;
    int misnamed;       /* refusals that did not name their request */
} garbage_count;

/* Bad packets of several kinds on every channel; returns how many bytes-level packets went. */
static void send_garbage(lcm_t *raw, garbage_count *g, int frame)
{
    uint8_t buf[1200];
    int ch, k;
    for (ch = 0; ch < 4; ++ch) {
        for (k = 0; k < 3; ++k) {
            int len = (int)(rnd() % 1100u), i;
            for (i = 0; i < len; ++i)
                buf[i] = (uint8_t)rnd();
            if (k == 2 && len >= 8) { /* a real fingerprint with a truncated body */
                bezkick_sensor_frame_t f;
                build_frame(&f, 1, 1, NULL);
                len = bezkick_sensor_frame_t_encode(buf, 0, (int)sizeof buf, &f);
                len = (int)(rnd() % (uint32_t)len);
            }
            lcm_publish(raw, chan[ch], buf, (unsigned)len);
            g->sent++;
            g->dropped++; /* bezkickd listens on all four (commands and status: other instances) */
            if (ch == 1 || ch == 3)
                g->robot_drops++;
        }
    }
    (void)frame;
}

static void send_bad_requests(bk_bus *bus, robot *r, garbage_count *g, int frame)
{
    bezkick_kick_request_t q;
    int kind = frame % 6;
    int32_t before = r->st.rejected_requests;
    memset(&q, 0, sizeof q);
    q.request_id = 9000 + frame;
    memcpy(q.motion, "kick_forward", 12);
    q.kicking_foot = 1;
    q.use_ball = 1;
    q.ball_position[0] = 0.15f;
    q.ball_position[1] = -0.05f;
    q.ball_position[2] = -0.19f;
    switch (kind) {
    case 0: q.kicking_foot = 7; break;
    case 1: memcpy(q.motion, "no_such_motion", 14); break;
    case 2: q.ball_position[1] = NAN; break;
    case 3: q.ball_position[0] = 5.0f; break;
    case 4: q.num_points = 40; break;
    default: q.use_ball = 3; break;
    }
    bk_bus_publish_kick_request(bus, &q);
    g->rejected_requests++;
    r->new_status = 0;
    PUMP_UNTIL(bus, r->new_status && r->st.rejected_requests > before, 2000);
    /* issue 22: the refusal names this request (also the NaN one), with its whole reason */
    {
        char want[40];
        snprintf(want, sizeof want, "request %lld: ", (long long)q.request_id);
        if (r->st.last_request_id != q.request_id || r->st.last_request_result >= 0 ||
            r->st.reason_code == BEZKICK_ENGINE_STATUS_T_REASON_NONE ||
            strncmp((const char *)r->st.reason, want, strlen(want)) != 0 ||
            (kind == 2 && r->st.reason_code != BEZKICK_ENGINE_STATUS_T_REASON_NON_FINITE)) {
            fprintf(stderr, "rt_robot: FAIL: bad request %lld (kind %d) answered as request %lld, "
                    "result %d, reason %d '%.100s'\n", (long long)q.request_id, kind,
                    (long long)r->st.last_request_id, r->st.last_request_result,
                    r->st.reason_code, (const char *)r->st.reason);
            g->misnamed++;
        }
    }
}

/* ---------------------------------------------------------------- main */
int main(int argc, char **argv)
{
    bk_bus_config cfg;
    bk_bus_handlers h;
    robot *r = calloc(1, sizeof *r);
    int period_ms = 0, no_offline = 0, hup_at = 0, hup_pid = 0, hup_seen = 0;
    int frames = 200, kick_at = 0, stall_at = 0, stall_ms = 0, garbage = 0, wait_only = 0;
    int flood = 0, spoof = 0, flood_sent = 0, spoof_sent = 0, spam = 0, spam_sent = 0;
    const char *record = NULL, *rtt_path = NULL, *motions = "motions", *robot_name = "nao_v5", *motion = "kick_forward";
    float ball[3] = {0.16f, -0.05f, -0.1925f}, dir = 0.0f;
    int foot = 1, i, errors = 0, k;
    static bezkick_sensor_frame_t sent[MAX_FRAMES];
    static bezkick_joint_command_t got[MAX_FRAMES];
    static int kick_before[MAX_FRAMES];
    static int restart_before[MAX_FRAMES]; /* a stall past the watchdog came before it */
    static int64_t rtt_us[MAX_FRAMES];     /* publish to command arrival, per answered frame */
    int64_t sent_at_us = 0;
    int n_sent = 0;
    char err[512];
    bk_bus *bus;
    lcm_t *raw = NULL;
    garbage_count g;
    bezkick_kick_request_t q;
    int kick_result = 0, saw_done = 0, hold_status = 0, stale_commands = 0;
    int64_t ts = 1000000, seq = 0;

    memset(&cfg, 0, sizeof cfg);
    memset(&g, 0, sizeof g);
    {
        struct timespec t;
        clock_gettime(CLOCK_REALTIME, &t);
        g_session = (((int64_t)t.tv_sec * 1000000007LL) ^ t.tv_nsec ^ ((int64_t)getpid() << 20)) &
                    INT64_MAX;
        if (g_session == 0)
            g_session = 1;
    }
    for (i = 1; i < argc; ++i) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : "";
        if (strcmp(a, "--garbage") == 0) { garbage = 1; continue; }
        if (strcmp(a, "--wait-only") == 0) { wait_only = 1; continue; }
        if (strcmp(a, "--no-offline") == 0) { no_offline = 1; continue; }
        if (strcmp(a, "--spoof") == 0) { spoof = 1; continue; }
        ++i;
        if (strcmp(a, "--frames") == 0) frames = atoi(v);
        else if (strcmp(a, "--kick-at") == 0) kick_at = atoi(v);
        else if (strcmp(a, "--flood") == 0) flood = atoi(v);
        else if (strcmp(a, "--spam") == 0) spam = atoi(v);
        else if (strcmp(a, "--period-ms") == 0) period_ms = atoi(v);
        else if (strcmp(a, "--hup-at") == 0) hup_at = atoi(v);
        else if (strcmp(a, "--hup-pid") == 0) hup_pid = atoi(v);
        else if (strcmp(a, "--stall-at") == 0) stall_at = atoi(v);
        else if (strcmp(a, "--stall-ms") == 0) stall_ms = atoi(v);
        else if (strcmp(a, "--record") == 0) record = v;
        else if (strcmp(a, "--rtt") == 0) rtt_path = v;
        else if (strcmp(a, "--motions") == 0) motions = v;
        else if (strcmp(a, "--robot") == 0) robot_name = v;
        else if (strcmp(a, "--motion") == 0) motion = v;
        else if (strcmp(a, "--dir") == 0) dir = (float)atof(v);
        else if (strcmp(a, "--foot") == 0) foot = strcmp(v, "left") == 0 ? 0 : 1;
        else if (strcmp(a, "--ball") == 0) {
            if (sscanf(v, "%f,%f,%f", &ball[0], &ball[1], &ball[2]) != 3) {
                fprintf(stderr, "rt_robot: --ball X,Y,Z\n");
                return 2;
            }
        } else if (strcmp(a, "--transport") == 0) cfg.transport = strcmp(v, "dds") == 0 ? BK_BUS_DDS : BK_BUS_LCM;
        else {
            fprintf(stderr, "rt_robot: unknown option %s\n", a);
            return 2;
        }
    }
    if (frames < 1 || frames > MAX_FRAMES - 10) {
        fprintf(stderr, "rt_robot: --frames 1..%d\n", MAX_FRAMES - 10);
        return 2;
    }
    memset(&h, 0, sizeof h);
    h.ctx = r;
    h.on_command = on_command;
    h.on_status = on_status;
    h.on_drop = on_drop;
    bus = bk_bus_open(&cfg, &h, err, sizeof err);
    if (!bus) {
        fprintf(stderr, "rt_robot: %s\n", err);
        return 1;
    }
    /* bezkickd is up (and, on DDS, matched) once its heartbeat status arrives. */
    PUMP_UNTIL(bus, r->any_status, 10000);
    if (!r->any_status)
        return fail("no status from bezkickd within 10 s");
    if (wait_only)
        return 0;
    if (cfg.transport == BK_BUS_DDS) /* the reverse match (its reader of our frames) */
        PUMP_UNTIL(bus, 0, 300);
    if (garbage || flood) {
        raw = lcm_create(NULL);
        if (!raw)
            return fail("cannot open raw LCM");
    }

    memset(&q, 0, sizeof q);
    for (k = 0; k < 31 && motion[k]; ++k)
        q.motion[k] = (int8_t)motion[k];
    q.request_id = 4242;
    q.kicking_foot = (int8_t)foot;
    q.use_ball = 1;
    q.com_balance = 1;
    q.gyro_balance = 1;
    memcpy(q.ball_position, ball, sizeof ball);
    q.target_direction = dir;

    for (i = 1; i <= frames; ++i) {
        bezkick_sensor_frame_t f;
        int answered;
        if (kick_at && i == kick_at) {
            r->new_status = 0;
            bk_bus_publish_kick_request(bus, &q);
            PUMP_UNTIL(bus, r->new_status && (r->st.request_id == q.request_id ||
                                               r->st.last_request_result < 0), 3000);
            kick_result = r->new_status ? r->st.last_request_result : 0;
            if (kick_result != 1)
                errors += fail("kick request not started: result %lld", (long long)(kick_result));
            kick_before[n_sent] = 1;
        }
        if (garbage && i > 5 && i < frames - 5) {
            send_garbage(raw, &g, i);
            if (i % 7 == 0)
                send_bad_requests(bus, r, &g, i);
            if (i % 11 == 0) { /* a NaN gyro: answered, the engine leaves the gyro out */
                seq++;
                ts += 20000;
                build_frame(&f, seq, ts, i > 1 ? &r->last_cmd : NULL);
                f.gyro[1] = NAN;
                r->expect_seq = seq;
                r->new_cmd = 0;
                r->new_status = 0;
                bk_bus_publish_sensors(bus, &f);
                PUMP_UNTIL(bus, r->new_cmd && r->new_status && r->st.sequence == seq, 2000);
                if (!r->new_cmd)
                    errors += fail("frame %lld with a NaN gyro: no command", (long long)seq);
                if (!(r->st.flags & BEZKICK_ENGINE_STATUS_T_FLAG_GYRO_FAULT))
                    errors += fail("frame %lld with a NaN gyro: no FLAG_GYRO_FAULT", (long long)seq);
                sent[n_sent] = f; /* replayed in-process below like every answered frame */
                got[n_sent] = r->last_cmd;
                n_sent++;
                g.rejected_frames++;
            }
            if (i % 13 == 0 && seq > 2) { /* a repeated (old) frame: dropped, not answered */
                bezkick_sensor_frame_t old = sent[n_sent - 2];
                bk_bus_publish_sensors(bus, &old);
                g.out_of_order++;
            }
            if (i % 17 == 0) { /* skip three sequence numbers */
                seq += 3;
                g.gaps += 3;
            }
        }
        if (spam > 0 && kick_at && i > kick_at && !saw_done) {
            /* the requests of one frame period (period-ms), other senders' */
            const int per_frame = spam * (period_ms > 0 ? period_ms : 20) / 1000;
            for (k = 0; k < per_frame && spam_sent < SPAM_MAX; ++k) {
                bezkick_kick_request_t o = q;
                o.request_id = SPAM_BASE + spam_sent;
                o.firmware_instance = (spam_sent & 1) ? r->st.instance_id : 0;
                o.ball_position[1] = q.ball_position[1] - 0.01f;
                o.target_direction = q.target_direction + 0.1f;
                if (spam_sent % 10 == 9)
                    o.ball_position[0] = NAN;
                bk_bus_publish_kick_request(bus, &o);
                spam_sent++;
            }
        }
        if (flood && i > 2) {
            uint8_t junk[1100];
            int n, len;
            for (n = 0; n < flood; ++n) {
                len = 1 + (int)(rnd() % 1000u);
                for (k = 0; k < len; ++k)
                    junk[k] = (uint8_t)rnd();
                lcm_publish(raw, chan[0], junk, (unsigned)len);
                flood_sent++;
            }
        }
        if (spoof && i > 2 && i % 5 == 0) {
            /* far-future sequence and timestamp; the extremes; a sequence just past the jump
             * limit. None may be answered, none may cost a real frame. */
            static const int64_t fs[4][2] = {{1000000000000LL, 1000000000000LL},
                                             {INT64_MAX, INT64_MIN},
                                             {INT64_MIN, INT64_MAX},
                                             {BK_RT_MAX_SEQ_JUMP + 2, 60000}};
            const int w = (i / 5) % 5;
            if (w < 4) {
                build_frame(&f, w == 0 || w == 3 ? seq + fs[w][0] : fs[w][0],
                            w == 0 || w == 3 ? ts + fs[w][1] : fs[w][1], n_sent > 0 ? &got[n_sent - 1] : NULL);
            } else {
                /* the very next sequence and time, from another robot_session: a live stream
                 * is not handed over (issue 22) */
                build_frame(&f, seq + 1, ts + 20000, n_sent > 0 ? &got[n_sent - 1] : NULL);
                f.robot_session = g_session ^ 0x5a5a5a5a5a5aLL;
            }
            r->expect_seq = seq; /* an answer to it would be counted as unexpected */
            bk_bus_publish_sensors(bus, &f);
            spoof_sent++;
        }
        seq++;
        ts += 20000;
        build_frame(&f, seq, ts, n_sent > 0 ? &got[n_sent - 1] : NULL);
        if (garbage && i % 19 == 0) { /* finite but out of range: answered, engine rejects */
            f.accel[0] = 5000.0f; /* beyond 200 g: a broken sensor, not an impact */
            g.rejected_frames++;
        }
        r->expect_seq = seq;
        r->new_cmd = 0;
        r->new_status = 0;
        sent_at_us = now_us();
        bk_bus_publish_sensors(bus, &f);
        PUMP_UNTIL(bus, r->new_cmd && r->new_status && r->st.sequence == seq, 2000);
        answered = r->new_cmd;
        if (!answered) {
            errors += fail("frame %lld: no command within 2 s", (long long)((long long)seq));
            break;
        }
        sent[n_sent] = f;
        got[n_sent] = r->last_cmd;
        rtt_us[n_sent] = r->cmd_at_us - sent_at_us;
        n_sent++;
        if (period_ms > 0)
            PUMP_UNTIL(bus, 0, period_ms);
        if (hup_at && i == hup_at) {
            if (hup_pid <= 0 || kill((pid_t)hup_pid, SIGHUP) != 0)
                errors += fail("cannot send SIGHUP to %lld", (long long)hup_pid);
            PUMP_UNTIL(bus, 0, 100); /* bezkickd reloads between frames */
        }
        if (hup_at && i > hup_at && (r->st.flags & BEZKICK_ENGINE_STATUS_T_FLAG_RELOAD_FAILED) &&
            r->st.last_error[0] != 0)
            hup_seen = 1;
        if (r->st.state == 2)
            saw_done = 1;
        if (stall_at && i == stall_at) {
            int64_t end = now_us() + (int64_t)stall_ms * 1000;
            int32_t trips = r->st.watchdog_trips;
            r->new_cmd = 0;
            while (now_us() < end) {
                r->new_status = 0;
                bk_bus_wait(bus, 5);
                if (r->new_status && r->st.state == 3 &&
                    (r->st.flags & BEZKICK_ENGINE_STATUS_T_FLAG_STALE_SENSORS))
                    hold_status++;
            }
            if (r->new_cmd)
                stale_commands++;
            if (r->st.watchdog_trips != trips + 1)
                errors += fail("watchdog_trips %lld, expected %lld", (long long)(r->st.watchdog_trips), (long long)(trips + 1));
            /* 60 ms to trip, then one status per 20 ms */
            if (hold_status < (stall_ms - 60) / 20 - 2)
                errors += fail("only %lld HOLD statuses during a %lld ms stall", (long long)(hold_status), (long long)(stall_ms));
            if (stale_commands)
                errors += fail("%lld commands while stale", (long long)(stale_commands));
            printf("rt_robot: stall of %d ms: %d HOLD/STALE statuses, watchdog_trips %d\n",
                   stall_ms, hold_status, r->st.watchdog_trips);
            ts += (int64_t)stall_ms * 1000; /* the robot's clock went on */
            restart_before[n_sent] = stall_ms * 1000 > BK_RT_WATCHDOG_US;
            stall_at = 0;
        }
    }
    if (hup_at && !hup_seen)
        errors += fail("no FLAG_RELOAD_FAILED with last_error after the SIGHUP");
    if (hup_at && hup_seen) {
        char e2[97];
        for (k = 0; k < 96 && r->st.last_error[k]; ++k)
            e2[k] = (char)r->st.last_error[k];
        e2[k] = 0;
        printf("rt_robot: reload failed as expected, status says: %s\n", e2);
    }
    if (r->extra_commands)
        errors += fail("%lld unexpected or duplicate commands", (long long)(r->extra_commands));
    if (spam > 0) {
        int busy = 0, nan = 0, missing = 0;
        /* the spam stops at the kick's DONE: the frames after it gave the answers time */
        for (k = 0; k < spam_sent; ++k) {
            const int want = k % 10 == 9 ? SPAM_NAN : SPAM_BUSY;
            if (r->spam_answer[k] == want)
                want == SPAM_NAN ? nan++ : busy++;
            else
                missing++;
        }
        printf("rt_robot: spam: %d requests from other senders during the kick (%d/s): %d answered "
               "busy under their own id, %d NaN ones invalid under their own id, %d unanswered or "
               "misanswered, %d answers naming another request; kick request %lld: state %d\n",
               spam_sent, spam, busy, nan, missing, r->spam_bad_answers, (long long)q.request_id,
               r->st.request_state);
        if (spam_sent < 1000)
            errors += fail("only %d spam requests sent", spam_sent);
        /* UDP on loopback may lose a datagram under load; every answer that came must be right */
        if (missing > spam_sent / 100 || r->spam_bad_answers)
            errors += fail("%d spam requests without their own answer, %d wrong answers", missing,
                           r->spam_bad_answers);
        if (r->st.request_id != q.request_id || r->st.request_state != BEZKICK_ENGINE_STATUS_T_REQ_DONE)
            errors += fail("the kick's request is not DONE after the spam: request %lld state %d",
                           (long long)r->st.request_id, r->st.request_state);
    }
    if (kick_at && !saw_done)
        errors += fail("the kick did not report DONE within %lld frames", (long long)(frames));
    if (r->st.state == 3 || (r->st.flags & BEZKICK_ENGINE_STATUS_T_FLAG_STALE_SENSORS))
        errors += fail("not recovered: state %lld flags %lld", (long long)(r->st.state), (long long)(r->st.flags));

    if (flood || spoof) {
        const int32_t trips = r->st.watchdog_trips; /* before the pause below trips it */
        PUMP_UNTIL(bus, 0, 1200); /* one queue-drop reading (bezkickd looks once a second) */
        r->st.watchdog_trips = trips;
        printf("rt_robot: %d junk packets on BEZKICK_SENSORS (%d per frame), %d forged frames; "
               "bezkickd: frames %d dropped %d out_of_order %d resyncs %d watchdog_trips %d "
               "queue_drops %d\n", flood_sent, flood, spoof_sent, r->st.sensor_frames,
               r->st.dropped_packets, r->st.out_of_order, r->st.resyncs, r->st.watchdog_trips,
               r->st.queue_drops);
        if (r->st.sensor_frames != n_sent || n_sent != frames)
            errors += fail("sensor_frames %lld, answered %lld of %lld", (long long)r->st.sensor_frames,
                           (long long)n_sent, (long long)frames);
        if (r->st.dropped_packets != flood_sent)
            errors += fail("dropped_packets %lld, flooded %lld", (long long)r->st.dropped_packets, (long long)flood_sent);
        if (r->st.out_of_order != spoof_sent)
            errors += fail("out_of_order %lld, forged %lld", (long long)r->st.out_of_order, (long long)spoof_sent);
        if (r->st.robot_restarts != 0)
            errors += fail("robot_restarts %d: a forged frame restarted the robot side", r->st.robot_restarts);
        if (r->st.resyncs != 0 || r->st.watchdog_trips != 0 || r->st.queue_drops != 0)
            errors += fail("resyncs %lld, watchdog trips %lld, queue drops %lld: expected 0",
                           (long long)r->st.resyncs, (long long)r->st.watchdog_trips, (long long)r->st.queue_drops);
        if (raw)
            lcm_destroy(raw);
    }
    if (garbage) {
        /* What bezkickd reports must be exactly what was sent. */
        PUMP_UNTIL(bus, 0, 100);
        printf("rt_robot: garbage: %d raw packets, %d NaN/range frames, %d repeated, %d gaps, %d bad requests\n",
               g.sent, g.rejected_frames, g.out_of_order, g.gaps, g.rejected_requests);
        printf("rt_robot: bezkickd: dropped %d rejected_frames %d out_of_order %d gaps %d rejected_requests %d frames %d\n",
               r->st.dropped_packets, r->st.rejected_frames, r->st.out_of_order,
               r->st.sequence_gaps, r->st.rejected_requests, r->st.sensor_frames);
        if (r->st.dropped_packets != g.dropped)
            errors += fail("dropped_packets %lld, sent %lld", (long long)(r->st.dropped_packets), (long long)(g.dropped));
        if (r->st.rejected_frames != g.rejected_frames)
            errors += fail("rejected_frames %lld, sent %lld", (long long)(r->st.rejected_frames), (long long)(g.rejected_frames));
        if (r->st.out_of_order != g.out_of_order)
            errors += fail("out_of_order %lld, sent %lld", (long long)(r->st.out_of_order), (long long)(g.out_of_order));
        if (r->st.sequence_gaps != g.gaps)
            errors += fail("sequence_gaps %lld, made %lld", (long long)(r->st.sequence_gaps), (long long)(g.gaps));
        if (g.misnamed)
            errors += fail("%d refusals did not name their own request", g.misnamed);
        if (r->st.rejected_requests != g.rejected_requests)
            errors += fail("rejected_requests %lld, sent %lld", (long long)(r->st.rejected_requests), (long long)(g.rejected_requests));
        if (r->st.sensor_frames != n_sent)
            errors += fail("sensor_frames %lld, answered %lld", (long long)(r->st.sensor_frames), (long long)(n_sent));
        {
            int ours = 0, c2, k2;
            for (c2 = 1; c2 < 4; c2 += 2)
                for (k2 = 0; k2 < BK_BUS_NUM_DROP_REASONS; ++k2)
                    ours += r->drops[c2][k2];
            if (ours != g.robot_drops)
                errors += fail("our bus dropped %lld on COMMAND/STATUS, sent %lld", (long long)(ours), (long long)(g.robot_drops));
        }
        lcm_destroy(raw);
    }

    /* Offline: the engine library on the same frames and the same request. */
    if (!no_offline) {
        bk_motion_set *set = calloc(1, sizeof *set);
        const bk_robot_model *rm = bk_robot_model_by_name(robot_name);
        bk_engine *e = calloc(1, sizeof *e);
        int64_t first_ts = sent[0].timestamp_us;
        bk_rt_stream stream;
        int mismatches = 0;
        if (!set || !e || !rm || bk_motion_set_load_dir(set, motions, err, sizeof err) != 0)
            return fail("offline set-up: %s", err);
        bk_engine_init(e, rm);
        bk_rt_stream_init(&stream);
        for (i = 0; i < n_sent; ++i) {
            bk_sensors s;
            bk_joint_command c;
            bk_engine_status st;
            bk_real dt;
            int j, kind;
            if (kick_before[i]) {
                bk_kick_request req;
                const bk_motion_file *mf = bk_motion_set_find(set, motion);
                memset(&req, 0, sizeof req);
                req.motion = mf ? &mf->motion : NULL;
                req.kicking_foot = foot;
                req.use_ball = 1;
                req.ball = bk_v3(ball[0], ball[1], ball[2]);
                req.direction_rad = dir;
                req.com_balance = 1;
                req.gyro_balance = 1;
                if (bk_engine_start(e, &req) != BK_START_OK)
                    errors += fail("offline start refused");
            }
            /* bezkickd's dt rule (bk_rt_stream.h), on the frames it answered */
            kind = bk_rt_stream_accept(&stream, sent[i].sequence, restart_before[i]);
            dt = (bk_real)bk_rt_stream_dt_us(&stream, kind, sent[i].timestamp_us) * BK_R(1e-6);
            memset(&s, 0, sizeof s);
            s.time_s = (bk_real)((double)(sent[i].timestamp_us - first_ts) * 1e-6);
            for (j = 0; j < 25; ++j)
                s.joints[j] = sent[i].joint_position[j];
            s.gyro = bk_v3(sent[i].gyro[0], sent[i].gyro[1], sent[i].gyro[2]);
            s.accel = bk_v3(sent[i].accel[0], sent[i].accel[1], sent[i].accel[2]);
            s.torso_roll = sent[i].torso_angle[0];
            s.torso_pitch = sent[i].torso_angle[1];
            for (j = 0; j < 8; ++j)
                s.fsr[j] = sent[i].fsr[j];
            bk_engine_step(e, &s, dt, &c, &st);
            if (memcmp(c.position, got[i].joint_position, sizeof c.position) != 0 ||
                memcmp(c.stiffness, got[i].joint_stiffness, sizeof c.stiffness) != 0) {
                if (mismatches++ < 3)
                    fprintf(stderr, "rt_robot: frame %lld differs from the offline engine\n",
                            (long long)sent[i].sequence);
            }
        }
        if (mismatches)
            errors += fail("%lld of %lld commands differ from the offline engine", (long long)(mismatches), (long long)(n_sent));
        else
            printf("rt_robot: %d commands, each with its frame's sequence number, equal bit for bit to the offline engine\n",
                   n_sent);
        free(set);
        free(e);
    }
    if (record) {
        FILE *fp = fopen(record, "w");
        if (!fp)
            return fail("cannot write %s", record);
        for (i = 0; i < n_sent; ++i) {
            int j;
            fprintf(fp, "%lld", (long long)got[i].sequence);
            for (j = 0; j < 25; ++j)
                fprintf(fp, " %a", (double)got[i].joint_position[j]);
            for (j = 0; j < 25; ++j)
                fprintf(fp, " %a", (double)got[i].joint_stiffness[j]);
            fprintf(fp, "\n");
        }
        fclose(fp);
    }
    if (rtt_path && n_sent > 0) {
        FILE *fp = fopen(rtt_path, "w");
        if (!fp)
            return fail("cannot write %s", rtt_path);
        qsort(rtt_us, (size_t)n_sent, sizeof rtt_us[0], cmp_i64);
        fprintf(fp, "%d %lld %lld %lld\n", n_sent, (long long)rtt_us[n_sent / 2],
                (long long)rtt_us[(size_t)n_sent * 99 / 100], (long long)rtt_us[n_sent - 1]);
        fclose(fp);
    }
    bk_bus_close(bus);
    free(r);
    return errors ? 1 : 0;
}
