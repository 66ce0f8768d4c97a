/* bk_kick_planner.c - ball and target direction -> dynamic points (section 3.2, Fig. 3).
 *
 * Notation: kf the kicking foot, sf the standing foot, H the kicking hip joint
 * (0, +-hip_offset_y, 0) from the robot model, theta the target direction over the ground
 * (the robot frame at the request = the motion's reference pose, end of its last phase).
 *
 * 0. Striking face. The authored contact tangent (p3 - p2 of kf in phase c, in the foot's
 *    frame) says which face meets the ball: along +x the toe (face 0), -x the heel (pi),
 *    +-y a side. The foot turns by rot = theta - face, so that face looks along theta;
 *    below, "the turn" is rot (= theta for a toe kick).
 * 1. Yaw phases. The single-support phases (stand = sf) from the first one up to the
 *    contact phase c (the last phase in which kf's position is dynamic) and the retraction
 *    right after it (so the foot comes back along the kick line, not across the ball: in SIL
 *    the unturned retraction of a -45 deg kick landed the foot on the ball). In them the standing
 *    sole's yaw relative to the torso becomes s (authored yaw + s) and the kicking sole's
 *    becomes rot + s: the torso turns by -s over the standing foot (which stays on the
 *    ground), so the kicking sole's yaw over the ground is rot. Later phases (landing) keep
 *    their authored yaw, so the motion ends where it started.
 * 2. s from the IK. HipYawPitch is shared: with the standing leg as yaw master, the kicking
 *    foot's yaw is not free (bk_leg_ik turns it by a residual d). The planner solves d(s) = 0
 *    at the contact pose by the secant method (about s = -theta/3 for the Nao). If no s
 *    within the joint's range gives d = 0, the direction is refused.
 * 3. Frames. A ground point g (reference frame) is, in phase k's robot frame,
 *    S_k + Rz(s_k) (g - S_ref): S the standing sole point (authored p3 of sf), s_k = s in yaw
 *    phases and 0 elsewhere (torso yaw over the ground is -s_k; torso roll/pitch ignored).
 * 4. Kick position. The kick (every kf position target of a yaw phase) is turned by
 *    d_k = rot + s_k about the kicking hip H, the leg's own yaw axis, so the swing keeps its
 *    length and its hip-pitch speed; P2 turns by d_k too. Where the turned kicking sole at
 *    contact would come within BK_PLAN_FOOT_CLEARANCE_M of the standing sole (an inward kick
 *    crosses in front of it; an outward one swings its heel at it when lifted), the whole kick
 *    moves outward (along the torso's y, away from sf) in 5 mm steps; poses higher than
 *    BK_PLAN_PASS_OVER_M above the standing sole pass over it. An inside-of-foot kick's run-on
 *    (the retraction phase's curve, which first runs on along the kick: runon_touches) must
 *    keep clear too: kick_inside moves 25-30 mm out at 42-50 deg. The nominal ball moved the
 *    same way is b_nom(theta), the region's centre.
 * 5. Region. o = ball - b_nom(theta), in the kick frame u = (cos theta, sin theta),
 *    v = (-sin theta, cos theta): refused when o.u < -back (behind the robot when x < 0,
 *    else too close: under the foot) or the ball touches a foot of the stand pose (too
 *    close), o.u > forward (too far), |o.v| > side (sideways). A centre closer than
 *    BK_PLAN_STAND_CLEARANCE_M to a stand-pose foot, or closer than BK_PLAN_BALL_CLEARANCE_M
 *    to the kicking sole's path before the contact (path_gap: in SIL, balls on the near side
 *    of the -60..-90 deg regions were swept backwards by the turning foot in the lift), moves
 *    along u until it is clear.
 *    Otherwise every dynamic kf
 *    target gets Rz(s_k) o added (the kick follows the ball); z stays as authored.
 * 5b. Printed centre. For kick_long's measured boxes the centre a behaviour aims at
 *    (kick_position) lies in front of the box's back edge by a perception error's margin
 *    (aim_shift); o is still taken from the kick's reference ball, so the box and the points
 *    of every ball stay as measured.
 * 6. Reach. Each kf target is kept within the leg's reach in the leg's yawed frame: the
 *    ankle at most thigh + tibia - 5 mm from H, the sideways lean (across the foot) at most
 *    tan(0.369 rad) of the height (flat-foot roll range). A moved contact target sets
 *    CONTACT_REACH, a moved wind-up SWING_CLAMPED, each only above BK_PLAN_CLAMP_REPORT_M. A
 *    contact target whose outline still overlaps the standing sole's after the clamp (the lean limit took
 *    back the shift of step 4) refuses the direction: for the toe kick, inward beyond about
 *    15 deg (in SIL the right foot met the ball at 15 deg; at 20-25 deg it missed it or
 *    the feet touched and the robot fell). A toe kick that follows the ball (follows_ball)
 *    moves its wind-up forward only as far as the reach lets the contact target move
 *    (reach_lost_along, bk_kick_follow_windup_reach): in SIL a swing shortened against a
 *    clamped contact kicked kick_long's far balls weakly and the robot fell after the kick.
 * 7. Ball clearance. A wind-up whose sole outline comes within ball radius + 1 cm of the
 *    ball is moved back along the foot until the toe clears it (SWING_CLAMPED).
 * 7b. Standing-foot clearance. A wind-up that the ball's inward offset brings within
 *    BK_PLAN_FOOT_CLEARANCE_M of the standing sole moves back outward, by at most that
 *    offset, until it clears (SWING_CLAMPED; clear_standing_foot).
 * 8. Foot yaw. The kicking sole's yaw target of each yaw phase is rot + s plus the IK's
 *    residual for that phase's pose, so the IK meets it exactly (no yaw-residual flags).
 * 9. Whole motion (bk_swing_clearance.h). Steps 4 and 7b look at end poses only; the curves
 *    between them bulge, the retraction and the set-down are not looked at, and the IK and
 *    the safety stage meet some targets only approximately. So the points are run as the
 *    engine will command them (balancers off), every frame; a kick whose feet touch (the one
 *    definition, bk_swing_clearance_pose) is flagged FEET_TOUCH (info.feet_gap_m), one whose
 *    swing sole goes below the floor plane SWING_FLOOR (info.swing_floor_m). Not refused (126
 *    of the 160 region kicks of d873ad0's motions would be: the region's box would not be
 *    what is accepted) and not moved (every path move tried, bk_swing_clearance_fix, made the
 *    -45 deg kick fall in SIL): the motion file fails `bezkick-motion feet` instead.
 * 9a. Strike (bk_kick_contact_clear.h). One move is made, a toe kick's in kick_long's band (the
 *    directions bk_kick_choose_motion_foot gives kick_long), its contact target by a few
 *    mm outward where that check finds the contact phase within 2 mm of the standing foot (the
 *    engine's clipped strike runs off the curve step 6's path rule looks at: kick_long's region
 *    corners touched by up to 1.5 mm); a kick it cannot clear so keeps its points. */
#include "bk_kick_planner.h"
#include "bk_kick_follow.h"
#include "bk_kick_contact_clear.h"
#include "bk_bezier.h"

#include <stddef.h>

#include "bk_kick_roll_lean.h"
#include "bk_kinematics.h"
#include "bk_swing_clearance.h"

/* Ball radius (the paper-era SPL ball, 65 mm) and the gap a wind-up keeps from it, m. */
#define BK_PLAN_BALL_RADIUS_M BK_R(0.0325)
#define BK_PLAN_BALL_CLEARANCE_M BK_R(0.01)
/* Gap the region's centre keeps from both feet of the stand pose, m (a ball placed against
 * the toe was pushed away by the calibrated contact before the kick started). */
#define BK_PLAN_STAND_CLEARANCE_M BK_R(0.008)
/* Kick power (docs/engine.md "Kick power"): a requested distance d shortens the wind-up (its
 * distance from the contact target) to the fraction f = f0 + (1 - f0) sqrt(d / FULL), at least
 * MIN. Model: the ball rolls v^2 / (2 a) (constant rolling deceleration), v grows with the
 * foot's speed at contact, and that speed with the run-up beyond a dead part f0 that the foot
 * needs to get going. Fitted to kick_long (0.15 s kick phase) straight ahead in the calibrated
 * SIL: f 0.46 / 0.58 / 0.67 / 0.75 / 0.81 / 0.87 / 0.93 / 0.98 gave 1.01 / 1.54 / 2.38 / 3.11 /
 * 3.70 / 3.89 / 4.41 / 4.63 m (5-8 trials each), least squares on f: f0 = 0.03, FULL = 5.2 m.
 * The measured distance saturates near full power (4.67 m at f = 1: the swing joints are at
 * their speed limits), so FULL is a fit parameter above the reachable distance; requests beyond
 * about 4.4 m get nearly full power. (The 0.2 s kick phase before: f0 = 0.18, FULL = 4.2 m.) */
#define BK_PLAN_FULL_DISTANCE_M BK_R(5.2)
#define BK_PLAN_DEAD_RUNUP BK_R(0.03)
#define BK_PLAN_MIN_SWING_FRACTION BK_R(0.25)
/* Turned kicks: the region's centre advances along the kick direction by ADVANCE and its back
 * edge comes in by BACK_CUT, both times |sin(turn)| (measured in SIL, see step 5), m. */
#define BK_PLAN_TURN_ADVANCE_M BK_R(0.008)
#define BK_PLAN_TURN_BACK_CUT_M BK_R(0.012)
/* The legs' reach: hip to ankle at most thigh + tibia less 5 mm (knee never straight). */
#define BK_PLAN_KNEE_MARGIN_M BK_R(0.005)
/* Sideways lean of a flat-footed leg: the smaller of the hip and ankle roll ranges the lean
 * needs (hip roll 0.379 rad inward, ankle roll 0.398), less 0.01 rad; as its tangent. */
#define BK_PLAN_TAN_MAX_LEG_ROLL BK_R(0.3868)
/* A kicking sole this far above the standing sole passes over the standing foot (the foot's
 * body rises about 3 cm above its sole at the toe; 1 cm margin), m. */
#define BK_PLAN_PASS_OVER_M BK_R(0.04)
/* Gap kept between the kicking and the standing sole outlines, m. */
#define BK_PLAN_FOOT_CLEARANCE_M BK_R(0.015)
#define BK_PLAN_SHIFT_STEP_M BK_R(0.005)
/* Samples of an inside kick's run-on (runon_touches), as the contact path's. */
#define BK_PLAN_RUNON_STEPS 8
/* A toe kick's contact pose keeps this gap to the standing sole when the ball lies inward of
 * the region's centre (clear_standing_foot_contact), moving in steps of 1 mm, m. */
#define BK_PLAN_CONTACT_CLEARANCE_M BK_R(0.003)
#define BK_PLAN_CONTACT_STEP_M BK_R(0.001)
/* ... and its path from the wind-up (BK_PLAN_CONTACT_PATH_STEPS - 1 samples between) this gap. */
#define BK_PLAN_CONTACT_PATH_CLEARANCE_M BK_R(0.005)
#define BK_PLAN_CONTACT_PATH_STEPS 8
#define BK_PLAN_SHIFT_MAX_M BK_R(0.08)
/* Secant solve of step 2: iterations and the residual accepted as "exact", rad. */
#define BK_PLAN_YAW_ITERATIONS 12
#define BK_PLAN_YAW_TOL_RAD BK_R(0.005)
#define BK_PLAN_MAX_YAW_PHASES 6
/* The region's box (plan_region): sample spacing of the ball-dependent rules over it, the step
 * an edge moves in by when a sample fails, at most this many steps, and the tolerance of the
 * box test (float round-off of a point computed on an edge). */
#define BK_PLAN_REGION_SAMPLE_M BK_R(0.002)
#define BK_PLAN_REGION_SHRINK_M BK_R(0.001)
#define BK_PLAN_REGION_MAX_SHRINKS 80
#define BK_PLAN_REGION_EPS_M BK_R(0.00005)
/* The region's printed centre (aim_shift): at least this far from the box's back edge (a 2 cm
 * perception error along the line, 1 mm for where nao_sim puts a ball and 1 mm to spare), at
 * most the box's middle, m. */
#define BK_PLAN_REGION_AIM_MARGIN_M BK_R(0.022)
/* Samples per phase of the side kicks' path check (path_gap_fine). */
#define BK_PLAN_PATH_STEPS 4

typedef struct {
    const bk_robot_model *rm;
    const bk_motion *m;
    int kf, sf;            /* kicking / standing foot */
    int kpos, spos, krot, srot; /* limbs */
    int contact;           /* phase c */
    int first;             /* first yaw phase */
    int last;              /* last yaw phase: the retraction after the contact */
    bk_vec3 hip;           /* kicking hip joint, robot frame */
    bk_vec3 s_ref;         /* standing sole in the reference pose */
    bk_real out_sign;      /* +1: outward is +y (left foot kicks), -1 (right foot) */
    bk_real face;          /* striking face: direction of the authored contact tangent in the
                              foot's frame (0 toe, pi heel, +-pi/2 a side) */
} bk_plan_ctx;

/* v turned about z by the angle whose cosine and sine are c and s. */
static bk_vec3 rot_cs(bk_real c, bk_real s, bk_vec3 v)
{
    return bk_v3(bk_mul(c, v.x) - bk_mul(s, v.y), bk_mul(s, v.x) + bk_mul(c, v.y), v.z);
}

static bk_vec3 rotz(bk_real a, bk_vec3 v)
{
    return rot_cs(bk_cos(a), bk_sin(a), v);
}

static bk_vec3 flat(bk_vec3 v) { return bk_v3(v.x, v.y, BK_R(0.0)); }

static int is_yaw_phase(const bk_plan_ctx *c, int k)
{
    return k >= c->first && k <= c->last && c->m->phases[k].stand != BK_STAND_BOTH;
}

/* Step 3: reference-frame ground point -> phase k's robot frame (x, y). */
static bk_vec3 to_phase(const bk_plan_ctx *c, int k, bk_real s_k, bk_vec3 g)
{
    return bk_v3_add(flat(c->m->phases[k].p3[c->spos]), rotz(s_k, flat(bk_v3_sub(g, c->s_ref))));
}

/* Inverse of to_phase. */
static bk_vec3 to_ref(const bk_plan_ctx *c, int k, bk_real s_k, bk_vec3 p)
{
    return bk_v3_add(c->s_ref, rotz(-s_k, flat(bk_v3_sub(p, flat(c->m->phases[k].p3[c->spos])))));
}

/* Separating-axis test of two sole outlines (rectangles about their sole points, yawed),
 * each grown by half the clearance; 1 when they overlap. The corners about the sole point,
 * turned by the yaw whose cosine and sine are cy and sy: */
static void outline_offsets(const bk_robot_model *rm, int foot, bk_real cy, bk_real sy, bk_real grow,
                            bk_vec3 out[4])
{
    const bk_real left = (foot == BK_FOOT_LEFT ? rm->sole_outer : rm->sole_inner) + grow;
    const bk_real right = (foot == BK_FOOT_LEFT ? rm->sole_inner : rm->sole_outer) + grow;
    const bk_real fr = rm->sole_front + grow, bk = rm->sole_back + grow;
    out[0] = rot_cs(cy, sy, bk_v3(fr, left, BK_R(0.0)));
    out[1] = rot_cs(cy, sy, bk_v3(fr, -right, BK_R(0.0)));
    out[2] = rot_cs(cy, sy, bk_v3(-bk, -right, BK_R(0.0)));
    out[3] = rot_cs(cy, sy, bk_v3(-bk, left, BK_R(0.0)));
}

static void outline_at(bk_vec3 p, const bk_vec3 off[4], bk_vec3 out[4])
{
    int i;
    for (i = 0; i < 4; ++i)
        out[i] = bk_v3_add(flat(p), off[i]);
}

/* The outline's extent along axis (the projections' smallest and largest). */
static void project_on(const bk_vec3 a[4], bk_vec3 axis, bk_real *lo, bk_real *hi)
{
    bk_real amin = BK_R(1000.0), amax = BK_R(-1000.0);
    int i;
    for (i = 0; i < 4; ++i) {
        const bk_real pa = bk_mul(a[i].x, axis.x) + bk_mul(a[i].y, axis.y);
        amin = bk_min(amin, pa);
        amax = bk_max(amax, pa);
    }
    *lo = amin;
    *hi = amax;
}

/* One pair of soles as the separating-axis test sees it: the swing outline's corner offsets
 * (its yaw), the four axes and the standing outline's extent along each. A loop that only
 * moves the swing sole (step 6's contact moves) builds it once: the same arithmetic as
 * before, so the same answers. */
typedef struct {
    bk_vec3 off_a[4]; /* swing corners about its sole point */
    bk_vec3 axis[4];
    bk_real b_lo[4], b_hi[4]; /* the standing outline along axis[i] */
} sole_pair;

static void sole_pair_init(sole_pair *sp, const bk_robot_model *rm, int fa, bk_real ya, int fb,
                           bk_vec3 pb, bk_real yb, bk_real clearance)
{
    /* Each yaw's cosine and sine once (the planner's hottest test: step 6's path samples). */
    const bk_real ca = bk_cos(ya), sa = bk_sin(ya), cb = bk_cos(yb), sb = bk_sin(yb);
    const bk_real g = bk_mul(clearance, BK_R(0.5));
    bk_vec3 off_b[4], b[4];
    int i;
    outline_offsets(rm, fa, ca, sa, g, sp->off_a);
    outline_offsets(rm, fb, cb, sb, g, off_b);
    outline_at(pb, off_b, b);
    sp->axis[0] = bk_v3(ca, sa, BK_R(0.0));
    sp->axis[1] = bk_v3(-sa, ca, BK_R(0.0));
    sp->axis[2] = bk_v3(cb, sb, BK_R(0.0));
    sp->axis[3] = bk_v3(-sb, cb, BK_R(0.0));
    for (i = 0; i < 4; ++i)
        project_on(b, sp->axis[i], &sp->b_lo[i], &sp->b_hi[i]);
}

/* 1 when the swing sole at pa overlaps the standing outline (separated along no axis), and
 * then how deep: the smallest of the overlaps along the four axes (> 0), m. */
static int sole_pair_overlap_depth(const sole_pair *sp, bk_vec3 pa, bk_real *depth)
{
    bk_vec3 a[4];
    bk_real d = BK_R(1000.0);
    int i;
    outline_at(pa, sp->off_a, a);
    for (i = 0; i < 4; ++i) {
        bk_real lo, hi;
        project_on(a, sp->axis[i], &lo, &hi);
        if (hi < sp->b_lo[i] || sp->b_hi[i] < lo)
            return 0;
        d = bk_min(d, bk_min(hi - sp->b_lo[i], sp->b_hi[i] - lo));
    }
    *depth = d;
    return 1;
}

/* 1 when the swing sole at pa overlaps the standing outline. */
static int sole_pair_overlap(const sole_pair *sp, bk_vec3 pa)
{
    bk_real depth;
    return sole_pair_overlap_depth(sp, pa, &depth);
}

static int soles_overlap(const bk_robot_model *rm, int fa, bk_vec3 pa, bk_real ya, int fb,
                         bk_vec3 pb, bk_real yb, bk_real clearance)
{
    sole_pair sp;
    sole_pair_init(&sp, rm, fa, ya, fb, pb, yb, clearance);
    return sole_pair_overlap(&sp, pa);
}

/* Step 6 for one kf target t of phase k with the leg yawed by yaw; returns how far t moved (m).
 * A sole authored rolled with its outer edge up (roll r toward the leg's outward lean:
 * kick_side's follow-through) needs r less ankle roll, so the outward lean may be r larger
 * (bk_kick_roll_lean.c); every other motion authors roll 0 and keeps the flat-foot limit. */
/* The limits of step 6 for a target at height z in phase k (they depend on nothing else):
 * the reach on the ground rh and the sideways leans (inward b_max, outward b_out), m. */
typedef struct {
    bk_real rh, b_max, b_out;
} reach_limits;

static reach_limits reach_limits_at(const bk_plan_ctx *c, int k, bk_real z)
{
    const bk_robot_model *rm = c->rm;
    const bk_real reach = rm->thigh_length + rm->tibia_length - BK_PLAN_KNEE_MARGIN_M;
    const bk_real az = z + rm->foot_height;
    const bk_real rh2 = bk_mul(reach, reach) - bk_mul(az, az);
    reach_limits lim;
    lim.rh = rh2 > BK_R(0.0) ? bk_sqrt(rh2) : BK_R(0.0);
    lim.b_max = bk_min(bk_mul(BK_PLAN_TAN_MAX_LEG_ROLL, bk_fabs(az)), lim.rh);
    lim.b_out = bk_min(bk_mul(bk_kick_roll_lean_tan(BK_PLAN_TAN_MAX_LEG_ROLL, c->out_sign,
                                                    c->m->phases[k].p3[c->krot].x),
                              bk_fabs(az)),
                       lim.rh);
    return lim;
}

/* The clamp of step 6 within lim, in the leg's frame turned by the yaw whose cosine and sine
 * are cy, sy (cny, sny: of minus it). */
static void clamp_within(const bk_plan_ctx *c, bk_vec3 *t, const reach_limits *lim, bk_real cny, bk_real sny,
                         bk_real cy, bk_real sy)
{
    /* In the leg's yawed frame about the hip: a forward, b across. */
    bk_vec3 l = rot_cs(cny, sny, flat(bk_v3_sub(*t, c->hip)));
    bk_real a_max;
    l.y = c->out_sign > BK_R(0.0) ? bk_clamp(l.y, -lim->b_max, lim->b_out) : bk_clamp(l.y, -lim->b_out, lim->b_max);
    a_max = bk_sqrt(bk_max(BK_R(0.0), bk_mul(lim->rh, lim->rh) - bk_mul(l.y, l.y)));
    l.x = bk_clamp(l.x, -a_max, a_max);
    l = bk_v3_add(c->hip, rot_cs(cy, sy, l));
    t->x = l.x;
    t->y = l.y;
}

static bk_real clamp_reach_cs(const bk_plan_ctx *c, int k, bk_vec3 *t, bk_real cny, bk_real sny, bk_real cy,
                              bk_real sy)
{
    const reach_limits lim = reach_limits_at(c, k, t->z);
    const bk_vec3 before = *t;
    clamp_within(c, t, &lim, cny, sny, cy, sy);
    return bk_v3_norm(bk_v3_sub(*t, before));
}

/* The cosines and sines of -yaw and yaw given: a loop over many targets of one yaw (the box's
 * samples, ball_fits) turns them once, the same values. */
static bk_real clamp_reach(const bk_plan_ctx *c, int k, bk_vec3 *t, bk_real yaw)
{
    return clamp_reach_cs(c, k, t, bk_cos(-yaw), bk_sin(-yaw), bk_cos(yaw), bk_sin(yaw));
}

/* Distance from point b (x, y) to the outline of foot f with sole point p and yaw, m (0 inside);
 * cny, sny: the cosine and sine of -yaw. */
static bk_real outline_distance_cs(const bk_robot_model *rm, int f, bk_vec3 p, bk_real cny, bk_real sny,
                                   bk_vec3 b)
{
    const bk_real left = f == BK_FOOT_LEFT ? rm->sole_outer : rm->sole_inner;
    const bk_real right = f == BK_FOOT_LEFT ? rm->sole_inner : rm->sole_outer;
    const bk_vec3 l = rot_cs(cny, sny, flat(bk_v3_sub(b, p)));
    const bk_real ex = l.x > rm->sole_front ? l.x - rm->sole_front
                     : l.x < -rm->sole_back ? -rm->sole_back - l.x : BK_R(0.0);
    const bk_real ey = l.y > left ? l.y - left : l.y < -right ? -right - l.y : BK_R(0.0);
    return bk_sqrt(bk_mul(ex, ex) + bk_mul(ey, ey));
}

static bk_real outline_distance(const bk_robot_model *rm, int f, bk_vec3 p, bk_real yaw, bk_vec3 b)
{
    return outline_distance_cs(rm, f, p, bk_cos(-yaw), bk_sin(-yaw), b);
}

/* How close the ball b (reference frame) comes to either foot of the reference (stand) pose,
 * less the ball radius: < 0 means the ball lies against or under a foot. */
static bk_real stand_gap(const bk_plan_ctx *c, bk_vec3 b)
{
    const bk_phase *ref = &c->m->phases[c->m->num_phases - 1];
    const bk_real dk = outline_distance(c->rm, c->kf, ref->p3[c->kpos], ref->p3[c->krot].z, b);
    const bk_real ds = outline_distance(c->rm, c->sf, ref->p3[c->spos], ref->p3[c->srot].z, b);
    return bk_min(dk, ds) - BK_PLAN_BALL_RADIUS_M;
}

/* stand_gap with the cosines and sines of the stand pose's feet's -yaw given (kicking ck, sk;
 * standing cs, ss). */
static bk_real stand_gap_cs(const bk_plan_ctx *c, bk_real ck, bk_real sk, bk_real cs, bk_real ss, bk_vec3 b)
{
    const bk_phase *ref = &c->m->phases[c->m->num_phases - 1];
    const bk_real dk = outline_distance_cs(c->rm, c->kf, ref->p3[c->kpos], ck, sk, b);
    const bk_real ds = outline_distance_cs(c->rm, c->sf, ref->p3[c->spos], cs, ss, b);
    return bk_min(dk, ds) - BK_PLAN_BALL_RADIUS_M;
}

/* Step 7: wind-up t (phase frame, foot yaw yaw) off the ball centre b; returns the move. */
static bk_real clear_ball(const bk_plan_ctx *c, bk_vec3 *t, bk_real yaw, bk_vec3 b)
{
    const bk_robot_model *rm = c->rm;
    const bk_real left = c->kf == BK_FOOT_LEFT ? rm->sole_outer : rm->sole_inner;
    const bk_real right = c->kf == BK_FOOT_LEFT ? rm->sole_inner : rm->sole_outer;
    const bk_real keep = BK_PLAN_BALL_RADIUS_M + BK_PLAN_BALL_CLEARANCE_M;
    const bk_vec3 lb = rotz(-yaw, flat(bk_v3_sub(b, *t)));
    const bk_real ex = lb.x > rm->sole_front ? lb.x - rm->sole_front
                     : lb.x < -rm->sole_back ? -rm->sole_back - lb.x : BK_R(0.0);
    const bk_real ey = lb.y > left ? lb.y - left : lb.y < -right ? -right - lb.y : BK_R(0.0);
    bk_real back;
    if (bk_mul(ex, ex) + bk_mul(ey, ey) >= bk_mul(keep, keep))
        return BK_R(0.0);
    back = rm->sole_front + keep - lb.x;
    t->x -= bk_mul(bk_cos(yaw), back);
    t->y -= bk_mul(bk_sin(yaw), back);
    return back;
}

/* Step 4 without the ball offset: kf's target in phase k for direction theta, stand yaw s,
 * outward shift. */
static bk_vec3 turned_target(const bk_plan_ctx *c, int k, bk_real theta, bk_real s, bk_real shift)
{
    const bk_vec3 p3 = c->m->phases[k].p3[c->kpos];
    bk_vec3 t = bk_v3_add(c->hip, rotz(theta + s, flat(bk_v3_sub(p3, c->hip))));
    t.y += bk_mul(c->out_sign, shift);
    t.z = p3.z;
    return t;
}

static bk_pose pose_of(bk_vec3 pos, bk_vec3 rpy)
{
    bk_pose p;
    p.pos = pos;
    p.rot = bk_m3_from_rpy(rpy);
    return p;
}

/* The IK's yaw residual of the kicking sole for phase k with target pos t, yaw theta + s. */
static bk_real yaw_residual(const bk_plan_ctx *c, int k, bk_vec3 t, bk_real theta, bk_real s)
{
    const bk_phase *ph = &c->m->phases[k];
    bk_vec3 kr = ph->p3[c->krot], sr = ph->p3[c->srot];
    bk_pose soles[2];
    bk_real q[BK_NUM_JOINTS];
    bk_ik_report rep;
    int i;
    for (i = 0; i < BK_NUM_JOINTS; ++i)
        q[i] = BK_R(0.0);
    kr.z += theta + s;
    sr.z += s;
    soles[c->kf] = pose_of(t, kr);
    soles[c->sf] = pose_of(ph->p3[c->spos], sr);
    if (bk_leg_ik(c->rm, &soles[BK_FOOT_LEFT], &soles[BK_FOOT_RIGHT], c->sf, q, &rep) != 0)
        return BK_R(1000.0);
    if (rep.flags[c->sf == BK_FOOT_LEFT ? BK_IK_LIMB_LEFT_LEG : BK_IK_LIMB_RIGHT_LEG] & BK_IK_JOINT_LIMIT)
        return BK_R(1000.0); /* HipYawPitch at its limit: the standing foot cannot be turned so */
    return rep.yaw_residual_rad;
}

/* Step 8: the kicking sole's yaw target for phase k that makes the IK meet the foot's yaw
 * theta + s exactly at t; the plain yaw where the IK has no solution there (the residual is
 * left to the engine's IK). */
static bk_real exact_yaw(const bk_plan_ctx *c, int k, bk_vec3 t, bk_real theta, bk_real s)
{
    const bk_real yaw = c->m->phases[k].p3[c->krot].z + theta + s;
    const bk_real z = yaw + yaw_residual(c, k, t, theta, s);
    return bk_fabs(z - yaw) < BK_R(0.5) ? z : yaw;
}

/* 1 for a side kick: the striking face is the foot's inner or outer side (face near
 * +-pi/2), not the toe or the heel. */
static int side_face(const bk_plan_ctx *c)
{
    const bk_real a = bk_fabs(c->face);
    return a > BK_R(0.7854) && a < BK_R(2.3562); /* between 45 and 135 deg */
}

/* How far a side kick may move outward to clear the standing foot (step 4). The inside-of-foot
 * kicks sweep from the leg's lean limit inward, so an outward move eats their run-up
 * (BK_PLAN_SIDE_MAX_SHIFT_M); the outside-of-foot kick (face toward the kicking foot's own side:
 * kick_side) moves its wind-up, its contact and the ball together and only needs the leg's
 * reach, which its rolled sole widens (bk_kick_roll_lean.h): BK_PLAN_OUTSIDE_MAX_SHIFT_M. */
static bk_real side_max_shift(const bk_plan_ctx *c)
{
    return bk_mul(bk_sin(c->face), c->out_sign) > BK_R(0.7071) ? BK_PLAN_OUTSIDE_MAX_SHIFT_M
                                                              : BK_PLAN_SIDE_MAX_SHIFT_M;
}

/* The inward turn (+ toward the standing foot) of the striking face for the turn rot. */
static bk_real inward_turn(const bk_plan_ctx *c, bk_real rot)
{
    return c->kf == BK_FOOT_RIGHT ? rot : -rot;
}

/* 1 when the motion carries boxes measured per direction and rot lies within their turns:
 * the toe kick's points then follow the ball along the line by bk_kick_follow.h's gains and
 * its contact keeps clear of the standing foot for a ball further inward
 * (clear_standing_foot_contact) - both measured with those boxes (kick_long); elsewhere the
 * whole swing moves with the ball as before (kick_forward turned beyond 30 deg: with the
 * contact rule one of 8 balls perceived 2 cm off fell at -90 deg). */
static int follows_ball(const bk_plan_ctx *c, bk_real rot)
{
    const bk_motion *m = c->m;
    const bk_real ti = inward_turn(c, rot);
    const int n = m->region_num_boxes;
    return !side_face(c) && n >= 2 && ti >= m->region_box_turn_rad[0] - BK_R(1e-4) &&
           ti <= m->region_box_turn_rad[n - 1] + BK_R(1e-4);
}

/* Step 2: s with d(s) = 0 at the contact pose for the turn theta (= rot): the contact target
 * of the nominal ball, or *fixed when given (the second pass, with the target as planned).
 * Returns 0 or -1. */
static bk_real contact_residual(const bk_plan_ctx *c, bk_real theta, const bk_vec3 *fixed, bk_real s)
{
    const bk_vec3 t = fixed != NULL ? *fixed : turned_target(c, c->contact, theta, s, BK_R(0.0));
    return yaw_residual(c, c->contact, t, theta, s);
}

static int solve_stand_yaw(const bk_plan_ctx *c, bk_real theta, const bk_vec3 *fixed,
                           bk_real *s_out)
{
    bk_real s0 = bk_div(-theta, BK_R(3.0)), s1 = bk_div(-theta, BK_R(2.5)), d0, d1;
    int i;
    if (bk_fabs(theta) < BK_R(1e-4)) {
        *s_out = BK_R(0.0);
        return 0;
    }
    d0 = contact_residual(c, theta, fixed, s0);
    for (i = 0; i < BK_PLAN_YAW_ITERATIONS; ++i) {
        bk_real s2;
        d1 = contact_residual(c, theta, fixed, s1);
        if (bk_fabs(d1) < BK_R(1e-4))
            break;
        if (bk_fabs(d1 - d0) < BK_R(1e-4) || d0 > BK_R(100.0) || d1 > BK_R(100.0))
            break;
        s2 = s1 - bk_div(bk_mul(d1, s1 - s0), d1 - d0);
        s0 = s1;
        d0 = d1;
        s1 = bk_clamp(s2, BK_R(-1.2), BK_R(1.2));
    }
    d1 = contact_residual(c, theta, fixed, s1);
    if (!(bk_fabs(d1) <= BK_PLAN_YAW_TOL_RAD))
        return -1;
    *s_out = s1;
    return 0;
}

/* 1 when kf's sole at t (yaw yaw) in phase k is low enough to hit the standing foot and
 * its outline comes within the clearance of the standing sole's. */
static int touches_standing_foot(const bk_plan_ctx *c, int k, bk_vec3 t, bk_real yaw, bk_real s,
                                 bk_real clearance)
{
    const bk_phase *ph = &c->m->phases[k];
    if (t.z - ph->p3[c->spos].z >= BK_PLAN_PASS_OVER_M)
        return 0;
    return soles_overlap(c->rm, c->kf, t, yaw, c->sf, ph->p3[c->spos], ph->p3[c->srot].z + s,
                         clearance);
}

/* touches_standing_foot for many t of one phase, yaw, stand yaw and clearance: the pair once
 * (touches_standing_foot_pair), then each t (touches_standing_foot_at). */
static void touches_standing_foot_pair(const bk_plan_ctx *c, int k, bk_real yaw, bk_real s,
                                       bk_real clearance, sole_pair *sp)
{
    const bk_phase *ph = &c->m->phases[k];
    sole_pair_init(sp, c->rm, c->kf, yaw, c->sf, ph->p3[c->spos], ph->p3[c->srot].z + s, clearance);
}

static int touches_standing_foot_at(const bk_plan_ctx *c, int k, const sole_pair *sp, bk_vec3 t)
{
    if (t.z - c->m->phases[k].p3[c->spos].z >= BK_PLAN_PASS_OVER_M)
        return 0;
    return sole_pair_overlap(sp, t);
}

/* Step 7b: a wind-up t (phase k, foot yaw yaw) that the ball offset brought inward (towards
 * the standing foot, by up to inward_m along the torso's y) and within the foot clearance of
 * the standing sole moves back outward, at most by that offset, until it clears; returns the
 * move, m. Step 4 keeps the poses of the region's centre clear; in SIL a ball on the inner
 * side of the -15 deg (right foot) and +30 deg (left foot) regions drew the turned foot's heel
 * onto the standing foot's heel at the wind-up and the robot fell. Bounded by the offset, the
 * rule never moves a wind-up beyond the centre's (an outward wind-up of the strongly turned
 * kick_forward that far missed the ball). */
static bk_real clear_standing_foot(const bk_plan_ctx *c, int k, bk_vec3 *t, bk_real yaw, bk_real s,
                                   bk_real inward_m)
{
    bk_real moved = BK_R(0.0);
    while (moved < inward_m && touches_standing_foot(c, k, *t, yaw, s, BK_PLAN_FOOT_CLEARANCE_M)) {
        const bk_real step = bk_min(BK_PLAN_SHIFT_STEP_M, inward_m - moved);
        t->y += bk_mul(c->out_sign, step);
        moved += step;
    }
    return moved;
}

/* The contact target of a toe kick for a ball inward of the centre (o, reference frame) stops
 * BK_PLAN_CONTACT_CLEARANCE_M beside the standing sole: moved back outward, at most by the
 * ball's inward offset, so the toe's inner half meets the ball instead of the kick being
 * refused (SIL, kick_long straight: balls 20-40 mm inward, the foot stopped 23 mm inward, see
 * docs/tuning.md "Region boxes from SIL"; the motion's measured box says how far that works).
 * Side kicks keep their own rule (their face is the foot's side). Returns the move, m. */
/* The kick phase's curve as the trajectory will run it (bk_trajectory: a dynamic point moves
 * P3 to the target, translates P2 with it and turns it by the point's direction; P1 follows
 * from the wind-up phase's P2 by equation 6), sampled BK_PLAN_CONTACT_PATH_STEPS - 1 times
 * between its ends; the yaw between the end yaws linearly. 1 when a sample comes within
 * BK_PLAN_CONTACT_PATH_CLEARANCE_M of the standing sole. */
typedef struct {
    bk_vec3 p0, p1, d2; /* the curve's P0, P1 and P2 - P3 (the contact target moves P3 and P2) */
    sole_pair at[BK_PLAN_CONTACT_PATH_STEPS]; /* [i], i >= 1: sample i's soles (its yaw) */
} contact_path;

/* The parts of the path that the contact target's moves leave as they are; 0 when there is
 * no path to check (no wind-up given, or the contact is the first phase). */
static int contact_path_init(const bk_plan_ctx *c, const bk_vec3 *tw, bk_real yw, bk_real yaw,
                             bk_real dir, bk_real s, contact_path *cp)
{
    const bk_phase *pw, *pc;
    int i;
    if (tw == NULL || c->contact < 1)
        return 0;
    pw = &c->m->phases[c->contact - 1];
    pc = &c->m->phases[c->contact];
    cp->p0 = *tw;
    cp->p1 = bk_bezier_eq6_p1(bk_v3_add(*tw, rotz(dir, bk_v3_sub(pw->p2[c->kpos], pw->p3[c->kpos]))), *tw,
                              pw->duration_s, pc->duration_s);
    cp->d2 = rotz(dir, bk_v3_sub(pc->p2[c->kpos], pc->p3[c->kpos]));
    for (i = 1; i < BK_PLAN_CONTACT_PATH_STEPS; ++i) {
        const bk_real f = bk_div(bk_from_int(i), bk_from_int(BK_PLAN_CONTACT_PATH_STEPS));
        touches_standing_foot_pair(c, c->contact, yw + bk_mul(f, yaw - yw), s,
                                   BK_PLAN_CONTACT_PATH_CLEARANCE_M, &cp->at[i]);
    }
    return 1;
}

static int contact_path_touches(const bk_plan_ctx *c, const contact_path *cp, bk_vec3 t)
{
    bk_vec3 p[4];
    int i;
    p[0] = cp->p0;
    p[1] = cp->p1;
    p[2] = bk_v3_add(t, cp->d2);
    p[3] = t;
    for (i = 1; i < BK_PLAN_CONTACT_PATH_STEPS; ++i) {
        const bk_real f = bk_div(bk_from_int(i), bk_from_int(BK_PLAN_CONTACT_PATH_STEPS));
        if (touches_standing_foot_at(c, c->contact, &cp->at[i], bk_bezier_eq1_value(p, f)))
            return 1;
    }
    return 0;
}

/* The moves of clear_standing_foot_contact for the ball's inward offset inward (m), the contact
 * pose's soles sp and the path cp (NULL: none): while the soles overlap (or the path touches),
 * 1 mm outward. Cost (the box's samples run it, make bench-plan): a pose found overlapping by a
 * depth d still overlaps after moves of less than d - BK_PLAN_OVERLAP_SURE_M in all (a
 * translation by x shifts every projection on a unit axis by at most x), so those steps are
 * taken without the test; the step where the test answers again, and so every move, is the one
 * the test at every step gives. The margin covers what rounding can move a projection: float
 * below 1e-7 m here, Q16.16 (two products of 1 LSB each, at the pose and again at the moved
 * one) about 6e-5 m. */
#define BK_PLAN_OVERLAP_SURE_M BK_R(0.0002)
/* *apart (may be NULL): 1 when the loop ended on a test that found the soles apart (not on the
 * offset's bound). */
static bk_real contact_moves(const bk_plan_ctx *c, bk_vec3 *t, bk_real inward, const sole_pair *sp,
                             const contact_path *cp, int *apart)
{
    bk_real moved = BK_R(0.0), sure_until = BK_R(-1.0); /* moves below this overlap for sure */
    const int low = t->z - c->m->phases[c->contact].p3[c->spos].z < BK_PLAN_PASS_OVER_M; /* z stays */
    while (moved < inward) {
        if (!(moved < sure_until)) {
            bk_real depth;
            if (low && sole_pair_overlap_depth(sp, *t, &depth))
                sure_until = moved + depth - BK_PLAN_OVERLAP_SURE_M;
            else if (!(cp != NULL && contact_path_touches(c, cp, *t))) {
                if (apart != NULL)
                    *apart = 1;
                break;
            }
        }
        {
            const bk_real step = bk_min(BK_PLAN_CONTACT_STEP_M, inward - moved);
            t->y += bk_mul(c->out_sign, step);
            moved += step;
        }
    }
    return moved;
}

/* tw / yw: the wind-up the kick phase starts from (its target and yaw, the same frame), or
 * NULL: then the contact pose alone (the box's samples, ball_fits: the path rule only ever
 * moves the contact further from the standing foot). The kick phase's path, sampled on the
 * straight line from the wind-up to the contact, keeps BK_PLAN_CONTACT_PATH_CLEARANCE_M: in
 * SIL (kick_long at -15 deg, balls 30-50 mm inward) the turned foot's heel passed within 1.4-1.6
 * mm of the standing sole half-way through the kick, the swing leg lagged its commands (blocked)
 * and the robot fell without touching the ball; at 6.1 mm it kicked (4.5 m, 0.6 deg off). */
static bk_real clear_standing_foot_contact(const bk_plan_ctx *c, bk_vec3 *t, bk_real yaw, bk_real s,
                                           bk_vec3 o, const bk_vec3 *tw, bk_real yw, bk_real dir)
{
    const bk_real inward = bk_max(BK_R(0.0), -bk_mul(c->out_sign, rotz(s, o).y));
    sole_pair sp; /* the yaws stay: only t moves, so the soles' parts are computed once */
    contact_path cp;
    if (side_face(c))
        return BK_R(0.0);
    touches_standing_foot_pair(c, c->contact, yaw, s, BK_PLAN_CONTACT_CLEARANCE_M, &sp);
    return contact_moves(c, t, inward, &sp, contact_path_init(c, tw, yw, yaw, dir, s, &cp) ? &cp : NULL, NULL);
}

/* 1 for an inside-of-foot kick (the face toward the standing foot: kick_inside, kick_cross). */
static int inside_face(const bk_plan_ctx *c)
{
    return bk_mul(bk_sin(c->face), c->out_sign) < BK_R(-0.7071);
}

/* The run-on of an inside-of-foot kick: the retraction phase after the contact inherits the
 * kick's speed (equation 6) and first runs on along the kick, toward the standing foot; the
 * ball is met there (docs/tuning.md "Inward kicks"). Its curve as the trajectory runs it (P0
 * the contact target, P1 by equation 6, P2/P3 the retraction's turned target), sampled
 * BK_PLAN_RUNON_STEPS - 1 times, the yaw linear between the end yaws; 1 when a low sample
 * comes within the foot clearance of the standing sole. make report-feet on d873ad0: the +45
 * deg inside kick's run-on overlapped the standing toe by 10-26 mm, 13-22 mm up, while its
 * contact pose (all step 4 looked at) was clear. */
static int runon_touches(const bk_plan_ctx *c, bk_real theta, bk_real s, bk_real shift)
{
    const bk_phase *pc, *pl;
    bk_vec3 p[4];
    bk_real yc, yl;
    int i;
    if (c->last == c->contact || !inside_face(c))
        return 0;
    pc = &c->m->phases[c->contact];
    pl = &c->m->phases[c->last];
    p[0] = turned_target(c, c->contact, theta, s, shift);
    p[1] = bk_bezier_eq6_p1(bk_v3_add(p[0], rotz(theta + s, bk_v3_sub(pc->p2[c->kpos], pc->p3[c->kpos]))),
                            p[0], pc->duration_s, pl->duration_s);
    p[3] = turned_target(c, c->last, theta, s, shift);
    p[2] = bk_v3_add(p[3], rotz(theta + s, bk_v3_sub(pl->p2[c->kpos], pl->p3[c->kpos])));
    yc = pc->p3[c->krot].z + theta + s;
    yl = pl->p3[c->krot].z + theta + s;
    for (i = 1; i < BK_PLAN_RUNON_STEPS; ++i) {
        const bk_real f = bk_div(bk_from_int(i), bk_from_int(BK_PLAN_RUNON_STEPS));
        if (touches_standing_foot(c, c->last, bk_bezier_eq1_value(p, f), yc + bk_mul(f, yl - yc), s,
                                  BK_PLAN_FOOT_CLEARANCE_M))
            return 1;
    }
    return 0;
}

/* Step 4: outward shift so that no low yaw-phase pose of the turned kicking sole touches the
 * standing sole (for an inside-of-foot kick, its run-on neither). */
static bk_real foot_shift(const bk_plan_ctx *c, bk_real theta, bk_real s)
{
    bk_real shift = BK_R(0.0);
    while (shift < BK_PLAN_SHIFT_MAX_M) {
        int k, hit = 0;
        for (k = c->first; k <= c->contact && !hit; ++k)
            if (is_yaw_phase(c, k))
                hit = touches_standing_foot(c, k, turned_target(c, k, theta, s, shift),
                                            c->m->phases[k].p3[c->krot].z + theta + s, s,
                                            BK_PLAN_FOOT_CLEARANCE_M);
        if (!hit)
            hit = runon_touches(c, theta, s, shift);
        if (!hit)
            break;
        shift += BK_PLAN_SHIFT_STEP_M;
    }
    return shift;
}

/* Smallest gap (less the ball radius) between the ball b (reference frame) and the kicking
 * sole along its path before the contact, for stand yaw s and outward shift: the end poses of
 * the yaw phases before the contact and the midpoints between consecutive ones (the phase
 * before the first yaw phase gives the start, unturned). The lift turns the foot about its
 * own point while the torso turns, so its toe and heel sweep an arc the end points miss. */
static bk_real path_gap(const bk_plan_ctx *c, bk_real rot, bk_real s, bk_real shift, bk_vec3 b)
{
    bk_vec3 prev_p;
    bk_real prev_yaw, prev_s, gap = BK_R(1.0);
    int k;
    if (c->first > 0) {
        prev_p = c->m->phases[c->first - 1].p3[c->kpos];
        prev_yaw = c->m->phases[c->first - 1].p3[c->krot].z;
    } else {
        prev_p = c->m->phases[c->m->num_phases - 1].p3[c->kpos];
        prev_yaw = c->m->phases[c->m->num_phases - 1].p3[c->krot].z;
    }
    prev_s = BK_R(0.0);
    for (k = c->first; k < c->contact; ++k) {
        const bk_vec3 p = turned_target(c, k, rot, s, shift);
        const bk_real yaw = c->m->phases[k].p3[c->krot].z + rot + s;
        const bk_vec3 mid = bk_v3_scale(bk_v3_add(p, prev_p), BK_R(0.5));
        const bk_real mid_yaw = bk_mul(BK_R(0.5), yaw + prev_yaw), mid_s = bk_mul(BK_R(0.5), s + prev_s);
        gap = bk_min(gap, outline_distance(c->rm, c->kf, mid, mid_yaw, to_phase(c, k, mid_s, b)));
        gap = bk_min(gap, outline_distance(c->rm, c->kf, p, yaw, to_phase(c, k, s, b)));
        prev_p = p;
        prev_yaw = yaw;
        prev_s = s;
    }
    return gap - BK_PLAN_BALL_RADIUS_M;
}

/* Side kicks: the same path as path_gap, sampled finer (BK_PLAN_PATH_STEPS per phase, pose,
 * yaw and stand yaw interpolated linearly). The foot turns toes out by up to 72 deg while it
 * lifts, and its outer front corner sweeps outward by up to 6 cm: in SIL a ball within about
 * 1 cm of that arc was knocked outward before the strike (inward 30 deg: balls 7-10 mm nearer
 * the stand-pose foot than the region's centre then went to -90..-100 deg). The region's
 * centre keeps the ball clearance plus half the box's side from it (step 5), so that the
 * box's near half is clear too. */
static bk_real path_gap_fine(const bk_plan_ctx *c, bk_real rot, bk_real s, bk_real shift, bk_vec3 b)
{
    bk_vec3 prev_p;
    bk_real prev_yaw, prev_s, gap = BK_R(1.0);
    int k, i;
    if (c->first > 0) {
        prev_p = c->m->phases[c->first - 1].p3[c->kpos];
        prev_yaw = c->m->phases[c->first - 1].p3[c->krot].z;
    } else {
        prev_p = c->m->phases[c->m->num_phases - 1].p3[c->kpos];
        prev_yaw = c->m->phases[c->m->num_phases - 1].p3[c->krot].z;
    }
    prev_s = BK_R(0.0);
    for (k = c->first; k < c->contact; ++k) {
        const bk_vec3 p = turned_target(c, k, rot, s, shift);
        const bk_real yaw = c->m->phases[k].p3[c->krot].z + rot + s;
        for (i = 1; i <= BK_PLAN_PATH_STEPS; ++i) {
            const bk_real f = bk_div(bk_from_int(i), bk_from_int(BK_PLAN_PATH_STEPS));
            const bk_vec3 q = bk_v3_add(prev_p, bk_v3_scale(bk_v3_sub(p, prev_p), f));
            const bk_real qyaw = prev_yaw + bk_mul(f, yaw - prev_yaw), qs = prev_s + bk_mul(f, s - prev_s);
            gap = bk_min(gap, outline_distance(c->rm, c->kf, q, qyaw, to_phase(c, k, qs, b)));
        }
        prev_p = p;
        prev_yaw = yaw;
        prev_s = s;
    }
    return gap - BK_PLAN_BALL_RADIUS_M;
}

int bk_kick_choose_motion(bk_real direction_rad, bk_real distance_m)
{
    (void)distance_m;
    if (!bk_is_sane(direction_rad))
        return BK_KICK_CHOICE_TURN;
    return bk_fabs(bk_wrap_angle(direction_rad)) <= BK_KICK_LONG_MAX_DIRECTION_RAD
               ? BK_KICK_CHOICE_LONG : BK_KICK_CHOICE_TURN;
}

int bk_kick_choose_motion_foot(bk_real direction_rad, bk_real distance_m, int kicking_foot)
{
    const int choice = bk_kick_choose_motion(direction_rad, distance_m);
    bk_real th;
    if (!bk_is_sane(direction_rad))
        return choice;
    th = bk_wrap_angle(direction_rad);
    /* Inward: to the left (+) for the right foot, to the right (-) for the left foot. */
    if (kicking_foot == BK_FOOT_LEFT)
        th = -th; /* the left foot's inward is the right foot's mirrored */
    else if (kicking_foot != BK_FOOT_RIGHT)
        return choice;
    if (th > BK_KICK_CROSS_MIN_DIRECTION_RAD)
        return BK_KICK_CHOICE_CROSS;
    if (th > BK_KICK_INSIDE_MIN_DIRECTION_RAD)
        return BK_KICK_CHOICE_INSIDE;
    if (th < -BK_KICK_SIDE_MIN_DIRECTION_RAD)
        return BK_KICK_CHOICE_SIDE; /* outward band: the outside-of-foot kick */
    if (th < -BK_KICK_DIAG_MIN_DIRECTION_RAD)
        return BK_KICK_CHOICE_OTHER_FOOT; /* outward toe kicks touch the standing foot (header) */
    return choice;
}

const char *bk_kick_choice_name(int choice)
{
    switch (choice) {
    case BK_KICK_CHOICE_LONG: return "kick_long";
    case BK_KICK_CHOICE_INSIDE: return "kick_inside";
    case BK_KICK_CHOICE_CROSS: return "kick_cross";
    case BK_KICK_CHOICE_SIDE: return "kick_side";
    case BK_KICK_CHOICE_DIAG: return "kick_diag";
    case BK_KICK_CHOICE_WIDE: return "kick_wide";
    case BK_KICK_CHOICE_OTHER_FOOT: return NULL;
    default: return "kick_forward";
    }
}

const char *bk_kick_plan_refusal_text(int refusal)
{
    switch (refusal) {
    case BK_PLAN_OK: return "ok";
    case BK_PLAN_REFUSE_BEHIND: return "ball behind the robot";
    case BK_PLAN_REFUSE_TOO_CLOSE: return "ball under or against the kicking foot";
    case BK_PLAN_REFUSE_TOO_FAR: return "ball too far ahead for the kick";
    case BK_PLAN_REFUSE_SIDEWAYS: return "ball too far sideways of the kick line";
    case BK_PLAN_REFUSE_DIRECTION: return "direction beyond the foot's yaw range";
    case BK_PLAN_REFUSE_STANDING_FOOT: return "the standing foot blocks the side kick's sweep";
    default: return "unknown refusal";
    }
}

/* 0: a kick to plan; 1: no dynamic kicking-foot curve (nothing to plan); -1: a kick the
 * planner cannot handle (contact in double support, too many single-support phases). */
static int setup(bk_plan_ctx *c, const bk_robot_model *rm, const bk_motion *m)
{
    int k;
    c->rm = rm;
    c->m = m;
    c->kf = m->kicking_foot;
    c->sf = c->kf == BK_FOOT_LEFT ? BK_FOOT_RIGHT : BK_FOOT_LEFT;
    c->kpos = c->kf == BK_FOOT_LEFT ? BK_LIMB_LEFT_FOOT_POS : BK_LIMB_RIGHT_FOOT_POS;
    c->spos = c->sf == BK_FOOT_LEFT ? BK_LIMB_LEFT_FOOT_POS : BK_LIMB_RIGHT_FOOT_POS;
    c->krot = c->kf == BK_FOOT_LEFT ? BK_LIMB_LEFT_FOOT_ROT : BK_LIMB_RIGHT_FOOT_ROT;
    c->srot = c->sf == BK_FOOT_LEFT ? BK_LIMB_LEFT_FOOT_ROT : BK_LIMB_RIGHT_FOOT_ROT;
    c->hip = bk_v3(BK_R(0.0), c->kf == BK_FOOT_LEFT ? rm->hip_offset_y : -rm->hip_offset_y, BK_R(0.0));
    c->out_sign = c->kf == BK_FOOT_LEFT ? BK_R(1.0) : BK_R(-1.0);
    c->s_ref = flat(m->phases[m->num_phases - 1].p3[c->spos]);
    c->contact = -1;
    for (k = 0; k < m->num_phases; ++k)
        if ((m->phases[k].dynamic_limbs >> c->kpos) & 1)
            c->contact = k;
    if (c->contact < 0)
        return 1;
    if (m->phases[c->contact].stand == BK_STAND_BOTH)
        return -1;
    /* First yaw phase: walk back from the contact through the single-support phases. */
    c->first = c->contact;
    while (c->first > 0 && m->phases[c->first - 1].stand == m->phases[c->contact].stand)
        c->first--;
    c->last = c->contact;
    if (c->contact + 1 < m->num_phases && m->phases[c->contact + 1].stand == m->phases[c->contact].stand)
        c->last = c->contact + 1;
    if (c->last - c->first + 1 > BK_PLAN_MAX_YAW_PHASES)
        return -1;
    {
        const bk_phase *ph = &m->phases[c->contact];
        const bk_vec3 t = rotz(-ph->p3[c->krot].z, flat(bk_v3_sub(ph->p3[c->kpos], ph->p2[c->kpos])));
        c->face = bk_v3_norm(t) > BK_R(1e-6) ? bk_atan2(t.y, t.x) : BK_R(0.0);
    }
    return 0;
}

int bk_kick_plan(const bk_robot_model *rm, const bk_motion *m, bk_vec3 ball, bk_real direction_rad,
                 bk_dynamic_point out[BK_MAX_DYNAMIC_POINTS], int *count, bk_kick_plan_info *info)
{
    return bk_kick_plan_distance(rm, m, ball, direction_rad, BK_R(0.0), out, count, info);
}

bk_real bk_kick_swing_fraction(bk_real distance_m)
{
    bk_real f;
    if (!(distance_m > BK_R(0.0)))
        return BK_R(1.0);
    f = BK_PLAN_DEAD_RUNUP +
        bk_mul(BK_R(1.0) - BK_PLAN_DEAD_RUNUP, bk_sqrt(bk_div(distance_m, BK_PLAN_FULL_DISTANCE_M)));
    return bk_clamp(f, BK_PLAN_MIN_SWING_FRACTION, BK_R(1.0));
}

/* Steps 2-5 without the ball: s, the outward shift, the region's centre and its back edge
 * for the turn rot (fixed: the contact target to solve s at, NULL for the nominal one).
 * Returns a bk_plan_refusal (DIRECTION / STANDING_FOOT) or BK_PLAN_OK. */
static int plan_centre(const bk_plan_ctx *c, bk_real theta, bk_real rot, const bk_vec3 *fixed,
                       bk_real *s_out, bk_real *shift_out, bk_vec3 *centre, bk_real *back_out)
{
    const bk_motion *m = c->m;
    bk_real s, shift, back;
    bk_vec3 nb_c, bnom_c, bnom;
    int i;
    if (solve_stand_yaw(c, rot, fixed, &s) != 0)
        return BK_PLAN_REFUSE_DIRECTION;
    *s_out = s;
    shift = foot_shift(c, rot, s);
    *shift_out = shift;
    if (side_face(c) && shift > side_max_shift(c))
        return BK_PLAN_REFUSE_STANDING_FOOT;
    /* Step 4/5: the region's centre. */
    nb_c = to_phase(c, c->contact, BK_R(0.0), m->nominal_ball);
    bnom_c = bk_v3_add(c->hip, rotz(rot + s, flat(bk_v3_sub(nb_c, c->hip))));
    bnom_c.y += bk_mul(c->out_sign, shift);
    bnom = to_ref(c, c->contact, s, bnom_c);
    bnom.z = m->nominal_ball.z;
    {
        /* A centre the ball cannot lie on (against the toe of the stand pose) moves along
         * the kick direction until the ball keeps BK_PLAN_STAND_CLEARANCE_M from both feet;
         * the dynamic targets follow that ball as any other. */
        const bk_vec3 step = bk_v3(bk_mul(BK_R(0.002), bk_cos(theta)), bk_mul(BK_R(0.002), bk_sin(theta)), BK_R(0.0));
        for (i = 0; i < 20 && (stand_gap(c, bnom) < BK_PLAN_STAND_CLEARANCE_M ||
                               path_gap(c, rot, s, shift, bnom) < BK_PLAN_BALL_CLEARANCE_M ||
                               (side_face(c) && path_gap_fine(c, rot, s, shift, bnom) <
                                                    BK_PLAN_BALL_CLEARANCE_M + bk_mul(BK_R(0.5), BK_PLAN_REGION_SIDE_M))); ++i)
            bnom = bk_v3_add(bnom, step);
        if (stand_gap(c, bnom) < BK_R(0.0)) {
            /* Still on a foot of the stand pose: no ball can lie at this kick position. */
            *centre = bnom;
            return side_face(c) ? BK_PLAN_REFUSE_STANDING_FOOT : BK_PLAN_REFUSE_DIRECTION;
        }
    }
    /* Turned kicks (SIL, calibrated sim): a ball on the near half of the region (more than
     * about 5 mm behind its centre) was met early by the turning toe and squeezed backwards
     * in 2 of 5 trials at -60..-90 deg; 8-10 mm beyond the centre it was kicked cleanly. So the
     * centre advances and the back edge shrinks with |sin(turn)|. */
    back = BK_PLAN_REGION_BACK_M - bk_mul(BK_PLAN_TURN_BACK_CUT_M, bk_fabs(bk_sin(rot)));
    if (side_face(c))
        /* A side kick's sweep starts at the leg's lean limit just beside the ball: 20 mm nearer
         * than the centre, the unturned cross kick (90 deg) sent the ball to 52 deg; 10 mm
         * nearer it kicked within 3 deg, at 60 deg within 7 (SIL, no perception noise). */
        back = BK_PLAN_REGION_BACK_M - BK_PLAN_TURN_BACK_CUT_M;
    bnom = bk_v3_add(bnom, bk_v3_scale(bk_v3(bk_cos(theta), bk_sin(theta), BK_R(0.0)),
                                       bk_mul(BK_PLAN_TURN_ADVANCE_M, bk_fabs(bk_sin(rot)))));
    *centre = bnom;
    *back_out = back;
    return BK_PLAN_OK;
}

/* How far the reach clamp holds the contact target back along the kick line for the contact
 * offset oc (reference frame), beyond what it holds back the centre's: >= 0, m. The kick line
 * in the contact phase's frame is rot + s (a toe kick: face 0). */
static bk_real contact_along_clamp(const bk_plan_ctx *c, bk_real rot, bk_real s, bk_real shift, bk_vec3 oc)
{
    const bk_vec3 t0 = bk_v3_add(turned_target(c, c->contact, rot, s, shift), rotz(s, oc));
    bk_vec3 t = t0;
    (void)clamp_reach(c, c->contact, &t, rot + s);
    return bk_mul(t0.x - t.x, bk_cos(rot + s)) + bk_mul(t0.y - t.y, bk_sin(rot + s));
}

static bk_real reach_lost_along(const bk_plan_ctx *c, bk_real rot, bk_real s, bk_real shift, bk_vec3 oc)
{
    return bk_max(BK_R(0.0), contact_along_clamp(c, rot, s, shift, oc) -
                                 contact_along_clamp(c, rot, s, shift, bk_v3(BK_R(0.0), BK_R(0.0), BK_R(0.0))));
}

/* The points for the ball offset o (kick frame of the reference pose, relative to the
 * centre) and the real ball (for the wind-ups' ball clearance). Writes out, *n, the clamp
 * amounts in *inf, and the contact target in *contact_t. Returns 0, or -1 when the contact
 * pose's outline touches the standing sole (check_contact only). */
static int plan_points(const bk_plan_ctx *c, bk_real theta, bk_real rot, bk_real s, bk_real shift,
                       bk_real swing, bk_vec3 o, bk_vec3 ball, int check_contact,
                       bk_dynamic_point out[BK_MAX_DYNAMIC_POINTS], int *n_out,
                       bk_kick_plan_info *inf, bk_vec3 *contact_t)
{
    const bk_motion *m = c->m;
    /* Toe kicks: the wind-up follows the ball across the kick line, along it by the gains of
     * bk_kick_follow.h (side kicks sweep across their face: the whole swing moves). */
    const int follow = follows_ball(c, rot);
    const bk_vec3 oc = follow ? bk_kick_follow_contact(o, theta) : o; /* the contact's share */
    const bk_vec3 ow = follow ? bk_kick_follow_windup_reach(o, theta, reach_lost_along(c, rot, s, shift, oc)) : o;
    int k, n = 0, have_w = 0;
    bk_vec3 tw = {BK_R(0.0), BK_R(0.0), BK_R(0.0)}; /* the planned wind-up before the contact */
    bk_real yw = BK_R(0.0);
    inf->contact_reach_m = inf->swing_clamp_m = BK_R(0.0);
    for (k = c->first; k <= c->last; ++k) {
        const bk_phase *ph = &m->phases[k];
        const int dyn = (ph->dynamic_limbs >> c->kpos) & 1;
        const bk_real yaw = ph->p3[c->krot].z + rot + s;
        bk_vec3 t, rk, rs;
        bk_real moved;
        if (!is_yaw_phase(c, k))
            continue;
        t = turned_target(c, k, rot, s, shift);
        if (dyn)
            t = bk_v3_add(t, rotz(s, k < c->contact ? ow : k == c->contact ? oc : o));
        if (dyn && k < c->contact && swing < BK_R(1.0)) {
            /* Kick power: the wind-up comes nearer the contact by the swing fraction. */
            const bk_vec3 tc = bk_v3_add(turned_target(c, c->contact, rot, s, shift), rotz(s, oc));
            const bk_real z = t.z;
            t = bk_v3_add(tc, bk_v3_scale(bk_v3_sub(t, tc), swing));
            t.z = z;
        }
        moved = clamp_reach(c, k, &t, rot + s);
        if (k == c->contact && follow)
            moved += clear_standing_foot_contact(c, &t, yaw, s, o, have_w ? &tw : NULL, yw, rot + s);
        if (check_contact && k == c->contact && touches_standing_foot(c, k, t, yaw, s, BK_R(0.0)))
            return -1;
        if (k < c->contact) {
            const bk_vec3 b_k = to_phase(c, k, s, ball);
            const bk_real moved_back = clear_ball(c, &t, yaw, b_k);
            if (moved_back > BK_R(0.0))
                moved += moved_back + clamp_reach(c, k, &t, rot + s);
            if (dyn)
                moved += clear_standing_foot(c, k, &t, yaw, s,
                                             bk_max(BK_R(0.0), -bk_mul(c->out_sign, rotz(s, o).y)));
            if (dyn)
                inf->swing_clamp_m = bk_max(inf->swing_clamp_m, moved);
        } else if (k == c->contact) {
            inf->contact_reach_m = moved;
            *contact_t = t;
        }
        if (k == c->contact - 1) {
            tw = t; /* the kick phase starts here */
            yw = yaw;
            have_w = 1;
        }
        out[n].phase = k;
        out[n].limb = c->kpos;
        out[n].target = t;
        out[n].direction_rad = rot + s;
        ++n;
        /* Step 8: yaws, the kicking one made exact for this pose. */
        rk = ph->p3[c->krot];
        rk.z = exact_yaw(c, k, t, rot, s);
        rs = ph->p3[c->srot];
        rs.z += s;
        out[n].phase = k;
        out[n].limb = c->krot;
        out[n].target = rk;
        out[n].direction_rad = BK_R(0.0);
        ++n;
        out[n].phase = k;
        out[n].limb = c->srot;
        out[n].target = rs;
        out[n].direction_rad = BK_R(0.0);
        ++n;
    }
    *n_out = n;
    return 0;
}

/* The ball-dependent rules of a ball at p (reference frame) for a planned centre: it lies on
 * no foot of the stand pose, and the contact pose the kick moves to for it (reach clamp
 * included) keeps clear of the standing sole. Cheap (no IK): the region's edges are tested
 * with it densely. */
/* What ball_fits computes the same for every ball of one region (the plan's turn rot, stand
 * yaw s, shift and centre): the contact's turned target and yaw, the cosines and sines of the
 * turns, and the two sole pairs of the contact pose. Built once per box (fit_init), so each
 * sample costs its own arithmetic only: the same operations on the same values as before, the
 * same answers. */
typedef struct {
    const bk_plan_ctx *c;
    bk_real rot;
    bk_vec3 centre;
    bk_real ct, st;           /* cos, sin of the kick direction theta (box_point) */
    bk_vec3 t0;               /* turned_target of the contact */
    int follow;               /* follows_ball */
    bk_real cs, ss;           /* cos, sin of s */
    bk_real cy, sy, cny, sny; /* cos, sin of rot + s and of -(rot + s) */
    bk_real ck, sk, cst, sst; /* cos, sin of -yaw of the stand pose's kicking / standing sole */
    bk_real cf, sf;           /* cos, sin of rot + face (bk_kick_follow_contact's line) */
    reach_limits lim;         /* step 6 at the contact target's height (every sample's: only its
                                 x and y follow the ball) */
    sole_pair clear_sp;       /* the contact pose against the standing sole, contact clearance */
    sole_pair touch_sp;       /* the same, no clearance */
} fit_ctx;

static void fit_init(fit_ctx *f, const bk_plan_ctx *c, bk_real theta, bk_real rot, bk_real s, bk_real shift,
                     bk_vec3 centre)
{
    const bk_phase *ref = &c->m->phases[c->m->num_phases - 1];
    const bk_real yaw = c->m->phases[c->contact].p3[c->krot].z + rot + s, dir = rot + s;
    f->c = c;
    f->rot = rot;
    f->centre = centre;
    f->ct = bk_cos(theta);
    f->st = bk_sin(theta);
    f->t0 = turned_target(c, c->contact, rot, s, shift);
    f->follow = follows_ball(c, rot);
    f->cs = bk_cos(s);
    f->ss = bk_sin(s);
    f->cy = bk_cos(dir);
    f->sy = bk_sin(dir);
    f->cny = bk_cos(-dir);
    f->sny = bk_sin(-dir);
    f->ck = bk_cos(-ref->p3[c->krot].z);
    f->sk = bk_sin(-ref->p3[c->krot].z);
    f->cst = bk_cos(-ref->p3[c->srot].z);
    f->sst = bk_sin(-ref->p3[c->srot].z);
    f->cf = bk_cos(rot + c->face);
    f->sf = bk_sin(rot + c->face);
    /* a sample's target is t0 + a horizontal offset (z 0): its height is t0.z + 0 */
    f->lim = reach_limits_at(c, c->contact, f->t0.z + BK_R(0.0));
    touches_standing_foot_pair(c, c->contact, yaw, s, BK_PLAN_CONTACT_CLEARANCE_M, &f->clear_sp);
    touches_standing_foot_pair(c, c->contact, yaw, s, BK_R(0.0), &f->touch_sp);
}

static int ball_fits(const fit_ctx *f, bk_vec3 p)
{
    const bk_plan_ctx *c = f->c;
    const bk_vec3 o = flat(bk_v3_sub(p, f->centre));
    const bk_vec3 oc = f->follow ? bk_kick_follow_contact_cs(o, f->cf, f->sf) : o;
    bk_vec3 t = bk_v3_add(f->t0, rot_cs(f->cs, f->ss, oc));
    if (stand_gap_cs(c, f->ck, f->sk, f->cst, f->sst, p) < BK_R(0.0))
        return 0;
    clamp_within(c, &t, &f->lim, f->cny, f->sny, f->cy, f->sy); /* clamp_reach, its move unused */
    if (f->follow) { /* clear_standing_foot_contact without a path (a toe kick: not a side face) */
        int apart = 0;
        (void)contact_moves(c, &t, bk_max(BK_R(0.0), -bk_mul(c->out_sign, rot_cs(f->cs, f->ss, o).y)),
                            &f->clear_sp, NULL, &apart);
        /* Found apart with the contact clearance (each outline grown by half of it), or high
         * enough to pass over: then the outlines themselves are apart along the same axis by
         * that clearance more (3 mm, far beyond rounding), and so the test below says so. */
        if (apart)
            return 1;
    }
    return !touches_standing_foot_at(c, c->contact, &f->touch_sp, t);
}

/* The point of the box at (a along u, b along v) from the centre (u at the direction theta). */
static bk_vec3 box_point(const fit_ctx *f, bk_real a, bk_real b)
{
    bk_vec3 p = f->centre;
    p.x += bk_mul(a, f->ct) - bk_mul(b, f->st);
    p.y += bk_mul(a, f->st) + bk_mul(b, f->ct);
    return p;
}

/* Failing samples of ball_fits along one edge of the box (e = 0 back, 1 forward, 2 left,
 * 3 right), corners included, every BK_PLAN_REGION_SAMPLE_M. */
static int edge_failures(const fit_ctx *f, const bk_real ext[4], int e)
{
    const bk_real a0 = -ext[0], a1 = ext[1], b0 = -ext[3], b1 = ext[2];
    const int along = e >= 2; /* left / right edges run along u */
    const bk_real lo = along ? a0 : b0, hi = along ? a1 : b1;
    const bk_real fixed = e == 0 ? a0 : e == 1 ? a1 : e == 2 ? b1 : b0;
    bk_real x = lo;
    int last = 0, fails = 0;
    while (!last) {
        if (x >= hi) {
            x = hi;
            last = 1;
        }
        if (!ball_fits(f, along ? box_point(f, x, fixed) : box_point(f, fixed, x)))
            fails++;
        x += BK_PLAN_REGION_SAMPLE_M;
    }
    return fails;
}

/* The first failing sample of a grid over the box's inside (every BK_PLAN_REGION_SAMPLE_M);
 * 1 and its offsets in *a, *b when there is one. */
static int inside_failure(const fit_ctx *f, const bk_real ext[4], bk_real *fa, bk_real *fb)
{
    bk_real a;
    for (a = -ext[0] + BK_PLAN_REGION_SAMPLE_M; a < ext[1]; a += BK_PLAN_REGION_SAMPLE_M) {
        bk_real b;
        for (b = -ext[3] + BK_PLAN_REGION_SAMPLE_M; b < ext[2]; b += BK_PLAN_REGION_SAMPLE_M)
            if (!ball_fits(f, box_point(f, a, b))) {
                *fa = a;
                *fb = b;
                return 1;
            }
    }
    return 0;
}

/* Shrink the box (back, forward, left, right extents) until every sample of it passes
 * ball_fits: the edge with the most failing samples moves in by BK_PLAN_REGION_SHRINK_M (so a
 * failing corner pulls in the edge along which the obstacle lies, not its neighbour); with
 * clean edges, a failing sample inside pulls in the edge nearest to it. Returns 0, or -1 when
 * the box vanished. */
static int shrink_box(const bk_plan_ctx *c, bk_real theta, bk_real rot, bk_real s, bk_real shift,
                      bk_vec3 centre, bk_real ext[4])
{
    fit_ctx fc;
    int iter;
    fit_init(&fc, c, theta, rot, s, shift, centre);
    for (iter = 0; iter < BK_PLAN_REGION_MAX_SHRINKS; ++iter) {
        int e, best = -1, most = 0, best_in = -1, most_in = 0;
        /* side edges first on a tie: the obstacles (the standing foot) lie beside the kick */
        static const int order[4] = {2, 3, 0, 1};
        for (e = 0; e < 4; ++e) {
            const int f = edge_failures(&fc, ext, order[e]);
            if (f > most) {
                most = f;
                best = order[e];
            }
            /* an edge that can move in without passing the centre (the centre stays in its
             * box: a turned kick's back corner against the stand pose's toe pulls in that
             * side, not the back beyond the centre) */
            if (f > most_in && ext[order[e]] >= BK_PLAN_REGION_SHRINK_M) {
                most_in = f;
                best_in = order[e];
            }
        }
        if (best_in >= 0)
            best = best_in;
        if (best < 0) {
            bk_real a, b;
            if (!inside_failure(&fc, ext, &a, &b))
                return 0;
            {
                const bk_real d[4] = {a + ext[0], ext[1] - a, ext[2] - b, b + ext[3]};
                best = 0;
                for (e = 1; e < 4; ++e)
                    if (d[e] < d[best])
                        best = e;
            }
        }
        ext[best] -= BK_PLAN_REGION_SHRINK_M;
        if (ext[0] + ext[1] < BK_PLAN_REGION_SHRINK_M || ext[2] + ext[3] < BK_PLAN_REGION_SHRINK_M)
            return -1;
    }
    return -1;
}


/* The whole region for theta: refusal (DIRECTION / STANDING_FOOT) or OK with the centre, the
 * stand yaw, shift and the box. One function for the planner's acceptance and for
 * bk_kick_region (bezkick-motion region), so the printed box is the accepted one. */
typedef struct {
    bk_real theta, rot, s, shift, swing;
    bk_vec3 centre; /* the kick's reference ball: the points follow the offset from it */
    bk_real ext[4]; /* back, forward, left, right from centre, m */
    bk_real aim;    /* the printed centre (kick_position) lies this far beyond centre along
                       the kick line (aim_shift), m */
} bk_plan_region_state;

/* The motion's per-direction boxes (bk_motion.h region_box_*) at the turn rot: the extents
 * interpolated between the two measured boxes around it, into ext (back, forward, left,
 * right: +v, left of the kick line, is inward for the right foot). Returns 1, or 0 (ext
 * untouched) for a turn outside the measured ones. */
static int region_boxes(const bk_plan_ctx *c, bk_real rot, bk_real ext[4])
{
    const bk_motion *m = c->m;
    const bk_real ti = inward_turn(c, rot);
    const int n = m->region_num_boxes;
    bk_real e[4], f;
    int k, i;
    if (n < 2 || ti < m->region_box_turn_rad[0] - BK_R(1e-4) || ti > m->region_box_turn_rad[n - 1] + BK_R(1e-4))
        return 0;
    for (k = 0; k + 2 < n && ti > m->region_box_turn_rad[k + 1]; ++k)
        ;
    f = bk_div(ti - m->region_box_turn_rad[k], m->region_box_turn_rad[k + 1] - m->region_box_turn_rad[k]);
    f = bk_clamp(f, BK_R(0.0), BK_R(1.0));
    for (i = 0; i < 4; ++i)
        e[i] = m->region_box_m[k][i] + bk_mul(f, m->region_box_m[k + 1][i] - m->region_box_m[k][i]);
    ext[0] = e[0];
    ext[1] = e[1];
    ext[2] = c->kf == BK_FOOT_RIGHT ? e[2] : e[3];
    ext[3] = c->kf == BK_FOOT_RIGHT ? e[3] : e[2];
    return 1;
}

/* Step 5b, the printed centre. The box of a toe kick that follows the ball (kick_long) is
 * measured per direction in SIL, and its back edge is where the ball would touch the stand
 * pose's toe: 0-9 mm behind the kick's reference ball at -30..-15 deg, 20 mm at 0 and +15.
 * A behaviour aims at the printed centre (kick_position), so there a 2 cm perception error
 * along the line moved the perceived ball out of the box (offset sweep, docs/region.md: -30
 * deg 4 of 8 offsets accepted, -15 5, 0 and +15 7, every refusal a back offset). The printed
 * centre therefore lies at least BK_PLAN_REGION_AIM_MARGIN_M in front of the back edge, at
 * most at the box's middle; the box (the same balls, accepted by the same test) and the
 * points (which still follow the offset from the reference ball, with the gains the boxes
 * were measured with: bk_kick_follow.h) are unchanged, so every accepted ball is kicked as
 * before. Returns the shift along the kick line, m (0 for the other families, whose boxes
 * start at the reference ball by rule: plan_centre). */
static bk_real aim_shift(const bk_plan_ctx *c, const bk_plan_region_state *r)
{
    const bk_real middle = bk_mul(BK_R(0.5), r->ext[1] - r->ext[0]);
    if (!follows_ball(c, r->rot) || !(r->ext[0] < BK_PLAN_REGION_AIM_MARGIN_M))
        return BK_R(0.0);
    return bk_clamp(BK_PLAN_REGION_AIM_MARGIN_M - r->ext[0], BK_R(0.0), bk_max(BK_R(0.0), middle));
}

static int plan_region(const bk_plan_ctx *c, bk_real direction_rad, bk_real swing,
                       bk_plan_region_state *r, bk_kick_plan_info *inf)
{
    bk_dynamic_point scratch[BK_MAX_DYNAMIC_POINTS];
    bk_vec3 contact_t = {BK_R(0.0), BK_R(0.0), BK_R(0.0)};
    bk_real back = BK_PLAN_REGION_BACK_M;
    int refusal, n;
    r->theta = bk_wrap_angle(direction_rad);
    /* The foot turns so that its striking face looks along theta (the toe: by theta). */
    r->rot = bk_wrap_angle(r->theta - c->face);
    r->swing = swing;
    inf->swing_fraction = swing;
    inf->foot_yaw_rad = r->rot;
    if (side_face(c) && bk_fabs(r->rot) > BK_PLAN_SIDE_MAX_TURN_RAD)
        return BK_PLAN_REFUSE_DIRECTION;
    /* Two passes: the second solves s for the contact target the first one planned for the
     * centre (after the shift and the reach clamp), so the yaw is exact where the foot
     * really meets the ball. */
    r->s = r->shift = r->aim = BK_R(0.0);
    r->centre = c->m->nominal_ball;
    refusal = plan_centre(c, r->theta, r->rot, NULL, &r->s, &r->shift, &r->centre, &back);
    inf->stand_yaw_rad = r->s;
    inf->kick_position = r->centre;
    if (refusal != BK_PLAN_OK)
        return refusal;
    (void)plan_points(c, r->theta, r->rot, r->s, r->shift, swing, bk_v3(BK_R(0.0), BK_R(0.0), BK_R(0.0)),
                      r->centre, 0, scratch, &n, inf, &contact_t);
    refusal = plan_centre(c, r->theta, r->rot, &contact_t, &r->s, &r->shift, &r->centre, &back);
    inf->stand_yaw_rad = r->s;
    inf->kick_position = r->centre;
    if (refusal != BK_PLAN_OK)
        return refusal;
    r->ext[0] = back;
    r->ext[1] = BK_PLAN_REGION_FORWARD_M;
    r->ext[2] = r->ext[3] = BK_PLAN_REGION_SIDE_M;
    if (c->m->region_forward_m > BK_R(0.0) &&
        bk_fabs(r->rot) <= c->m->region_max_turn_rad) {
        /* The box measured for this motion (its file's "region", bk_motion.h) near its
         * unturned direction; +v (left of the kick line) is inward for the right foot. */
        r->ext[0] = c->m->region_back_m;
        r->ext[1] = c->m->region_forward_m;
        r->ext[2] = c->kf == BK_FOOT_RIGHT ? c->m->region_inward_m : c->m->region_outward_m;
        r->ext[3] = c->kf == BK_FOOT_RIGHT ? c->m->region_outward_m : c->m->region_inward_m;
    }
    if (c->m->region_num_boxes > 0)
        (void)region_boxes(c, r->rot, r->ext);
    if (shrink_box(c, r->theta, r->rot, r->s, r->shift, r->centre, r->ext) != 0)
        return BK_PLAN_REFUSE_DIRECTION; /* no ball can be kicked to theta */
    r->aim = aim_shift(c, r);
    inf->kick_position = r->centre;
    inf->kick_position.x += bk_mul(r->aim, bk_cos(r->theta));
    inf->kick_position.y += bk_mul(r->aim, bk_sin(r->theta));
    inf->centre_shift_m = r->aim;
    inf->back_m = r->ext[0] + r->aim;
    inf->forward_m = r->ext[1] - r->aim;
    inf->left_m = r->ext[2];
    inf->right_m = r->ext[3];
    return BK_PLAN_OK;
}

/* Step 9a's view of the planner (bk_kick_contact_clear.h): a moved contact target's foot yaw
 * made exact (step 8), for the turn rot and stand yaw s of the plan. Not clamped to the lean
 * limit of step 6 again: at kick_long's +15 deg forward-outward corner the contact already
 * lies on it and the clamp took the whole move back (the foot kept touching, 0.1 mm); the
 * whole-motion check that decides the move runs the engine's IK, which meets a target a few mm
 * beyond the flat-foot lean with the sole rolled by a fraction of a degree, and its floor. */
typedef struct {
    const bk_plan_ctx *c;
    bk_real rot, s;
} bk_plan_contact_ctx;

static void contact_pose(const void *ctx, bk_vec3 *t, bk_real *yaw_rad)
{
    const bk_plan_contact_ctx *cc = (const bk_plan_contact_ctx *)ctx;
    *yaw_rad = exact_yaw(cc->c, cc->c->contact, *t, cc->rot, cc->s);
}

static int bk_kick_region_inside(const bk_plan_region_state *r, bk_real ou, bk_real ov)
{
    return ou >= -r->ext[0] - BK_PLAN_REGION_EPS_M && ou <= r->ext[1] + BK_PLAN_REGION_EPS_M &&
           ov <= r->ext[2] + BK_PLAN_REGION_EPS_M && ov >= -r->ext[3] - BK_PLAN_REGION_EPS_M;
}

static void info_init(bk_kick_plan_info *inf)
{
    inf->refusal = BK_PLAN_OK;
    inf->stand_yaw_rad = inf->foot_yaw_rad = inf->along_m = inf->side_m = BK_R(0.0);
    inf->contact_reach_m = inf->swing_clamp_m = BK_R(0.0);
    inf->feet_gap_m = BK_R(1.0);
    inf->swing_floor_m = BK_R(1.0);
    inf->kick_position = bk_v3(BK_R(0.0), BK_R(0.0), BK_R(0.0));
    inf->centre_shift_m = BK_R(0.0);
    inf->back_m = inf->forward_m = inf->left_m = inf->right_m = BK_R(0.0);
    inf->swing_fraction = BK_R(1.0);
}

int bk_kick_region(const bk_robot_model *rm, const bk_motion *m, bk_real direction_rad,
                   bk_real distance_m, bk_kick_plan_info *info)
{
    bk_kick_plan_info inf;
    bk_plan_ctx c;
    bk_plan_region_state r;
    int k;
    info_init(&inf);
    if (info != NULL)
        *info = inf;
    if (rm == NULL || m == NULL || info == NULL || !bk_motion_valid(m) || !bk_is_sane(direction_rad) ||
        !bk_is_sane(distance_m) || distance_m < BK_R(0.0))
        return BK_PLAN_BAD_INPUT;
    k = setup(&c, rm, m);
    if (k != 0)
        return BK_PLAN_BAD_INPUT;
    inf.refusal = plan_region(&c, direction_rad, bk_kick_swing_fraction(distance_m), &r, &inf);
    *info = inf;
    return inf.refusal != BK_PLAN_OK ? BK_PLAN_REFUSED : 0;
}

int bk_kick_plan_distance(const bk_robot_model *rm, const bk_motion *m, bk_vec3 ball,
                          bk_real direction_rad, bk_real distance_m,
                          bk_dynamic_point out[BK_MAX_DYNAMIC_POINTS], int *count,
                          bk_kick_plan_info *info)
{
    bk_kick_plan_info inf;
    bk_plan_ctx c;
    bk_plan_region_state r;
    bk_real ou, ov;
    bk_vec3 o, u, v, contact_t;
    int k, n = 0, flags = 0;

    info_init(&inf);
    if (info != NULL)
        *info = inf;
    if (count != NULL)
        *count = 0;
    if (rm == NULL || m == NULL || out == NULL || count == NULL || !bk_motion_valid(m) ||
        !bk_v3_is_sane(ball) || !bk_is_sane(direction_rad) || !bk_is_sane(distance_m) ||
        distance_m < BK_R(0.0))
        return BK_PLAN_BAD_INPUT;
    k = setup(&c, rm, m);
    if (k == 1)
        return 0; /* no kick to bend (e.g. a one-leg stand): the motion runs as authored */
    if (k != 0)
        return BK_PLAN_BAD_INPUT;
    /* Points: three per yaw phase (kf position, kf yaw, sf yaw). */
    for (k = c.first; k <= c.last; ++k)
        n += is_yaw_phase(&c, k) ? 3 : 0;
    if (n > BK_MAX_DYNAMIC_POINTS)
        return BK_PLAN_BAD_INPUT;

    inf.refusal = plan_region(&c, direction_rad, bk_kick_swing_fraction(distance_m), &r, &inf);
    if (inf.refusal != BK_PLAN_OK) {
        if (info != NULL)
            *info = inf;
        return BK_PLAN_REFUSED;
    }
    /* Step 5: the ball's place in the box; outside, refused by the edge it is beyond. */
    o = flat(bk_v3_sub(ball, r.centre));
    u = bk_v3(bk_cos(r.theta), bk_sin(r.theta), BK_R(0.0));
    v = bk_v3(-u.y, u.x, BK_R(0.0));
    ou = bk_v3_dot(o, u);
    ov = bk_v3_dot(o, v);
    inf.along_m = ou - r.aim; /* from the printed centre (step 5b) */
    inf.side_m = ov;
    if (ou < -r.ext[0] - BK_PLAN_REGION_EPS_M && ball.x < BK_R(0.0))
        inf.refusal = BK_PLAN_REFUSE_BEHIND;
    else if (ou < -r.ext[0] - BK_PLAN_REGION_EPS_M)
        inf.refusal = BK_PLAN_REFUSE_TOO_CLOSE;
    else if (!bk_kick_region_inside(&r, ou, ov) && stand_gap(&c, ball) < BK_R(0.0))
        /* beyond a side or the forward edge but also on a foot of the stand pose: said so */
        inf.refusal = BK_PLAN_REFUSE_TOO_CLOSE;
    else if (ou > r.ext[1] + BK_PLAN_REGION_EPS_M)
        inf.refusal = BK_PLAN_REFUSE_TOO_FAR;
    else if (ov > r.ext[2] + BK_PLAN_REGION_EPS_M || ov < -r.ext[3] - BK_PLAN_REGION_EPS_M)
        inf.refusal = BK_PLAN_REFUSE_SIDEWAYS;
    else if (plan_points(&c, r.theta, r.rot, r.s, r.shift, r.swing, o, ball, 1, out, &n, &inf, &contact_t) != 0)
        /* Inside the box but between its samples the contact pose touches the standing foot
         * (the box's shrink samples every BK_PLAN_REGION_SAMPLE_M; test_planner_region.c
         * probes finer and finds none): said as what it is. */
        inf.refusal = BK_PLAN_REFUSE_DIRECTION;
    if (inf.refusal == BK_PLAN_OK) {
        /* Step 9: the whole motion as the engine commands it (bk_swing_clearance.h); flagged,
         * not refused (docs/engine.md "Safety" 3 says why). */
        bk_swing_clearance sc;
        bk_real cleared = BK_R(0.0);
        /* Step 9a (bk_kick_contact_clear.h): a toe kick in kick_long's band moves its contact
         * target a few mm outward where the commanded strike comes within a gap of the
         * standing foot (kick_long's region corners: up to 1.5 mm into it). Only there: it is
         * measured in SIL for that band; elsewhere it would move 79 of kick_diag's and
         * kick_wide's kicks (1 deg steps, centre and corners), not measured. */
        const bk_plan_contact_ctx cc = {&c, r.rot, r.s};
#ifdef BK_KICK_CONTACT_CLEAR_OFF
        (void)cc;
        (void)cleared;
        (void)contact_pose;
        if (bk_swing_clearance_check_motion(rm, m, out, n, &sc) != 0)
#else
        const int long_band =
            !side_face(&c) && bk_kick_choose_motion_foot(direction_rad, distance_m, c.kf) == BK_KICK_CHOICE_LONG;
        if (long_band ? bk_kick_contact_clear(rm, m, out, n, c.contact, c.kpos, c.krot, c.out_sign,
                                              contact_pose, &cc, &cleared, &sc) != 0
                      : bk_swing_clearance_check_motion(rm, m, out, n, &sc) != 0)
#endif
            return BK_PLAN_BAD_INPUT; /* the points did not apply: cannot happen for ours */
        inf.feet_gap_m = sc.gap_m;
        inf.swing_floor_m = sc.floor_m;
        if (sc.gap_m < BK_R(0.0))
            flags |= BK_PLAN_FEET_TOUCH;
        if (sc.floor_m < -BK_SWING_CLEARANCE_FLOOR_TOL_M)
            flags |= BK_PLAN_SWING_FLOOR;
    }
    if (inf.refusal != BK_PLAN_OK) {
        if (info != NULL)
            *info = inf;
        return BK_PLAN_REFUSED;
    }
    if (inf.contact_reach_m > BK_PLAN_CLAMP_REPORT_M)
        flags |= BK_PLAN_CONTACT_REACH;
    else
        inf.contact_reach_m = BK_R(0.0);
    if (inf.swing_clamp_m > BK_PLAN_CLAMP_REPORT_M)
        flags |= BK_PLAN_SWING_CLAMPED;
    else
        inf.swing_clamp_m = BK_R(0.0);
    *count = n;
    if (info != NULL)
        *info = inf;
    return flags;
}
