/* bench_kinematics.c - time and instruction counts of the kinematics (a benchmark, not a test:
 * nothing here passes or fails on time).
 *
 *   bench_kinematics table [IR_FK IR_IK]  100,000 timed calls of each function; prints one
 *                                         markdown table row per function: median and 99th
 *                                         percentile ns per call (each call timed on its own
 *                                         with clock_gettime(CLOCK_MONOTONIC); the clock pair's
 *                                         own median cost is printed and NOT subtracted), and
 *                                         the instructions per call measured by make under
 *                                         callgrind (passed in, "-" when absent).
 *   bench_kinematics calls FN N           N untimed calls of FN (fk_com or leg_ik), for
 *                                         callgrind: (Ir(N) - Ir(0)) / N is the per-call count,
 *                                         with input set-up in both runs.
 * Inputs: 1024 precomputed random joint vectors (FK) and the sole poses FK gives for them
 * (IK), cycled, so no call sees constant input. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bk_version.h"
#include "bk_kinematics.h"

#define N_INPUTS 1024
#define N_TIMED 100000

static bk_real inputs[N_INPUTS][BK_NUM_JOINTS];
static bk_pose soles[N_INPUTS][2];
static volatile bk_real sink;

static unsigned rng = 0x1234567u;
static double urand(double lo, double hi)
{
    rng ^= rng << 13;
    rng ^= rng >> 17;
    rng ^= rng << 5;
    return lo + (hi - lo) * (rng / 4294967296.0);
}

static void make_inputs(const bk_robot_model *rm)
{
    int i, j;
    for (i = 0; i < N_INPUTS; ++i) {
        bk_fk_result fk;
        for (j = 0; j < BK_NUM_JOINTS; ++j)
            inputs[i][j] = (bk_real)urand(rm->joint_min[j], rm->joint_max[j]);
        inputs[i][BK_J_L_KNEE_PITCH] = (bk_real)urand(0.0, rm->joint_max[BK_J_L_KNEE_PITCH]);
        inputs[i][BK_J_R_KNEE_PITCH] = (bk_real)urand(0.0, rm->joint_max[BK_J_R_KNEE_PITCH]);
        bk_fk(rm, inputs[i], &fk);
        soles[i][0] = fk.sole[0];
        soles[i][1] = fk.sole[1];
    }
}

static void call_fk(const bk_robot_model *rm, int i)
{
    bk_fk_result fk;
    bk_fk(rm, inputs[i % N_INPUTS], &fk);
    sink = fk.com.z;
}

static void call_ik(const bk_robot_model *rm, int i)
{
    bk_real q[BK_NUM_JOINTS];
    bk_ik_report rep;
    const bk_pose *s = soles[i % N_INPUTS];
    bk_leg_ik(rm, &s[0], &s[1], i & 1, q, &rep);
    sink = q[BK_J_L_KNEE_PITCH];
}

static double now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e9 + (double)t.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double samples[N_TIMED];

static void time_fn(const bk_robot_model *rm, void (*fn)(const bk_robot_model *, int), double *median, double *p99)
{
    int i;
    for (i = 0; i < 2000; ++i) /* warm caches and the branch predictor */
        fn(rm, i);
    for (i = 0; i < N_TIMED; ++i) {
        double t0 = now_ns();
        fn(rm, i);
        samples[i] = now_ns() - t0;
    }
    qsort(samples, N_TIMED, sizeof samples[0], cmp_double);
    *median = samples[N_TIMED / 2];
    *p99 = samples[(N_TIMED * 99) / 100];
}

static void empty(const bk_robot_model *rm, int i)
{
    (void)rm;
    sink = (bk_real)i;
}

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "--version") == 0) {
        printf("bench_kinematics %s\n", BEZKICK_VERSION);
        return 0;
    }
    if (argc > 1 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
        printf("usage: bench_kinematics table [IR_FK IR_IK] | calls fk_com|leg_ik N\n"
               "       bench_kinematics --help | --version\n"
               "exit codes: 0 ok, 2 usage\n");
        return 0;
    }
    const bk_robot_model *rm = &bk_robot_nao_v5;
    make_inputs(rm);
    if (argc == 4 && strcmp(argv[1], "calls") == 0) {
        long n = strtol(argv[3], NULL, 10), i;
        void (*fn)(const bk_robot_model *, int) = strcmp(argv[2], "fk_com") == 0 ? call_fk
                                                 : strcmp(argv[2], "leg_ik") == 0 ? call_ik : NULL;
        if (fn == NULL || n < 0) {
            fprintf(stderr, "bench_kinematics: calls fk_com|leg_ik N\n");
            return 2;
        }
        for (i = 0; i < n; ++i)
            fn(rm, (int)i);
        return 0;
    }
    if (argc >= 2 && strcmp(argv[1], "table") == 0) {
        double med, p99, cmed, cp99;
        const char *ir_fk = argc > 2 ? argv[2] : "-", *ir_ik = argc > 3 ? argv[3] : "-";
        time_fn(rm, empty, &cmed, &cp99);
        printf("| function (nao_v5, host -O2) | calls | median ns/call | p99 ns/call | instructions/call (callgrind) |\n");
        printf("|---|---|---|---|---|\n");
        time_fn(rm, call_fk, &med, &p99);
        printf("| bk_fk (FK + COM, eq. 7) | %d | %.0f | %.0f | %s |\n", N_TIMED, med, p99, ir_fk);
        time_fn(rm, call_ik, &med, &p99);
        printf("| bk_leg_ik (both legs, shared HipYawPitch) | %d | %.0f | %.0f | %s |\n", N_TIMED, med, p99, ir_ik);
        printf("| (clock_gettime pair, included above) | %d | %.0f | %.0f | - |\n", N_TIMED, cmed, cp99);
        return 0;
    }
    fprintf(stderr, "usage: bench_kinematics table [IR_FK IR_IK] | calls fk_com|leg_ik N\n");
    return 2;
}
