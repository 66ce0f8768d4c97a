/* bezkickd - the 50 Hz firmware process: answers every sensor frame of the robot side (the
 * DCM, or nao_sim) with one joint command from one bk_engine_step, publishes the engine
 * status, takes kick requests, reloads motions on SIGHUP. Options: bezkickd --help;
 * behaviour and exit codes: docs/runtime.md. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "bk_bus.h"
#include "bk_rt_daemon.h"
#include "bk_rt_log.h"
#include "bk_version.h"

enum {
    EXIT_OK = 0,
    EXIT_RUNTIME = 1,   /* transport could not open or failed while running */
    EXIT_USAGE = 2,     /* bad command line */
    EXIT_MOTIONS = 3,   /* the motion directory did not load at start */
    EXIT_STATS = 4      /* --stats-json could not be written */
};

static volatile sig_atomic_t g_stop = 0, g_reload = 0;

static void on_stop(int sig) { g_stop = sig; }
static void on_hup(int sig) { (void)sig; g_reload = 1; }

/* bezkickd-fixed is this file built on the Q16.16 engine (mk/fixed.mk). */
#define BK_ARITHMETIC (BK_REAL_IS_FIXED ? "Q16.16 fixed point (libfixmath)" : "float")

static void usage(FILE *f)
{
    fprintf(f,
            "usage: %s [options]\n"
            "  --transport lcm|dds   message transport (default lcm)\n"
            "  --lcm-url URL         LCM provider URL (default: $LCM_DEFAULT_URL, else LCM's own\n"
            "                        udpm://239.255.76.67:7667?ttl=0: multicast that stays on\n"
            "                        this host; LCM has no authentication, docs/runtime.md)\n"
            "  --dds-domain N        DDS domain id 0..232 (default 0)\n"
            "  --motions DIR         motion directory (default motions/); SIGHUP reloads it\n"
            "  --robot NAME          nao_v5 (default), nao_v6, nao_v4, nao_v33\n"
            "  --log-level LEVEL     error, warn, info (default), debug\n"
            "  --frames N            exit after answering N sensor frames\n"
            "  --max-seconds S       exit after S seconds (fractions allowed, e.g. 2.5)\n"
            "  --stats-json FILE     write the latency figures and counters at exit\n"
            "  --version             print the version\n"
            "  --help                this text\n"
            "exit codes: 0 ok, 1 transport error (at start: the bus cannot be opened, e.g. no\n"
            "  LCM tcpq server at the URL), 2 usage, 3 motions failed to load, 4 the --stats-json\n"
            "  file cannot be written (checked at start, and at exit)\n"
            "engine arithmetic: %s\n",
            BK_REAL_IS_FIXED ? "bezkickd-fixed" : "bezkickd", BK_ARITHMETIC);
}

static int parse_long(const char *s, long lo, long hi, long *out)
{
    char *end;
    long v;
    errno = 0;
    v = strtol(s, &end, 10);
    if (errno || end == s || *end || v < lo || v > hi)
        return -1;
    *out = v;
    return 0;
}

/* Seconds as a decimal (0.5, 2.5): every duration on bezkick's command lines takes fractions. */
static int parse_seconds(const char *s, double lo, double hi, double *out)
{
    char *end;
    double v;
    errno = 0;
    v = strtod(s, &end);
    if (errno || end == s || *end || !(v >= lo && v <= hi))
        return -1;
    *out = v;
    return 0;
}

static int write_stats(const char *path, const bk_rt *rt, double seconds)
{
    FILE *f = fopen(path, "w");
    int ok;
    if (!f)
        return -1;
    fprintf(f,
            "{\"frames\": %u, \"commands\": %llu, \"seconds\": %.3f,\n"
            " \"latency_us\": {\"median\": %u, \"p99\": %u, \"max\": %u, \"count\": %llu},\n"
            " \"dropped_packets\": %u, \"rejected_frames\": %u, \"sequence_gaps\": %u,\n"
            " \"out_of_order\": %u, \"rejected_requests\": %u, \"watchdog_trips\": %u,\n"
            " \"publish_errors\": %u, \"instance_id\": \"%016llx\", \"passive\": %d,\n"
            " \"foreign_instance\": \"%016llx\", \"foreign_packets\": %u, \"queue_drops\": %u,\n"
            " \"resyncs\": %u, \"robot_restarts\": %u, \"session_drops\": %u,\n"
            " \"delayed_frames\": %u, \"sensor_age_max_us\": %lld}\n",
            rt->sensor_frames, (unsigned long long)rt->commands, seconds,
            bk_latency_quantile_us(&rt->latency, 0.5), bk_latency_quantile_us(&rt->latency, 0.99),
            rt->latency.max_us, (unsigned long long)rt->latency.count, rt->dropped_packets,
            rt->rejected_frames_bus + rt->est.bad_sensor_frames, rt->stream.gaps,
            rt->stream.out_of_order, rt->rejected_requests, rt->watchdog_trips, rt->publish_errors,
            (unsigned long long)rt->instance_id, rt->passive,
            (unsigned long long)rt->foreign_instance, rt->foreign_packets, rt->queue_drops,
            rt->stream.resyncs, rt->robot_restarts, rt->session_drops, rt->delayed_frames,
            (long long)rt->age_max_us);
    ok = ferror(f) == 0;
    return (fclose(f) == 0 && ok) ? 0 : -1;
}

/* Can path be written at exit? Checked at start so a wrong path fails at once, not after a
 * whole session (issue 22). An existing file is left as it is; a new one is removed again. */
static int check_writable(const char *path)
{
    struct stat st;
    const int existed = stat(path, &st) == 0;
    FILE *f;
    if (existed && !S_ISREG(st.st_mode)) {
        errno = EISDIR;
        if (!S_ISDIR(st.st_mode))
            errno = EINVAL;
        return -1;
    }
    f = fopen(path, "a");
    if (!f)
        return -1;
    fclose(f);
    if (!existed)
        (void)remove(path);
    return 0;
}

int main(int argc, char **argv)
{
    bk_bus_config cfg;
    const char *motions = "motions", *robot = "nao_v5", *stats = NULL;
    long frames = 0, dom = 0;
    double max_s = 0;
    int level = BK_LOG_INFO, i, code = EXIT_OK;
    const bk_robot_model *rm;
    bk_rt *rt;
    bk_bus *bus;
    bk_bus_handlers h;
    char err[512];
    struct sigaction sa;
    int64_t t_start;

    memset(&cfg, 0, sizeof cfg);
    cfg.transport = BK_BUS_LCM;
    bk_log_setup("bezkickd", level);
    for (i = 1; i < argc; ++i) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return EXIT_OK;
        }
        if (strcmp(a, "--version") == 0) {
            printf("%s %s\n", BK_REAL_IS_FIXED ? "bezkickd-fixed" : "bezkickd", BEZKICK_VERSION);
            return EXIT_OK;
        }
        if (!v) {
            fprintf(stderr, "bezkickd: %s: unknown option or missing value (see --help)\n", a);
            return EXIT_USAGE;
        }
        ++i;
        if (strcmp(a, "--transport") == 0) {
            if (strcmp(v, "lcm") == 0)
                cfg.transport = BK_BUS_LCM;
            else if (strcmp(v, "dds") == 0)
                cfg.transport = BK_BUS_DDS;
            else {
                fprintf(stderr, "bezkickd: --transport %s: must be lcm or dds\n", v);
                return EXIT_USAGE;
            }
        } else if (strcmp(a, "--lcm-url") == 0) {
            cfg.lcm_url = v;
        } else if (strcmp(a, "--dds-domain") == 0) {
            if (parse_long(v, 0, 232, &dom) != 0) {
                fprintf(stderr, "bezkickd: --dds-domain %s: must be 0..232\n", v);
                return EXIT_USAGE;
            }
        } else if (strcmp(a, "--motions") == 0) {
            motions = v;
        } else if (strcmp(a, "--robot") == 0) {
            robot = v;
        } else if (strcmp(a, "--log-level") == 0) {
            level = bk_log_level_from_name(v);
            if (level < 0) {
                fprintf(stderr, "bezkickd: --log-level %s: error, warn, info or debug\n", v);
                return EXIT_USAGE;
            }
        } else if (strcmp(a, "--frames") == 0) {
            if (parse_long(v, 1, 2000000000L, &frames) != 0) {
                fprintf(stderr, "bezkickd: --frames %s: must be 1..2000000000\n", v);
                return EXIT_USAGE;
            }
        } else if (strcmp(a, "--max-seconds") == 0) {
            if (parse_seconds(v, 0.001, 1e8, &max_s) != 0) {
                fprintf(stderr, "bezkickd: --max-seconds %s: seconds, 0.001..1e8\n", v);
                return EXIT_USAGE;
            }
        } else if (strcmp(a, "--stats-json") == 0) {
            stats = v;
        } else {
            fprintf(stderr, "bezkickd: %s: unknown option (see --help)\n", a);
            return EXIT_USAGE;
        }
    }
    cfg.dds_domain = (int)dom;
    bk_log_setup("bezkickd", level);
    rm = bk_robot_model_by_name(robot);
    if (!rm) {
        fprintf(stderr, "bezkickd: --robot %s: nao_v5, nao_v6, nao_v4 or nao_v33\n", robot);
        return EXIT_USAGE;
    }

    if (stats && check_writable(stats) != 0) {
        bk_log(BK_LOG_ERROR, "--stats-json %s: cannot write: %s", stats, strerror(errno));
        return EXIT_STATS;
    }

    rt = malloc(sizeof *rt); /* large (two motion sets): not on the stack */
    if (!rt) {
        bk_log(BK_LOG_ERROR, "out of memory");
        return EXIT_RUNTIME;
    }
    if (bk_rt_init(rt, rm, motions, err, sizeof err) != 0) {
        bk_log(BK_LOG_ERROR, "motions: %s", err);
        free(rt);
        return EXIT_MOTIONS;
    }
    h = bk_rt_handlers(rt);
    bus = bk_bus_open(&cfg, &h, err, sizeof err);
    if (!bus) {
        bk_log(BK_LOG_ERROR, "%s", err);
        free(rt);
        return EXIT_RUNTIME;
    }
    bk_rt_attach(rt, bus);
    bk_bus_skip_own(bus, rt->instance_id); /* its own command / status echoes: not decoded */

    memset(&sa, 0, sizeof sa);
    sigemptyset(&sa.sa_mask);
    sa.sa_handler = on_stop; /* no SA_RESTART: the wait returns EINTR at once */
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sa.sa_handler = on_hup;
    sigaction(SIGHUP, &sa, NULL);
    signal(SIGPIPE, SIG_IGN);

    bk_log(BK_LOG_INFO, "running: instance %016llx, transport %s%s%s, robot %s, %d motion(s) from %s, %s",
           (unsigned long long)rt->instance_id,
           cfg.transport == BK_BUS_LCM ? "lcm" : "dds",
           cfg.transport == BK_BUS_LCM && cfg.lcm_url ? " " : "",
           cfg.transport == BK_BUS_LCM && cfg.lcm_url ? cfg.lcm_url : "", rm->name,
           rt->sets[rt->active].count, motions, BK_ARITHMETIC);
    t_start = bk_rt_now_us();
    while (!g_stop) {
        int64_t now = bk_rt_now_us();
        int r = bk_bus_wait(bus, bk_rt_next_timeout_ms(rt, now));
        if (r < 0 && errno != EINTR) {
            bk_log(BK_LOG_ERROR, "transport failed: %s", strerror(errno));
            code = EXIT_RUNTIME;
            break;
        }
        if (g_reload) {
            g_reload = 0;
            bk_rt_reload(rt);
        }
        now = bk_rt_now_us();
        bk_rt_tick(rt, now);
        if (frames > 0 && rt->sensor_frames >= (uint32_t)frames)
            break;
        if (max_s > 0 && (double)(now - t_start) >= max_s * 1e6)
            break;
    }
    if (g_stop)
        bk_log(BK_LOG_INFO, "signal %d: stopping", (int)g_stop);
    bk_log(BK_LOG_INFO,
           "frames %u, latency median %u us, p99 %u us, max %u us; dropped %u, rejected frames %u, "
           "gaps %u, out of order %u, resyncs %u, refused requests %u, watchdog trips %u, "
           "queue drops %u, foreign packets %u",
           rt->sensor_frames, bk_latency_quantile_us(&rt->latency, 0.5),
           bk_latency_quantile_us(&rt->latency, 0.99), rt->latency.max_us, rt->dropped_packets,
           rt->rejected_frames_bus + rt->est.bad_sensor_frames, rt->stream.gaps,
           rt->stream.out_of_order, rt->stream.resyncs, rt->rejected_requests, rt->watchdog_trips,
           rt->queue_drops, rt->foreign_packets);
    if (stats && write_stats(stats, rt, (double)(bk_rt_now_us() - t_start) * 1e-6) != 0) {
        bk_log(BK_LOG_ERROR, "--stats-json %s: cannot write: %s", stats, strerror(errno));
        if (code == EXIT_OK)
            code = EXIT_STATS;
    }
    bk_bus_close(bus);
    free(rt);
    return code;
}
