/* bench_plan.c (make bench-plan) - what a kick request costs the frame it arrives in (a
 * benchmark, not a test). bezkickd calls bk_engine_start inside its 50 Hz cycle, for a new
 * request and for every mid-kick update, so the plan (the region, the whole-motion check of
 * bk_swing_clearance, step 9a's contact moves) shares that 20 ms with the frame's step.
 * Cases: the motion the planner picks (bk_kick_choose_motion_foot) every degree of -90..+90,
 * right foot (the left is the mirror image: the same work), the ball at the region's centre
 * and its four corners (0.999 of the box, so each is accepted), from the stand pose.
 *   bench_plan --time             per family: plans, median and max microseconds of one
 *                                 bk_engine_start (host clock, the fastest of 3 runs each), and
 *                                 the slowest case overall as "worst: DEG BALL"
 *   bench_plan --case DEG BALL    init and one start of that case (BALL 0 centre, 1-4 the
 *                                 corners back-right, back-left, forward-right, forward-left)
 *   bench_plan --case DEG BALL --baseline   the same without bk_engine_start (callgrind's
 *                                 baseline: loading the motions and the engine's init)
 *   bench_plan --all              one start of every case, untimed, one line "DEG BALL family index"
 *                                 each (make bench-plan counts each start's instructions under
 *                                 callgrind: the slowest case and the medians do not depend on
 *                                 the machine's load)
 *   bench_plan --dump             every output of the planner as raw hex (bk_kick_region's info
 *                                 and bk_kick_plan_distance's points, flags and info for every
 *                                 degree, both feet, distance 0 and 2.5 m, the centre, the
 *                                 corners and two balls outside): compared before and after a
 *                                 change meant to be byte-identical (make bench-plan-dump)
 * Run from the project's root (it reads motions/). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bk_engine.h"
#include "bk_kick_planner.h"
#include "bk_test_kicks.h"

#define PI 3.14159265358979323846
#define CORNER_FRACTION 0.999 /* a corner just inside the box: accepted (test_planner_region) */
#define REPS 3

static bk_test_kicks g_k;

static double now_us(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return 1e6 * (double)t.tv_sec + 1e-3 * (double)t.tv_nsec;
}

/* The ball of case (deg, ball, fraction of the box) for foot's motion m and the region reg. */
static bk_vec3 case_ball(const bk_motion *m, const bk_kick_plan_info *reg, double th, int ball, double frac)
{
    static const double along[5] = {0, -1, -1, 1, 1}, across[5] = {0, -1, 1, -1, 1};
    const double da = frac * along[ball] * bk_real_to_float(along[ball] > 0 ? reg->forward_m : reg->back_m);
    const double db = frac * across[ball] * bk_real_to_float(across[ball] > 0 ? reg->left_m : reg->right_m);
    return bk_v3(bk_real_from_float(bk_real_to_float(reg->kick_position.x) + (float)(da * cos(th) - db * sin(th))),
                 bk_real_from_float(bk_real_to_float(reg->kick_position.y) + (float)(da * sin(th) + db * cos(th))),
                 m->nominal_ball.z);
}

/* The request of case (deg, ball) in *r; 0, or -1 when the planner picks no motion or the
 * region is refused for that direction (no ball can be kicked so: nothing to plan). */
static int make_request(int deg, int ball, bk_kick_request *r, int *family)
{
    const double th = deg * PI / 180.0;
    const int i = bk_test_kicks_choice(BK_FOOT_RIGHT, th);
    bk_kick_plan_info reg;
    const bk_motion *m;
    if (i < 0)
        return -1;
    m = &g_k.m[i][BK_FOOT_RIGHT];
    if (bk_kick_region(&bk_robot_nao_v5, m, bk_real_from_float((float)th), bk_real_from_float(0.0f), &reg) != 0)
        return -1;
    memset(r, 0, sizeof *r);
    r->motion = m;
    r->kicking_foot = BK_FOOT_RIGHT;
    r->use_ball = 1;
    r->ball = case_ball(m, &reg, th, ball, CORNER_FRACTION);
    r->direction_rad = bk_real_from_float((float)th);
    r->com_balance = 1;
    r->gyro_balance = 1;
    *family = i;
    return 0;
}

/* One start from a fresh engine; its duration in us (timed != 0), else 0. */
static double start_once(const bk_kick_request *r, int run, int timed)
{
    static bk_engine e; /* large: not on the stack */
    double t0, t1;
    int rc = BK_START_OK;
    bk_engine_init(&e, &bk_robot_nao_v5);
    t0 = timed ? now_us() : 0.0;
    if (run)
        rc = bk_engine_start(&e, r);
    t1 = timed ? now_us() : 0.0;
    if (rc != BK_START_OK) {
        fprintf(stderr, "bench_plan: start refused (%s)\n",
                bk_kick_plan_refusal_text(bk_engine_plan_info(&e)->refusal));
        exit(1);
    }
    return t1 - t0;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static void time_all(void)
{
    static double us[BK_TEST_KICKS][181 * 5];
    int n[BK_TEST_KICKS] = {0}, worst_deg = 0, worst_ball = 0, deg, ball, i;
    double worst = -1.0;
    for (deg = -90; deg <= 90; ++deg)
        for (ball = 0; ball < 5; ++ball) {
            bk_kick_request r;
            int fam, k;
            double best = 1e30;
            if (make_request(deg, ball, &r, &fam) != 0)
                continue;
            for (k = 0; k < REPS; ++k)
                best = fmin(best, start_once(&r, 1, 1));
            us[fam][n[fam]++] = best;
            if (best > worst) {
                worst = best;
                worst_deg = deg;
                worst_ball = ball;
            }
        }
    for (i = 0; i < BK_TEST_KICKS; ++i) {
        if (n[i] == 0)
            continue;
        qsort(us[i], (size_t)n[i], sizeof us[i][0], cmp_double);
        printf("bench-plan: %-12s %4d plans: median %6.0f us, max %6.0f us (bk_engine_start, host)\n",
               bk_test_kick_names[i], n[i], us[i][n[i] / 2], us[i][n[i] - 1]);
    }
    printf("worst: %d %d (%.0f us)\n", worst_deg, worst_ball, worst);
}

/* One bk_real's bytes as hex (float or Q16.16: the same bits are the same value). */
static void hex_real(bk_real v)
{
    unsigned char b[sizeof v];
    size_t i;
    memcpy(b, &v, sizeof v);
    putchar(' ');
    for (i = 0; i < sizeof v; ++i)
        printf("%02x", b[i]);
}

static void hex_v3(bk_vec3 v)
{
    hex_real(v.x);
    hex_real(v.y);
    hex_real(v.z);
}

static void hex_info(const bk_kick_plan_info *f)
{
    printf(" refusal %d", f->refusal);
    hex_real(f->stand_yaw_rad);
    hex_real(f->foot_yaw_rad);
    hex_v3(f->kick_position);
    hex_real(f->centre_shift_m);
    hex_real(f->along_m);
    hex_real(f->side_m);
    hex_real(f->back_m);
    hex_real(f->forward_m);
    hex_real(f->left_m);
    hex_real(f->right_m);
    hex_real(f->swing_fraction);
    hex_real(f->contact_reach_m);
    hex_real(f->swing_clamp_m);
    hex_real(f->feet_gap_m);
    hex_real(f->swing_floor_m);
}

static void dump_all(void)
{
    static const double fracs[7] = {CORNER_FRACTION, CORNER_FRACTION, CORNER_FRACTION, CORNER_FRACTION,
                                    CORNER_FRACTION, 1.3, 1.3};
    static const int balls[7] = {0, 1, 2, 3, 4, 2, 3};
    static const double dists[2] = {0.0, 2.5};
    int deg, foot, di, b, j;
    for (foot = 0; foot < 2; ++foot)
        for (deg = -90; deg <= 90; ++deg)
            for (di = 0; di < 2; ++di) {
                const double th = deg * PI / 180.0;
                const int i = bk_test_kicks_choice(foot, th);
                const bk_motion *m;
                bk_kick_plan_info reg;
                int rc;
                if (i < 0) {
                    printf("foot %d deg %d dist %.1f: no motion\n", foot, deg, dists[di]);
                    continue;
                }
                m = &g_k.m[i][foot];
                rc = bk_kick_region(&bk_robot_nao_v5, m, bk_real_from_float((float)th),
                                    bk_real_from_float((float)dists[di]), &reg);
                printf("foot %d deg %d dist %.1f %s region %d", foot, deg, dists[di], bk_test_kick_names[i], rc);
                hex_info(&reg);
                putchar('\n');
                if (rc != 0)
                    continue;
                for (b = 0; b < 7; ++b) {
                    bk_dynamic_point pts[BK_MAX_DYNAMIC_POINTS];
                    bk_kick_plan_info inf;
                    int n = 0;
                    const bk_vec3 ball = case_ball(m, &reg, th, balls[b], fracs[b]);
                    rc = bk_kick_plan_distance(&bk_robot_nao_v5, m, ball, bk_real_from_float((float)th),
                                               bk_real_from_float((float)dists[di]), pts, &n, &inf);
                    printf("  ball %d rc %d n %d", b, rc, n);
                    hex_info(&inf);
                    putchar('\n');
                    for (j = 0; j < n; ++j) {
                        printf("   %d %d", pts[j].phase, pts[j].limb);
                        hex_v3(pts[j].target);
                        hex_real(pts[j].direction_rad);
                        putchar('\n');
                    }
                }
            }
}

int main(int argc, char **argv)
{
    char err[256];
    if (bk_test_kicks_load(&g_k, err, sizeof err) != 0) {
        fprintf(stderr, "bench_plan: %s (run from the project's root)\n", err);
        return 2;
    }
    if (argc == 2 && strcmp(argv[1], "--all") == 0) {
        int deg, ball;
        for (deg = -90; deg <= 90; ++deg)
            for (ball = 0; ball < 5; ++ball) {
                bk_kick_request r;
                int fam;
                if (make_request(deg, ball, &r, &fam) != 0)
                    continue;
                printf("%d %d %s %d\n", deg, ball, bk_test_kick_names[fam], fam);
                fflush(stdout);
                start_once(&r, 1, 0);
            }
        return 0;
    }
    if (argc == 2 && strcmp(argv[1], "--dump") == 0) {
        dump_all();
        return 0;
    }
    if (argc == 2 && strcmp(argv[1], "--time") == 0) {
        time_all();
        return 0;
    }
    if ((argc == 4 || (argc == 5 && strcmp(argv[4], "--baseline") == 0)) && strcmp(argv[1], "--case") == 0) {
        bk_kick_request r;
        int fam;
        const int deg = atoi(argv[2]), ball = atoi(argv[3]);
        if (deg < -90 || deg > 90 || ball < 0 || ball > 4 || make_request(deg, ball, &r, &fam) != 0) {
            fprintf(stderr, "bench_plan: no case %s %s (DEG -90..90 with a region, BALL 0..4)\n", argv[2], argv[3]);
            return 2;
        }
        start_once(&r, argc == 4, 0);
        printf("%s\n", bk_test_kick_names[fam]);
        return 0;
    }
    fprintf(stderr, "usage: bench_plan --time | --all | --dump | --case DEG BALL [--baseline]\n");
    return 2;
}
