/* bench_engine.c - cost of bk_engine_step over the whole forward kick (a benchmark, not a
 * test). The kick: motions/kick_forward.json, right foot, planned ball (0.16, -0.045) m at
 * 0.1 rad as in the golden test, both balancers on, sensors echoing the last command.
 *   bench_engine --time      many repetitions; mean, median and 99th percentile ns per frame, and
 *                            sizeof(bk_engine)
 *   bench_engine --count 1   one kick with the engine stepping (for callgrind)
 *   bench_engine --count 0   the same loop without bk_engine_step (callgrind baseline)
 *   bench_engine --frames    number of frames of one kick
 *   bench_engine --stand --count 0|1 / --stand --frames   the same for standing frames: the
 *                            engine from init, no request, STAND_FRAMES frames (the stand move
 *                            to the stand pose, then holding it)
 *   bench_engine --dump      every command of the kick and the stand runs, hex floats (a
 *                            change meant to be bit-identical leaves this output unchanged)
 * Builds on either engine (float, or Q16.16 for make bench-fixed): values enter through
 * bk_real_from_float. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bk_engine.h"
#include "bk_motion_loader.h"

#define REPS 400
#define MAX_FRAMES 400
#define STAND_FRAMES 150

static bk_motion g_kick;

static void sensors(bk_sensors *s, const bk_real q[BK_NUM_JOINTS], int frame)
{
    int j;
    memset(s, 0, sizeof *s);
    s->time_s = bk_real_from_float(0.02f * (float)frame);
    for (j = 0; j < BK_NUM_JOINTS; ++j)
        s->joints[j] = q[j];
    s->accel.z = bk_real_from_float(9.81f);
    s->gyro.y = bk_real_from_float(0.01f * (float)((frame % 7) - 3));
    for (j = 0; j < 8; ++j)
        s->fsr[j] = bk_real_from_float(0.66f);
}

static void start(bk_engine *e, bk_joint_command *cmd)
{
    bk_kick_request req;
    bk_engine_init(e, &bk_robot_nao_v5);
    memcpy(cmd->position, e->meas_joints, sizeof cmd->position);
    memset(&req, 0, sizeof req);
    req.motion = &g_kick;
    req.kicking_foot = BK_FOOT_RIGHT;
    req.use_ball = 1;
    req.ball = bk_v3(bk_real_from_float(0.16f), bk_real_from_float(-0.045f), bk_real_from_float(-0.1925f));
    req.direction_rad = bk_real_from_float(0.1f);
    req.com_balance = 1;
    req.gyro_balance = 1;
    if (bk_engine_start(e, &req) != BK_START_OK) {
        fprintf(stderr, "bench_engine: start refused (%s)\n",
                bk_kick_plan_refusal_text(e->plan_info.refusal));
        exit(1);
    }
}

static void dump(int frame, const bk_joint_command *cmd, const bk_engine_status *st)
{
    int j;
    printf("%d %u", frame, (unsigned)st->flags);
    for (j = 0; j < BK_NUM_JOINTS; ++j)
        printf(" %a %a", (double)bk_real_to_float(cmd->position[j]),
               (double)bk_real_to_float(cmd->stiffness[j]));
    printf("\n");
}

/* One kick (stand = 0) or STAND_FRAMES standing frames (stand = 1); returns the frame count.
 * step = 0: the loop without the engine. ns may be NULL; print: every command to stdout (--dump). */
static int kick(int stand, int step, long *ns, int print)
{
    bk_engine e;
    bk_joint_command cmd;
    bk_engine_status st;
    int frame, frames = (int)(bk_real_to_float(bk_motion_duration(&g_kick)) / 0.02f + 0.5f) + 1;
    if (stand) {
        bk_engine_init(&e, &bk_robot_nao_v5);
        memcpy(cmd.position, e.meas_joints, sizeof cmd.position);
        frames = STAND_FRAMES;
    } else {
        start(&e, &cmd);
    }
    for (frame = 0; frame < frames && frame < MAX_FRAMES; ++frame) {
        bk_sensors s;
        sensors(&s, cmd.position, frame);
        if (step) {
            struct timespec a, b;
            if (ns != NULL)
                clock_gettime(CLOCK_MONOTONIC, &a);
            bk_engine_step(&e, &s, BK_FRAME_DT_S, &cmd, &st);
            if (ns != NULL) {
                clock_gettime(CLOCK_MONOTONIC, &b);
                ns[frame] = (b.tv_sec - a.tv_sec) * 1000000000L + (b.tv_nsec - a.tv_nsec);
            }
            if (print)
                dump(frame, &cmd, &st);
        } else {
            cmd.position[0] += bk_mul(s.joints[0], BK_R(0.0)); /* keep the loop's data flow */
        }
    }
    return frame;
}

static int cmp_long(const void *a, const void *b)
{
    long x = *(const long *)a, y = *(const long *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
    char err[256];
    int stand = 0;
    if (bk_motion_load_file("motions/kick_forward.json", &g_kick, err, sizeof err) != 0) {
        fprintf(stderr, "bench_engine: %s\n", err);
        return 1;
    }
    if (argc >= 2 && strcmp(argv[1], "--stand") == 0) {
        stand = 1;
        argc--;
        argv++;
    }
    if (argc >= 2 && strcmp(argv[1], "--frames") == 0) {
        printf("%d\n", kick(stand, 0, NULL, 0));
        return 0;
    }
    if (argc >= 3 && strcmp(argv[1], "--count") == 0) {
        printf("%d frames\n", kick(stand, atoi(argv[2]) != 0, NULL, 0));
        return 0;
    }
    if (argc >= 2 && strcmp(argv[1], "--dump") == 0) {
        kick(0, 1, NULL, 1);
        kick(1, 1, NULL, 1);
        return 0;
    }
    if (argc >= 2 && strcmp(argv[1], "--time") == 0) {
        static long ns[REPS * MAX_FRAMES];
        long frame_ns[MAX_FRAMES];
        int r, i, n = 0, frames = 0;
        kick(0, 1, frame_ns, 0); /* warm caches */
        for (r = 0; r < REPS; ++r) {
            frames = kick(0, 1, frame_ns, 0);
            for (i = 0; i < frames; ++i)
                ns[n++] = frame_ns[i];
        }
        {
            double sum = 0.0;
            for (i = 0; i < n; ++i)
                sum += (double)ns[i];
            qsort(ns, (size_t)n, sizeof ns[0], cmp_long);
            printf("bench-engine: bk_engine_step over the forward kick (%d frames x %d runs, both "
                   "balancers, planned ball): mean %.0f ns, median %ld ns, p99 %ld ns per frame "
                   "(aim < 10000); sizeof(bk_engine) %zu bytes\n",
                   frames, REPS, sum / (double)n, ns[n / 2], ns[(size_t)n * 99 / 100], sizeof(bk_engine));
        }
        return 0;
    }
    fprintf(stderr, "usage: bench_engine --time | [--stand] --count 0|1 | [--stand] --frames | --dump\n");
    return 2;
}
