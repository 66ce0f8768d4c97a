/* test_lola_conformance.c - bezkick-lola against a test peer that speaks LoLA (the server side:
 * a Unix stream socket, one MessagePack sensor map per cycle, one command map back) and plays
 * the firmware on LCM (answers the bridge's sensor_frame_t with joint_command_t).
 *
 * The peer builds and reads the maps with msgpack-c directly from its own table of LoLA's keys
 * (docs/robot.md "LoLA"), not with the bridge's code. The bridge under test is the binary in
 * $BEZKICK_LOLA (the ASan + UBSan build in make check); it runs in the caller's network
 * namespace (tools/netns-run.sh). Each test starts its own bridge and checks what it sends to
 * LoLA, what it publishes to the firmware, its status channel, its log and its exit. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cmocka.h>
#include <cjson/cJSON.h>
#include <lcm/lcm.h>
#include <msgpack.h>

#include "bezkick_lola_status_t.h"
#include "bk_bus.h"
#include "bk_robot_model.h"

#define NJ 25
#define CYCLE_S 0.012

/* LoLA's keys as the sources list them (docs/robot.md "LoLA"). */
static const struct {
    const char *name;
    int size;
} kSensorKeys[] = {{"RobotConfig", 4}, {"Accelerometer", 3}, {"Angles", 2}, {"Battery", 4},
                   {"Current", 25},    {"FSR", 8},           {"Gyroscope", 3}, {"Position", 25},
                   {"Sonar", 2},       {"Stiffness", 25},    {"Temperature", 25}, {"Touch", 14},
                   {"Status", 25}};
enum { K_CONFIG, K_ACCEL, K_ANGLES, K_BATTERY, K_CURRENT, K_FSR, K_GYRO, K_POSITION, K_SONAR,
       K_STIFFNESS, K_TEMPERATURE, K_TOUCH, K_STATUS, K_NUM };
static const struct {
    const char *name;
    int size;
} kCommandKeys[] = {{"Position", 25}, {"Stiffness", 25}, {"Chest", 3}, {"LEar", 10}, {"REar", 10},
                    {"LEye", 24},     {"REye", 24},      {"LFoot", 3}, {"RFoot", 3}, {"Skull", 12},
                    {"Sonar", 2}};
#define N_COMMAND_KEYS 11

/* ------------------------------------------------------------------ sensor packets */

typedef struct {
    float pos[NJ], stiff[NJ], cur[NJ], temp[NJ];
    int status[NJ];
    float accel[3], gyro[3], angles[2], fsr[8], battery[4], sonar[2], touch[14];
    unsigned omit; /* bit per K_*: leave the key out */
} sensors;

static void sensors_default(sensors *s, int cycle)
{
    memset(s, 0, sizeof *s);
    for (int j = 0; j < NJ; ++j) {
        s->pos[j] = 0.0f;
        s->stiff[j] = 1.0f;
        s->cur[j] = 0.01f * (float)j;
        s->temp[j] = 30.0f + 0.1f * (float)j;
    }
    s->pos[10] = s->pos[15] = 0.5f; /* knees slightly bent: inside their limits */
    /* LoLA's accelerometer: about -9.81 on z when upright; a little noise so it is not stuck. */
    s->accel[0] = 0.1f + 1e-4f * (float)(cycle % 7);
    s->accel[1] = -0.2f;
    s->accel[2] = -9.81f;
    s->gyro[0] = 0.01f;
    s->gyro[1] = -0.02f + 1e-5f * (float)(cycle % 5);
    s->gyro[2] = 0.03f;
    s->angles[0] = 0.004f;
    s->angles[1] = -0.005f;
    for (int i = 0; i < 8; ++i)
        s->fsr[i] = 0.1f * (float)(i + 1);
    s->battery[0] = 0.8f;  /* charge */
    s->battery[1] = 0.0f;  /* status */
    s->battery[2] = -1.0f; /* current, A */
    s->battery[3] = 35.0f; /* temperature, degC */
    s->sonar[0] = s->sonar[1] = 1.0f;
}

static void pk_key(msgpack_packer *pk, const char *k)
{
    msgpack_pack_str(pk, strlen(k));
    msgpack_pack_str_body(pk, k, strlen(k));
}

static void pk_floats(msgpack_packer *pk, const char *k, const float *v, int n)
{
    pk_key(pk, k);
    msgpack_pack_array(pk, (size_t)n);
    for (int i = 0; i < n; ++i)
        msgpack_pack_float(pk, v[i]);
}

static void build_sensors(msgpack_sbuffer *sb, const sensors *s)
{
    msgpack_sbuffer_clear(sb);
    msgpack_packer pk;
    msgpack_packer_init(&pk, sb, msgpack_sbuffer_write);
    int n = 0;
    for (int k = 0; k < K_NUM; ++k)
        n += !(s->omit & (1u << k));
    msgpack_pack_map(&pk, (size_t)n);
    static const char *cfg[4] = {"P0000073A03S83I00011", "6.0.0", "P0000074A03S84F00006", "6.0.0"};
    for (int k = 0; k < K_NUM; ++k) {
        if (s->omit & (1u << k))
            continue;
        const char *name = kSensorKeys[k].name;
        switch (k) {
        case K_CONFIG:
            pk_key(&pk, name);
            msgpack_pack_array(&pk, 4);
            for (int i = 0; i < 4; ++i) {
                msgpack_pack_str(&pk, strlen(cfg[i]));
                msgpack_pack_str_body(&pk, cfg[i], strlen(cfg[i]));
            }
            break;
        case K_ACCEL: pk_floats(&pk, name, s->accel, 3); break;
        case K_ANGLES: pk_floats(&pk, name, s->angles, 2); break;
        case K_BATTERY: pk_floats(&pk, name, s->battery, 4); break;
        case K_CURRENT: pk_floats(&pk, name, s->cur, NJ); break;
        case K_FSR: pk_floats(&pk, name, s->fsr, 8); break;
        case K_GYRO: pk_floats(&pk, name, s->gyro, 3); break;
        case K_POSITION: pk_floats(&pk, name, s->pos, NJ); break;
        case K_SONAR: pk_floats(&pk, name, s->sonar, 2); break;
        case K_STIFFNESS: pk_floats(&pk, name, s->stiff, NJ); break;
        case K_TEMPERATURE: pk_floats(&pk, name, s->temp, NJ); break;
        case K_TOUCH: pk_floats(&pk, name, s->touch, 14); break;
        case K_STATUS:
            pk_key(&pk, name);
            msgpack_pack_array(&pk, NJ);
            for (int j = 0; j < NJ; ++j)
                msgpack_pack_int(&pk, s->status[j]);
            break;
        }
    }
}

/* ------------------------------------------------------------------ command maps */

typedef struct {
    int ok; /* exactly LoLA's 11 keys, sizes right, numbers finite float32, Sonar booleans */
    char why[160];
    float pos[NJ], stiff[NJ], chest[3], lear[10], rear[10], leye[24], reye[24], lfoot[3], rfoot[3],
        skull[12];
    int sonar[2];
} command;

static float *command_field(command *c, int k)
{
    switch (k) {
    case 0: return c->pos;
    case 1: return c->stiff;
    case 2: return c->chest;
    case 3: return c->lear;
    case 4: return c->rear;
    case 5: return c->leye;
    case 6: return c->reye;
    case 7: return c->lfoot;
    case 8: return c->rfoot;
    case 9: return c->skull;
    default: return NULL;
    }
}

static void decode_command(const msgpack_object *o, command *c)
{
    memset(c, 0, sizeof *c);
    c->ok = 1;
    if (o->type != MSGPACK_OBJECT_MAP) {
        c->ok = 0;
        snprintf(c->why, sizeof c->why, "command is not a map");
        return;
    }
    int seen[N_COMMAND_KEYS] = {0};
    for (uint32_t i = 0; i < o->via.map.size; ++i) {
        const msgpack_object_kv *kv = &o->via.map.ptr[i];
        int k = -1;
        for (int j = 0; j < N_COMMAND_KEYS; ++j)
            if (kv->key.type == MSGPACK_OBJECT_STR && kv->key.via.str.size == strlen(kCommandKeys[j].name) &&
                memcmp(kv->key.via.str.ptr, kCommandKeys[j].name, kv->key.via.str.size) == 0)
                k = j;
        if (k < 0) {
            c->ok = 0;
            snprintf(c->why, sizeof c->why, "unknown key in command");
            continue;
        }
        ++seen[k];
        if (kv->val.type != MSGPACK_OBJECT_ARRAY || kv->val.via.array.size != (uint32_t)kCommandKeys[k].size) {
            c->ok = 0;
            snprintf(c->why, sizeof c->why, "%s: not an array of %d", kCommandKeys[k].name, kCommandKeys[k].size);
            continue;
        }
        for (uint32_t e = 0; e < kv->val.via.array.size; ++e) {
            const msgpack_object *v = &kv->val.via.array.ptr[e];
            if (k == 10) {
                if (v->type != MSGPACK_OBJECT_BOOLEAN) {
                    c->ok = 0;
                    snprintf(c->why, sizeof c->why, "Sonar: not booleans");
                } else {
                    c->sonar[e] = v->via.boolean;
                }
            } else if (v->type != MSGPACK_OBJECT_FLOAT32 || !isfinite(v->via.f64)) {
                c->ok = 0;
                snprintf(c->why, sizeof c->why, "%s[%u]: not a finite float32", kCommandKeys[k].name, e);
            } else {
                command_field(c, k)[e] = (float)v->via.f64;
            }
        }
    }
    for (int j = 0; j < N_COMMAND_KEYS; ++j)
        if (seen[j] != 1) {
            c->ok = 0;
            snprintf(c->why, sizeof c->why, "%s appears %d times", kCommandKeys[j].name, seen[j]);
        }
}

/* ------------------------------------------------------------------ the peer */

#define MAX_FRAMES 4096
typedef struct {
    char dir[64], sock[128], stats[160], trace[160], log[160];
    int lfd, fd;
    pid_t pid;
    bk_bus *bus;
    lcm_t *lcm;
    msgpack_unpacker unp;
    msgpack_sbuffer sb;
    /* firmware role */
    int answer;
    float fw_pos[NJ], fw_stiff[NJ];
    bezkick_sensor_frame_t frames[MAX_FRAMES];
    int nframes;
    /* bridge status channel */
    bezkick_lola_status_t status;
    int nstatus;
    int commands; /* command maps received */
    bezkick_lola_status_t_subscription_t *sub;
} peer;

/* The bridge of the running test, killed by the teardown if a test fails half-way. */
static pid_t g_bridge = -1;

static void on_frame(void *ctx, const bezkick_sensor_frame_t *m)
{
    peer *p = ctx;
    if (p->nframes < MAX_FRAMES)
        p->frames[p->nframes++] = *m;
    if (p->answer) {
        bezkick_joint_command_t c;
        memset(&c, 0, sizeof c);
        c.sequence = m->sequence;
        memcpy(c.joint_position, p->fw_pos, sizeof c.joint_position);
        memcpy(c.joint_stiffness, p->fw_stiff, sizeof c.joint_stiffness);
        bk_bus_publish_command(p->bus, &c);
    }
}

static void on_lola_status(const lcm_recv_buf_t *rbuf, const char *ch, const bezkick_lola_status_t *m, void *u)
{
    (void)rbuf;
    (void)ch;
    peer *p = u;
    p->status = *m;
    p->nstatus++;
}

static void pump(peer *p, int ms)
{
    bk_bus_wait(p->bus, ms);
    while (lcm_handle_timeout(p->lcm, 0) > 0) {
    }
}

static int accept_bridge(peer *p, double wait_s)
{
    struct pollfd q = {p->lfd, POLLIN, 0};
    const double end = wait_s;
    for (double t = 0; t < end; t += 0.01) {
        pump(p, 0);
        if (poll(&q, 1, 10) > 0) {
            p->fd = accept(p->lfd, NULL, NULL);
            if (p->fd >= 0) {
                fcntl(p->fd, F_SETFL, fcntl(p->fd, F_GETFL) | O_NONBLOCK);
                return 0;
            }
        }
    }
    return -1;
}

/* Start a bridge with the default test options plus extra ones (NULL-terminated). */
static void peer_start(peer *p, ...)
{
    memset(p, 0, sizeof *p);
    p->fd = -1;
    p->answer = 1;
    for (int j = 0; j < NJ; ++j) {
        p->fw_pos[j] = 0.0f;
        p->fw_stiff[j] = 1.0f;
    }
    p->fw_pos[10] = p->fw_pos[15] = 0.5f;
    strcpy(p->dir, "/tmp/bkl-test-XXXXXX");
    assert_non_null(mkdtemp(p->dir));
    snprintf(p->sock, sizeof p->sock, "%s/robocup", p->dir);
    snprintf(p->stats, sizeof p->stats, "%s/stats.json", p->dir);
    snprintf(p->trace, sizeof p->trace, "%s/trace.csv", p->dir);
    snprintf(p->log, sizeof p->log, "%s/bridge.log", p->dir);
    struct sockaddr_un a;
    memset(&a, 0, sizeof a);
    a.sun_family = AF_UNIX;
    strcpy(a.sun_path, p->sock);
    p->lfd = socket(AF_UNIX, SOCK_STREAM, 0);
    assert_true(p->lfd >= 0);
    assert_int_equal(bind(p->lfd, (struct sockaddr *)&a, sizeof a), 0);
    assert_int_equal(listen(p->lfd, 1), 0);
    bk_bus_config cfg = {BK_BUS_LCM, NULL, 0};
    bk_bus_handlers h;
    memset(&h, 0, sizeof h);
    h.ctx = p;
    h.on_sensors = on_frame;
    char err[256];
    p->bus = bk_bus_open(&cfg, &h, err, sizeof err);
    assert_non_null(p->bus);
    p->lcm = lcm_create(NULL);
    assert_non_null(p->lcm);
    p->sub = bezkick_lola_status_t_subscribe(p->lcm, "BEZKICK_LOLA_STATUS", on_lola_status, p);
    msgpack_unpacker_init(&p->unp, 4096);
    msgpack_sbuffer_init(&p->sb);

    const char *bin = getenv("BEZKICK_LOLA");
    assert_non_null(bin);
    const char *argv[40];
    int n = 0;
    argv[n++] = bin;
    argv[n++] = "--lola-socket";
    argv[n++] = p->sock;
    argv[n++] = "--stats-json";
    argv[n++] = p->stats;
    argv[n++] = "--trace";
    argv[n++] = p->trace;
    argv[n++] = "--answer-wait-ms";
    argv[n++] = "1000";
    /* The peer answers at once, faster than LoLA's 12 ms: lockstep, so the limits count per
     * frame; the real-time tests turn the wall-clock guard back on. */
    argv[n++] = "--wall-clock-limits";
    argv[n++] = "off";
    va_list ap;
    va_start(ap, p);
    const char *x;
    while ((x = va_arg(ap, const char *)) != NULL && n < 38)
        argv[n++] = x;
    va_end(ap);
    argv[n] = NULL;
    p->pid = fork();
    assert_true(p->pid >= 0);
    if (p->pid == 0) {
        int fd = open(p->log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(fd, 2);
        execv(bin, (char *const *)argv);
        _exit(127);
    }
    g_bridge = p->pid;
    assert_int_equal(accept_bridge(p, 10.0), 0);
}

/* Send one sensor packet (raw bytes) and wait up to wait_s for one command map. */
static int peer_cycle_raw(peer *p, const void *data, size_t len, command *out, double wait_s)
{
    if (len > 0) {
        size_t off = 0;
        while (off < len) {
            ssize_t n = send(p->fd, (const char *)data + off, len - off, MSG_NOSIGNAL);
            if (n > 0)
                off += (size_t)n;
            else if (n < 0 && errno == EAGAIN)
                poll(&(struct pollfd){p->fd, POLLOUT, 0}, 1, 5);
            else
                return -1;
        }
    }
    struct timespec t0, t;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (;;) {
        msgpack_unpacked u;
        msgpack_unpacked_init(&u);
        if (msgpack_unpacker_next(&p->unp, &u) == MSGPACK_UNPACK_SUCCESS) {
            decode_command(&u.data, out);
            msgpack_unpacked_destroy(&u);
            p->commands++;
            return 1;
        }
        msgpack_unpacked_destroy(&u);
        pump(p, 0);
        struct pollfd q = {p->fd, POLLIN, 0};
        if (poll(&q, 1, 1) > 0) {
            msgpack_unpacker_reserve_buffer(&p->unp, 4096);
            ssize_t n = recv(p->fd, msgpack_unpacker_buffer(&p->unp), msgpack_unpacker_buffer_capacity(&p->unp), 0);
            if (n == 0)
                return -1;
            if (n > 0)
                msgpack_unpacker_buffer_consumed(&p->unp, (size_t)n);
        }
        clock_gettime(CLOCK_MONOTONIC, &t);
        if ((double)(t.tv_sec - t0.tv_sec) + 1e-9 * (double)(t.tv_nsec - t0.tv_nsec) > wait_s)
            return 0;
    }
}

static int peer_cycle(peer *p, const sensors *s, command *out)
{
    build_sensors(&p->sb, s);
    return peer_cycle_raw(p, p->sb.data, p->sb.size, out, 3.0);
}

static int bridge_alive(peer *p)
{
    return waitpid(p->pid, NULL, WNOHANG) == 0;
}

/* Cycles first..end-1 with the default sensors, each answered by the bridge; the last answer
 * in *out. Returns end, the next cycle. */
static int peer_default_cycles(peer *p, int first, int end, command *out)
{
    sensors s;
    for (int k = first; k < end; ++k) {
        sensors_default(&s, k);
        assert_int_equal(peer_cycle(p, &s, out), 1);
    }
    return end;
}

static cJSON *peer_reap(peer *p);

/* Stop the bridge (SIGTERM; the peer sends no more packets, so the bridge's exit ramp ends at
 * once), expect exit 0, return the parsed stats (caller frees). */
static cJSON *peer_stop(peer *p)
{
    for (int i = 0; i < 5; ++i)
        pump(p, 2);
    kill(p->pid, SIGTERM);
    return peer_reap(p);
}

/* Wait for the bridge's exit, expect 0, return the parsed stats (caller frees). */
static cJSON *peer_reap(peer *p)
{
    int st = 0;
    assert_int_equal(waitpid(p->pid, &st, 0), p->pid);
    g_bridge = -1;
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
        char cmd[256];
        snprintf(cmd, sizeof cmd, "cat %s >&2", p->log);
        if (system(cmd) != 0)
            fprintf(stderr, "(no log)\n");
    }
    assert_true(WIFEXITED(st));
    assert_int_equal(WEXITSTATUS(st), 0);
    if (p->fd >= 0)
        close(p->fd);
    close(p->lfd);
    unlink(p->sock);
    FILE *f = fopen(p->stats, "r");
    assert_non_null(f);
    char buf[8192];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
    cJSON *j = cJSON_Parse(buf);
    assert_non_null(j);
    bk_bus_close(p->bus);
    bezkick_lola_status_t_unsubscribe(p->lcm, p->sub);
    lcm_destroy(p->lcm);
    msgpack_unpacker_destroy(&p->unp);
    msgpack_sbuffer_destroy(&p->sb);
    return j;
}

static double stat_num(cJSON *j, const char *k)
{
    cJSON *v = cJSON_GetObjectItem(j, k);
    assert_non_null(v);
    return v->valuedouble;
}

static int log_has(const peer *p, const char *text)
{
    FILE *f = fopen(p->log, "r");
    if (!f)
        return 0;
    char line[1024];
    int found = 0;
    while (!found && fgets(line, sizeof line, f))
        found = strstr(line, text) != NULL;
    fclose(f);
    return found;
}

static void cleanup(peer *p, cJSON *j)
{
    cJSON_Delete(j);
    char cmd[200];
    snprintf(cmd, sizeof cmd, "rm -rf %s", p->dir);
    if (system(cmd) != 0)
        fprintf(stderr, "could not remove %s\n", p->dir);
}

static const bk_robot_model *model(void) { return bk_robot_model_by_name("nao_v5"); }

/* Every position inside the limits, each step within max speed * 12 ms, stiffness 0..1. */
static void assert_safe(const command *c, const command *prev)
{
    const bk_robot_model *rm = model();
    for (int j = 0; j < NJ; ++j) {
        assert_true(c->pos[j] >= (float)rm->joint_min[j] - 1e-6f && c->pos[j] <= (float)rm->joint_max[j] + 1e-6f);
        assert_true(c->stiff[j] >= 0.0f && c->stiff[j] <= 1.0f);
        if (prev) {
            const float lim = (float)(rm->joint_max_speed[j] * CYCLE_S) * 1.0001f + 1e-6f;
            assert_true(fabsf(c->pos[j] - prev->pos[j]) <= lim);
        }
    }
}

/* ------------------------------------------------------------------ tests */

/* Key names, sizes and types of the command map; one answer per cycle; the first answer holds
 * the measured pose; firmware commands reach the joints. */
static void test_command_map_and_cycle(void **state)
{
    (void)state;
    peer p;
    peer_start(&p, NULL);
    sensors s;
    command c, prev;
    int answered = 0;
    p.answer = 0; /* no firmware yet */
    for (int k = 0; k < 100; ++k) {
        sensors_default(&s, k);
        if (k < 5)
            s.pos[2] = 0.3f; /* the measured pose differs from the firmware's */
        if (k == 5)
            p.answer = 1;
        const int r = peer_cycle(&p, &s, &c);
        assert_int_equal(r, 1);
        if (!c.ok)
            fail_msg("cycle %d: %s", k, c.why);
        if (k < 5) {
            assert_float_equal(c.pos[2], 0.3f, 1e-6); /* WAITING holds what was measured */
            assert_float_equal(c.chest[0], 1.0f, 0);  /* yellow */
            assert_float_equal(c.chest[1], 1.0f, 0);
            assert_float_equal(c.chest[2], 0.0f, 0);
        }
        if (k > 0)
            assert_safe(&c, &prev);
        prev = c;
        ++answered;
        assert_int_equal(c.sonar[0], 1);
    }
    assert_int_equal(answered, 100);
    /* The firmware's pose (pos[2] = 0) is reached. */
    assert_float_equal(c.pos[2], 0.0f, 1e-6);
    assert_float_equal(c.stiff[0], 1.0f, 1e-6);
    /* Chest green: firmware connected, standing. */
    assert_float_equal(c.chest[0], 0.0f, 1e-6);
    assert_float_equal(c.chest[1], 1.0f, 1e-6);
    assert_float_equal(c.chest[2], 0.0f, 1e-6);
    /* Battery 0.8 -> 8 of 10 ear segments. */
    int lit = 0;
    for (int i = 0; i < 10; ++i)
        lit += c.lear[i] > 0.5f;
    assert_int_equal(lit, 8);
    cJSON *j = peer_stop(&p);
    assert_int_equal((int)stat_num(j, "cycles"), 100);
    assert_int_equal((int)stat_num(j, "malformed_packets"), 0);
    cleanup(&p, j);
}

/* Units, frames and order of sensor_frame_t; 50 Hz from the 12 ms cycle; 83 Hz on request. */
static void check_rate(const char *rate, const char *stamps, int expect_every_cycle)
{
    peer p;
    peer_start(&p, "--firmware-rate", rate, "--frame-stamps", stamps, NULL);
    const int grid = strcmp(stamps, "grid") == 0;
    sensors s;
    command c;
    const int cycles = 250; /* 3 s */
    for (int k = 0; k < cycles; ++k) {
        sensors_default(&s, k);
        for (int j = 0; j < NJ; ++j)
            s.pos[j] = 0.001f * (float)j; /* distinct per joint: order check */
        s.pos[10] = 0.5f;
        assert_int_equal(peer_cycle(&p, &s, &c), 1);
    }
    cJSON *j = peer_stop(&p);
    if (expect_every_cycle) {
        assert_int_equal(p.nframes, cycles);
    } else {
        /* 3 s at 50 Hz: 150 frames (one either way at the ends). */
        assert_true(p.nframes >= 149 && p.nframes <= 151);
    }
    for (int i = 0; i < p.nframes; ++i) {
        const bezkick_sensor_frame_t *f = &p.frames[i];
        assert_int_equal(f->sequence, i);
        if (i > 0) {
            const int64_t dt = f->timestamp_us - p.frames[i - 1].timestamp_us;
            if (expect_every_cycle)
                assert_int_equal(dt, 12000);
            else if (grid)
                assert_int_equal(dt, 20000); /* the frame's slot on the 20 ms grid */
            else
                assert_true(dt == 12000 || dt == 24000); /* 20 ms on average on a 12 ms grid */
        }
    }
    if (!expect_every_cycle) {
        const double span = (double)(p.frames[p.nframes - 1].timestamp_us - p.frames[0].timestamp_us);
        assert_float_equal(span / (p.nframes - 1), 20000.0, 200.0);
    }
    const bezkick_sensor_frame_t *f = &p.frames[10];
    for (int jj = 0; jj < NJ; ++jj) {
        if (jj != 10)
            assert_float_equal(f->joint_position[jj], 0.001f * (float)jj, 1e-7);
        assert_float_equal(f->joint_current[jj], 0.01f * (float)jj, 1e-7);
        assert_float_equal(f->joint_stiffness[jj], 1.0f, 0);
    }
    /* Accelerometer: LoLA's sign flipped to the specific force (+9.81 up). */
    assert_true(f->accel[2] > 9.8f && f->accel[2] < 9.82f);
    assert_true(f->accel[0] < -0.09f);
    assert_float_equal(f->accel[1], 0.2f, 1e-6);
    assert_float_equal(f->gyro[0], 0.01f, 1e-7);
    assert_float_equal(f->gyro[2], 0.03f, 1e-7);
    assert_float_equal(f->torso_angle[0], 0.004f, 1e-7);
    assert_float_equal(f->torso_angle[1], -0.005f, 1e-7);
    for (int i = 0; i < 8; ++i)
        assert_float_equal(f->fsr[i], 0.1f * (float)(i + 1), 1e-6);
    cleanup(&p, j);
}

static void test_units_order_50hz(void **state)
{
    (void)state;
    check_rate("50", "grid", 0);
}

static void test_50hz_cycle_stamps(void **state)
{
    (void)state;
    check_rate("50", "cycle", 0);
}

static void test_every_cycle_83hz(void **state)
{
    (void)state;
    check_rate("83.4", "grid", 1);
}

/* Malformed maps and garbage: logged, counted, answered (the pose held), never a crash; good
 * packets afterwards work as before. */
static void test_malformed(void **state)
{
    (void)state;
    peer p;
    peer_start(&p, NULL);
    sensors s;
    command c, prev;
    peer_default_cycles(&p, 0, 20, &c);
    prev = c;
    const int frames_before = p.nframes;
    int malformed = 0;
    msgpack_sbuffer sb;
    msgpack_sbuffer_init(&sb);
    msgpack_packer pk;
    /* 1: an array instead of a map. */
    msgpack_sbuffer_clear(&sb);
    msgpack_packer_init(&pk, &sb, msgpack_sbuffer_write);
    msgpack_pack_array(&pk, 2);
    msgpack_pack_int(&pk, 1);
    msgpack_pack_int(&pk, 2);
    /* Not a LoLA packet: never answered (one answer per LoLA frame; garbage is no frame). */
    assert_int_equal(peer_cycle_raw(&p, sb.data, sb.size, &c, 0.1), 0);
    /* 2..6: a required key missing, a short array, strings for numbers, NaN, nested maps. */
    for (int variant = 0; variant < 5; ++variant) {
        sensors_default(&s, 100 + variant);
        if (variant == 0)
            s.omit = 1u << K_POSITION;
        build_sensors(&sb, &s);
        if (variant == 1) { /* Gyroscope with 2 values */
            msgpack_sbuffer_clear(&sb);
            msgpack_packer_init(&pk, &sb, msgpack_sbuffer_write);
            msgpack_pack_map(&pk, 6);
            pk_floats(&pk, "Position", s.pos, NJ);
            pk_floats(&pk, "Stiffness", s.stiff, NJ);
            pk_floats(&pk, "Accelerometer", s.accel, 3);
            pk_floats(&pk, "Angles", s.angles, 2);
            pk_floats(&pk, "FSR", s.fsr, 8);
            pk_floats(&pk, "Gyroscope", s.gyro, 2);
        } else if (variant == 2) { /* Angles as strings */
            msgpack_sbuffer_clear(&sb);
            msgpack_packer_init(&pk, &sb, msgpack_sbuffer_write);
            msgpack_pack_map(&pk, 6);
            pk_floats(&pk, "Position", s.pos, NJ);
            pk_floats(&pk, "Stiffness", s.stiff, NJ);
            pk_floats(&pk, "Accelerometer", s.accel, 3);
            pk_key(&pk, "Angles");
            msgpack_pack_array(&pk, 2);
            pk_key(&pk, "x");
            pk_key(&pk, "y");
            pk_floats(&pk, "FSR", s.fsr, 8);
            pk_floats(&pk, "Gyroscope", s.gyro, 3);
        } else if (variant == 3) { /* NaN in Position */
            s.pos[5] = NAN;
            build_sensors(&sb, &s);
        } else if (variant == 4) { /* a map of maps, no LoLA key at all */
            msgpack_sbuffer_clear(&sb);
            msgpack_packer_init(&pk, &sb, msgpack_sbuffer_write);
            msgpack_pack_map(&pk, 2);
            pk_key(&pk, "Position");
            msgpack_pack_map(&pk, 1);
            pk_key(&pk, "a");
            msgpack_pack_nil(&pk);
            msgpack_pack_int(&pk, 7); /* a non-string key */
            msgpack_pack_true(&pk);
        }
        /* Rejected: no answer, no cycle, no frame to the firmware. */
        assert_int_equal(peer_cycle_raw(&p, sb.data, sb.size, &c, 0.1), 0);
        ++malformed;
        assert_int_equal(p.nframes, frames_before);
    }
    /* The next good packet is answered, within the limits of the last answer. */
    sensors_default(&s, 150);
    assert_int_equal(peer_cycle(&p, &s, &c), 1);
    assert_true(c.ok);
    assert_safe(&c, &prev);
    prev = c;
    /* 7: bytes that are not MessagePack (0xc1 is never used): no map, so no answer; the bridge
     * drops what it buffered and resynchronises. */
    const unsigned char junk[] = {0xc1, 0xc1, 0xc1, 0xc1};
    assert_int_equal(peer_cycle_raw(&p, junk, sizeof junk, &c, 0.3), 0);
    /* 8: an unknown key besides the real ones: ignored, the packet accepted. */
    sensors_default(&s, 200);
    build_sensors(&sb, &s);
    {
        msgpack_sbuffer_clear(&sb);
        msgpack_packer_init(&pk, &sb, msgpack_sbuffer_write);
        msgpack_pack_map(&pk, 7);
        pk_floats(&pk, "Position", s.pos, NJ);
        pk_floats(&pk, "Stiffness", s.stiff, NJ);
        pk_floats(&pk, "Accelerometer", s.accel, 3);
        pk_floats(&pk, "Angles", s.angles, 2);
        pk_floats(&pk, "FSR", s.fsr, 8);
        pk_floats(&pk, "Gyroscope", s.gyro, 3);
        pk_floats(&pk, "Unknown", s.gyro, 3);
    }
    assert_int_equal(peer_cycle_raw(&p, sb.data, sb.size, &c, 3.0), 1);
    assert_true(c.ok);
    /* 9: a packet cut in two writes (a stream may split anywhere) is one packet. */
    sensors_default(&s, 201);
    build_sensors(&sb, &s);
    assert_int_equal(peer_cycle_raw(&p, sb.data, 100, &c, 0.2), 0);
    assert_int_equal(peer_cycle_raw(&p, sb.data + 100, sb.size - 100, &c, 3.0), 1);
    assert_true(c.ok);
    /* 10: 200 random byte strings: whatever happens, the bridge lives and answers good maps. */
    srand(14);
    for (int i = 0; i < 200; ++i) {
        unsigned char r[64];
        const size_t n = 1 + (size_t)(rand() % (int)sizeof r);
        for (size_t b = 0; b < n; ++b)
            r[b] = (unsigned char)(rand() & 0xff);
        r[0] = 0xc1; /* start with an invalid byte so the bytes cannot pose as a long header */
        peer_cycle_raw(&p, r, n, &c, 0.002);
    }
    assert_true(bridge_alive(&p));
    int good = 0;
    for (int k = 0; k < 40 && good < 5; ++k) {
        sensors_default(&s, 300 + k);
        if (peer_cycle(&p, &s, &c) == 1 && c.ok)
            ++good;
    }
    assert_int_equal(good, 5);
    msgpack_sbuffer_destroy(&sb);
    cJSON *j = peer_stop(&p);
    assert_true((int)stat_num(j, "malformed_packets") >= malformed);
    assert_true((int)stat_num(j, "parse_errors") >= 1);
    assert_true((int)stat_num(j, "unknown_keys") >= 1);
    assert_true(log_has(&p, "Position missing"));
    assert_true(log_has(&p, "Gyroscope malformed"));
    assert_true(log_has(&p, "not LoLA packets dropped"));
    cleanup(&p, j);
}

/* Optional keys missing: accepted (current 0), health fields untouched. */
static void test_missing_optional_keys(void **state)
{
    (void)state;
    peer p;
    peer_start(&p, NULL);
    sensors s;
    command c;
    for (int k = 0; k < 10; ++k) {
        sensors_default(&s, k);
        s.omit = (1u << K_CONFIG) | (1u << K_BATTERY) | (1u << K_CURRENT) | (1u << K_SONAR) |
                 (1u << K_TEMPERATURE) | (1u << K_TOUCH) | (1u << K_STATUS);
        assert_int_equal(peer_cycle(&p, &s, &c), 1);
        assert_true(c.ok);
    }
    cJSON *j = peer_stop(&p);
    assert_true(p.nframes >= 5);
    assert_float_equal(p.frames[1].joint_current[3], 0.0f, 0);
    assert_int_equal((int)stat_num(j, "malformed_packets"), 0);
    cleanup(&p, j);
}

/* LoLA goes away and comes back: the bridge logs it, reconnects, latches the measured pose of
 * the new connection and slews from it. */
static void test_disconnect_reconnect(void **state)
{
    (void)state;
    peer p;
    peer_start(&p, NULL);
    sensors s;
    command c;
    peer_default_cycles(&p, 0, 30, &c);
    close(p.fd);
    p.fd = -1;
    msgpack_unpacker_destroy(&p.unp);
    msgpack_unpacker_init(&p.unp, 4096);
    assert_int_equal(accept_bridge(&p, 5.0), 0);
    sensors_default(&s, 30);
    s.pos[4] = -0.5f; /* the robot moved meanwhile */
    assert_int_equal(peer_cycle(&p, &s, &c), 1);
    assert_true(c.ok);
    /* The first answer on the new connection starts from the measured pose. */
    const float lim = (float)(model()->joint_max_speed[4] * CYCLE_S) * 1.0001f;
    assert_true(fabsf(c.pos[4] - (-0.5f)) <= lim);
    command prev = c;
    for (int k = 31; k < 60; ++k) {
        sensors_default(&s, k);
        assert_int_equal(peer_cycle(&p, &s, &c), 1);
        assert_safe(&c, &prev);
        prev = c;
    }
    assert_float_equal(c.pos[4], 0.0f, 1e-6); /* back on the firmware's command */
    cJSON *j = peer_stop(&p);
    assert_int_equal((int)stat_num(j, "connects"), 2);
    assert_true(log_has(&p, "LoLA connection closed"));
    cleanup(&p, j);
}

/* LoLA stops sending for 300 ms: logged as a stall, the firmware gets no frames meanwhile, the
 * bridge answers again when packets come back. */
static void test_stalled_socket(void **state)
{
    (void)state;
    peer p;
    peer_start(&p, NULL);
    sensors s;
    command c;
    peer_default_cycles(&p, 0, 20, &c);
    const int frames = p.nframes;
    for (int i = 0; i < 30; ++i)
        pump(&p, 10);
    assert_int_equal(p.nframes, frames);
    assert_true(bridge_alive(&p));
    for (int k = 20; k < 40; ++k) {
        sensors_default(&s, k);
        assert_int_equal(peer_cycle(&p, &s, &c), 1);
        assert_true(c.ok);
    }
    cJSON *j = peer_stop(&p);
    assert_int_equal((int)stat_num(j, "stalls"), 1);
    assert_true(log_has(&p, "LoLA stalled"));
    assert_true(log_has(&p, "LoLA sends again"));
    cleanup(&p, j);
}

/* The silence policy with the default options: 8 cycles without a command -> HOLD (pose and
 * stiffness kept) for 42 cycles -> LOWER (stiffness down by 0.5/s * 12 ms per cycle to 0);
 * positions never move; LEDs follow. A command brings it back with bounded steps. */
static void test_silence_policy(void **state)
{
    (void)state;
    peer p;
    peer_start(&p, "--answer-wait-ms", "50", "--after-hold", "freeze", NULL);
    sensors s;
    command c, prev;
    int k = peer_default_cycles(&p, 0, 40, &c);
    /* Firmware moves a joint, then falls silent. */
    p.fw_pos[2] = 0.05f;
    k = peer_default_cycles(&p, k, k + 3, &c);
    p.answer = 0;
    prev = c;
    const command held = c;
    int hold_start = -1, lower_start = -1, limp = -1;
    for (int i = 0; i < 400; ++i, ++k) {
        sensors_default(&s, k);
        assert_int_equal(peer_cycle(&p, &s, &c), 1);
        assert_true(c.ok);
        assert_safe(&c, &prev);
        for (int j = 0; j < NJ; ++j)
            assert_float_equal(c.pos[j], held.pos[j], 1e-6); /* never a position change */
        const float ds = c.stiff[0] - prev.stiff[0];
        assert_true(ds <= 1e-6f);                   /* stiffness never rises while silent */
        assert_true(ds >= -(0.5f * 0.012f) - 1e-6f); /* and falls at most 0.006 a cycle */
        const int red = c.chest[0] > 0.5f && c.chest[1] < 0.5f && c.chest[2] < 0.5f;
        const int green = c.chest[1] > 0.5f && c.chest[0] < 0.5f;
        if (hold_start < 0 && !green)
            hold_start = i;
        if (hold_start >= 0 && lower_start < 0 && c.stiff[0] < 1.0f - 1e-6f) {
            lower_start = i;
            assert_true(red); /* steady red while lowering */
        }
        if (limp < 0 && c.stiff[0] <= 0.0f)
            limp = i;
        prev = c;
    }
    /* The firmware answered frame ~k0 in cycle ~k0; with 50 Hz frames at most 2 cycles pass
     * between commands, so silence starts within 8..10 cycles of the last command. */
    assert_true(hold_start >= 7 && hold_start <= 11);
    assert_true(lower_start - hold_start >= 41 && lower_start - hold_start <= 43);
    /* 1.0 -> 0 at 0.006 per cycle: 167 cycles (2 s). */
    assert_true(limp - lower_start >= 165 && limp - lower_start <= 168);
    for (int j = 0; j < NJ; ++j)
        assert_float_equal(c.stiff[j], 0.0f, 1e-6);
    /* The firmware answers again: ACTIVE, stiffness ramps up, steps stay bounded. */
    p.answer = 1;
    p.fw_pos[2] = 0.3f;
    for (int i = 0; i < 60; ++i, ++k) {
        sensors_default(&s, k);
        assert_int_equal(peer_cycle(&p, &s, &c), 1);
        assert_safe(&c, &prev);
        assert_true(c.stiff[0] - prev.stiff[0] <= 0.5f * 0.012f + 1e-6f);
        prev = c;
    }
    assert_true(c.stiff[0] > 0.3f);
    cJSON *j = peer_stop(&p);
    assert_int_equal((int)stat_num(j, "silences"), 1);
    assert_true(stat_num(j, "max_step_ratio") <= 1.0 + 1e-6);
    assert_true(log_has(&p, "active -> hold"));
    assert_true(log_has(&p, "hold -> lower"));
    cleanup(&p, j);
}

/* Out-of-range firmware commands: clamped to the limits, stiffness to 0..1, steps bounded. */
static void test_limits(void **state)
{
    (void)state;
    peer p;
    peer_start(&p, NULL);
    for (int j = 0; j < NJ; ++j) {
        p.fw_pos[j] = (j % 2) ? 5.0f : -5.0f;
        p.fw_stiff[j] = (j % 2) ? 1.5f : -0.5f;
    }
    sensors s;
    command c, prev;
    for (int k = 0; k < 220; ++k) {
        sensors_default(&s, k);
        assert_int_equal(peer_cycle(&p, &s, &c), 1);
        if (k > 0)
            assert_safe(&c, &prev);
        prev = c;
    }
    const bk_robot_model *rm = model();
    for (int j = 0; j < NJ; ++j) {
        assert_float_equal(c.pos[j], (j % 2) ? (float)rm->joint_max[j] : (float)rm->joint_min[j], 1e-5);
        assert_float_equal(c.stiff[j], (j % 2) ? 1.0f : 0.0f, 1e-6);
    }
    cJSON *j = peer_stop(&p);
    assert_true(stat_num(j, "limited_steps") > 0);
    cleanup(&p, j);
}

/* --max-stiffness caps what is sent, whatever the firmware asks. */
static void test_max_stiffness(void **state)
{
    (void)state;
    peer p;
    peer_start(&p, "--max-stiffness", "0.3", NULL);
    sensors s;
    command c;
    for (int k = 0; k < 200; ++k) {
        sensors_default(&s, k);
        assert_int_equal(peer_cycle(&p, &s, &c), 1);
        for (int j = 0; j < NJ; ++j)
            assert_true(c.stiff[j] <= 0.3f + 1e-6f || k < 120); /* ramps down from 1 first */
    }
    for (int j = 0; j < NJ; ++j)
        assert_float_equal(c.stiff[j], 0.3f, 1e-6);
    cJSON *j = peer_stop(&p);
    cleanup(&p, j);
}

/* Interpolation: between two firmware commands the positions move linearly. */
static void test_interpolate(void **state)
{
    (void)state;
    peer p;
    peer_start(&p, "--between", "interpolate", "--firmware-rate", "41.6667", NULL);
    sensors s;
    command c;
    int k = peer_default_cycles(&p, 0, 20, &c);
    /* Every second cycle a frame (24 ms); the firmware steps joint 0 by 0.02 rad a frame. */
    float seen[40];
    for (int i = 0; i < 40; ++i, ++k) {
        p.fw_pos[0] = 0.02f * (float)(p.nframes + 1);
        sensors_default(&s, k);
        assert_int_equal(peer_cycle(&p, &s, &c), 1);
        seen[i] = c.pos[0];
    }
    /* Steady state: the output advances 0.01 rad every cycle (half a frame's step). */
    for (int i = 10; i < 40; ++i)
        assert_float_equal(seen[i] - seen[i - 1], 0.01f, 2e-4);
    cJSON *j = peer_stop(&p);
    cleanup(&p, j);
}

/* Health: battery in LoLA's order, temperatures, joint status, hot-joint warnings, RFoot LED,
 * the status channel. A stuck IMU zeroes the gyro and is flagged. */
static void test_health_and_imu(void **state)
{
    (void)state;
    peer p;
    peer_start(&p, "--hot-temp", "70", NULL);
    sensors s;
    command c;
    int k = 0;
    for (; k < 30; ++k) {
        sensors_default(&s, k);
        s.battery[0] = 0.42f;
        s.battery[1] = 3.0f;
        s.battery[2] = -1.1f;
        s.battery[3] = 44.0f;
        assert_int_equal(peer_cycle(&p, &s, &c), 1);
    }
    assert_float_equal(c.rfoot[0], 0.0f, 0); /* cool: RFoot off */
    for (int i = 0; i < 30; ++i, ++k) {
        sensors_default(&s, k);
        s.battery[0] = 0.42f;
        s.battery[1] = 3.0f;
        s.battery[2] = -1.1f;
        s.battery[3] = 44.0f;
        s.temp[9] = 75.0f;
        s.status[14] = i >= 15 ? 2 : 0;
        assert_int_equal(peer_cycle(&p, &s, &c), 1);
    }
    assert_float_equal(c.rfoot[0], 1.0f, 0); /* critical: red */
    assert_float_equal(c.rfoot[1], 0.0f, 0);
    for (int i = 0; i < 10; ++i)
        pump(&p, 5);
    assert_true(p.nstatus > 0);
    assert_float_equal(p.status.battery_charge, 0.42f, 1e-6);
    assert_int_equal(p.status.battery_status, 3);
    assert_float_equal(p.status.battery_current, -1.1f, 1e-6);
    assert_float_equal(p.status.battery_temperature, 44.0f, 1e-6);
    assert_int_equal(p.status.hottest_joint, 9);
    assert_float_equal(p.status.max_temperature, 75.0f, 1e-6);
    assert_int_equal(p.status.joint_status[14], 2);
    assert_true(p.status.flags & BEZKICK_LOLA_STATUS_T_FLAG_JOINT_HOT);
    assert_true(p.status.flags & BEZKICK_LOLA_STATUS_T_FLAG_JOINT_CRITICAL);
    assert_string_equal((const char *)p.status.robot_config[0], "P0000073A03S83I00011");
    /* Stuck IMU: six identical packets. */
    sensors_default(&s, k);
    const int frames0 = p.nframes;
    for (int i = 0; i < 12; ++i, ++k)
        assert_int_equal(peer_cycle(&p, &s, &c), 1);
    for (int i = 0; i < 10; ++i)
        pump(&p, 5);
    assert_true(p.status.flags & BEZKICK_LOLA_STATUS_T_FLAG_IMU_STUCK);
    const bezkick_sensor_frame_t *last = &p.frames[p.nframes - 1];
    assert_true(p.nframes > frames0);
    assert_float_equal(last->gyro[0], 0.0f, 0);
    assert_float_equal(last->gyro[2], 0.0f, 0);
    cJSON *j = peer_stop(&p);
    assert_int_equal((int)stat_num(j, "imu_stuck"), 1);
    assert_true((int)stat_num(j, "hot_warnings") >= 2);
    assert_true(log_has(&p, "IMU stuck"));
    assert_true(log_has(&p, "critical"));
    cleanup(&p, j);
}

/* SIGTERM while LoLA keeps its cycle: the bridge stops following the firmware, freezes the
 * pose, lowers the stiffness to 0 at the documented rate and then exits 0. */
static void test_exit_ramp(void **state)
{
    (void)state;
    peer p;
    peer_start(&p, NULL);
    sensors s;
    command c, prev;
    int k = peer_default_cycles(&p, 0, 30, &c);
    prev = c;
    kill(p.pid, SIGTERM);
    int cycles = 0;
    for (; cycles < 400; ++cycles, ++k) {
        sensors_default(&s, k);
        const int r = peer_cycle(&p, &s, &c);
        if (r != 1)
            break; /* the bridge closed the socket */
        assert_true(c.ok);
        for (int j = 0; j < NJ; ++j) {
            assert_float_equal(c.pos[j], prev.pos[j], 1e-6);
            assert_true(c.stiff[j] <= prev.stiff[j] + 1e-6f);
            assert_true(prev.stiff[j] - c.stiff[j] <= 0.5f * 0.012f + 1e-6f);
        }
        prev = c;
    }
    /* 1.0 -> 0 at 0.006 per cycle: about 167 cycles, then the socket closes. */
    assert_true(cycles >= 160 && cycles <= 175);
    for (int j = 0; j < NJ; ++j)
        assert_float_equal(prev.stiff[j], 0.0f, 1e-6);
    cJSON *j = peer_reap(&p);
    assert_true(log_has(&p, "stiffness 0 at cycle"));
    cleanup(&p, j);
}

/* ------------------------------------------------------------------ real time, garbled input */

static double mono_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

typedef struct {
    double t; /* wall clock when the peer read it */
    command c;
} answer;
#define MAX_ANSWERS 3000

/* Read every command map that has arrived, without waiting; stamp each. Returns the count. */
static int collect(peer *p, answer *a, int n)
{
    for (;;) {
        msgpack_unpacked u;
        msgpack_unpacked_init(&u);
        const int got = msgpack_unpacker_next(&p->unp, &u) == MSGPACK_UNPACK_SUCCESS;
        if (got && n < MAX_ANSWERS) {
            decode_command(&u.data, &a[n].c);
            a[n].t = mono_s();
            ++n;
            p->commands++;
        }
        msgpack_unpacked_destroy(&u);
        if (got)
            continue;
        msgpack_unpacker_reserve_buffer(&p->unp, 4096);
        const ssize_t r = recv(p->fd, msgpack_unpacker_buffer(&p->unp), msgpack_unpacker_buffer_capacity(&p->unp),
                               MSG_DONTWAIT);
        if (r <= 0)
            return n;
        msgpack_unpacker_buffer_consumed(&p->unp, (size_t)r);
    }
}

/* Write all bytes, answering the firmware role and collecting answers meanwhile. */
static void send_collecting(peer *p, const void *data, size_t len, answer *a, int *n)
{
    size_t off = 0;
    while (off < len) {
        const ssize_t r = send(p->fd, (const char *)data + off, len - off, MSG_NOSIGNAL | MSG_DONTWAIT);
        if (r > 0) {
            off += (size_t)r;
            continue;
        }
        assert_true(r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK));
        pump(p, 0);
        *n = collect(p, a, *n);
        poll(&(struct pollfd){p->fd, POLLOUT, 0}, 1, 2);
    }
}

/* Until wall time `until`: serve the firmware role and collect answers. */
static void idle_until(peer *p, double until, answer *a, int *n)
{
    while (mono_s() < until) {
        pump(p, 1);
        *n = collect(p, a, *n);
    }
    *n = collect(p, a, *n);
}

static void random_bytes(unsigned char *b, size_t n, unsigned *seed)
{
    for (size_t i = 0; i < n; ++i) {
        *seed = *seed * 1103515245u + 12345u;
        b[i] = (unsigned char)(*seed >> 16);
    }
}

/* Every pair of answers: no joint faster than its no-load speed and no stiffness change faster
 * than 0.5/s, per wall-clock time (one cycle of slack for the answer in flight). */
static void assert_wallclock_limits(const answer *a, int n, int from)
{
    const bk_robot_model *rm = model();
    for (int i = from; i < n; ++i)
        for (int k = i + 1; k < n; ++k) {
            const double dt = a[k].t - a[i].t + CYCLE_S + 2e-3;
            for (int j = 0; j < NJ; ++j) {
                const double dq = fabs((double)a[k].c.pos[j] - (double)a[i].c.pos[j]);
                if (dq > rm->joint_max_speed[j] * dt + 1e-5)
                    fail_msg("joint %d moved %.4f rad in %.1f ms between answers %d and %d (limit %.2f rad/s)", j, dq,
                             1e3 * (a[k].t - a[i].t), i, k, rm->joint_max_speed[j]);
                const double ds = fabs((double)a[k].c.stiff[j] - (double)a[i].c.stiff[j]);
                if (ds > 0.5 * dt + 1e-5)
                    fail_msg("stiffness %d changed %.4f in %.1f ms between answers %d and %d (limit 0.5/s)", j, ds,
                             1e3 * (a[k].t - a[i].t), i, k);
            }
        }
}

/* LoLA's 12 ms frames in real time with 1 MB of random bytes between two of them, truncated
 * packets and malformed maps among them, the firmware silent: the bridge answers at most once
 * per valid frame, its clock counts only the valid frames, HOLD lasts its 504 ms of wall-clock
 * time, the sit-down and the stiffness ramp keep their limits per wall-clock time. */
static void test_garbled_realtime(void **state)
{
    (void)state;
    static answer a[MAX_ANSWERS];
    int n = 0;
    peer p;
    peer_start(&p, "--answer-wait-ms", "4", "--wall-clock-limits", "on", NULL);
    sensors s;
    command c;
    int valid = 0, k = 0;
    for (; k < 20; ++k, ++valid) {
        sensors_default(&s, k);
        assert_int_equal(peer_cycle(&p, &s, &c), 1);
    }
    assert_float_equal(c.stiff[0], 1.0, 1e-6);
    static unsigned char junk[1 << 20];
    unsigned seed = 21;
    msgpack_sbuffer sb;
    msgpack_sbuffer_init(&sb);
    const double t0 = mono_s();
    double t_silent = -1;
    int garbage_mb = 0, truncated = 0, malformed = 0;
    for (int f = 0; mono_s() - t0 < 9.0; ++f, ++k) {
        idle_until(&p, t0 + f * CYCLE_S, a, &n);
        if (f == 10) {
            p.answer = 0; /* the firmware falls silent */
            t_silent = mono_s();
        }
        if (f % 60 == 15) { /* 1 MB of random bytes between two frames */
            random_bytes(junk, sizeof junk, &seed);
            send_collecting(&p, junk, sizeof junk, a, &n);
            ++garbage_mb;
        } else if (f % 60 == 35) { /* a packet cut short, then the next one whole */
            sensors_default(&s, k);
            build_sensors(&sb, &s);
            send_collecting(&p, sb.data, sb.size / 2, a, &n);
            ++truncated;
        } else if (f % 60 == 50) { /* a map without Position */
            sensors_default(&s, k);
            s.omit = 1u << K_POSITION;
            build_sensors(&sb, &s);
            send_collecting(&p, sb.data, sb.size, a, &n);
            ++malformed;
        }
        sensors_default(&s, k);
        build_sensors(&sb, &s);
        send_collecting(&p, sb.data, sb.size, a, &n);
        ++valid;
        if (n > 0 && a[n - 1].c.stiff[0] <= 0.1f + 1e-6f && a[n - 1].c.stiff[10] <= 0.1f + 1e-6f)
            break; /* down in the crouch at --crouch-stiffness 0.1 */
    }
    idle_until(&p, mono_s() + 0.05, a, &n);
    msgpack_sbuffer_destroy(&sb);
    const int frames_rt = valid - 20;
    /* At most one answer per valid frame (the old bridge: 190 for one frame after 1 MB). */
    assert_true(n <= frames_rt);
    /* Alive throughout; how many frames arrive together (one answer for them) depends on how
     * busy the machine is, so only a loose lower bound. */
    assert_true(n >= frames_rt / 4);
    /* Hold, then crouch: no position change for 96 + 504 ms of wall-clock time after the
     * firmware's last command. */
    int first_move = -1;
    for (int i = 1; i < n && first_move < 0; ++i)
        for (int j = 0; j < NJ; ++j)
            if (fabsf(a[i].c.pos[j] - a[i - 1].c.pos[j]) > 1e-6f) {
                first_move = i;
                break;
            }
    assert_true(first_move > 0);
    const double hold_s = a[first_move].t - t_silent;
    fprintf(stderr, "garbled: %d valid frames, %d answers, %d MB garbage, %d truncated, %d malformed; "
                    "pose held %.0f ms after the firmware fell silent\n",
            frames_rt, n, garbage_mb, truncated, malformed, 1e3 * hold_s);
    assert_true(hold_s >= 0.096 + 0.504 - 0.015);
    assert_true(hold_s <= 0.096 + 0.504 + 0.4); /* late frames (a loaded machine) only delay it */
    /* Stiffness kept until the crouch is reached. */
    for (int i = 0; i < n; ++i)
        if (a[i].c.pos[10] < 2.1f - 1e-4f)
            assert_float_equal(a[i].c.stiff[10], 1.0, 1e-6);
    assert_float_equal(a[n - 1].c.pos[10], 2.1, 1e-4); /* knees in the crouch */
    assert_float_equal(a[n - 1].c.stiff[10], 0.1, 1e-6);
    assert_wallclock_limits(a, n, 0);
    cJSON *j = peer_stop(&p);
    /* The clock counted valid frames only. */
    assert_int_equal((int)stat_num(j, "cycles"), valid);
    assert_true(stat_num(j, "dropped_bytes") >= 0.9 * garbage_mb * (double)sizeof junk);
    assert_true(stat_num(j, "malformed_packets") >= malformed);
    assert_true(log_has(&p, "hold -> crouch"));
    assert_true(log_has(&p, "crouch -> lower"));
    cleanup(&p, j);
}

/* The first packets are garbage, a truncated packet and a malformed map, the robot stands at
 * stiffness 1.0: nothing is sent until a valid frame; then the measured pose at the measured
 * stiffness (the old bridge sent positions 0 at stiffness 0). */
static void test_malformed_first_packet(void **state)
{
    (void)state;
    peer p;
    peer_start(&p, "--answer-wait-ms", "4", NULL);
    p.answer = 0;
    sensors s;
    command c;
    msgpack_sbuffer sb;
    msgpack_sbuffer_init(&sb);
    sensors_default(&s, 0);
    s.omit = 1u << K_STIFFNESS;
    build_sensors(&sb, &s);
    assert_int_equal(peer_cycle_raw(&p, sb.data, sb.size, &c, 0.2), 0);
    const unsigned char junk[] = {0xc1, 0x8d, 0xa3, 'F', 'S', 'R', 0xdd, 0xff, 0xff, 0xff, 0xff, 0x00};
    assert_int_equal(peer_cycle_raw(&p, junk, sizeof junk, &c, 0.2), 0);
    sensors_default(&s, 1);
    for (int j = 0; j < NJ; ++j)
        s.pos[j] = 0.02f * (float)(j % 7) - 0.05f;
    s.pos[10] = s.pos[15] = 0.9f;
    build_sensors(&sb, &s);
    assert_int_equal(peer_cycle_raw(&p, sb.data, sb.size / 3, &c, 0.2), 0);
    int answers = 0;
    for (int k = 0; k < 30; ++k) {
        sensors_default(&s, 2 + k);
        for (int j = 0; j < NJ; ++j)
            s.pos[j] = 0.02f * (float)(j % 7) - 0.05f;
        s.pos[10] = s.pos[15] = 0.9f;
        build_sensors(&sb, &s);
        const int r = peer_cycle_raw(&p, sb.data, sb.size, &c, 1.0);
        if (k == 0 && r == 0)
            continue; /* the truncated packet's rest may swallow this one: dropped, not answered */
        assert_int_equal(r, 1);
        ++answers;
        assert_true(c.ok);
        for (int j = 0; j < NJ; ++j) {
            const bk_robot_model *rm = model();
            const float want = fminf(fmaxf(s.pos[j], (float)rm->joint_min[j]), (float)rm->joint_max[j]);
            assert_float_equal(c.pos[j], want, 1e-6);  /* the measured pose */
            assert_float_equal(c.stiff[j], 1.0, 1e-6); /* at the measured stiffness */
        }
    }
    assert_true(answers >= 29);
    msgpack_sbuffer_destroy(&sb);
    cJSON *j = peer_stop(&p);
    assert_true(stat_num(j, "malformed_packets") >= 1);
    assert_true(stat_num(j, "dropped_bytes") >= (double)sizeof junk);
    cleanup(&p, j);
}

/* One truncated packet between whole ones (lockstep): exactly one answer per whole packet,
 * one cycle each (the old bridge answered 9 times for it). */
static void test_truncated_packet(void **state)
{
    (void)state;
    peer p;
    peer_start(&p, NULL);
    sensors s;
    command c;
    msgpack_sbuffer sb;
    msgpack_sbuffer_init(&sb);
    int valid = 0;
    for (int k = 0; k < 10; ++k, ++valid) {
        sensors_default(&s, k);
        assert_int_equal(peer_cycle(&p, &s, &c), 1);
    }
    for (int cut = 1; cut < 900; cut += 97) {
        sensors_default(&s, 100 + cut);
        build_sensors(&sb, &s);
        if ((size_t)cut >= sb.size)
            break;
        assert_int_equal(peer_cycle_raw(&p, sb.data, (size_t)cut, &c, 0.05), 0);
        int got = 0;
        for (int k = 0; k < 3; ++k, ++valid) {
            sensors_default(&s, 200 + k);
            build_sensors(&sb, &s);
            got += peer_cycle_raw(&p, sb.data, sb.size, &c, 0.5);
        }
        /* The packet right behind the cut may be lost with it; never more answers than frames. */
        assert_true(got >= 2 && got <= 3);
    }
    msgpack_sbuffer_destroy(&sb);
    cJSON *j = peer_stop(&p);
    assert_true((int)stat_num(j, "cycles") <= valid);
    assert_true((int)stat_num(j, "cycles") >= valid - 10);
    assert_int_equal((int)stat_num(j, "commands_received") > 0, 1);
    cleanup(&p, j);
}

/* Per-robot calibration, picked by RobotConfig's body id: offsets applied both ways, the
 * stiffness cap, the model named; a missing or broken file is said and the bridge runs on. */
static void test_calibration(void **state)
{
    (void)state;
    char dir[64] = "/tmp/bkl-robots-XXXXXX";
    assert_non_null(mkdtemp(dir));
    char path[128];
    snprintf(path, sizeof path, "%s/P0000073A03S83I00011.conf", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "# test robot\nrobot nao_v6\noffset LShoulderPitch 0.1  # reads 0.1 rad too much\n"
               "max_stiffness RAnklePitch 0.5\n");
    fclose(f);
    peer p;
    peer_start(&p, "--robot-dir", dir, NULL);
    sensors s;
    command c;
    for (int k = 0; k < 40; ++k) {
        sensors_default(&s, k);
        assert_int_equal(peer_cycle(&p, &s, &c), 1);
        assert_true(c.stiff[16] <= 0.5f + 1e-6f);
    }
    assert_true(p.nframes > 0);
    /* The firmware sees the true angle: measured 0 - offset 0.1. */
    assert_float_equal(p.frames[p.nframes - 1].joint_position[2], -0.1, 1e-6);
    /* The robot gets the firmware's 0 + offset 0.1. */
    assert_float_equal(c.pos[2], 0.1, 1e-5);
    assert_float_equal(c.stiff[16], 0.5, 1e-6);
    assert_float_equal(c.stiff[15], 1.0, 1e-6);
    cJSON *j = peer_stop(&p);
    assert_true(log_has(&p, "calibration for body P0000073A03S83I00011"));
    assert_true(log_has(&p, "robot nao_v6, 1 joint offsets (largest +0.1000 rad LShoulderPitch), 1 stiffness caps"));
    cleanup(&p, j);
    /* A broken file: said, not used, the bridge runs. */
    f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "offset LShoulderPitch 0.5\n");
    fclose(f);
    peer_start(&p, "--robot-dir", dir, NULL);
    peer_default_cycles(&p, 0, 5, &c);
    assert_float_equal(p.frames[p.nframes - 1].joint_position[2], 0.0, 1e-6);
    j = peer_stop(&p);
    assert_true(log_has(&p, "not used: line 1: offset LShoulderPitch wants a number in [-0.2, 0.2], got '0.5'"));
    cleanup(&p, j);
    /* None for this robot: said, not fatal. */
    unlink(path);
    peer_start(&p, "--robot-dir", dir, NULL);
    peer_default_cycles(&p, 0, 5, &c);
    j = peer_stop(&p);
    assert_true(log_has(&p, "no calibration for body P0000073A03S83I00011"));
    cleanup(&p, j);
    rmdir(dir);
}

/* A busy LoLA (it accepts a second client and closes it at once): the bridge backs off
 * (0.1, 0.2, 0.4 ... 5 s) and says why, instead of reconnecting in a tight loop (the old bridge:
 * 1,520 connects in 5 s). */
static void test_busy_lola(void **state)
{
    (void)state;
    peer p;
    peer_start(&p, NULL); /* accepts the first connection */
    close(p.fd);
    p.fd = -1;
    int accepts = 1;
    const double t0 = mono_s();
    while (mono_s() - t0 < 4.0) {
        pump(&p, 0);
        struct pollfd q = {p.lfd, POLLIN, 0};
        if (poll(&q, 1, 10) > 0) {
            const int fd = accept(p.lfd, NULL, NULL);
            if (fd >= 0) {
                ++accepts;
                close(fd);
            }
        }
    }
    fprintf(stderr, "busy LoLA: %d connections in 4 s\n", accepts);
    /* 0 + 0.1 + 0.2 + 0.4 + 0.8 + 1.6 = 3.1 s: 6 tries, plus scheduling slack. */
    assert_true(accepts >= 4 && accepts <= 8);
    cJSON *j = peer_stop(&p);
    assert_true(log_has(&p, "another LoLA client probably holds it"));
    cleanup(&p, j);
}

/* Command-line errors: exit 2 with a message. */
static void test_usage(void **state)
{
    (void)state;
    const char *bin = getenv("BEZKICK_LOLA");
    char cmd[512];
    snprintf(cmd, sizeof cmd, "%s --between sometimes 2>/dev/null", bin);
    int st = system(cmd);
    assert_true(WIFEXITED(st) && WEXITSTATUS(st) == 2);
    snprintf(cmd, sizeof cmd, "%s --firmware-rate 0 2>/dev/null", bin);
    st = system(cmd);
    assert_true(WIFEXITED(st) && WEXITSTATUS(st) == 2);
    snprintf(cmd, sizeof cmd, "%s --help >/dev/null", bin);
    st = system(cmd);
    assert_true(WIFEXITED(st) && WEXITSTATUS(st) == 0);
    snprintf(cmd, sizeof cmd, "%s --version | grep -q bezkick-lola", bin);
    st = system(cmd);
    assert_true(WIFEXITED(st) && WEXITSTATUS(st) == 0);
}

static int teardown(void **state)
{
    (void)state;
    if (g_bridge > 0) {
        kill(g_bridge, SIGKILL);
        waitpid(g_bridge, NULL, 0);
        g_bridge = -1;
    }
    return 0;
}

int main(void)
{
    signal(SIGPIPE, SIG_IGN);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_command_map_and_cycle, teardown),
        cmocka_unit_test_teardown(test_units_order_50hz, teardown),
        cmocka_unit_test_teardown(test_50hz_cycle_stamps, teardown),
        cmocka_unit_test_teardown(test_every_cycle_83hz, teardown),
        cmocka_unit_test_teardown(test_malformed, teardown),
        cmocka_unit_test_teardown(test_missing_optional_keys, teardown),
        cmocka_unit_test_teardown(test_disconnect_reconnect, teardown),
        cmocka_unit_test_teardown(test_stalled_socket, teardown),
        cmocka_unit_test_teardown(test_silence_policy, teardown),
        cmocka_unit_test_teardown(test_limits, teardown),
        cmocka_unit_test_teardown(test_interpolate, teardown),
        cmocka_unit_test_teardown(test_max_stiffness, teardown),
        cmocka_unit_test_teardown(test_health_and_imu, teardown),
        cmocka_unit_test_teardown(test_exit_ramp, teardown),
        cmocka_unit_test_teardown(test_garbled_realtime, teardown),
        cmocka_unit_test_teardown(test_malformed_first_packet, teardown),
        cmocka_unit_test_teardown(test_truncated_packet, teardown),
        cmocka_unit_test_teardown(test_calibration, teardown),
        cmocka_unit_test_teardown(test_busy_lola, teardown),
        cmocka_unit_test_teardown(test_usage, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
