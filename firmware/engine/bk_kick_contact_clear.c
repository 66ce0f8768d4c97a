/* bk_kick_contact_clear.c - the strike kept off the standing foot (bk_kick_contact_clear.h). */
#include "bk_kick_contact_clear.h"

#include <stddef.h>

#include "bk_swing_clearance_run.h"

static bk_dynamic_point *find_point(bk_dynamic_point *pts, int n, int phase, int limb)
{
    int i;
    for (i = 0; i < n; ++i)
        if (pts[i].phase == phase && pts[i].limb == limb)
            return &pts[i];
    return NULL;
}

/* The whole-motion check of the points (bk_swing_clearance_check_motion) into *out; from the
 * saved run *at (stopped where the contact phase's points apply: only they moved) when
 * have_at, else from the start. 0 or -1 as that check. */
static int check(const bk_robot_model *rm, const bk_motion *m, const bk_dynamic_point *pts, int n,
                 const bk_swing_clearance_run *at, int have_at, bk_swing_clearance_run *r,
                 bk_swing_clearance *out)
{
    int rc = 0;
    if (have_at)
        *r = *at;
    else
        rc = bk_swing_clearance_run_motion(r, rm, m, pts, n);
    if (rc == 0)
        rc = bk_swing_clearance_run_until(r, pts, n, -1);
    *out = r->out;
    return rc == 0 ? 0 : -1;
}

int bk_kick_contact_clear(const bk_robot_model *rm, const bk_motion *m, bk_dynamic_point *pts, int n,
                          int contact, int pos_limb, int rot_limb, bk_real out_sign,
                          bk_kick_contact_pose_fn pose, const void *ctx, bk_real *moved_m,
                          bk_swing_clearance *out)
{
    bk_dynamic_point *p, *r;
    bk_vec3 start, start_rot;
    bk_swing_clearance first; /* the check of the kick as planned, for a revert */
    /* That check's run stopped where the contact phase starts: each moved target's check goes
     * on from a copy of it (the frames before do not change: bk_swing_clearance_run.h). */
    bk_swing_clearance_run run, at_contact;
    bk_real moved = BK_R(0.0);
    int floor_ok, have_at, rc;
    if (moved_m != NULL)
        *moved_m = BK_R(0.0);
    if (rm == NULL || m == NULL || pts == NULL || out == NULL || moved_m == NULL || pose == NULL || n < 0 ||
        contact < 0 || contact >= m->num_phases || contact >= BK_MAX_PHASES ||
        !(out_sign == BK_R(1.0) || out_sign == BK_R(-1.0)))
        return -1;
    rc = bk_swing_clearance_run_motion(&run, rm, m, pts, n);
    if (rc == 0)
        rc = bk_swing_clearance_run_until(&run, pts, n, contact >= 1 ? contact : -1);
    have_at = rc == 1;
    if (have_at) {
        at_contact = run;
        rc = bk_swing_clearance_run_until(&run, pts, n, -1);
    }
    *out = run.out;
    if (rc != 0)
        return -1;
    p = find_point(pts, n, contact, pos_limb);
    r = find_point(pts, n, contact, rot_limb);
    if (p == NULL || r == NULL || !(out->phase_gap_m[contact] < BK_CONTACT_CLEAR_WANT_M))
        return 0; /* no contact target to move, or clear by the wanted gap already */
    if (!(out->phase_gap_m[contact] + BK_CONTACT_CLEAR_MAX_M >= BK_CONTACT_CLEAR_GAP_M))
        return 0; /* deeper than any move within the bound clears: not tried (no cost) */
    start = p->target;
    start_rot = r->target;
    first = *out;
    floor_ok = out->floor_m >= -BK_SWING_CLEARANCE_FLOOR_TOL_M;
    /* A gap grows by at most the move (the outline moves by it), so the loop ends as soon as
     * what is left of the bound cannot close what is missing of the gap it must have; beyond
     * that it goes on toward the gap it wants while the bound lasts. The same bound skips the
     * steps whose gap cannot reach the wanted one yet (each check is a whole motion: about
     * 4 M instructions, bench/bench_plan.c); the step it stops at is the one every step in
     * turn would reach. */
    while (out->phase_gap_m[contact] < BK_CONTACT_CLEAR_WANT_M && moved < BK_CONTACT_CLEAR_MAX_M &&
           out->phase_gap_m[contact] + (BK_CONTACT_CLEAR_MAX_M - moved) >= BK_CONTACT_CLEAR_GAP_M) {
        bk_vec3 t = start;
        bk_real yaw = start_rot.z;
        const bk_real at = moved, gap = out->phase_gap_m[contact];
        moved = bk_min(BK_CONTACT_CLEAR_MAX_M, moved + BK_CONTACT_CLEAR_STEP_M);
        while (moved < BK_CONTACT_CLEAR_MAX_M &&
               gap + (moved - at) + BK_CONTACT_CLEAR_SKIP_TOL_M < BK_CONTACT_CLEAR_WANT_M)
            moved = bk_min(BK_CONTACT_CLEAR_MAX_M, moved + BK_CONTACT_CLEAR_STEP_M);
        t.y += bk_mul(out_sign, moved);
        pose(ctx, &t, &yaw);
        p->target = t;
        r->target.z = yaw;
        if (check(rm, m, pts, n, &at_contact, have_at, &run, out) != 0)
            break; /* points that applied before apply moved: cannot happen; reverted below */
    }
    if (!(out->phase_gap_m[contact] >= BK_CONTACT_CLEAR_GAP_M) || out->frames <= 0 ||
        (floor_ok && !(out->floor_m >= -BK_SWING_CLEARANCE_FLOOR_TOL_M))) {
        /* not cleared within the bound: the kick as planned (its touch is its motion's), or one
         * that would dig into the floor */
        p->target = start;
        r->target = start_rot;
        *out = first;
        return 0;
    }
    *moved_m = bk_fabs(bk_mul(out_sign, p->target.y - start.y));
    return 0;
}
