/* bk_capture_step.c - the capture step (bk_capture_step.h has what and why). */
#include "bk_capture_step.h"

#include <stddef.h>
#include <string.h>

#include "bk_bezier.h"
#include "bk_com_balancer.h"

#define BK_CAPTURE_G_M_S2 BK_R(9.81)
/* The lifted foot catches only within this of beside the standing one (fore / aft), m. */
#define BK_CAPTURE_CATCH_MAX_X_M BK_R(0.02)

void bk_capture_params_default(bk_capture_params *p)
{
    if (p == NULL)
        return;
    p->enabled = 1;
    /* 20 mm beyond the edge: a capture point just outside the sole is still held by the PIDs
     * and the ankle, and the kick's own swing must never make a step (kick_long ships the step
     * on its PIDs: with 10 mm an unpushed kick_long at -30 deg rocked sideways at 0.4 rad/s while
     * its foot came down and stepped after the kick, 1 of 32 SIL straight-band kicks, 0 with
     * 20 mm; its pushes in the wind-up, 44-46 mm out at the trigger, are caught as with 10). */
    p->margin_m = BK_R(0.020);
    /* 2 frames: one noisy or spiking gyro sample does not step. (1 frame lowered the peak tilt
     * of the caught hits by ~1 deg in SIL and caught no more of them.) */
    p->trigger_frames = 2;
    /* The capture point runs away from the sole as e^(t/Tc) (Tc = sqrt(h/g) ~ 0.16 s): over the
     * step its excess grows ~2.5x; aiming at 1 + 1.5 = 2.5x the excess lands the foot under it
     * (the reach limits cut in first for the hard hits). */
    p->lead = BK_R(1.5);
    /* 0.15 s: as fast as the leg follows (the output safety's speed and acceleration limits
     * act on top); SIL: 0.2 s caught the same hits with ~1-3 deg more tilt. */
    p->step_time_s = BK_R(0.15);
    /* 10 mm above the straight path: the foot clears the floor while it moves. */
    p->lift_m = BK_R(0.010);
    /* 1.5 s on both feet before the stand move: the robot settles first. */
    p->hold_s = BK_R(1.5);
    /* 0.6 s back to the sole plane: about one swing of the robot righting itself (0.25 s: the
     * same falls in SIL). */
    p->settle_s = BK_R(0.6);
    /* The floor at landing: the tilt at the trigger plus the gyro's rate over the step. */
    p->land_tilt_share = BK_R(1.0);
    /* 8 cm behind to 2 cm ahead of the standing foot (SIL, hits from the front: 8 cm caught
     * them, 6 cm and 10 cm did not - 10 cm stretches the knee to its end and the leg pushes;
     * steps forward are not made, see step_forward). 9.5 - 18 cm lateral distance of the sole
     * points: the inner sole sides are 38 mm from the sole point, 95 mm leaves 19 mm between the
     * feet; 18 cm is within the hip roll range at the stand height. */
    p->reach_back_m = BK_R(0.08);
    p->reach_front_m = BK_R(0.02);
    p->min_width_m = BK_R(0.095);
    p->max_width_m = BK_R(0.18);
    /* While holding, the body moves half the way over the landed foot, both ways (SIL: without
     * the sideways shift the robot standing on the right foot fell after catching a hit from the
     * right; without the fore / aft one hits from the front fell after the catch). */
    p->shift_x = BK_R(0.5);
    p->shift_y = BK_R(0.5);
    /* ...eased over 1.2 s: the standing leg's joints then move < 0.01 rad per frame (over
     * 0.6 s: up to 0.017). */
    p->shift_s = BK_R(1.2);
    /* 0.35 of the sideways distance (3.3 cm at the 9.5 cm minimum) already while the foot
     * swings (header). SIL, kick_long with the step, pushed at 0.5 kg in its wind-up, seeds
     * 7300-7302: from the front 0 -> 3 of 3 stand with 3-4 cm (1-2 cm: all fell, later; the
     * body moved the other way, -2 cm: fell sooner), from behind (the step on the rebound
     * after the kick) 0 -> 1 of 1. Moving it over in the hold alone, even within 0.1 s of the
     * landing, came too late (all fell). */
    p->step_shift_y = BK_R(0.35);
    /* A sole tilt estimate beyond 0.5 rad (29 deg) is an IMU fault or a fall already past
     * catching: no step. */
    p->max_tilt_rad = BK_R(0.5);
    /* Pushes from behind are held by the PIDs and the ankle (0/6 falls without any step); a
     * step forward made the diagonal hits from behind towards the lifted foot fall (SIL, 315
     * deg with the right foot lifted, 45 deg with the left: the landed foot threw the robot
     * back over the standing foot). */
    p->step_forward = 0;
    /* Behind the one-leg stage: 25 mm beyond the edge, the hip strategy's reach sideways and fore
     * / aft (tools/balance_ceiling.py: 23-26 mm); a push of 10 mm (twice the stage's deadband). */
    p->margin_one_leg_m = BK_R(0.025);
    p->push_min_m = BK_R(0.010);
    /* 25 mm: stand_left's lifted foot (20 mm up) catches the rolls towards it (SIL, toppling
     * masses from 270 deg with the capture step off: 1.0 kg, the 35 mm foot 0.61 kg), and a
     * step there ended the motion for nothing; a kick's foot in its wind-up and strike
     * (30-35 mm) is above it. */
    p->catch_height_m = BK_R(0.025);
    /* A fall outwards over the standing sole's outer side (away from the lifted foot) is out of
     * the lifted foot's reach: it cannot land beyond the standing one (SIL, 0.5 kg rig from 90
     * deg with the right foot lifted: the step put the foot down at min_width_m on the far side,
     * ended the one-leg stage and the robot rolled over the outer edge in 3 of 3). */
    p->step_outward = 0;
    /* The rebound: behind the stage, a capture point beyond the edge opposite to the one the
     * push first carried it over counts only while its excess is not shrinking. A capture
     * point outside the sole runs away (LIPM: d excess / dt = excess / Tc > 0) unless
     * something brings it back; a shrinking one on the rebound is the one-leg controller (and
     * the floor under a sole rolling back flat) winning. SIL, the rig from 45 deg with the left
     * foot lifted: the robot rocked onto its toe, rolled back onto the heel at 1.7 rad/s and
     * the step fired on that rebound, 0.48 s after the hit, with the excess already falling
     * (34 -> 26 mm), in 3 of 3 (the robot stands without it). Not on the first side: there
     * the excess dips while the hip strategy acts and then grows again - from the front (180
     * deg) waiting for the growth made the step 0.2 s late and the robot fell in 3 of 3. The
     * push's direction is where the capture point first moved, not the first edge it crossed:
     * from 45 deg with the right foot lifted it never left the toe, only the heel on the
     * rebound. */
    p->growing_only = 1;
    /* ...and beyond 50 mm (twice margin_one_leg_m): on the rebound the sole rolls back flat
     * from its toe, and the whole-body rate the estimate assumes is the body landing on it (SIL,
     * stand_left with the 10 mm forward COM target, from 45 deg with the right foot lifted: the
     * rebound's excess grew to 40 mm at -2.0 rad/s and the step fired in 3 of 3, though the
     * stage alone holds that push: toppling mass 0.73 kg). */
    p->rebound_margin_m = BK_R(0.050);
    /* ...for 4 frames (80 ms) in a row: the sole slapping back flat from its toe makes a 2-3
     * frame spike of the whole-body rate the estimate assumes (SIL, h20a's stage of c2244d6,
     * the rig from 315 deg with the right foot lifted, seed 7001: -2.6 rad/s for 3 frames, the
     * excess 61 and 63 mm, then 37 mm and back inside; the step fired on the second frame though
     * the robot stands without it, tilt 11.9 deg either way). Real falls grow for longer: from
     * 135 / 225 deg the excess grows for > 10 frames. */
    p->rebound_frames = 4;
    /* ...but a capture point that stays beyond the edge on the rebound for 8 frames (0.16 s, one
     * LIPM time constant; counted beyond half the trigger's margin, so an excess hovering about
     * the margin counts) is a robot resting on that edge, not a slap: it steps (SIL, kick_long
     * pushed from the right in its wind-up, seed 7302: the body rolled back from its outer
     * edge over the inner one, 24-40 mm beyond it for 14 frames, sole roll 0.19 rad, and fell
     * later without the step; seed 7304: 13-30 mm for 15 frames, dipping below 20 mm twice; the
     * slaps and rebounds the PIDs hold from behind and the front stayed beyond 10 mm for at
     * most 5 frames). */
    p->rebound_hold_frames = 8;
    /* The push's direction: the capture point 20 mm from where it rested (twice push_min_m);
     * forgotten after 0.5 s with the capture point 10 mm inside the sole. */
    p->first_m = BK_R(0.020);
    p->quiet_m = BK_R(0.010);
    p->quiet_frames = 25;
    /* Resuming (stand_left): 1.0 s back over the standing foot on both feet, about the
     * motion's own weight shift (stand_left's shift_masses: 0.6 s for 5 cm; the hold's shift is
     * up to 9 cm), then 0.5 s for the foot back up (lift_foot's 0.5 s), 10 mm above the line
     * (as the step) so it leaves the floor at once. */
    p->back_s = BK_R(1.0);
    p->return_s = BK_R(0.5);
    p->return_lift_m = BK_R(0.010);
}

static int bk_in(bk_real v, bk_real lo, bk_real hi)
{
    return v >= lo && v <= hi; /* NaN fails */
}

int bk_capture_params_valid(const bk_capture_params *p)
{
    return p != NULL && (p->enabled == 0 || p->enabled == 1) &&
           bk_in(p->margin_m, BK_R(0.0), BK_R(0.1)) && p->trigger_frames >= 1 &&
           p->trigger_frames <= 50 && bk_in(p->lead, BK_R(0.0), BK_R(10.0)) &&
           bk_in(p->step_time_s, BK_R(0.05), BK_R(2.0)) && bk_in(p->lift_m, BK_R(0.0), BK_R(0.1)) &&
           bk_in(p->hold_s, BK_R(0.0), BK_R(10.0)) && bk_in(p->settle_s, BK_R(0.0), p->hold_s) &&
           bk_in(p->land_tilt_share, BK_R(0.0), BK_R(2.0)) && bk_in(p->reach_back_m, BK_R(0.0), BK_R(0.2)) &&
           bk_in(p->reach_front_m, BK_R(0.0), BK_R(0.2)) && bk_in(p->shift_x, BK_R(0.0), BK_R(1.0)) &&
           bk_in(p->shift_y, BK_R(0.0), BK_R(1.0)) &&
           bk_in(p->shift_s, BK_R(0.05), p->hold_s) && bk_in(p->step_shift_y, BK_R(0.0), BK_R(1.0)) &&
           bk_in(p->min_width_m, BK_R(0.05), BK_R(0.3)) &&
           bk_in(p->max_width_m, p->min_width_m, BK_R(0.3)) &&
           bk_in(p->max_tilt_rad, BK_R(0.0), BK_R(1.5)) &&
           (p->step_forward == 0 || p->step_forward == 1) &&
           bk_in(p->margin_one_leg_m, BK_R(0.0), BK_R(0.1)) && bk_in(p->push_min_m, BK_R(0.0), BK_R(0.1)) &&
           bk_in(p->catch_height_m, BK_R(0.0), BK_R(0.1)) &&
           (p->step_outward == 0 || p->step_outward == 1) &&
           (p->growing_only == 0 || p->growing_only == 1) && bk_in(p->rebound_margin_m, BK_R(0.0), BK_R(0.2)) &&
           p->rebound_frames >= 1 && p->rebound_frames <= 50 &&
           p->rebound_hold_frames >= 0 && p->rebound_hold_frames <= 50 &&
           bk_in(p->quiet_m, BK_R(0.0), BK_R(0.1)) && bk_in(p->first_m, BK_R(0.001), BK_R(0.1)) &&
           p->quiet_frames >= 1 && p->quiet_frames <= 1000 &&
           bk_in(p->back_s, BK_R(0.05), BK_R(5.0)) && bk_in(p->return_s, BK_R(0.05), BK_R(5.0)) &&
           bk_in(p->return_lift_m, BK_R(0.0), BK_R(0.1));
}

void bk_capture_step_init(bk_capture_step *c)
{
    if (c == NULL)
        return;
    memset(c, 0, sizeof *c);
    c->phase = BK_CAPTURE_IDLE;
}

void bk_capture_step_gate(bk_capture_step *c, int gated, bk_real push_m)
{
    if (c == NULL)
        return;
    c->gated = gated != 0;
    c->push_m = bk_is_sane(push_m) ? push_m : BK_R(0.0);
}

void bk_capture_step_reset(bk_capture_step *c)
{
    uint32_t steps;
    int resumes;
    if (c == NULL)
        return;
    steps = c->steps;
    resumes = c->resumes;
    bk_capture_step_init(c);
    c->steps = steps;
    c->resumes = resumes;
}

void bk_capture_step_resume(bk_capture_step *c, int resume)
{
    if (c != NULL)
        c->want_resume = resume != 0;
}

int bk_capture_step_holds_balance(const bk_capture_step *c)
{
    return c != NULL && (c->phase == BK_CAPTURE_STEPPING || c->phase == BK_CAPTURE_HOLDING ||
                         c->phase == BK_CAPTURE_OVER || c->phase == BK_CAPTURE_SHIFTING_BACK);
}

bk_real bk_capture_time_constant(bk_real com_height_m)
{
    return bk_sqrt(bk_div(bk_max(com_height_m, BK_COM_MIN_HEIGHT_M), BK_CAPTURE_G_M_S2));
}

bk_vec3 bk_capture_point(bk_vec3 com_sole, const bk_real tilt[2], bk_vec3 gyro)
{
    bk_real h = bk_max(com_sole.z, BK_COM_MIN_HEIGHT_M);
    bk_real tc = bk_capture_time_constant(h); /* s */
    bk_real x = com_sole.x + bk_mul(h, bk_sin(tilt[1])); /* pitch forward moves the COM +x */
    bk_real y = com_sole.y - bk_mul(h, bk_sin(tilt[0])); /* roll right-side-down moves it -y */
    bk_real vx = bk_mul(h, gyro.y), vy = -bk_mul(h, gyro.x);
    return bk_v3(x + bk_mul(vx, tc), y + bk_mul(vy, tc), BK_R(0.0));
}

/* The sole outline of foot f in its own frame: x in [-back, front], y in [ylo, yhi]. */
static void bk_capture_outline(const bk_robot_model *rm, int f, bk_real *ylo, bk_real *yhi)
{
    if (f == BK_FOOT_LEFT) { /* outer side +y */
        *ylo = -rm->sole_inner;
        *yhi = rm->sole_outer;
    } else {
        *ylo = -rm->sole_outer;
        *yhi = rm->sole_inner;
    }
}

bk_real bk_capture_excess(const bk_robot_model *rm, int stand_foot, bk_vec3 p, bk_vec3 *edge)
{
    bk_real ylo, yhi, ex, ey;
    bk_capture_outline(rm, stand_foot, &ylo, &yhi);
    if (edge != NULL)
        *edge = bk_v3(bk_clamp(p.x, -rm->sole_back, rm->sole_front), bk_clamp(p.y, ylo, yhi),
                      BK_R(0.0));
    ex = bk_max(p.x - rm->sole_front, -rm->sole_back - p.x);
    ey = bk_max(p.y - yhi, ylo - p.y);
    return bk_max(ex, ey);
}

int bk_capture_lifted_catches(const bk_capture_params *p, const bk_robot_model *rm, int stand_foot,
                              const bk_pose *stand_sole, const bk_pose *swing_sole, bk_vec3 cp)
{
    bk_vec3 rel;
    bk_real lo, hi;
    if (p == NULL || rm == NULL || stand_sole == NULL || swing_sole == NULL ||
        !(p->catch_height_m > BK_R(0.0)) || !bk_v3_is_sane(cp))
        return 0;
    /* The lifted sole point in the standing sole's frame (z: height above its plane). */
    rel = bk_m3_tmul_v3(&stand_sole->rot, bk_v3_sub(swing_sole->pos, stand_sole->pos));
    if (!bk_v3_is_sane(rel) || rel.z > p->catch_height_m || rel.z < -p->catch_height_m)
        return 0;
    /* Beside the standing foot only: a kick's foot swinging fore / aft low over the floor does
     * not catch (SIL, kick_long pushed from the left after the strike, foot ~7 cm ahead: the
     * robot fell where the step held it). */
    if (rel.x > BK_CAPTURE_CATCH_MAX_X_M || rel.x < -BK_CAPTURE_CATCH_MAX_X_M)
        return 0;
    /* Fore / aft: inside both soles' range. */
    if (cp.x > bk_min(rm->sole_front, rel.x + rm->sole_front) ||
        cp.x < bk_max(-rm->sole_back, rel.x - rm->sole_back))
        return 0;
    /* Sideways: from the standing sole's far side to the lifted sole's far side. */
    if (stand_foot == BK_FOOT_LEFT) { /* the lifted right foot is on the -y side */
        lo = rel.y - rm->sole_outer;
        hi = rm->sole_outer;
    } else {
        lo = -rm->sole_outer;
        hi = rel.y + rm->sole_outer;
    }
    return cp.y >= lo && cp.y <= hi;
}

bk_vec3 bk_capture_target(const bk_capture_params *p, const bk_robot_model *rm, int stand_foot,
                          bk_vec3 cp, const bk_real tilt[2])
{
    bk_vec3 edge, land;
    bk_real y, z;
    (void)bk_capture_excess(rm, stand_foot, cp, &edge);
    /* The capture point at landing (header), under the new foot's centre. */
    land = bk_v3_add(edge, bk_v3_scale(bk_v3_sub(cp, edge), BK_R(1.0) + p->lead));
    land.x -= BK_FOOT_CENTRE_X_M;
    land.x = bk_clamp(land.x, -p->reach_back_m, p->reach_front_m);
    if (stand_foot == BK_FOOT_LEFT) /* the swing foot is the right one, on the -y side */
        y = bk_clamp(land.y, -p->max_width_m, -p->min_width_m);
    else
        y = bk_clamp(land.y, p->min_width_m, p->max_width_m);
    /* The floor under the target: the sole plane turned back by the tilt about the edge. */
    z = bk_mul(bk_tan(tilt[1]), land.x - edge.x) - bk_mul(bk_tan(tilt[0]), y - edge.y);
    return bk_v3(land.x, y, bk_clamp(z, BK_R(-0.05), BK_R(0.05)));
}

/* The standing sole's tilt on the floor: IMU torso angles minus the angles the command implies
 * for a flat sole (the sole's rpy target, and the hip offsets of the gyro balancer, which turn
 * the torso by -offset). Clamped to +/- max. */
int bk_capture_sole_tilt(bk_vec3 sole_rpy, const bk_real gyro_offset[2], bk_real imu_roll,
                         bk_real imu_pitch, bk_real max_tilt_rad, bk_real tilt[2])
{
    tilt[0] = imu_roll + sole_rpy.x + gyro_offset[0];
    tilt[1] = imu_pitch + sole_rpy.y + gyro_offset[1];
    return bk_fabs(tilt[0]) <= max_tilt_rad && bk_fabs(tilt[1]) <= max_tilt_rad;
}

static int bk_capture_tilt(const bk_capture_params *p, bk_vec3 sole_rpy,
                           const bk_real gyro_offset[2], bk_real imu_roll, bk_real imu_pitch,
                           bk_real tilt[2])
{
    return bk_capture_sole_tilt(sole_rpy, gyro_offset, imu_roll, imu_pitch, p->max_tilt_rad, tilt);
}

int bk_capture_outward(const bk_robot_model *rm, int stand_foot, bk_vec3 cp, bk_real excess_m)
{
    bk_real outer_excess;
    if (rm == NULL || !bk_v3_is_sane(cp) || !bk_is_sane(excess_m))
        return 0;
    /* The outer side is +y for the left foot, -y for the right one. */
    outer_excess = stand_foot == BK_FOOT_LEFT ? cp.y - rm->sole_outer : -rm->sole_outer - cp.y;
    return outer_excess >= excess_m;
}

/* The push's direction (c->first_dir: the unit direction in which the capture point first
 * moved more than first_m away from where it rested) and whether this frame's capture point is
 * beyond the sole on the opposite side (the rebound, 1). The direction is forgotten after
 * quiet_frames frames with the capture point quiet_m inside the sole, when the standing foot
 * changes and after any frame without an estimate (not on one leg, a sensor not good); the rest
 * point follows the quiet capture point (0.1 a frame). */
static int bk_capture_track_push(bk_capture_step *c, const bk_capture_params *p, int sf,
                                 bk_vec3 edge)
{
    bk_vec3 d;
    bk_real n;
    if (c->first_foot != sf || !c->has_rest) {
        c->has_first = 0;
        c->has_rest = 1;
        c->first_foot = sf;
        c->rest_cp = c->cp;
    }
    if (c->has_first && c->excess_m < -p->quiet_m) {
        if (++c->quiet_count >= p->quiet_frames) {
            c->has_first = 0;
            c->rest_cp = c->cp;
        }
    } else {
        c->quiet_count = 0;
    }
    if (!c->has_first) {
        d = bk_v3_sub(c->cp, c->rest_cp);
        d.z = BK_R(0.0);
        n = bk_v3_norm(d);
        if (n > p->first_m) {
            c->first_dir = bk_v3_scale(d, bk_div(BK_R(1.0), n));
            c->has_first = 1;
            c->quiet_count = 0;
        } else {
            c->rest_cp = bk_v3_add(c->rest_cp, bk_v3_scale(d, BK_R(0.1)));
        }
        return 0;
    }
    if (!(c->excess_m > BK_R(0.0)))
        return 0;
    d = bk_v3_sub(c->cp, edge);
    d.z = BK_R(0.0);
    /* Opposite: more than 120 deg from the push's direction. A kick's own swing can set that
     * direction (kick_long's strike carries the capture point 20 mm forward, first_dir +x); a
     * push from the side then leaves the sole at 90 deg to it, which is no rebound (SIL,
     * kick_long pushed from the left after the strike: with "beyond 90 deg" the fall over the
     * lifted foot's side read as a rebound). */
    return bk_mul(d.x, c->first_dir.x) + bk_mul(d.y, c->first_dir.y) <
           -bk_mul(BK_R(0.5), bk_v3_norm(d));
}

int bk_capture_step_check(bk_capture_step *c, const bk_capture_params *p,
                          const bk_robot_model *rm, int stand, int on, int sensors_ok,
                          bk_real imu_roll, bk_real imu_pitch, bk_vec3 gyro, int com_ok,
                          bk_vec3 com_sole, const bk_vec3 limbs[BK_NUM_LIMBS],
                          const bk_pose soles[2], const bk_real gyro_offset[2])
{
    bk_real tilt[2], prev, margin;
    int sf, wf, had_prev, rebound, rests, slow;
    bk_vec3 tgt, up, edge;
    if (c == NULL || p == NULL || rm == NULL || limbs == NULL || soles == NULL ||
        gyro_offset == NULL || c->phase != BK_CAPTURE_IDLE)
        return 0;
    if (!p->enabled || !on || !sensors_ok || !com_ok ||
        (stand != BK_STAND_LEFT && stand != BK_STAND_RIGHT) || !bk_v3_is_sane(com_sole) ||
        !bk_v3_is_sane(gyro) || !bk_is_sane(imu_roll) || !bk_is_sane(imu_pitch)) {
        c->over_frames = 0;
        c->rebound_over = 0;
        c->has_excess = 0; /* no estimate this frame: the next one has nothing to compare */
        c->has_rest = 0;   /* ...and the push's direction starts afresh */
        return 0;
    }
    sf = stand == BK_STAND_LEFT ? BK_FOOT_LEFT : BK_FOOT_RIGHT;
    wf = sf == BK_FOOT_LEFT ? BK_FOOT_RIGHT : BK_FOOT_LEFT;
    if (!bk_capture_tilt(p, limbs[sf == BK_FOOT_LEFT ? BK_LIMB_LEFT_FOOT_ROT
                                                     : BK_LIMB_RIGHT_FOOT_ROT],
                         gyro_offset, imu_roll, imu_pitch, tilt)) {
        c->over_frames = 0; /* not believed (header): no step */
        c->rebound_over = 0;
        c->has_excess = 0;
        c->has_rest = 0;
        return 0;
    }
    c->sole_tilt[0] = tilt[0];
    c->sole_tilt[1] = tilt[1];
    c->cp = bk_capture_point(com_sole, tilt, gyro);
    prev = c->excess_m;
    had_prev = c->has_excess;
    c->excess_m = bk_capture_excess(rm, sf, c->cp, &edge);
    c->has_excess = 1;
    rebound = bk_capture_track_push(c, p, sf, edge);
    margin = c->gated ? p->margin_one_leg_m : p->margin_m;
    c->rebound_over = rebound && c->excess_m > bk_mul(BK_R(0.5), margin) ? c->rebound_over + 1 : 0;
    /* resting on the rebound's edge (bk_capture_params.rebound_hold_frames): no slap */
    rests = p->rebound_hold_frames > 0 && c->rebound_over >= p->rebound_hold_frames;
    /* a rebound judged by the growing-only rule (bk_capture_params.growing_only) */
    slow = p->growing_only && rebound && !rests;
    if (!(c->excess_m > margin) ||
        (c->gated && !(c->push_m > p->push_min_m)) ||
        (c->gated && bk_capture_lifted_catches(p, rm, sf, &soles[sf], &soles[wf], c->cp)) ||
        (slow && (!had_prev || c->excess_m < prev || !(c->excess_m > p->rebound_margin_m))) ||
        (!p->step_outward && bk_capture_outward(rm, sf, c->cp, c->excess_m)) ||
        (!p->step_forward && c->cp.x - rm->sole_front >= c->excess_m)) {
        c->over_frames = 0;
        return 0;
    }
    if (++c->over_frames < (slow && p->rebound_frames > p->trigger_frames ? p->rebound_frames
                                                                          : p->trigger_frames))
        return 0;

    /* Step: from where the swing foot is to the target on the standing sole's floor plane. */
    memcpy(c->held, limbs, sizeof c->held);
    c->stand_foot = sf;
    c->swing_foot = wf;
    /* The floor as it will be at landing: the sole keeps turning at the gyro's rate. */
    c->tilt[0] = tilt[0] + bk_mul(bk_mul(p->land_tilt_share, gyro.x), p->step_time_s);
    c->tilt[1] = tilt[1] + bk_mul(bk_mul(p->land_tilt_share, gyro.y), p->step_time_s);
    c->stand_sole = soles[sf];
    c->target_in_sole = bk_capture_target(p, rm, sf, c->cp, c->tilt);
    tgt = bk_v3_add(soles[sf].pos, bk_m3_mul_v3(&soles[sf].rot, c->target_in_sole));
    up = bk_v3(soles[sf].rot.m[0][2], soles[sf].rot.m[1][2], soles[sf].rot.m[2][2]);
    c->curve[0] = limbs[wf == BK_FOOT_LEFT ? BK_LIMB_LEFT_FOOT_POS : BK_LIMB_RIGHT_FOOT_POS];
    c->curve[1] = bk_v3_add(c->curve[0], bk_v3_scale(up, p->lift_m));
    c->curve[2] = bk_v3_add(tgt, bk_v3_scale(up, p->lift_m));
    c->curve[3] = tgt;
    c->rot_from = limbs[wf == BK_FOOT_LEFT ? BK_LIMB_LEFT_FOOT_ROT : BK_LIMB_RIGHT_FOOT_ROT];
    c->rot_to = limbs[sf == BK_FOOT_LEFT ? BK_LIMB_LEFT_FOOT_ROT : BK_LIMB_RIGHT_FOOT_ROT];
    c->t_s = BK_R(0.0);
    c->phase = BK_CAPTURE_STEPPING;
    c->resume = c->want_resume;
    c->over_frames = 0;
    c->steps++;
    return 1;
}

static bk_real bk_capture_ease(bk_real t_s, bk_real span_s)
{
    bk_real v = span_s > BK_R(0.0) ? bk_clamp(bk_div(t_s, span_s), BK_R(0.0), BK_R(1.0)) : BK_R(1.0);
    return bk_mul(bk_mul(v, v), BK_R(3.0) - bk_mul(BK_R(2.0), v)); /* 3v^2 - 2v^3 */
}

/* Both feet moved by minus the body's shift relative to the torso: `share_x` of the step's
 * fore / aft distance, `share_y` of its lateral one (standing sole axes). */
static void bk_capture_shift_feet(const bk_capture_step *c, bk_real share_x, bk_real share_y,
                                  bk_vec3 limbs[BK_NUM_LIMBS])
{
    bk_vec3 shift = bk_m3_mul_v3(&c->stand_sole.rot,
                                 bk_v3(bk_mul(share_x, c->target_in_sole.x),
                                       bk_mul(share_y, c->target_in_sole.y), BK_R(0.0)));
    limbs[BK_LIMB_LEFT_FOOT_POS] = bk_v3_sub(limbs[BK_LIMB_LEFT_FOOT_POS], shift);
    limbs[BK_LIMB_RIGHT_FOOT_POS] = bk_v3_sub(limbs[BK_LIMB_RIGHT_FOOT_POS], shift);
}

/* On both feet: the landed foot with its height eased back to the sole plane by `down` (0..1)
 * and both feet moved by minus `share` (0..1) of the body's shift over the step; sideways the
 * shift runs from `from_y` (share 0) to shift_y (share 1). */
static void bk_capture_both_feet(const bk_capture_step *c, const bk_capture_params *p,
                                 bk_real down, bk_real share, bk_real from_y,
                                 bk_vec3 limbs[BK_NUM_LIMBS])
{
    int wp = c->swing_foot == BK_FOOT_LEFT ? BK_LIMB_LEFT_FOOT_POS : BK_LIMB_RIGHT_FOOT_POS;
    bk_vec3 t = c->target_in_sole;
    t.z = bk_mul(t.z, BK_R(1.0) - down);
    limbs[wp] = bk_v3_add(c->stand_sole.pos, bk_m3_mul_v3(&c->stand_sole.rot, t));
    /* The body moves over the middle of both feet: both feet move by minus a share of the
     * step relative to the torso (see bk_capture_params_default's shift_x / shift_y). */
    bk_capture_shift_feet(c, bk_mul(p->shift_x, share),
                          from_y + bk_mul(p->shift_y - from_y, share), limbs);
}

int bk_capture_step_sample(bk_capture_step *c, const bk_capture_params *p, bk_real dt_s,
                           bk_vec3 limbs[BK_NUM_LIMBS])
{
    int wp, wr, one_leg;
    bk_real u, s;
    if (c == NULL || p == NULL || limbs == NULL || c->phase == BK_CAPTURE_IDLE)
        return BK_STAND_BOTH;
    if (!(dt_s > BK_R(0.0)) || !bk_is_sane(dt_s))
        dt_s = BK_R(0.0);
    memcpy(limbs, c->held, sizeof c->held);
    wp = c->swing_foot == BK_FOOT_LEFT ? BK_LIMB_LEFT_FOOT_POS : BK_LIMB_RIGHT_FOOT_POS;
    wr = c->swing_foot == BK_FOOT_LEFT ? BK_LIMB_LEFT_FOOT_ROT : BK_LIMB_RIGHT_FOOT_ROT;
    one_leg = c->stand_foot == BK_FOOT_LEFT ? BK_STAND_LEFT : BK_STAND_RIGHT;
    c->t_s += dt_s;
    if (c->phase == BK_CAPTURE_STEPPING && c->t_s >= p->step_time_s) {
        c->t_s -= p->step_time_s;
        c->phase = BK_CAPTURE_HOLDING;
    }
    if (c->phase == BK_CAPTURE_HOLDING && c->t_s >= p->hold_s) {
        if (!c->resume) {
            c->phase = BK_CAPTURE_OVER;
        } else {
            c->t_s -= p->hold_s;
            c->phase = BK_CAPTURE_SHIFTING_BACK;
        }
    }
    if (c->phase == BK_CAPTURE_SHIFTING_BACK && c->t_s >= p->back_s) {
        /* On the standing foot again: the landed foot's path back up to the motion's target
         * of the trigger frame, starting where it stands (on the sole plane, no shift). */
        bk_vec3 up = bk_v3(c->stand_sole.rot.m[0][2], c->stand_sole.rot.m[1][2],
                           c->stand_sole.rot.m[2][2]);
        bk_vec3 t = c->target_in_sole;
        t.z = BK_R(0.0);
        c->t_s -= p->back_s;
        c->phase = BK_CAPTURE_RETURNING;
        c->curve[0] = bk_v3_add(c->stand_sole.pos, bk_m3_mul_v3(&c->stand_sole.rot, t));
        c->curve[1] = bk_v3_add(c->curve[0], bk_v3_scale(up, p->return_lift_m));
        c->curve[3] = c->held[wp];
        c->curve[2] = bk_v3_add(c->curve[3], bk_v3_scale(up, p->return_lift_m));
    }
    if (c->phase == BK_CAPTURE_RETURNING && c->t_s >= p->return_s) {
        /* Back where the motion stopped: its targets exactly (limbs hold them), its clock runs
         * on from the next frame (the engine samples the same point: no joint step). */
        c->resumes++;
        bk_capture_step_reset(c);
        return one_leg;
    }
    switch (c->phase) {
    case BK_CAPTURE_STEPPING:
        u = bk_clamp(bk_div(c->t_s, p->step_time_s), BK_R(0.0), BK_R(1.0));
        s = bk_capture_ease(c->t_s, p->step_time_s);
        limbs[wp] = bk_bezier_eq1_value(c->curve, u);
        limbs[wr] = bk_v3_add(c->rot_from, bk_v3_scale(bk_v3_sub(c->rot_to, c->rot_from), s));
        /* ...while the body already moves over towards it (header: step_shift_y). */
        bk_capture_shift_feet(c, BK_R(0.0), bk_mul(p->step_shift_y, s), limbs);
        return one_leg;
    case BK_CAPTURE_RETURNING:
        u = bk_clamp(bk_div(c->t_s, p->return_s), BK_R(0.0), BK_R(1.0));
        s = bk_capture_ease(c->t_s, p->return_s);
        limbs[wp] = bk_bezier_eq1_value(c->curve, u);
        limbs[wr] = bk_v3_add(c->rot_to, bk_v3_scale(bk_v3_sub(c->rot_from, c->rot_to), s));
        return one_leg;
    case BK_CAPTURE_SHIFTING_BACK:
        /* The hold's shift undone: the body back over the standing foot, the landed foot on
         * the floor where it is. */
        bk_capture_both_feet(c, p, BK_R(1.0),
                             BK_R(1.0) - bk_capture_ease(c->t_s, p->back_s), BK_R(0.0), limbs);
        limbs[wr] = c->rot_to;
        return BK_STAND_BOTH;
    default: /* HOLDING, OVER */
        /* Holding: the landed foot's height eases back to the sole plane (header) while the
         * body moves over the middle (not fore / aft beyond shift_x: after a step backwards
         * the body is behind the standing foot already; moving it further back threw the
         * robot over, SIL hits from 225 deg). */
        bk_capture_both_feet(c, p, bk_capture_ease(c->t_s, p->settle_s),
                             bk_capture_ease(c->t_s, p->shift_s), p->step_shift_y, limbs);
        limbs[wr] = c->rot_to;
        return BK_STAND_BOTH;
    }
}

void bk_capture_step_slow(bk_capture_step *c, bk_real dt_s, bk_real scale)
{
    if (c == NULL || c->phase != BK_CAPTURE_STEPPING || !bk_is_sane(scale) || !bk_is_sane(dt_s))
        return;
    scale = bk_clamp(scale, BK_R(0.0), BK_R(1.0));
    c->t_s = bk_max(BK_R(0.0), c->t_s - bk_mul(dt_s, BK_R(1.0) - scale));
}
