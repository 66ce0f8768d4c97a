/* lcm_fault_proxy.c - a man in the middle on the wire, for the fault comparison tests
 * (tests/runtime/fault_compare.sh): it joins two LCM URLs, the robot side's (nao_sim) and the
 * firmware's (bezkickd), forwards BEZKICK_SENSORS and BEZKICK_KICK_REQUEST from the robot to
 * the firmware and BEZKICK_COMMAND and BEZKICK_STATUS back, and applies one fault to the
 * sensor frames whose robot timestamp (nao_sim's sim time) is inside [T0, T1):
 *   sensors:loss@T0-T1          the frame is not forwarded (sensors:loss:p=P@T0-T1: each
 *                               frame with probability P, from a fixed-seed generator)
 *   sensors:reorder@T0-T1       frames are swapped in pairs: the first of a pair is held and
 *                               sent right after the second
 *   sensors:delay_ms:MS@T0-T1   the frame is forwarded MS ms late (a slower link)
 *   accel:zero@T0-T1            the accelerometer reads 0, 0, 0
 * The same specs as nao_sim's --fault (sim_host/sim_fault.hpp), so a test can compare the two
 * injection paths. Options: --robot-url URL --fw-url URL --fault SPEC --seconds S
 * (default 30) --stats FILE (JSON counts at exit) --seed N (the loss generator). Loopback only (run under netns-run.sh).
 * Exit 0, 2 on a bad command line, 1 when LCM cannot be opened. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <lcm/lcm.h>

#include "bezkick_sensor_frame_t.h"

enum { F_LOSS, F_REORDER, F_DELAY, F_ACCEL_ZERO };

#define MAX_HELD 64
#define MAX_PKT 4096

typedef struct {
    unsigned char data[MAX_PKT];
    int len;
    int64_t due_us;
} held_pkt;

typedef struct {
    lcm_t *robot, *fw;
    int mode;
    double t0, t1, delay_ms, prob;
    uint32_t rng;
    /* reorder: the first frame of a pair */
    held_pkt pair;
    int have_pair;
    /* delay: a FIFO of frames and their release times */
    held_pkt q[MAX_HELD];
    int q_head, q_n;
    long forwarded, lost, reordered, delayed, zeroed, requests, answers;
} proxy;

static volatile sig_atomic_t g_stop = 0;
static void on_stop(int sig) { g_stop = sig; }

static int64_t now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

static void to_fw(proxy *p, const char *ch, const void *data, int len)
{
    if (lcm_publish(p->fw, ch, data, (unsigned)len) == 0)
        p->forwarded++;
}

static void on_sensors(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    proxy *p = user;
    bezkick_sensor_frame_t m;
    double t;
    (void)ch;
    if (rb->data_size > MAX_PKT || bezkick_sensor_frame_t_decode(rb->data, 0, (int)rb->data_size, &m) < 0) {
        to_fw(p, "BEZKICK_SENSORS", rb->data, (int)rb->data_size); /* not ours to judge */
        return;
    }
    t = (double)m.timestamp_us * 1e-6;
    if (!(t >= p->t0 - 1e-9 && t < p->t1 - 1e-9)) {
        if (p->have_pair) { /* the window closed on the first of a pair: send it late */
            to_fw(p, "BEZKICK_SENSORS", rb->data, (int)rb->data_size);
            to_fw(p, "BEZKICK_SENSORS", p->pair.data, p->pair.len);
            p->have_pair = 0;
            return;
        }
        if (p->mode == F_DELAY && p->q_n > 0) { /* keep the order behind the delayed ones */
            held_pkt *h = &p->q[(p->q_head + p->q_n) % MAX_HELD];
            if (p->q_n < MAX_HELD) {
                memcpy(h->data, rb->data, rb->data_size);
                h->len = (int)rb->data_size;
                h->due_us = now_us();
                p->q_n++;
                return;
            }
        }
        to_fw(p, "BEZKICK_SENSORS", rb->data, (int)rb->data_size);
        return;
    }
    switch (p->mode) {
    case F_LOSS:
        if (p->prob < 1.0) {
            p->rng = p->rng * 1664525u + 1013904223u;
            if ((double)(p->rng >> 8) / 16777216.0 >= p->prob) {
                to_fw(p, "BEZKICK_SENSORS", rb->data, (int)rb->data_size);
                return;
            }
        }
        p->lost++;
        return;
    case F_REORDER:
        if (!p->have_pair) {
            memcpy(p->pair.data, rb->data, rb->data_size);
            p->pair.len = (int)rb->data_size;
            p->have_pair = 1;
        } else {
            to_fw(p, "BEZKICK_SENSORS", rb->data, (int)rb->data_size);
            to_fw(p, "BEZKICK_SENSORS", p->pair.data, p->pair.len);
            p->have_pair = 0;
            p->reordered++;
        }
        return;
    case F_DELAY:
        if (p->q_n < MAX_HELD) {
            held_pkt *h = &p->q[(p->q_head + p->q_n) % MAX_HELD];
            memcpy(h->data, rb->data, rb->data_size);
            h->len = (int)rb->data_size;
            h->due_us = now_us() + (int64_t)(p->delay_ms * 1000.0);
            p->q_n++;
            p->delayed++;
        } else {
            p->lost++;
        }
        return;
    case F_ACCEL_ZERO: {
        unsigned char buf[MAX_PKT];
        int n;
        m.accel[0] = m.accel[1] = m.accel[2] = 0.0f;
        n = bezkick_sensor_frame_t_encode(buf, 0, (int)sizeof buf, &m);
        if (n > 0) {
            to_fw(p, "BEZKICK_SENSORS", buf, n);
            p->zeroed++;
        }
        return;
    }
    default:
        return;
    }
}

static void on_request(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    proxy *p = user;
    to_fw(p, ch, rb->data, (int)rb->data_size);
    p->requests++;
}

static void on_answer(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    proxy *p = user;
    if (lcm_publish(p->robot, ch, rb->data, (unsigned)rb->data_size) == 0)
        p->answers++;
}

static int parse_fault(const char *spec, proxy *p)
{
    const char *at = strchr(spec, '@');
    char *end;
    if (!at)
        return -1;
    p->prob = 1.0;
    if (strncmp(spec, "sensors:loss@", 13) == 0)
        p->mode = F_LOSS;
    else if (strncmp(spec, "sensors:loss:p=", 15) == 0) {
        p->mode = F_LOSS;
        p->prob = strtod(spec + 15, &end);
        if (end != at || !(p->prob > 0 && p->prob <= 1))
            return -1;
    }
    else if (strncmp(spec, "sensors:reorder@", 16) == 0)
        p->mode = F_REORDER;
    else if (strncmp(spec, "accel:zero@", 11) == 0)
        p->mode = F_ACCEL_ZERO;
    else if (strncmp(spec, "sensors:delay_ms:", 17) == 0) {
        p->mode = F_DELAY;
        p->delay_ms = strtod(spec + 17, &end);
        if (end != at || !(p->delay_ms > 0 && p->delay_ms <= 1000))
            return -1;
    } else
        return -1;
    p->t0 = strtod(at + 1, &end);
    if (end == at + 1 || *end != '-')
        return -1;
    p->t1 = strtod(end + 1, &end);
    if (*end || !(p->t1 > p->t0) || p->t0 < 0)
        return -1;
    return 0;
}

int main(int argc, char **argv)
{
    static proxy p;
    const char *robot_url = NULL, *fw_url = NULL, *fault = NULL, *stats = NULL;
    double seconds = 30;
    int64_t end;
    int i;
    for (i = 1; i + 1 < argc; i += 2) {
        if (strcmp(argv[i], "--robot-url") == 0) robot_url = argv[i + 1];
        else if (strcmp(argv[i], "--fw-url") == 0) fw_url = argv[i + 1];
        else if (strcmp(argv[i], "--fault") == 0) fault = argv[i + 1];
        else if (strcmp(argv[i], "--seconds") == 0) seconds = atof(argv[i + 1]);
        else if (strcmp(argv[i], "--stats") == 0) stats = argv[i + 1];
        else if (strcmp(argv[i], "--seed") == 0) p.rng = (uint32_t)strtoul(argv[i + 1], NULL, 10);
        else break;
    }
    if (i != argc || !robot_url || !fw_url || !fault || parse_fault(fault, &p) != 0 || !(seconds > 0)) {
        fprintf(stderr, "usage: lcm_fault_proxy --robot-url URL --fw-url URL --fault "
                        "sensors:loss[:p=P]|sensors:reorder|sensors:delay_ms:MS|accel:zero@T0-T1 "
                        "[--seconds S] [--stats FILE] [--seed N]\n");
        return 2;
    }
    p.robot = lcm_create(robot_url);
    p.fw = lcm_create(fw_url);
    if (!p.robot || !p.fw) {
        fprintf(stderr, "lcm_fault_proxy: cannot open LCM\n");
        return 1;
    }
    lcm_subscribe(p.robot, "BEZKICK_SENSORS", on_sensors, &p);
    lcm_subscribe(p.robot, "BEZKICK_KICK_REQUEST", on_request, &p);
    lcm_subscribe(p.fw, "BEZKICK_COMMAND", on_answer, &p);
    lcm_subscribe(p.fw, "BEZKICK_STATUS", on_answer, &p);
    signal(SIGTERM, on_stop); /* stop and write the stats */
    signal(SIGINT, on_stop);
    end = now_us() + (int64_t)(seconds * 1e6);
    while (!g_stop && now_us() < end) {
        struct pollfd pf[2];
        int timeout = 5;
        pf[0].fd = lcm_get_fileno(p.robot);
        pf[1].fd = lcm_get_fileno(p.fw);
        pf[0].events = pf[1].events = POLLIN;
        if (p.q_n > 0) {
            int64_t wait = p.q[p.q_head].due_us - now_us();
            timeout = wait <= 0 ? 0 : (int)(wait / 1000) + 1;
            if (timeout > 5)
                timeout = 5;
        }
        if (poll(pf, 2, timeout) < 0 && errno != EINTR)
            break;
        if (pf[0].revents & POLLIN)
            lcm_handle(p.robot);
        if (pf[1].revents & POLLIN)
            lcm_handle(p.fw);
        while (p.q_n > 0 && p.q[p.q_head].due_us <= now_us()) {
            to_fw(&p, "BEZKICK_SENSORS", p.q[p.q_head].data, p.q[p.q_head].len);
            p.q_head = (p.q_head + 1) % MAX_HELD;
            p.q_n--;
        }
    }
    if (stats) {
        FILE *f = fopen(stats, "w");
        if (f) {
            fprintf(f, "{\"forwarded\": %ld, \"lost\": %ld, \"reordered\": %ld, \"delayed\": %ld, "
                       "\"zeroed\": %ld, \"requests\": %ld, \"answers\": %ld}\n",
                    p.forwarded, p.lost, p.reordered, p.delayed, p.zeroed, p.requests, p.answers);
            fclose(f);
        }
    }
    lcm_destroy(p.robot);
    lcm_destroy(p.fw);
    return 0;
}
