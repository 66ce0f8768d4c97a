/* bezkick-kick - send one kick request to bezkickd and follow its lifecycle (accepted,
 * updated, running, done, aborted, refused) until it ends. The request is addressed to the
 * firmware instance heard first, and only that instance's statuses are followed.
 * Options: bezkick-kick --help. Exit: 0 the kick (or the update) ran to its end, 1 transport
 * error, 2 usage, 3 refused (the reason is printed), 4 timed out (no bezkickd, no answer, or
 * the kick did not end), 5 aborted (by the firmware, or the firmware instance changed). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bk_bus.h"
#include "bk_motion_loader.h"
#include "bk_version.h"

enum { KICK_DONE = 0, KICK_TRANSPORT = 1, KICK_USAGE = 2, KICK_REFUSED = 3, KICK_TIMEOUT = 4,
       KICK_ABORTED = 5 };

#define ST(x) BEZKICK_ENGINE_STATUS_T_##x

typedef struct {
    int have;      /* a status of the followed instance arrived since the last look */
    int any;       /* any active firmware was heard */
    int64_t instance;     /* the followed firmware instance (0: none yet) */
    double instance_seen; /* when it was last heard, s */
    int64_t other;        /* another active instance heard after it */
    bezkick_engine_status_t st;
} watch;

static volatile sig_atomic_t g_stop = 0;
static void on_stop(int sig) { g_stop = sig; }

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static void on_status(void *c, const bezkick_engine_status_t *m)
{
    watch *w = c;
    if (m->state == ST(STATE_PASSIVE))
        return; /* an instance that stopped commanding: not the robot's firmware */
    if (w->instance == 0)
        w->instance = m->instance_id;
    if (m->instance_id != w->instance) {
        w->other = m->instance_id;
        return;
    }
    w->instance_seen = now_s();
    w->st = *m;
    w->have = 1;
    w->any = 1;
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: bezkick-kick [options]\n"
            "  --motion NAME        motion to run (default kick_forward)\n"
            "  --foot left|right|either  kicking foot (default right; either: the firmware picks\n"
            "                       the foot whose region holds the ball, docs/runtime.md)\n"
            "  --ball X,Y[,Z]       ball centre in the robot frame, m (Z default -0.1925: the centre\n"
            "                       of a 32.5 mm-radius ball on the ground at the stand height);\n"
            "                       without it the motion runs as authored\n"
            "  --direction DEG      target direction, degrees: 0 straight, +90 to the left\n"
            "  --distance M         how far the ball should roll, m (kick power; default 0 = full)\n"
            "  --no-balance         COM and gyro balancing off (--no-com, --no-gyro: one of them)\n"
            "  --id N               request id (default: from the clock)\n"
            "  --transport lcm|dds  (default lcm)   --lcm-url URL   --dds-domain N\n"
            "  --timeout S          give up after S seconds (fractions allowed; default 15)\n"
            "  --motions DIR        where to read the running motion's phase names (default\n"
            "                       motions/, as bezkickd; phase numbers when it is not there)\n"
            "  --version            print the version\n"
            "  --help               this text (also without arguments)\n"
            "exit codes: 0 kick (or its update) done, 1 transport error, 2 usage, 3 refused,\n"
            "            4 timeout, 5 aborted (by the firmware, or the firmware restarted)\n");
}

static const char *state_name(int s)
{
    switch (s) {
    case BEZKICK_ENGINE_STATUS_T_STATE_STAND: return "stand";
    case BEZKICK_ENGINE_STATUS_T_STATE_RUNNING: return "running";
    case BEZKICK_ENGINE_STATUS_T_STATE_DONE: return "done";
    case BEZKICK_ENGINE_STATUS_T_STATE_HOLD: return "hold (sensors stale)";
    default: return "?";
    }
}

static const char *abort_name(int r)
{
    switch (r) {
    case ST(ABORT_FOREIGN_FIRMWARE): return "another firmware instance commands the robot";
    case ST(ABORT_ENGINE): return "the engine ended the motion early";
    case ST(ABORT_FELL): return "fell";
    default: return "unknown reason";
    }
}

/* What the status's last_request_result means, in words. */
static const char *result_name(int r)
{
    switch (r) {
    case ST(REQUEST_BUSY): return "busy";
    case ST(REQUEST_INVALID): return "invalid";
    case ST(REQUEST_UNKNOWN_MOTION): return "unknown motion";
    case ST(REQUEST_ABORTED): return "aborted";
    case ST(REQUEST_WRONG_INSTANCE): return "wrong firmware instance";
    case ST(REQUEST_OUT_OF_REGION): return "out of region";
    default: return "refused";
    }
}

/* The status flags as their names (engine_status_t.lcm), '|'-joined; "-" when none. Bits
 * without a name print as hex, so nothing is hidden. */
static void flag_names(uint32_t flags, char *out, size_t len)
{
    static const struct { uint32_t bit; const char *name; } names[] = {
        {ST(FLAG_UNREACHABLE), "unreachable"}, {ST(FLAG_JOINT_LIMIT), "joint_limit"},
        {ST(FLAG_BAD_SENSORS), "bad_sensors"}, {ST(FLAG_CONTACT_REACH), "contact_reach"},
        {ST(FLAG_REQUEST_REJECTED), "request_rejected"}, {ST(FLAG_YAW_RESIDUAL), "yaw_residual"},
        {ST(FLAG_STALE_SENSORS), "stale_sensors"}, {ST(FLAG_RELOAD_FAILED), "reload_failed"},
        {ST(FLAG_FOREIGN_FIRMWARE), "foreign_firmware"}, {ST(FLAG_SPEED_LIMITED), "speed_limited"},
        {ST(FLAG_ACCEL_LIMITED), "accel_limited"}, {ST(FLAG_SWING_SCALED), "swing_scaled"},
        {ST(FLAG_SWING_FLOOR), "swing_floor"}, {ST(FLAG_SAFE_START), "safe_start"},
        {ST(FLAG_GYRO_FAULT), "gyro_fault"}, {ST(FLAG_JOINT_FAULT), "joint_fault"},
        {ST(FLAG_JOINT_DEVIATION), "joint_deviation"}, {ST(FLAG_IMU_FAULT), "imu_fault"},
        {ST(FLAG_FSR_FAULT), "fsr_fault"}, {ST(FLAG_CAPTURE_STEP), "capture_step"},
        {ST(FLAG_FALLEN), "fallen"}, {ST(FLAG_SWING_CLEAR), "swing_clear"},
    };
    size_t i, n = 0;
    uint32_t rest = flags;
    out[0] = '\0';
    for (i = 0; i < sizeof names / sizeof names[0]; ++i)
        if (flags & names[i].bit) {
            n += (size_t)snprintf(out + n, n < len ? len - n : 0, "%s%s", n ? "|" : "", names[i].name);
            rest &= ~names[i].bit;
        }
    if (rest)
        n += (size_t)snprintf(out + n, n < len ? len - n : 0, "%s0x%x", n ? "|" : "", (unsigned)rest);
    if (n == 0)
        snprintf(out, len, "-");
}

/* Phase names of the motion the firmware runs, read from DIR/NAME.json once per name (the
 * status carries the index only); NULL when the file is not there or does not load. */
typedef struct {
    char name[32];
    int tried, count; /* count < 0: no names */
    char phases[BK_MAX_PHASES][BK_NAME_LEN];
} phase_names;

static const char *phase_name(phase_names *pn, const char *dir, const char *motion, int phase)
{
    char path[512], err[256];
    if (strcmp(pn->name, motion) != 0 || !pn->tried) {
        bk_motion_file *mf = malloc(sizeof *mf); /* large: not on the stack, freed at once */
        int i;
        memcpy(pn->name, motion, strnlen(motion, sizeof pn->name - 1));
        pn->name[strnlen(motion, sizeof pn->name - 1)] = '\0';
        pn->tried = 1;
        pn->count = -1;
        snprintf(path, sizeof path, "%s/%s.json", dir, motion);
        if (mf != NULL && motion[0] && bk_motion_file_load(path, mf, err, sizeof err) == 0) {
            pn->count = mf->motion.num_phases;
            for (i = 0; i < pn->count; ++i)
                snprintf(pn->phases[i], sizeof pn->phases[i], "%s", mf->motion.phases[i].name);
        }
        free(mf);
    }
    if (phase < 0 || phase >= pn->count)
        return NULL;
    return pn->phases[phase];
}

/* The whole reason (engine_status_t.reason, 256 bytes; last_error is its first 95). */
static void error_text(const bezkick_engine_status_t *st, char why[257])
{
    int i;
    for (i = 0; i < 256 && st->reason[i]; ++i)
        why[i] = (char)st->reason[i];
    if (i == 0)
        for (; i < 96 && st->last_error[i]; ++i)
            why[i] = (char)st->last_error[i];
    why[i] = '\0';
}

static int parse_double(const char *s, double *out)
{
    char *end;
    errno = 0;
    *out = strtod(s, &end);
    return (errno || end == s || *end || !isfinite(*out)) ? -1 : 0;
}

int main(int argc, char **argv)
{
    bk_bus_config cfg;
    bk_bus_handlers h;
    bezkick_kick_request_t q;
    watch w;
    const char *motion = "kick_forward", *motions_dir = "motions";
    phase_names pn;
    double timeout = 15.0, t0, last_send = 0.0, dir = 0.0;
    char err[512], *end;
    int i, sends = 0, accepted = 0, last_phase = -2, last_state = -1;
    long long id = (long long)(now_s() * 1000.0) % 1000000000LL, followed;
    bk_bus *bus;
    struct sigaction sa;

    memset(&cfg, 0, sizeof cfg);
    memset(&q, 0, sizeof q);
    memset(&w, 0, sizeof w);
    memset(&pn, 0, sizeof pn);
    cfg.transport = BK_BUS_LCM;
    q.kicking_foot = BEZKICK_KICK_REQUEST_T_FOOT_RIGHT;
    q.com_balance = 1;
    q.gyro_balance = 1;
    if (argc < 2) { /* a kick needs at least one deliberate word */
        usage(stderr);
        return KICK_USAGE;
    }
    for (i = 1; i < argc; ++i) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return KICK_DONE;
        }
        if (strcmp(a, "--version") == 0) {
            printf("bezkick-kick %s\n", BEZKICK_VERSION);
            return KICK_DONE;
        }
        if (strcmp(a, "--no-balance") == 0) { q.com_balance = q.gyro_balance = 0; continue; }
        if (strcmp(a, "--no-com") == 0) { q.com_balance = 0; continue; }
        if (strcmp(a, "--no-gyro") == 0) { q.gyro_balance = 0; continue; }
        if (!v) {
            fprintf(stderr, "bezkick-kick: %s: unknown option or missing value (see --help)\n", a);
            return KICK_USAGE;
        }
        ++i;
        if (strcmp(a, "--motion") == 0) {
            if (strlen(v) == 0 || strlen(v) > 31) {
                fprintf(stderr, "bezkick-kick: --motion: 1..31 characters\n");
                return KICK_USAGE;
            }
            motion = v;
        } else if (strcmp(a, "--foot") == 0) {
            if (strcmp(v, "left") == 0) q.kicking_foot = BEZKICK_KICK_REQUEST_T_FOOT_LEFT;
            else if (strcmp(v, "right") == 0) q.kicking_foot = BEZKICK_KICK_REQUEST_T_FOOT_RIGHT;
            else if (strcmp(v, "either") == 0) q.kicking_foot = BEZKICK_KICK_REQUEST_T_FOOT_EITHER;
            else { fprintf(stderr, "bezkick-kick: --foot left|right|either\n"); return KICK_USAGE; }
        } else if (strcmp(a, "--ball") == 0) {
            double b[3] = {0.0, 0.0, -0.1925};
            int n = 0;
            const char *p = v;
            while (n < 3) {
                b[n] = strtod(p, &end);
                if (end == p || !isfinite(b[n]))
                    break;
                ++n;
                if (*end == ',') p = end + 1;
                else break;
            }
            if (n < 2 || *end != '\0') {
                fprintf(stderr, "bezkick-kick: --ball X,Y[,Z] in metres\n");
                return KICK_USAGE;
            }
            q.use_ball = 1;
            for (n = 0; n < 3; ++n)
                q.ball_position[n] = (float)b[n];
        } else if (strcmp(a, "--direction") == 0) {
            if (parse_double(v, &dir) != 0 || dir < -180.0 || dir > 180.0) {
                fprintf(stderr, "bezkick-kick: --direction: degrees, -180..180\n");
                return KICK_USAGE;
            }
            q.target_direction = (float)(dir * 3.14159265358979323846 / 180.0);
        } else if (strcmp(a, "--distance") == 0) {
            double dist;
            if (parse_double(v, &dist) != 0 || !(dist >= 0.0 && dist <= 20.0)) {
                fprintf(stderr, "bezkick-kick: --distance: metres in [0, 20]\n");
                return KICK_USAGE;
            }
            q.target_distance = (float)dist;
        } else if (strcmp(a, "--id") == 0) {
            id = strtoll(v, &end, 10);
            if (*end || end == v) { fprintf(stderr, "bezkick-kick: --id: an integer\n"); return KICK_USAGE; }
        } else if (strcmp(a, "--transport") == 0) {
            if (strcmp(v, "lcm") == 0) cfg.transport = BK_BUS_LCM;
            else if (strcmp(v, "dds") == 0) cfg.transport = BK_BUS_DDS;
            else { fprintf(stderr, "bezkick-kick: --transport lcm|dds\n"); return KICK_USAGE; }
        } else if (strcmp(a, "--lcm-url") == 0) {
            cfg.lcm_url = v;
        } else if (strcmp(a, "--dds-domain") == 0) {
            long d = strtol(v, &end, 10);
            if (*end || end == v || d < 0 || d > 232) { fprintf(stderr, "bezkick-kick: --dds-domain 0..232\n"); return KICK_USAGE; }
            cfg.dds_domain = (int)d;
        } else if (strcmp(a, "--timeout") == 0) {
            if (parse_double(v, &timeout) != 0 || timeout <= 0.0) {
                fprintf(stderr, "bezkick-kick: --timeout: seconds > 0\n");
                return KICK_USAGE;
            }
        } else if (strcmp(a, "--motions") == 0) {
            motions_dir = v;
        } else {
            fprintf(stderr, "bezkick-kick: %s: unknown option (see --help)\n", a);
            return KICK_USAGE;
        }
    }
    q.request_id = id;
    followed = id;
    for (i = 0; motion[i] && i < 31; ++i)
        q.motion[i] = (int8_t)motion[i];

    memset(&h, 0, sizeof h);
    h.ctx = &w;
    h.on_status = on_status;
    bus = bk_bus_open(&cfg, &h, err, sizeof err);
    if (!bus) {
        fprintf(stderr, "bezkick-kick: %s\n", err);
        return KICK_TRANSPORT;
    }
    memset(&sa, 0, sizeof sa);
    sigemptyset(&sa.sa_mask);
    sa.sa_handler = on_stop;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);

    t0 = now_s();
    while (!g_stop && now_s() - t0 < timeout) {
        int r = bk_bus_wait(bus, 20);
        const bezkick_engine_status_t *st = &w.st;
        char why[257];
        if (r < 0 && errno != EINTR) {
            fprintf(stderr, "bezkick-kick: transport failed: %s\n", strerror(errno));
            bk_bus_close(bus);
            return KICK_TRANSPORT;
        }
        /* The followed instance went silent while another answers: it restarted (or was
         * replaced), and whatever it had taken is gone. */
        if (w.instance != 0 && w.other != 0 && now_s() - w.instance_seen > 0.5) {
            if (accepted) {
                printf("request %lld: aborted: the firmware instance changed (%016llx -> %016llx)\n",
                       id, (unsigned long long)w.instance, (unsigned long long)w.other);
                bk_bus_close(bus);
                return KICK_ABORTED;
            }
            w.instance = 0; /* not accepted yet: follow the new one, send again */
            w.other = 0;
            w.any = 0;
            sends = 0;
            continue;
        }
        /* Send once a firmware is heard (so DDS has matched), addressed to it; again after
         * 0.5 s without an answer, at most 4 times, same id. */
        if (!accepted && w.any && (sends == 0 || (now_s() - last_send > 0.5 && sends < 4))) {
            q.firmware_instance = w.instance;
            if (bk_bus_publish_kick_request(bus, &q) != 0) {
                fprintf(stderr, "bezkick-kick: publish failed\n");
                bk_bus_close(bus);
                return KICK_TRANSPORT;
            }
            sends++;
            last_send = now_s();
            w.have = 0;
            continue;
        }
        if (!w.have || sends == 0)
            continue;
        w.have = 0;
        if (!accepted) {
            if (st->last_request_id == id && st->last_request_result < 0) {
                error_text(st, why);
                printf("request %lld: refused (%s): %s\n", id, result_name(st->last_request_result), why);
                bk_bus_close(bus);
                return KICK_REFUSED;
            }
            if (st->request_id != id)
                continue;
            accepted = 1;
            {
                /* The motion the firmware runs: for "kick", the one the planner picked. */
                char picked[33];
                int k;
                for (k = 0; k < 32 && st->motion[k]; ++k)
                    picked[k] = (char)st->motion[k];
                picked[k] = '\0';
                printf("request %lld: %s '%s', motion %s, %s foot (firmware instance %016llx)\n", id,
                       st->request_state == ST(REQ_UPDATED) ? "accepted, updating the running motion" : "accepted",
                       motion, picked, st->kicking_foot == ST(FOOT_LEFT) ? "left" : "right",
                       (unsigned long long)w.instance);
            }
        }
        /* Someone else updated the motion we asked for: its end is ours. */
        if (st->request_id != followed) {
            if (st->request_state == ST(REQ_UPDATED) || (st->request_state == ST(REQ_RUNNING) &&
                                                        st->state == ST(STATE_RUNNING))) {
                printf("request %lld: updated by request %lld\n", id, (long long)st->request_id);
                followed = st->request_id;
            } else {
                printf("request %lld: replaced by request %lld before it ended\n", id,
                       (long long)st->request_id);
                bk_bus_close(bus);
                return KICK_ABORTED;
            }
        }
        if (st->state != last_state || st->phase != last_phase) {
            char running[33], flags[400], ph[48];
            const char *pname;
            int k;
            for (k = 0; k < 32 && st->motion[k]; ++k)
                running[k] = (char)st->motion[k];
            running[k] = '\0';
            pname = phase_name(&pn, motions_dir, running, st->phase);
            if (st->phase < 0)
                snprintf(ph, sizeof ph, "-");
            else if (pname)
                snprintf(ph, sizeof ph, "%s", pname);
            else
                snprintf(ph, sizeof ph, "%d", st->phase);
            flag_names((uint32_t)st->flags, flags, sizeof flags);
            printf("t %.2f s  frame %lld  %s  motion %s  phase %s  motion time %.2f s  flags %s\n",
                   now_s() - t0, (long long)st->sequence, state_name(st->state),
                   running[0] ? running : "-", ph, (double)st->motion_time, flags);
            fflush(stdout);
            last_state = st->state;
            last_phase = st->phase;
        }
        if (st->request_state == ST(REQ_DONE)) {
            printf("kick done\n");
            bk_bus_close(bus);
            return KICK_DONE;
        }
        if (st->request_state == ST(REQ_ABORTED)) {
            error_text(st, why);
            printf("request %lld: aborted: %s (%s)\n", id, abort_name(st->abort_reason), why);
            bk_bus_close(bus);
            return KICK_ABORTED;
        }
    }
    fprintf(stderr, "bezkick-kick: %s\n", g_stop ? "interrupted" :
            (!w.any ? "timed out: no status from bezkickd" :
             (!accepted ? "timed out: no answer to the request" : "timed out: the kick did not end")));
    bk_bus_close(bus);
    return KICK_TIMEOUT;
}
