/* bk_swing_clearance.c - whole-motion swing-foot check through the IK'd joints
 * (bk_swing_clearance.h). */
#include "bk_swing_clearance.h"

#include <stddef.h>

#include "bk_swing_clearance_run.h"

/* Signed gap of two rectangles projected on the x-y plane (corners in order): the largest
 * separation along an edge normal of either (< 0: the smallest overlap depth over those
 * normals, which for two convex polygons is the penetration depth). Opposite edges are
 * parallel: two normals per rectangle. */
static bk_real outline_gap(const bk_vec3 a[4], const bk_vec3 b[4])
{
    bk_real best = BK_R(-1000.0);
    int e, i;
    for (e = 0; e < 4; ++e) {
        const bk_vec3 *q = e < 2 ? a : b;
        const int k = e & 1;
        const bk_real ex = q[k + 1].x - q[k].x, ey = q[k + 1].y - q[k].y;
        const bk_real len = bk_sqrt(bk_mul(ex, ex) + bk_mul(ey, ey));
        bk_real nx, ny, amin = BK_R(1000.0), amax = BK_R(-1000.0), bmin = BK_R(1000.0),
                        bmax = BK_R(-1000.0);
        if (!(len > BK_R(1e-4)))
            continue; /* a sole seen edge-on: its other normal decides */
        nx = bk_div(-ey, len);
        ny = bk_div(ex, len);
        for (i = 0; i < 4; ++i) {
            const bk_real pa = bk_mul(a[i].x, nx) + bk_mul(a[i].y, ny);
            const bk_real pb = bk_mul(b[i].x, nx) + bk_mul(b[i].y, ny);
            amin = bk_min(amin, pa);
            amax = bk_max(amax, pa);
            bmin = bk_min(bmin, pb);
            bmax = bk_max(bmax, pb);
        }
        best = bk_max(best, bk_max(bmin - amax, amin - bmax));
    }
    return best;
}

/* Signed distance from the point (px, py) to the convex quad c (corners in order) in the x-y
 * plane: > 0 outside, < 0 inside (minus the depth to its nearest edge). */
static bk_real point_quad_distance(const bk_vec3 c[4], bk_real px, bk_real py)
{
    bk_real inside = BK_R(1000.0), edge = BK_R(1000.0);
    int e, out = 0;
    /* orientation of the quad: the sign of its area */
    const bk_real area = bk_mul(c[1].x - c[0].x, c[2].y - c[0].y) - bk_mul(c[1].y - c[0].y, c[2].x - c[0].x);
    for (e = 0; e < 4; ++e) {
        const bk_vec3 a = c[e], b = c[(e + 1) & 3];
        const bk_real ex = b.x - a.x, ey = b.y - a.y;
        const bk_real len = bk_sqrt(bk_mul(ex, ex) + bk_mul(ey, ey));
        bk_real side, t, dx, dy;
        if (!(len > BK_R(1e-4)))
            continue; /* a sole seen edge-on: its other edges decide */
        /* > 0: the point is on the outer side of this edge */
        side = bk_div(bk_mul(ex, py - a.y) - bk_mul(ey, px - a.x), len);
        if (area > BK_R(0.0))
            side = -side;
        inside = bk_min(inside, -side);
        out |= side > BK_R(0.0);
        /* the distance to the edge as a segment: outside, the nearest of these is the
         * distance to the quad */
        t = bk_clamp(bk_div(bk_mul(px - a.x, ex) + bk_mul(py - a.y, ey), bk_mul(len, len)), BK_R(0.0),
                     BK_R(1.0));
        dx = px - (a.x + bk_mul(t, ex));
        dy = py - (a.y + bk_mul(t, ey));
        edge = bk_min(edge, bk_sqrt(bk_mul(dx, dx) + bk_mul(dy, dy)));
    }
    return out ? edge : -inside;
}

void bk_swing_clearance_pose(const bk_robot_model *rm, int swing_foot, const bk_pose *sw,
                             const bk_pose *st, bk_real tilt_rad, bk_swing_clearance_sample *out)
{
    const int sf = swing_foot == BK_FOOT_LEFT ? BK_FOOT_RIGHT : BK_FOOT_LEFT;
    const bk_vec3 hip_r = bk_v3(BK_R(0.0), sf == BK_FOOT_LEFT ? rm->hip_offset_y : -rm->hip_offset_y, BK_R(0.0));
    const bk_vec3 hip = bk_m3_tmul_v3(&st->rot, bk_v3_sub(hip_r, st->pos));
    bk_vec3 cs[4], cw[4];
    bk_real low = BK_R(1000.0), drop = BK_R(0.0), shrink;
    int k;
    bk_fk_sole_corners(rm, sf, st, st, cs);
    bk_fk_sole_corners(rm, swing_foot, sw, st, cw);
    for (k = 0; k < 4; ++k) {
        bk_real r = BK_R(0.0);
        if (tilt_rad > BK_R(0.0)) {
            /* A rotation by tilt about the standing hip moves the corner by at most tilt
             * times its distance from the hip: sideways by the height part, down by the
             * horizontal part. */
            const bk_real dx = cw[k].x - hip.x, dy = cw[k].y - hip.y;
            r = bk_sqrt(bk_mul(dx, dx) + bk_mul(dy, dy));
        }
        low = bk_min(low, cw[k].z - bk_mul(tilt_rad, r));
        drop = bk_max(drop, hip.z - cw[k].z);
    }
    shrink = bk_mul(tilt_rad, drop);
    out->low_m = low;
    out->outline_m = outline_gap(cs, cw) - shrink;
    /* The standing foot's body: its outline up to BK_SWING_CLEARANCE_PASS_OVER_M (body top plus
     * margin). Two convex solids are apart when some axis separates them: the outlines' normals
     * (outline_m) or the vertical (the swing sole above that height): the larger separation. */
    out->foot_m = bk_max(out->outline_m, low - BK_SWING_CLEARANCE_PASS_OVER_M);
    /* The standing leg above the ankle: no height passes over it. */
    out->leg_m = point_quad_distance(cw, BK_R(0.0), BK_R(0.0)) - BK_SWING_CLEARANCE_LEG_RADIUS_M - shrink;
    out->gap_m = bk_min(out->foot_m, out->leg_m);
}

/* The check in one run (bk_swing_clearance_run.h); ball_s (may be NULL): the ball centre in
 * the standing sole's frame (it stands on the ground, so it is fixed there), its gap to the
 * swing sole's outline measured in the one-leg frames of the phases before ball_until. */
static int check_run(const bk_robot_model *rm, const bk_trajectory *tr, const bk_dynamic_point *pts,
                     int n, int kicking_foot, bk_real dt_s, bk_real tilt_rad, const bk_vec3 *ball_s,
                     int ball_until, bk_swing_clearance *out)
{
    bk_swing_clearance_run r;
    int rc;
    if (out == NULL)
        return -1;
    rc = bk_swing_clearance_run_start(&r, rm, tr, pts, n, kicking_foot, dt_s, tilt_rad, ball_s, ball_until);
    if (rc == 0)
        rc = bk_swing_clearance_run_until(&r, pts, n, -1);
    *out = r.out;
    return rc == 0 ? 0 : -1;
}

int bk_swing_clearance_check(const bk_robot_model *rm, const bk_trajectory *tr,
                             const bk_dynamic_point *pts, int n, int kicking_foot, bk_real dt_s,
                             bk_real tilt_rad, bk_swing_clearance *out)
{
    return check_run(rm, tr, pts, n, kicking_foot, dt_s, tilt_rad, NULL, 0, out);
}

/* The kicking foot's position point of phase k, -1 none. */
static int point_of(const bk_dynamic_point *pts, int n, int limb, int k)
{
    int i;
    for (i = 0; i < n; ++i)
        if (pts[i].phase == k && pts[i].limb == limb)
            return i;
    return -1;
}

int bk_swing_clearance_fix(const bk_robot_model *rm, const bk_motion *m, bk_dynamic_point *pts,
                           int n, bk_real min_gap_m, bk_real tilt_rad, const bk_vec3 *ball,
                           bk_real *moved_m, bk_swing_clearance *out)
{
    bk_vec3 ball_s, last_d = {BK_R(0.0), BK_R(0.0), BK_R(0.0)};
    bk_real ball_keep = BK_R(1.0);
    bk_trajectory tr;
    bk_vec3 start[BK_NUM_LIMBS];
    bk_real shift[BK_MAX_PHASES], moved[BK_MAX_PHASES];
    int up[BK_MAX_PHASES];
    int kf, kpos, spos, contact = -1, k, iter, last_p = -1;
    if (moved_m != NULL)
        *moved_m = BK_R(0.0);
    if (out == NULL)
        return -1;
    bk_swing_clearance_reset(out);
    if (rm == NULL || m == NULL || pts == NULL || n < 0 || !bk_motion_valid(m) ||
        !(min_gap_m > BK_R(-0.1) && min_gap_m < BK_R(0.1)))
        return -1;
    kf = m->kicking_foot;
    kpos = kf == BK_FOOT_LEFT ? BK_LIMB_LEFT_FOOT_POS : BK_LIMB_RIGHT_FOOT_POS;
    spos = kf == BK_FOOT_LEFT ? BK_LIMB_RIGHT_FOOT_POS : BK_LIMB_LEFT_FOOT_POS;
    for (k = 0; k < m->num_phases; ++k) {
        shift[k] = moved[k] = BK_R(0.0);
        up[k] = 0;
        if ((m->phases[k].dynamic_limbs >> kpos) & 1)
            contact = k;
    }
    for (k = 0; k < BK_NUM_LIMBS; ++k)
        start[k] = m->phases[m->num_phases - 1].p3[k];
    if (bk_trajectory_init(&tr, m, start) != 0)
        return -1;
    if (ball != NULL) {
        /* The ball in the standing sole's frame of the reference pose (it lies on the ground,
         * and so does that sole while the swing foot is up). */
        const bk_vec3 *ref = m->phases[m->num_phases - 1].p3;
        const bk_mat3 r = bk_m3_from_rpy(ref[spos == BK_LIMB_LEFT_FOOT_POS ? BK_LIMB_LEFT_FOOT_ROT
                                                                         : BK_LIMB_RIGHT_FOOT_ROT]);
        ball_s = bk_m3_tmul_v3(&r, bk_v3_sub(*ball, ref[spos]));
    }
    for (iter = 0; iter < BK_SWING_CLEARANCE_ROUNDS; ++iter) {
        bk_real worst = min_gap_m;
        int p = -1;
        if (check_run(rm, &tr, pts, n, kf, BK_SWING_CLEARANCE_DT_S, tilt_rad,
                      ball != NULL ? &ball_s : NULL, contact, out) != 0)
            return -1;
        if (iter == 0)
            /* The wind-ups keep off the ball (the planner's step 7): no move may bring the
             * path before the contact nearer to it than that, or than the ball radius plus
             * 1 cm, whichever is less. */
            ball_keep = bk_min(out->ball_gap_m, BK_SWING_CLEARANCE_BALL_KEEP_M);
        if (last_p >= 0 && out->ball_gap_m < ball_keep - BK_SWING_CLEARANCE_BALL_TOL_M) {
            /* That move swept the ball: taken back; that point rises instead from now on (and
             * when rising sweeps it too, it moves no more). (SIL, right foot -45 deg, a ball 13
             * mm inward of the region's centre: the outward-moved lift swept it 10 cm back and
             * the robot fell.) */
            const int ph = pts[last_p].phase;
            pts[last_p].target = bk_v3_sub(pts[last_p].target, last_d);
            moved[ph] = bk_max(BK_R(0.0), moved[ph] - bk_v3_norm(last_d));
            if (up[ph])
                shift[ph] = BK_SWING_CLEARANCE_MAX_SHIFT_M;
            up[ph] = 1; /* it rises from now on, over the standing foot, not towards the ball */
            last_p = -1;
            continue;
        }
        last_p = -1;
        /* The phase with the smallest gap below min_gap_m that a point can still widen: the
         * point nearer in time to where the gap is smallest (the one that ends the phase for
         * the second half, the one it starts from for the first), else the other. */
        for (k = 0; k < m->num_phases; ++k) {
            int j, o, cand = -1;
            const int late = out->phase_gap_at[k] >= BK_R(0.5);
            if (!(out->phase_gap_m[k] < worst))
                continue;
            for (o = 0; o < 2 && cand < 0; ++o) {
                const int i = point_of(pts, n, kpos, j = (late == (o == 0)) ? k : k - 1);
                if (j >= 0 && i >= 0 && j != contact && shift[j] < BK_SWING_CLEARANCE_MAX_SHIFT_M - BK_R(1e-4))
                    cand = i;
            }
            if (cand >= 0) {
                worst = out->phase_gap_m[k];
                p = cand;
            }
        }
        if (p < 0)
            break;
        {
            /* As far as the gap is short (the end of a curve follows its end point one to one,
             * its middle less: the next round adds what is still missing), at least the small
             * step, at most the large one and the point's bound. */
            const bk_real step = bk_min(bk_clamp(min_gap_m - worst + BK_SWING_CLEARANCE_STEP_M,
                                                 BK_SWING_CLEARANCE_STEP_M, BK_SWING_CLEARANCE_STEP_MAX_M),
                                        BK_SWING_CLEARANCE_MAX_SHIFT_M - shift[pts[p].phase]);
            /* Away from the standing foot: along the ground line from its sole point in that
             * phase (as authored) to the swing point. */
            const bk_vec3 sp = m->phases[pts[p].phase].p3[spos];
            const bk_real dx = pts[p].target.x - sp.x, dy = pts[p].target.y - sp.y;
            const bk_real len = bk_sqrt(bk_mul(dx, dx) + bk_mul(dy, dy));
            last_d = bk_v3(BK_R(0.0), BK_R(0.0), BK_R(0.0));
            if (pts[p].phase > contact || up[pts[p].phase]) {
                /* After the contact: up, towards the pass-over height. (Sideways too made the
                 * set-down wider, and the COM balancer's tilt then added 0.0102-0.015 rad per
                 * frame to the standing hip pitch at -90 deg: test_engine_continuity.c.) */
                last_d.z = step;
            } else if (len > BK_R(1e-3)) {
                last_d.x = bk_mul(step, bk_div(dx, len));
                last_d.y = bk_mul(step, bk_div(dy, len));
            }
            pts[p].target = bk_v3_add(pts[p].target, last_d);
            shift[pts[p].phase] += step;
            moved[pts[p].phase] += step;
            last_p = p;
        }
    }
    if (moved_m != NULL)
        for (k = 0; k < m->num_phases; ++k)
            *moved_m = bk_max(*moved_m, moved[k]);
    if (last_p >= 0) {
        /* The rounds ran out after a move: *out for the final points, the move kept only if
         * it kept off the ball. */
        if (check_run(rm, &tr, pts, n, kf, BK_SWING_CLEARANCE_DT_S, tilt_rad,
                      ball != NULL ? &ball_s : NULL, contact, out) != 0)
            return -1;
        if (out->ball_gap_m < ball_keep - BK_SWING_CLEARANCE_BALL_TOL_M) {
            pts[last_p].target = bk_v3_sub(pts[last_p].target, last_d);
            moved[pts[last_p].phase] = bk_max(BK_R(0.0), moved[pts[last_p].phase] - bk_v3_norm(last_d));
            if (check_run(rm, &tr, pts, n, kf, BK_SWING_CLEARANCE_DT_S, tilt_rad,
                          ball != NULL ? &ball_s : NULL, contact, out) != 0)
                return -1;
        }
    }
    /* min_gap_m is the room aimed at; touching (an overlap) or digging in is refused. */
    return out->gap_m < BK_R(0.0) || out->floor_m < -BK_SWING_CLEARANCE_FLOOR_TOL_M ? 1 : 0;
}

int bk_swing_clearance_check_motion(const bk_robot_model *rm, const bk_motion *m,
                                    const bk_dynamic_point *pts, int n, bk_swing_clearance *out)
{
    bk_swing_clearance_run r;
    int rc;
    if (out == NULL)
        return -1;
    rc = bk_swing_clearance_run_motion(&r, rm, m, pts, n);
    if (rc == 0)
        rc = bk_swing_clearance_run_until(&r, pts, n, -1);
    *out = r.out;
    return rc == 0 ? 0 : -1;
}
