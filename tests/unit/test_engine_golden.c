/* test_engine_golden.c - determinism and the golden trace of the forward kick.
 *
 * The run: stand 1 s, then motions/kick_forward.json for the right foot with a planned ball
 * (0.175, -0.045) at 0.1 rad, both balancers on, joints measured through a lagging servo
 * (bk_test_servo) with a deterministic gyro wobble, until 1 s after the motion. Determinism: two runs
 * give bit-identical commands and statuses. Golden: the commands are compared with
 * tests/golden/kick_forward_engine.csv.
 *
 * Tolerance: 1e-5 rad per joint. The host build, the ASan build and the 32-bit Nao V5 build
 * must all agree with the file within it: -ffp-contract=off keeps the engine's own arithmetic
 * identical (SSE float everywhere), but the 32-bit and 64-bit glibc libm routines (sinf,
 * atan2f, acosf) may round a last bit differently, and the IK can amplify that a little.
 * The largest difference is printed.
 *
 * Regenerate (after an intended change of the engine, the motion or the kinematics):
 *   make golden-engine     (runs this test with BK_GOLDEN_UPDATE=1 on the host build)
 * and commit the new file with a note saying why it changed. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bk_test_engine.h"

#define GOLDEN_PATH "tests/golden/kick_forward_engine.csv"
#define MAX_FRAMES 300
#define GOLDEN_TOL 1e-5

typedef struct {
    int frames;
    bk_joint_command cmd[MAX_FRAMES];
    bk_engine_status st[MAX_FRAMES];
} trace;

static bk_motion g_kick;

static int setup(void **st)
{
    (void)st;
    bk_test_load_kick(&g_kick);
    return 0;
}

/* The gyro wobble: a fixed table-free sequence (integer arithmetic, identical everywhere). */
static float wobble(int frame, int axis)
{
    int v = ((frame * 37 + axis * 11) % 41) - 20; /* -20..20 */
    return 0.005f * (float)v;                     /* +-0.1 rad/s */
}

static void run(trace *tr)
{
    bk_engine e;
    bk_joint_command cmd;
    bk_kick_request req;
    bk_test_servo sv;
    int frame, after = -1;
    bk_engine_init(&e, &bk_robot_nao_v5);
    bk_test_servo_init(&sv, e.meas_joints);
    memset(tr, 0, sizeof *tr);
    for (frame = 0; frame < MAX_FRAMES; ++frame) {
        bk_sensors s;
        if (frame == 50) {
            bk_test_request(&req, &g_kick, BK_FOOT_RIGHT);
            req.use_ball = 1;
            req.ball = bk_v3(0.175f, -0.045f, -0.1925f);
            req.direction_rad = 0.1f;
            req.com_balance = 1;
            req.gyro_balance = 1;
            assert_int_equal(bk_engine_start(&e, &req), BK_START_OK);
        }
        bk_test_sensors(&s, sv.meas, 0.02f * (float)frame);
        s.gyro = bk_v3(wobble(frame, 0), wobble(frame, 1), 0.0f);
        bk_engine_step(&e, &s, BK_FRAME_DT_S, &cmd, &tr->st[frame]);
        bk_test_servo_step(&sv, cmd.position);
        tr->cmd[frame] = cmd;
        tr->frames = frame + 1;
        if (tr->st[frame].state == BK_ENGINE_DONE)
            after = frame + 50;
        if (frame == after)
            break;
    }
    assert_true(after > 0);
}

static void test_deterministic(void **state)
{
    static trace a, b;
    int i;
    (void)state;
    run(&a);
    run(&b);
    assert_int_equal(a.frames, b.frames);
    for (i = 0; i < a.frames; ++i) {
        assert_memory_equal(&a.cmd[i], &b.cmd[i], sizeof a.cmd[i]);
        assert_memory_equal(&a.st[i], &b.st[i], sizeof a.st[i]);
    }
}

static void write_golden(const trace *t)
{
    FILE *f = fopen(GOLDEN_PATH, "w");
    int i, j;
    assert_non_null(f);
    fprintf(f, "# forward kick, engine output (test_engine_golden.c; regenerate: make golden-engine)\n");
    fprintf(f, "frame,state,phase,flags");
    for (j = 0; j < BK_NUM_JOINTS; ++j)
        fprintf(f, ",%s", bk_joint_name(j));
    fprintf(f, "\n");
    for (i = 0; i < t->frames; ++i) {
        fprintf(f, "%d,%d,%d,%u", i, t->st[i].state, t->st[i].phase, (unsigned)t->st[i].flags);
        for (j = 0; j < BK_NUM_JOINTS; ++j)
            fprintf(f, ",%.9g", (double)t->cmd[i].position[j]);
        fprintf(f, "\n");
    }
    fclose(f);
}

static void test_golden(void **state)
{
    static trace t;
    char line[4096];
    FILE *f;
    int rows = 0;
    double worst = 0.0;
    (void)state;
    run(&t);
    if (getenv("BK_GOLDEN_UPDATE") != NULL) {
        write_golden(&t);
        printf("  wrote %s (%d frames)\n", GOLDEN_PATH, t.frames);
    }
    f = fopen(GOLDEN_PATH, "r");
    if (f == NULL) {
        fprintf(stderr, "missing %s: run `make golden-engine`\n", GOLDEN_PATH);
        fail();
    }
    while (fgets(line, sizeof line, f) != NULL) {
        char *p = line, *end;
        int frame, state_v, phase, j;
        unsigned flags;
        if (line[0] == '#' || strncmp(line, "frame", 5) == 0)
            continue;
        assert_int_equal(sscanf(p, "%d,%d,%d,%u", &frame, &state_v, &phase, &flags), 4);
        assert_int_equal(frame, rows);
        assert_true(frame < t.frames);
        assert_int_equal(state_v, t.st[frame].state);
        assert_int_equal(phase, t.st[frame].phase);
        assert_int_equal(flags, t.st[frame].flags);
        for (j = 0; j < 4; ++j)
            p = strchr(p, ',') + 1;
        for (j = 0; j < BK_NUM_JOINTS; ++j) {
            double v = strtod(p, &end), d;
            assert_true(end != p);
            d = fabs(v - (double)t.cmd[frame].position[j]);
            if (d > worst)
                worst = d;
            if (d > GOLDEN_TOL)
                fprintf(stderr, "frame %d %s: golden %.9g, now %.9g\n", frame, bk_joint_name(j), v,
                        (double)t.cmd[frame].position[j]);
            assert_true(d <= GOLDEN_TOL);
            p = end + 1;
        }
        rows++;
    }
    fclose(f);
    assert_int_equal(rows, t.frames);
    printf("  golden trace: %d frames, largest difference %.3g rad (tolerance %.0e)\n", rows,
           worst, GOLDEN_TOL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_deterministic),
        cmocka_unit_test(test_golden),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
