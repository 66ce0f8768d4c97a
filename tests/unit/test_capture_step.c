/* test_capture_step.c - the capture step (bk_capture_step.h): the capture point estimate and
 * its signs, the sole outline test, the target (reach box, collision-free width, the floor
 * under a tilted sole), the trigger rules (balancing off, faulty sensors, double support,
 * pushes from behind, one-frame spikes), the swing path and the hold, and the engine stage:
 * a one-leg stand pushed towards its lifted foot steps, flags it, counts it, ends the motion
 * early; the same push with balancing off or with a faulty gyro does not step. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bk_capture_step.h"
#include "bk_engine.h"
#include "bk_motion_loader.h"
#include "bk_test_engine.h"

#define STAND_LEFT_PATH "motions/stand_left.json"

static void test_params(void **st)
{
    bk_capture_params p;
    (void)st;
    bk_capture_params_default(&p);
    assert_true(bk_capture_params_valid(&p));
    assert_int_equal(p.enabled, 1);
    p.step_time_s = NAN;
    assert_false(bk_capture_params_valid(&p));
    bk_capture_params_default(&p);
    p.max_width_m = p.min_width_m - 0.01f; /* the box would be empty */
    assert_false(bk_capture_params_valid(&p));
    bk_capture_params_default(&p);
    p.settle_s = p.hold_s + 0.1f;
    assert_false(bk_capture_params_valid(&p));
    assert_false(bk_capture_params_valid(NULL));
}

static void test_capture_point_signs(void **st)
{
    bk_vec3 com = bk_v3(0.02f, 0.0f, 0.26f), cp;
    bk_real tilt0[2] = {0.0f, 0.0f}, tilt_roll[2] = {0.1f, 0.0f}, tilt_pitch[2] = {0.0f, -0.1f};
    double tc = sqrt(0.26 / 9.81);
    (void)st;
    /* At rest the capture point is the COM's ground projection. */
    cp = bk_capture_point(com, tilt0, bk_v3(0.0f, 0.0f, 0.0f));
    assert_float_equal(cp.x, 0.02f, 1e-6f);
    assert_float_equal(cp.y, 0.0f, 1e-6f);
    assert_float_equal(cp.z, 0.0f, 1e-6f);
    /* Falling forward (gyro y > 0, nose down): ahead by h * omega * sqrt(h / g). */
    cp = bk_capture_point(com, tilt0, bk_v3(0.0f, 1.0f, 0.0f));
    assert_float_equal(cp.x, 0.02 + 0.26 * 1.0 * tc, 1e-4f);
    /* Rolling right side down (gyro x > 0): to the right (-y). */
    cp = bk_capture_point(com, tilt0, bk_v3(1.0f, 0.0f, 0.0f));
    assert_float_equal(cp.y, -0.26 * tc, 1e-4f);
    /* A sole tilted right side down moves the COM right; pitched back moves it back. */
    cp = bk_capture_point(com, tilt_roll, bk_v3(0.0f, 0.0f, 0.0f));
    assert_float_equal(cp.y, -0.26 * sin(0.1), 1e-4f);
    cp = bk_capture_point(com, tilt_pitch, bk_v3(0.0f, 0.0f, 0.0f));
    assert_float_equal(cp.x, 0.02 - 0.26 * sin(0.1), 1e-4f);
}

static void test_excess_outline(void **st)
{
    const bk_robot_model *rm = &bk_robot_nao_v5;
    bk_vec3 edge;
    (void)st;
    /* Inside: negative, the distance to the nearest edge. */
    assert_true(bk_capture_excess(rm, BK_FOOT_LEFT, bk_v3(0.0f, 0.0f, 0.0f), &edge) < 0.0f);
    /* 2 cm beyond the toe. */
    assert_float_equal(bk_capture_excess(rm, BK_FOOT_LEFT, bk_v3(rm->sole_front + 0.02f, 0.0f, 0.0f),
                                         &edge), 0.02f, 1e-6f);
    assert_float_equal(edge.x, rm->sole_front, 1e-6f);
    /* Left foot: outer side +y (48 mm), inner side -y (38 mm); the right foot mirrored. */
    assert_float_equal(bk_capture_excess(rm, BK_FOOT_LEFT, bk_v3(0.0f, -0.05f, 0.0f), &edge),
                       0.05f - rm->sole_inner, 1e-6f);
    assert_float_equal(bk_capture_excess(rm, BK_FOOT_LEFT, bk_v3(0.0f, 0.05f, 0.0f), &edge),
                       0.05f - rm->sole_outer, 1e-6f);
    assert_float_equal(bk_capture_excess(rm, BK_FOOT_RIGHT, bk_v3(0.0f, 0.05f, 0.0f), &edge),
                       0.05f - rm->sole_inner, 1e-6f);
    assert_float_equal(edge.y, rm->sole_inner, 1e-6f);
}

static void test_target_box_and_floor(void **st)
{
    const bk_robot_model *rm = &bk_robot_nao_v5;
    bk_capture_params p;
    bk_real flat[2] = {0.0f, 0.0f}, rolled[2] = {0.2f, 0.0f}, pitched_back[2] = {0.0f, -0.2f};
    bk_vec3 t;
    (void)st;
    bk_capture_params_default(&p);
    /* Just beyond the inner edge of the left sole: the right foot goes to the minimum width
     * (never onto the standing foot), on the flat floor. */
    t = bk_capture_target(&p, rm, BK_FOOT_LEFT, bk_v3(0.02f, -0.045f, 0.0f), flat);
    assert_float_equal(t.y, -p.min_width_m, 1e-6f);
    assert_float_equal(t.z, 0.0f, 1e-6f);
    /* Far out: clamped to the maximum width and the reach; mirrored for the right foot. */
    t = bk_capture_target(&p, rm, BK_FOOT_LEFT, bk_v3(-0.5f, -0.5f, 0.0f), flat);
    assert_float_equal(t.y, -p.max_width_m, 1e-6f);
    assert_float_equal(t.x, -p.reach_back_m, 1e-6f);
    t = bk_capture_target(&p, rm, BK_FOOT_RIGHT, bk_v3(-0.5f, 0.5f, 0.0f), flat);
    assert_float_equal(t.y, p.max_width_m, 1e-6f);
    t = bk_capture_target(&p, rm, BK_FOOT_LEFT, bk_v3(0.5f, -0.05f, 0.0f), flat);
    assert_float_equal(t.x, p.reach_front_m, 1e-6f);
    /* The sole rolled right side down on its inner edge: the floor beside it is above the
     * sole plane (the foot would go into the floor otherwise). */
    t = bk_capture_target(&p, rm, BK_FOOT_LEFT, bk_v3(0.0f, -0.08f, 0.0f), rolled);
    assert_true(t.z > 0.01f);
    assert_float_equal(t.z, tanf(0.2f) * (-rm->sole_inner - t.y), 1e-5f);
    /* Pitched back on the heel: the floor behind the heel is above the sole plane. */
    t = bk_capture_target(&p, rm, BK_FOOT_LEFT, bk_v3(-0.1f, -0.05f, 0.0f), pitched_back);
    assert_true(t.x < -rm->sole_back);
    assert_true(t.z > 0.0f);
}

/* One-leg limb targets: left foot standing under the left hip, right foot lifted 35 mm. */
static void one_leg_limbs(bk_vec3 limbs[BK_NUM_LIMBS], bk_pose soles[2])
{
    memset(limbs, 0, sizeof(bk_vec3) * BK_NUM_LIMBS);
    limbs[BK_LIMB_LEFT_FOOT_POS] = bk_v3(0.0f, 0.0f, -0.215f);
    limbs[BK_LIMB_RIGHT_FOOT_POS] = bk_v3(0.0f, -0.1f, -0.18f);
    limbs[BK_LIMB_LEFT_HAND_POS] = bk_v3(0.05f, 0.14f, -0.005f);
    limbs[BK_LIMB_RIGHT_HAND_POS] = bk_v3(0.04f, -0.14f, -0.005f);
    soles[BK_FOOT_LEFT].pos = limbs[BK_LIMB_LEFT_FOOT_POS];
    soles[BK_FOOT_LEFT].rot = bk_m3_identity();
    soles[BK_FOOT_RIGHT].pos = limbs[BK_LIMB_RIGHT_FOOT_POS];
    soles[BK_FOOT_RIGHT].rot = bk_m3_identity();
}

static int check(bk_capture_step *c, const bk_capture_params *p, int stand, int on, int ok,
                 bk_vec3 gyro)
{
    bk_vec3 limbs[BK_NUM_LIMBS];
    bk_pose soles[2];
    bk_real off[2] = {0.0f, 0.0f};
    one_leg_limbs(limbs, soles);
    return bk_capture_step_check(c, p, &bk_robot_nao_v5, stand, on, ok, 0.0f, 0.0f, gyro, 1,
                                 bk_v3(0.02f, 0.0f, 0.26f), limbs, soles, off);
}

static void test_trigger_rules(void **st)
{
    bk_capture_params p;
    bk_capture_step c;
    bk_vec3 push_right = bk_v3(1.5f, 0.0f, 0.0f);  /* rolling towards the lifted right foot */
    bk_vec3 push_fwd = bk_v3(0.0f, 3.0f, 0.0f);    /* falling forward, far over the toe */
    bk_vec3 quiet = bk_v3(0.05f, 0.05f, 0.0f);
    (void)st;
    bk_capture_params_default(&p);
    bk_capture_step_init(&c);
    /* Quiet: never. */
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, quiet), 0);
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, quiet), 0);
    /* Balancing off, faulty sensors, double support: never, however hard the push. */
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 0, 1, push_right), 0);
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 0, 1, push_right), 0);
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 0, push_right), 0);
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 0, push_right), 0);
    assert_int_equal(check(&c, &p, BK_STAND_BOTH, 1, 1, push_right), 0);
    assert_int_equal(check(&c, &p, BK_STAND_BOTH, 1, 1, push_right), 0);
    /* Disabled: never. */
    p.enabled = 0;
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, push_right), 0);
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, push_right), 0);
    p.enabled = 1;
    /* Beyond the toe: the PIDs' job (step_forward 0). */
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, push_fwd), 0);
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, push_fwd), 0);
    assert_int_equal(c.steps, 0);
    /* One spike frame does not step (trigger_frames 2)... */
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, push_right), 0);
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, quiet), 0);
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, push_right), 0);
    /* ...two in a row do: the right foot, to the right of the left one. */
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, push_right), 1);
    assert_int_equal(c.phase, BK_CAPTURE_STEPPING);
    assert_int_equal(c.steps, 1);
    assert_int_equal(c.swing_foot, BK_FOOT_RIGHT);
    assert_true(c.cp.y < -bk_robot_nao_v5.sole_inner - p.margin_m);
    assert_true(c.target_in_sole.y <= -p.min_width_m && c.target_in_sole.y >= -p.max_width_m);
    /* While a step runs the check does not start another. */
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, push_right), 0);
    assert_int_equal(c.steps, 1);
    /* Reset keeps the counter. */
    bk_capture_step_reset(&c);
    assert_int_equal(c.phase, BK_CAPTURE_IDLE);
    assert_int_equal(c.steps, 1);
    /* With step_forward the forward push steps too. */
    p.step_forward = 1;
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, push_fwd), 0);
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, push_fwd), 1);
}

/* Behind the one-leg stage (bk_capture_step_gate): a capture point 13 mm beyond the sole
 * steps under the plain rule (10 mm) but not behind the stage (25 mm, the hip's reach); 47 mm
 * beyond steps behind the stage only with a push (the stage's |e| beyond 10 mm): a motion's own
 * swing that moves the capture point as far is no push and never steps. */
static void test_gate_behind_the_one_leg_stage(void **st)
{
    bk_capture_params p;
    bk_capture_step c;
    bk_vec3 mid = bk_v3(1.45f, 0.0f, 0.0f), hard = bk_v3(2.0f, 0.0f, 0.0f);
    int k;
    (void)st;
    bk_capture_params_default(&p);
    assert_true(bk_capture_params_valid(&p));
    /* Plain rule: the mid push (its excess between margin_m and margin_one_leg_m) steps. */
    bk_capture_step_init(&c);
    bk_capture_step_gate(&c, 0, 0.0f);
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, mid), 0);
    assert_true(c.excess_m > p.margin_m && c.excess_m < p.margin_one_leg_m);
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, mid), 1);
    /* Behind the stage, with a push: the mid one does not (the stage holds it)... */
    bk_capture_step_init(&c);
    for (k = 0; k < 10; ++k) {
        bk_capture_step_gate(&c, 1, 0.03f);
        assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, mid), 0);
    }
    /* ...the hard one without a push (the motion's own swing) does not... */
    for (k = 0; k < 10; ++k) {
        bk_capture_step_gate(&c, 1, 0.005f);
        assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, hard), 0);
    }
    assert_int_equal(c.steps, 0);
    /* ...the hard one with a push does. */
    bk_capture_step_gate(&c, 1, 0.03f);
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, hard), 0);
    bk_capture_step_gate(&c, 1, 0.03f);
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, hard), 1);
    assert_true(c.excess_m > p.margin_one_leg_m);
    /* A NaN push is no push; bad parameters are refused. */
    bk_capture_step_init(&c);
    bk_capture_step_gate(&c, 1, NAN);
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, hard), 0);
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, hard), 0);
    bk_capture_step_gate(NULL, 1, 0.0f); /* no crash */
    p.push_min_m = NAN;
    assert_false(bk_capture_params_valid(&p));
}

/* A low lifted foot catches a roll towards it (bk_capture_lifted_catches): behind the stage a
 * capture point beyond the standing sole's inner edge but inside the lifted sole (20 mm up)
 * makes no step; beyond the lifted sole's far edge, 50 mm ahead, or with the foot 35 mm up, or with
 * catch_height_m 0, it does; the plain rule (not gated) always steps. */
static void test_low_lifted_foot_catches(void **st)
{
    const bk_robot_model *rm = &bk_robot_nao_v5;
    bk_capture_params p;
    bk_capture_step c;
    bk_vec3 limbs[BK_NUM_LIMBS];
    bk_pose soles[2];
    bk_real off[2] = {0.0f, 0.0f};
    bk_vec3 mid = bk_v3(2.0f, 0.0f, 0.0f), huge = bk_v3(6.0f, 0.0f, 0.0f);
    int k, stepped;
    (void)st;
    bk_capture_params_default(&p);
    one_leg_limbs(limbs, soles);
    soles[BK_FOOT_RIGHT].pos.z = -0.195f; /* stand_left: 20 mm up */
    /* The outline: between the soles and inside the lifted one, not beyond it or the toe. */
    assert_int_equal(bk_capture_lifted_catches(&p, rm, BK_FOOT_LEFT, &soles[0], &soles[1],
                                               bk_v3(0.02f, -0.06f, 0.0f)), 1);
    assert_int_equal(bk_capture_lifted_catches(&p, rm, BK_FOOT_LEFT, &soles[0], &soles[1],
                                               bk_v3(0.02f, -0.14f, 0.0f)), 1);
    assert_int_equal(bk_capture_lifted_catches(&p, rm, BK_FOOT_LEFT, &soles[0], &soles[1],
                                               bk_v3(0.02f, -0.16f, 0.0f)), 0);
    assert_int_equal(bk_capture_lifted_catches(&p, rm, BK_FOOT_LEFT, &soles[0], &soles[1],
                                               bk_v3(0.13f, -0.06f, 0.0f)), 0);
    assert_int_equal(bk_capture_lifted_catches(&p, rm, BK_FOOT_LEFT, &soles[0], &soles[1],
                                               bk_v3(-0.06f, -0.06f, 0.0f)), 0);
    assert_int_equal(bk_capture_lifted_catches(&p, rm, BK_FOOT_LEFT, &soles[0], &soles[1],
                                               bk_v3(0.02f, NAN, 0.0f)), 0);
    assert_int_equal(bk_capture_lifted_catches(NULL, rm, BK_FOOT_LEFT, &soles[0], &soles[1],
                                               bk_v3(0.02f, -0.06f, 0.0f)), 0);
    /* Mirrored: standing on the right foot, the left one lifted on the +y side. */
    {
        bk_pose m[2] = {soles[1], soles[0]};
        m[0].pos = bk_v3(0.0f, 0.1f, -0.195f);
        m[1].pos = bk_v3(0.0f, 0.0f, -0.215f);
        assert_int_equal(bk_capture_lifted_catches(&p, rm, BK_FOOT_RIGHT, &m[1], &m[0],
                                                   bk_v3(0.02f, 0.06f, 0.0f)), 1);
        assert_int_equal(bk_capture_lifted_catches(&p, rm, BK_FOOT_RIGHT, &m[1], &m[0],
                                                   bk_v3(0.02f, 0.16f, 0.0f)), 0);
    }
    /* 50 mm ahead (a kick's foot swinging back): not beside the standing foot, no catch. */
    soles[BK_FOOT_RIGHT].pos.x = 0.05f;
    assert_int_equal(bk_capture_lifted_catches(&p, rm, BK_FOOT_LEFT, &soles[0], &soles[1],
                                               bk_v3(0.06f, -0.06f, 0.0f)), 0);
    soles[BK_FOOT_RIGHT].pos.x = 0.0f;
    /* 35 mm up: above catch_height_m, no catch. */
    soles[BK_FOOT_RIGHT].pos.z = -0.18f;
    assert_int_equal(bk_capture_lifted_catches(&p, rm, BK_FOOT_LEFT, &soles[0], &soles[1],
                                               bk_v3(0.02f, -0.06f, 0.0f)), 0);
    soles[BK_FOOT_RIGHT].pos.z = -0.195f;
    /* Through the check, gated with a push: the mid roll (cp inside the lifted sole) makes no
     * step; the huge one (cp beyond it) does. */
    bk_capture_step_init(&c);
    for (k = 0, stepped = 0; k < 10; ++k) {
        bk_capture_step_gate(&c, 1, 0.05f);
        stepped |= bk_capture_step_check(&c, &p, rm, BK_STAND_LEFT, 1, 1, 0.0f, 0.0f, mid, 1,
                                         bk_v3(0.02f, 0.0f, 0.26f), limbs, soles, off);
    }
    assert_int_equal(stepped, 0);
    assert_true(c.excess_m > p.margin_one_leg_m); /* a step but for the catch */
    for (k = 0, stepped = 0; k < 3 && !stepped; ++k) {
        bk_capture_step_gate(&c, 1, 0.05f);
        stepped = bk_capture_step_check(&c, &p, rm, BK_STAND_LEFT, 1, 1, 0.0f, 0.0f, huge, 1,
                                        bk_v3(0.02f, 0.0f, 0.26f), limbs, soles, off);
    }
    assert_int_equal(stepped, 1);
    /* catch_height_m 0: the mid roll steps. */
    p.catch_height_m = 0.0f;
    bk_capture_step_init(&c);
    for (k = 0, stepped = 0; k < 3 && !stepped; ++k) {
        bk_capture_step_gate(&c, 1, 0.05f);
        stepped = bk_capture_step_check(&c, &p, rm, BK_STAND_LEFT, 1, 1, 0.0f, 0.0f, mid, 1,
                                        bk_v3(0.02f, 0.0f, 0.26f), limbs, soles, off);
    }
    assert_int_equal(stepped, 1);
    p.catch_height_m = NAN;
    assert_false(bk_capture_params_valid(&p));
}

/* Behind the stage, n frames of one gyro reading (a push of 30 mm); returns 1 if a step began. */
static int gated_frames(bk_capture_step *c, const bk_capture_params *p, bk_vec3 gyro, int n)
{
    int k, stepped = 0;
    for (k = 0; k < n && !stepped; ++k) {
        bk_capture_step_gate(c, 1, 0.03f);
        stepped = check(c, p, BK_STAND_LEFT, 1, 1, gyro);
    }
    return stepped;
}

/* A fresh trigger, 10 quiet frames, then fwd_frames of a forward push (the capture point beyond
 * the toe on the paper's PIDs: no step). */
static void quiet_then_forward(bk_capture_step *c, const bk_capture_params *p, int fwd_frames)
{
    const bk_vec3 quiet = bk_v3(0.0f, 0.0f, 0.0f), fwd = bk_v3(-0.1f, 2.0f, 0.0f);
    int k;
    bk_capture_step_init(c);
    for (k = 0; k < 10; ++k)
        assert_int_equal(check(c, p, BK_STAND_LEFT, 1, 1, quiet), 0);
    for (k = 0; k < fwd_frames; ++k)
        assert_int_equal(check(c, p, BK_STAND_LEFT, 1, 1, fwd), 0);
}

/* On the paper's PIDs (not gated: kick_long) the rebound rule holds too: pushed forward first
 * (the capture point beyond the toe, no step), a rebound 42 mm beyond the heel - within
 * rebound_margin_m, not growing - makes no step where the plain rule stepped on its 2nd frame
 * (SIL, kick_long pushed from behind: the PIDs alone hold it); resting there for
 * rebound_hold_frames it steps. Without the forward push first (a push from the front) the same
 * capture point steps on the 2nd frame. A fall sideways after a forward first direction (a
 * kick's own swing) is no rebound: 90 deg from it, it steps on the 2nd frame. */
static void test_rebound_on_the_pids(void **st)
{
    bk_capture_params p;
    bk_capture_step c;
    bk_vec3 back_hard = bk_v3(0.0f, -2.6f, 0.0f), right = bk_v3(1.5f, 0.0f, 0.0f);
    int k;
    (void)st;
    bk_capture_params_default(&p);
    assert_int_equal(p.rebound_hold_frames, 8);
    quiet_then_forward(&c, &p, 5);
    assert_true(c.has_first && c.first_dir.x > 0.9f && c.first_dir.y > 0.0f);
    assert_int_equal(c.gated, 0);
    for (k = 0; k < p.rebound_hold_frames; ++k)
        assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, back_hard), 0);
    assert_true(c.excess_m > p.margin_m && c.excess_m < p.rebound_margin_m);
    assert_int_equal(c.rebound_over, p.rebound_hold_frames);
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, back_hard), 1); /* resting: a step */
    /* rebound_hold_frames 0: never by that rule */
    p.rebound_hold_frames = 0;
    assert_true(bk_capture_params_valid(&p));
    quiet_then_forward(&c, &p, 5);
    for (k = 0; k < 30; ++k)
        assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, back_hard), 0);
    p.rebound_hold_frames = 51;
    assert_false(bk_capture_params_valid(&p));
    bk_capture_params_default(&p);
    /* a push from the front: the same capture point is the push's own side */
    quiet_then_forward(&c, &p, 0);
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, back_hard), 0);
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, back_hard), 1);
    /* sideways after the forward first direction: no rebound */
    quiet_then_forward(&c, &p, 5);
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, right), 0);
    assert_true(c.excess_m > p.margin_m);
    assert_int_equal(c.rebound_over, 0);
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, right), 1);
}

/* The rebound (growing_only): pushed forward (the capture point beyond the toe: no step, the
 * PIDs' side), the robot rolls back and the capture point goes beyond the heel by 76 mm, then
 * 68 mm: shrinking on the side opposite to the push, the one-leg controller is catching it: no
 * step. Growing there but within rebound_margin_m (34, then 42 mm) no step either; growing
 * beyond it (68, then 76 mm) it steps; without the forward push first (the push is from the
 * front) a shrinking 42 -> 34 mm sequence steps (the push's own side: margin_one_leg_m); with
 * growing_only 0 the rebound steps. */
static void test_rebound_makes_no_step_while_it_shrinks(void **st)
{
    bk_capture_params p;
    bk_capture_step c;
    bk_vec3 quiet = bk_v3(0.0f, 0.0f, 0.0f), fwd = bk_v3(0.0f, 2.0f, 0.0f);
    bk_vec3 back_hard = bk_v3(0.0f, -2.6f, 0.0f), back_less = bk_v3(0.0f, -2.4f, 0.0f);
    /* 76 and 68 mm beyond the heel: beyond rebound_margin_m (50 mm). */
    bk_vec3 back_huge = bk_v3(0.0f, -3.4f, 0.0f), back_big = bk_v3(0.0f, -3.2f, 0.0f);
    (void)st;
    bk_capture_params_default(&p);
    assert_int_equal(p.growing_only, 1);
    /* Rebound, shrinking: no step. */
    bk_capture_step_init(&c);
    assert_int_equal(gated_frames(&c, &p, quiet, 10), 0);
    assert_int_equal(gated_frames(&c, &p, fwd, 5), 0);
    assert_int_equal(c.has_first, 1);
    assert_true(c.first_dir.x > 0.9f);
    assert_int_equal(gated_frames(&c, &p, back_huge, 1), 0);
    assert_true(c.excess_m > p.rebound_margin_m);
    assert_int_equal(gated_frames(&c, &p, back_big, 1), 0);
    assert_true(c.excess_m > p.rebound_margin_m); /* still beyond: a step but for the rule */
    /* Level is not shrinking: it counts, but a rebound needs rebound_frames (4) in a row. */
    assert_int_equal(p.rebound_frames, 4);
    assert_int_equal(gated_frames(&c, &p, back_big, p.rebound_frames - 1), 0);
    assert_int_equal(gated_frames(&c, &p, back_big, 1), 1);  /* ...the 4th: the trigger */
    /* Rebound, growing but within rebound_margin_m (34, then 42 mm): no step. */
    bk_capture_step_init(&c);
    assert_int_equal(gated_frames(&c, &p, quiet, 10), 0);
    assert_int_equal(gated_frames(&c, &p, fwd, 5), 0);
    assert_int_equal(gated_frames(&c, &p, back_less, 1), 0);
    assert_int_equal(gated_frames(&c, &p, back_hard, 3), 0);
    assert_true(c.excess_m > p.margin_one_leg_m && c.excess_m < p.rebound_margin_m);
    /* Rebound, growing beyond it: steps on its rebound_frames-th frame, not on the 2nd
     * (trigger_frames) as on the push's own side. */
    assert_int_equal(gated_frames(&c, &p, back_big, 1), 0);
    assert_int_equal(gated_frames(&c, &p, back_huge, 1), 0);
    assert_int_equal(gated_frames(&c, &p, back_huge, p.rebound_frames - 3), 0);
    assert_int_equal(gated_frames(&c, &p, back_huge, 1), 1);
    /* A sole slapping back flat from its toe: 3 frames beyond the heel by > 50 mm, then back
     * inside: no step (SIL, the rig from 315 deg, right foot lifted). */
    bk_capture_step_init(&c);
    assert_int_equal(gated_frames(&c, &p, quiet, 10), 0);
    assert_int_equal(gated_frames(&c, &p, fwd, 5), 0);
    assert_int_equal(gated_frames(&c, &p, back_big, 1), 0);
    assert_int_equal(gated_frames(&c, &p, back_huge, 2), 0);
    assert_int_equal(gated_frames(&c, &p, quiet, 10), 0);
    assert_int_equal(c.steps, 0);
    p.rebound_frames = 0;
    assert_false(bk_capture_params_valid(&p));
    bk_capture_params_default(&p);
    /* The push's own side (from the front, no forward swing first): shrinking steps. */
    bk_capture_step_init(&c);
    assert_int_equal(gated_frames(&c, &p, quiet, 10), 0);
    assert_int_equal(gated_frames(&c, &p, back_hard, 1), 0);
    assert_true(c.first_dir.x < -0.9f);
    assert_int_equal(gated_frames(&c, &p, back_less, 1), 1);
    /* The push's direction is forgotten after quiet_frames quiet frames: then the backward
     * capture point is a new push and steps. */
    bk_capture_step_init(&c);
    assert_int_equal(gated_frames(&c, &p, quiet, 10), 0);
    assert_int_equal(gated_frames(&c, &p, fwd, 5), 0);
    assert_int_equal(gated_frames(&c, &p, quiet, p.quiet_frames), 0);
    assert_int_equal(c.has_first, 0);
    assert_int_equal(gated_frames(&c, &p, back_hard, 1), 0);
    assert_int_equal(gated_frames(&c, &p, back_less, 1), 1);
    /* A frame off one leg (double support) forgets it too. */
    bk_capture_step_init(&c);
    assert_int_equal(gated_frames(&c, &p, quiet, 10), 0);
    assert_int_equal(gated_frames(&c, &p, fwd, 5), 0);
    assert_int_equal(c.has_first, 1);
    bk_capture_step_gate(&c, 1, 0.03f);
    assert_int_equal(check(&c, &p, BK_STAND_BOTH, 1, 1, quiet), 0);
    assert_int_equal(gated_frames(&c, &p, quiet, 1), 0);
    assert_int_equal(c.has_first, 0);
    /* growing_only 0: the shrinking rebound steps. */
    p.growing_only = 0;
    bk_capture_step_init(&c);
    assert_int_equal(gated_frames(&c, &p, quiet, 10), 0);
    assert_int_equal(gated_frames(&c, &p, fwd, 5), 0);
    assert_int_equal(gated_frames(&c, &p, back_hard, 1), 0);
    assert_int_equal(gated_frames(&c, &p, back_less, 1), 1);
    p.growing_only = 2;
    assert_false(bk_capture_params_valid(&p));
    bk_capture_params_default(&p);
    p.quiet_frames = 0;
    assert_false(bk_capture_params_valid(&p));
}

/* Outwards (step_outward 0): a capture point beyond the standing left sole's outer side (+y) is
 * out of the lifted right foot's reach: no step, gated or not; inwards it steps; with
 * step_outward 1 the outward one steps too. */
static void test_no_step_outwards(void **st)
{
    const bk_robot_model *rm = &bk_robot_nao_v5;
    bk_capture_params p;
    bk_capture_step c;
    bk_vec3 out = bk_v3(-2.0f, 0.0f, 0.0f); /* rolling left side down: cp +y */
    int k, stepped;
    (void)st;
    bk_capture_params_default(&p);
    assert_int_equal(bk_capture_outward(rm, BK_FOOT_LEFT, bk_v3(0.0f, 0.09f, 0.0f), 0.042f), 1);
    assert_int_equal(bk_capture_outward(rm, BK_FOOT_LEFT, bk_v3(0.0f, -0.09f, 0.0f), 0.052f), 0);
    assert_int_equal(bk_capture_outward(rm, BK_FOOT_RIGHT, bk_v3(0.0f, -0.09f, 0.0f), 0.042f), 1);
    assert_int_equal(bk_capture_outward(rm, BK_FOOT_LEFT, bk_v3(-0.2f, 0.06f, 0.0f), 0.152f), 0);
    assert_int_equal(bk_capture_outward(NULL, BK_FOOT_LEFT, bk_v3(0.0f, 0.09f, 0.0f), 0.04f), 0);
    bk_capture_step_init(&c);
    for (k = 0, stepped = 0; k < 10; ++k)
        stepped |= check(&c, &p, BK_STAND_LEFT, 1, 1, out);
    assert_int_equal(stepped, 0);
    assert_true(c.excess_m > p.margin_m);
    for (k = 0, stepped = 0; k < 10; ++k)
        stepped |= gated_frames(&c, &p, out, 1);
    assert_int_equal(stepped, 0);
    p.step_outward = 1;
    bk_capture_step_init(&c);
    for (k = 0, stepped = 0; k < 3 && !stepped; ++k)
        stepped = check(&c, &p, BK_STAND_LEFT, 1, 1, out);
    assert_int_equal(stepped, 1);
    p.step_outward = 3;
    assert_false(bk_capture_params_valid(&p));
}

static void test_swing_path_and_hold(void **st)
{
    bk_capture_params p;
    bk_capture_step c;
    bk_vec3 limbs[BK_NUM_LIMBS], start[BK_NUM_LIMBS];
    bk_pose soles[2];
    int k, stand = -1, frames_stepping = 0, frames_holding = 0;
    bk_vec3 prev;
    (void)st;
    bk_capture_params_default(&p);
    bk_capture_step_init(&c);
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, bk_v3(1.5f, 0.0f, 0.0f)), 0);
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, bk_v3(1.5f, 0.0f, 0.0f)), 1);
    one_leg_limbs(start, soles);
    prev = start[BK_LIMB_RIGHT_FOOT_POS];
    for (k = 0; k < 200 && c.phase != BK_CAPTURE_OVER; ++k) {
        stand = bk_capture_step_sample(&c, &p, 0.02f, limbs);
        /* The standing foot and the hands hold their targets. */
        assert_float_equal(limbs[BK_LIMB_LEFT_FOOT_POS].z, start[BK_LIMB_LEFT_FOOT_POS].z, 1e-6f);
        assert_float_equal(limbs[BK_LIMB_LEFT_HAND_POS].x, start[BK_LIMB_LEFT_HAND_POS].x, 1e-6f);
        /* The swing foot moves smoothly: at most 3 cm per 20 ms frame. */
        assert_true(bk_v3_norm(bk_v3_sub(limbs[BK_LIMB_RIGHT_FOOT_POS], prev)) < 0.03f);
        prev = limbs[BK_LIMB_RIGHT_FOOT_POS];
        if (c.phase == BK_CAPTURE_STEPPING) {
            assert_int_equal(stand, BK_STAND_LEFT);
            frames_stepping++;
        } else {
            assert_int_equal(stand, BK_STAND_BOTH);
            frames_holding++;
        }
    }
    assert_int_equal(c.phase, BK_CAPTURE_OVER);
    /* step_time_s of 20 ms frames (the last one may round either way). */
    assert_true(frames_stepping >= (int)lroundf(p.step_time_s / 0.02f) - 1 &&
                frames_stepping <= (int)lroundf(p.step_time_s / 0.02f));
    assert_true(frames_holding >= (int)lroundf(p.hold_s / 0.02f) - 1);
    /* Landed on the floor of the (flat) standing sole, at the target beside it, the body
     * moved over the middle (both feet moved by minus the shift relative to the torso). */
    assert_float_equal(limbs[BK_LIMB_RIGHT_FOOT_POS].z, start[BK_LIMB_LEFT_FOOT_POS].z, 1e-5f);
    assert_float_equal(limbs[BK_LIMB_RIGHT_FOOT_POS].y - limbs[BK_LIMB_LEFT_FOOT_POS].y,
                       c.target_in_sole.y, 1e-5f);
    assert_float_equal(limbs[BK_LIMB_LEFT_FOOT_POS].y, -p.shift_y * c.target_in_sole.y, 1e-5f);
    assert_float_equal(limbs[BK_LIMB_RIGHT_FOOT_ROT].x, 0.0f, 1e-6f);
}

/* A step backwards: while the foot swings, the body already moves sideways towards it by
 * step_shift_y of the step's lateral distance (both feet move by minus that relative to the
 * torso, the standing foot's height and fore / aft place held); the hold goes on from there to
 * shift_y without a jump; with step_shift_y 0 the standing foot holds still while stepping. */
static void test_body_moves_over_while_stepping(void **st)
{
    bk_capture_params p;
    bk_capture_step c;
    bk_vec3 limbs[BK_NUM_LIMBS], start[BK_NUM_LIMBS];
    bk_pose soles[2];
    int k, run, stepping_frames = 0;
    (void)st;
    one_leg_limbs(start, soles);
    for (run = 0; run < 2; ++run) {
        bk_real prev_y = start[BK_LIMB_LEFT_FOOT_POS].y, want, ty;
        bk_capture_params_default(&p);
        assert_true(p.step_shift_y > 0.0f && p.step_shift_y <= 1.0f);
        if (run == 1)
            p.step_shift_y = 0.0f;
        bk_capture_step_init(&c);
        /* Falling backwards (gyro y < 0: the COM moves back). */
        assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, bk_v3(0.0f, -3.0f, 0.0f)), 0);
        assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, bk_v3(0.0f, -3.0f, 0.0f)), 1);
        assert_true(c.target_in_sole.x < 0.0f);
        ty = c.target_in_sole.y;
        assert_true(ty < -0.05f); /* the right foot lands on the right */
        want = start[BK_LIMB_LEFT_FOOT_POS].y - p.step_shift_y * ty;
        for (k = 0; k < 200 && c.phase != BK_CAPTURE_OVER; ++k) {
            int was = c.phase;
            (void)bk_capture_step_sample(&c, &p, 0.02f, limbs);
            /* Smooth through the switch to holding: < 1 cm per 20 ms frame sideways. */
            assert_true(fabsf(limbs[BK_LIMB_LEFT_FOOT_POS].y - prev_y) < 0.01f);
            prev_y = limbs[BK_LIMB_LEFT_FOOT_POS].y;
            if (was == BK_CAPTURE_STEPPING && c.phase == BK_CAPTURE_STEPPING) {
                stepping_frames++;
                /* Fore / aft and height held; sideways between the start and the step's share. */
                assert_float_equal(limbs[BK_LIMB_LEFT_FOOT_POS].x, start[BK_LIMB_LEFT_FOOT_POS].x, 1e-6f);
                assert_float_equal(limbs[BK_LIMB_LEFT_FOOT_POS].z, start[BK_LIMB_LEFT_FOOT_POS].z, 1e-6f);
                if (run == 1) {
                    assert_float_equal(limbs[BK_LIMB_LEFT_FOOT_POS].y, start[BK_LIMB_LEFT_FOOT_POS].y, 1e-6f);
                } else {
                    assert_true(limbs[BK_LIMB_LEFT_FOOT_POS].y >= start[BK_LIMB_LEFT_FOOT_POS].y - 1e-6f);
                    assert_true(limbs[BK_LIMB_LEFT_FOOT_POS].y <= want + 1e-6f);
                }
            }
            if (c.phase == BK_CAPTURE_HOLDING && c.t_s < 0.021f) {
                /* The first frame of the hold: the step's whole share, the feet their step apart. */
                assert_float_equal(limbs[BK_LIMB_LEFT_FOOT_POS].y, want, 2e-3f);
                assert_float_equal(limbs[BK_LIMB_RIGHT_FOOT_POS].y - limbs[BK_LIMB_LEFT_FOOT_POS].y, ty, 1e-5f);
            }
        }
        assert_int_equal(c.phase, BK_CAPTURE_OVER);
        /* The hold ends at shift_y, as before. */
        assert_float_equal(limbs[BK_LIMB_LEFT_FOOT_POS].y, start[BK_LIMB_LEFT_FOOT_POS].y - p.shift_y * ty, 1e-5f);
    }
    assert_true(stepping_frames > 0);
    bk_capture_params_default(&p);
    p.step_shift_y = 1.5f;
    assert_false(bk_capture_params_valid(&p));
    p.step_shift_y = NAN;
    assert_false(bk_capture_params_valid(&p));
}

/* With resume (bk_capture_step_resume, latched at the trigger): after the hold the body moves
 * back over the standing foot on both feet, the landed foot rises back to the motion's target
 * of the trigger frame on one leg, and the capture ends idle with exactly those targets. */
static void test_resume_path(void **st)
{
    bk_capture_params p;
    bk_capture_step c;
    bk_vec3 limbs[BK_NUM_LIMBS], start[BK_NUM_LIMBS];
    bk_pose soles[2];
    int k, j, stand, seen[6] = {0, 0, 0, 0, 0, 0}, last_phase = BK_CAPTURE_STEPPING;
    bk_vec3 prev;
    (void)st;
    bk_capture_params_default(&p);
    bk_capture_step_init(&c);
    bk_capture_step_resume(&c, 1);
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, bk_v3(1.5f, 0.0f, 0.0f)), 0);
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, bk_v3(1.5f, 0.0f, 0.0f)), 1);
    bk_capture_step_resume(&c, 0); /* latched: a later change does not alter this capture */
    assert_int_equal(c.resume, 1);
    one_leg_limbs(start, soles);
    prev = start[BK_LIMB_RIGHT_FOOT_POS];
    for (k = 0; k < 400 && c.phase != BK_CAPTURE_IDLE; ++k) {
        int phase_before = c.phase;
        stand = bk_capture_step_sample(&c, &p, 0.02f, limbs);
        /* Phases only move forwards, never to OVER (the motion is not ended). */
        assert_true(c.phase == BK_CAPTURE_IDLE || c.phase >= phase_before ||
                    (phase_before == BK_CAPTURE_HOLDING && c.phase == BK_CAPTURE_SHIFTING_BACK));
        assert_int_not_equal(c.phase, BK_CAPTURE_OVER);
        assert_true(bk_v3_norm(bk_v3_sub(limbs[BK_LIMB_RIGHT_FOOT_POS], prev)) < 0.03f);
        prev = limbs[BK_LIMB_RIGHT_FOOT_POS];
        /* The hands hold the trigger frame's targets throughout. */
        assert_float_equal(limbs[BK_LIMB_LEFT_HAND_POS].x, start[BK_LIMB_LEFT_HAND_POS].x, 1e-6f);
        if (c.phase == BK_CAPTURE_IDLE)
            break;
        seen[c.phase]++;
        last_phase = c.phase;
        if (c.phase == BK_CAPTURE_STEPPING || c.phase == BK_CAPTURE_RETURNING)
            assert_int_equal(stand, BK_STAND_LEFT);
        else
            assert_int_equal(stand, BK_STAND_BOTH);
        /* The balancers are replaced until the foot returns on one leg. */
        assert_int_equal(bk_capture_step_holds_balance(&c), c.phase != BK_CAPTURE_RETURNING);
        if (c.phase == BK_CAPTURE_SHIFTING_BACK) {
            /* The landed foot stays on the floor where it landed, relative to the standing one. */
            assert_float_equal(limbs[BK_LIMB_RIGHT_FOOT_POS].z, limbs[BK_LIMB_LEFT_FOOT_POS].z, 1e-5f);
            assert_float_equal(limbs[BK_LIMB_RIGHT_FOOT_POS].y - limbs[BK_LIMB_LEFT_FOOT_POS].y,
                               c.target_in_sole.y, 1e-5f);
        }
    }
    assert_int_equal(c.phase, BK_CAPTURE_IDLE);
    assert_int_equal(last_phase, BK_CAPTURE_RETURNING);
    assert_false(bk_capture_step_holds_balance(&c));
    assert_true(seen[BK_CAPTURE_STEPPING] > 0 && seen[BK_CAPTURE_HOLDING] > 0 &&
                seen[BK_CAPTURE_SHIFTING_BACK] >= (int)lroundf(p.back_s / 0.02f) - 1 &&
                seen[BK_CAPTURE_RETURNING] >= (int)lroundf(p.return_s / 0.02f) - 1);
    assert_int_equal(c.resumes, 1);
    assert_int_equal(c.steps, 1);
    /* The last frame is the motion's targets of the trigger frame, exactly. */
    for (j = 0; j < BK_NUM_LIMBS; ++j) {
        assert_true(limbs[j].x == start[j].x && limbs[j].y == start[j].y && limbs[j].z == start[j].z);
    }
    /* Without resume the same push ends OVER after the hold. */
    bk_capture_step_init(&c);
    bk_capture_step_resume(&c, 0);
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, bk_v3(1.5f, 0.0f, 0.0f)), 0);
    assert_int_equal(check(&c, &p, BK_STAND_LEFT, 1, 1, bk_v3(1.5f, 0.0f, 0.0f)), 1);
    for (k = 0; k < 400 && c.phase != BK_CAPTURE_OVER; ++k)
        (void)bk_capture_step_sample(&c, &p, 0.02f, limbs);
    assert_int_equal(c.phase, BK_CAPTURE_OVER);
    assert_true(bk_capture_step_holds_balance(&c)); /* its last frame: no balancer either */
    assert_int_equal(c.resumes, 0);
    /* Out-of-range resume timings are invalid. */
    bk_capture_params_default(&p);
    p.back_s = 0.0f;
    assert_false(bk_capture_params_valid(&p));
    bk_capture_params_default(&p);
    p.return_s = NAN;
    assert_false(bk_capture_params_valid(&p));
    bk_capture_params_default(&p);
    p.return_lift_m = -0.01f;
    assert_false(bk_capture_params_valid(&p));
    bk_capture_step_resume(NULL, 1); /* no crash */
    assert_false(bk_capture_step_holds_balance(NULL));
}

/* --------------------------------------------------------------- the engine stage */

/* Runs stand_left (standing on the left foot) with an ideal servo; from frame 100 on, for 0.3 s
 * the IMU reports the robot rolling towards its lifted right foot (1.2 rad/s, tilting). Returns
 * the last status; *flagged: frames with BK_STATUS_CAPTURE_STEP; *ended_early: the motion left
 * RUNNING without a DONE. */
static bk_engine_status run_push_resume(int balance, int gyro_nan, int motion_capture,
                                        int resume, int *flagged, int *ended_early, int *done_out,
                                        int *one_leg_after)
{
    static bk_motion m;
    char err[256];
    bk_engine e;
    bk_kick_request r;
    bk_joint_command cmd;
    bk_engine_status st;
    bk_sensors s;
    bk_real t = 0.0f, roll = 0.0f;
    int k, was_running = 0, done = 0;
    if (bk_motion_load_file(STAND_LEFT_PATH, &m, err, sizeof err) != 0) {
        fprintf(stderr, "cannot load %s: %s\n", STAND_LEFT_PATH, err);
        fail();
    }
    assert_int_equal(m.balance.capture_step, 1); /* stand_left keeps the default */
    assert_int_equal(m.balance.capture_resume, 1);
    m.balance.capture_step = motion_capture;
    m.balance.capture_resume = resume;
    bk_engine_init(&e, NULL);
    bk_test_run_ideal(&e, 60, &t, &cmd, &st);
    bk_test_request(&r, &m, BK_FOOT_RIGHT);
    r.com_balance = r.gyro_balance = balance;
    assert_int_equal(bk_engine_start(&e, &r), BK_START_OK);
    *flagged = 0;
    *ended_early = 0;
    *one_leg_after = 0;
    for (k = 0; k < 600; ++k) {
        bk_test_sensors(&s, cmd.position, t);
        if (k >= 100 && k < 115) { /* the push: in the hold phase (1.1 s on) */
            s.gyro = bk_v3(1.2f, 0.0f, 0.0f);
            roll += 1.2f * 0.02f;
        }
        if (gyro_nan && k >= 100) /* the gyro fails with the push and stays failed */
            s.gyro = bk_v3(NAN, NAN, NAN);
        s.torso_roll = roll;
        bk_engine_step(&e, &s, 0.02f, &cmd, &st);
        bk_test_assert_command_safe(&cmd);
        t += 0.02f;
        if (st.flags & BK_STATUS_CAPTURE_STEP)
            (*flagged)++;
        /* After the capture: running again on the left leg alone, the right foot up. */
        if (*flagged > 0 && !(st.flags & BK_STATUS_CAPTURE_STEP) && st.state == BK_ENGINE_RUNNING &&
            e.capture.phase == BK_CAPTURE_IDLE && st.phase == 2 /* stand_left's hold */)
            (*one_leg_after)++;
        if (st.state == BK_ENGINE_DONE)
            done = 1;
        if (was_running && st.state == BK_ENGINE_STAND && !done)
            *ended_early = 1;
        was_running = st.state == BK_ENGINE_RUNNING;
    }
    *done_out = done;
    return st;
}

static bk_engine_status run_push(int balance, int gyro_nan, int motion_capture, int *flagged,
                                 int *ended_early)
{
    int done, after;
    return run_push_resume(balance, gyro_nan, motion_capture, 0, flagged, ended_early, &done,
                           &after);
}

static void test_engine_steps_on_push(void **st)
{
    int flagged, early;
    bk_engine_status s;
    (void)st;
    s = run_push(1, 0, 1, &flagged, &early);
    assert_int_equal(s.capture_steps, 1);
    assert_true(flagged > 10);
    assert_true(early); /* the motion was given up: the firmware reports ABORT_ENGINE */
}

/* With balance.capture_resume (stand_left's default) the same push is caught by the step and
 * the motion goes on: the foot returns, the one-leg stand runs on and ends DONE, never early. */
static void test_engine_resumes_after_step(void **st)
{
    int flagged, early, done, after;
    bk_engine_status s;
    (void)st;
    s = run_push_resume(1, 0, 1, 1, &flagged, &early, &done, &after);
    assert_int_equal(s.capture_steps, 1);
    assert_true(flagged > 10);
    assert_false(early);
    assert_true(done);
    assert_true(after > 10); /* frames of the motion itself after the capture */
}

static void test_engine_no_step_without_balancing(void **st)
{
    int flagged, early;
    bk_engine_status s;
    (void)st;
    s = run_push(0, 0, 1, &flagged, &early);
    assert_int_equal(s.capture_steps, 0);
    assert_int_equal(flagged, 0);
    assert_false(early);
}

static void test_engine_no_step_on_gyro_fault(void **st)
{
    int flagged, early;
    bk_engine_status s;
    (void)st;
    s = run_push(1, 1, 1, &flagged, &early);
    assert_int_equal(s.capture_steps, 0);
    assert_int_equal(flagged, 0);
    assert_true(s.gyro_fault_frames > 0);
}

/* A motion that switches the step off (balance.capture_step false, the kicks) is never
 * stepped out of, with balancing on: the PIDs alone act. */
static void test_engine_no_step_when_motion_says_so(void **st)
{
    int flagged, early;
    bk_engine_status s;
    (void)st;
    s = run_push(1, 0, 0, &flagged, &early);
    assert_int_equal(s.capture_steps, 0);
    assert_int_equal(flagged, 0);
    assert_false(early);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_params),
        cmocka_unit_test(test_capture_point_signs),
        cmocka_unit_test(test_excess_outline),
        cmocka_unit_test(test_target_box_and_floor),
        cmocka_unit_test(test_trigger_rules),
        cmocka_unit_test(test_gate_behind_the_one_leg_stage),
        cmocka_unit_test(test_low_lifted_foot_catches),
        cmocka_unit_test(test_rebound_makes_no_step_while_it_shrinks),
        cmocka_unit_test(test_rebound_on_the_pids),
        cmocka_unit_test(test_no_step_outwards),
        cmocka_unit_test(test_swing_path_and_hold),
        cmocka_unit_test(test_body_moves_over_while_stepping),
        cmocka_unit_test(test_resume_path),
        cmocka_unit_test(test_engine_steps_on_push),
        cmocka_unit_test(test_engine_resumes_after_step),
        cmocka_unit_test(test_engine_no_step_without_balancing),
        cmocka_unit_test(test_engine_no_step_on_gyro_fault),
        cmocka_unit_test(test_engine_no_step_when_motion_says_so),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
