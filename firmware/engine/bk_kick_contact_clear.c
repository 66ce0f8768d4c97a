/* bk_kick_contact_clear.c - the strike kept off the standing foot (bk_kick_contact_clear.h).
 *
 * Cost (make bench-plan): each check is the whole motion through the engine's stages, so the
 * runs share what they can without changing a bit of any result (bk_swing_clearance_run.h):
 *  - every moved target's check goes on from the first check's run stopped where the contact
 *    phase starts (the frames before do not depend on the contact's points);
 *  - a check stops where the contact phase ends (its gap there is final then: later frames
 *    do not write it) and goes on to the motion's end only where its whole result is used:
 *    the first check when no move is tried or the move is reverted, the last move's check when
 *    its gap is enough (its frames, its floor and the result the planner reports); the floor of
 *    the first check only when the moved one dips below the floor plane. Stopping and going on
 *    later applies the same points: those of the phases after the contact never move. Where a
 *    point of a later phase does not apply (then a check would fail where a stopped run does
 *    not look), every check runs to the end as before. */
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

/* 1 when every point applies to the run's curves (whether one does depends on the point
 * alone, bk_trajectory_apply_dynamic_point): a stopped run that goes on later cannot fail. */
static int points_apply(const bk_swing_clearance_run *r, const bk_dynamic_point *pts, int n)
{
    bk_trajectory tr = r->run;
    int i;
    for (i = 0; i < n; ++i)
        if (bk_trajectory_apply_dynamic_point(&tr, &pts[i]) != 0)
            return 0;
    return 1;
}

/* A run stopped after the contact phase (or ended) to the motion's end; 0 or -1. */
static int finish(bk_swing_clearance_run *r, const bk_dynamic_point *pts, int n)
{
    return bk_swing_clearance_run_until(r, pts, n, -1) == 0 ? 0 : -1;
}

int bk_kick_contact_clear(const bk_robot_model *rm, const bk_motion *m, bk_dynamic_point *pts, int n,
                          int contact, int pos_limb, int rot_limb, bk_real out_sign,
                          bk_kick_contact_pose_fn pose, const void *ctx, bk_real *moved_m,
                          bk_swing_clearance *out)
{
    bk_dynamic_point *p, *r;
    bk_vec3 start, start_rot;
    /* run: the current check; first: the check of the kick as planned (for a revert);
     * at_contact: that check stopped where the contact phase starts */
    bk_swing_clearance_run run, first, at_contact;
    bk_real moved = BK_R(0.0), gap;
    int have_at = 0, stop_end, rc, failed = 0;
    if (moved_m != NULL)
        *moved_m = BK_R(0.0);
    if (rm == NULL || m == NULL || pts == NULL || out == NULL || moved_m == NULL || pose == NULL || n < 0 ||
        contact < 0 || contact >= m->num_phases || contact >= BK_MAX_PHASES ||
        !(out_sign == BK_R(1.0) || out_sign == BK_R(-1.0)))
        return -1;
    rc = bk_swing_clearance_run_motion(&run, rm, m, pts, n);
    /* where the checks stop: after the contact phase (-1: at the end, every check whole) */
    stop_end = rc == 0 && contact + 1 < m->num_phases && points_apply(&run, pts, n) ? contact + 1 : -1;
    if (rc == 0 && contact >= 1)
        rc = bk_swing_clearance_run_until(&run, pts, n, contact);
    if (rc == 1) {
        at_contact = run;
        have_at = 1;
    }
    if (rc >= 0)
        rc = bk_swing_clearance_run_until(&run, pts, n, stop_end);
    if (rc < 0) {
        *out = run.out;
        return -1;
    }
    first = run;
    gap = run.out.phase_gap_m[contact];
    p = find_point(pts, n, contact, pos_limb);
    r = find_point(pts, n, contact, rot_limb);
    if (p == NULL || r == NULL || !(gap < BK_CONTACT_CLEAR_WANT_M) ||
        /* deeper than any move within the bound clears: not tried (no cost) */
        !(gap + BK_CONTACT_CLEAR_MAX_M >= BK_CONTACT_CLEAR_GAP_M)) {
        /* no contact target to move, or clear by the wanted gap already */
        rc = finish(&first, pts, n);
        *out = first.out;
        return rc;
    }
    start = p->target;
    start_rot = r->target;
    /* A gap grows by at most the move (the outline moves by it), so the loop ends as soon as
     * what is left of the bound cannot close what is missing of the gap it must have; beyond
     * that it goes on toward the gap it wants while the bound lasts. The same bound skips the
     * steps whose gap cannot reach the wanted one yet (each check is a whole motion, see the
     * cost above); the step it stops at is the one every step in turn would reach. */
    while (gap < BK_CONTACT_CLEAR_WANT_M && moved < BK_CONTACT_CLEAR_MAX_M &&
           gap + (BK_CONTACT_CLEAR_MAX_M - moved) >= BK_CONTACT_CLEAR_GAP_M) {
        bk_vec3 t = start;
        bk_real yaw = start_rot.z;
        const bk_real at = moved;
        moved = bk_min(BK_CONTACT_CLEAR_MAX_M, moved + BK_CONTACT_CLEAR_STEP_M);
        while (moved < BK_CONTACT_CLEAR_MAX_M &&
               gap + (moved - at) + BK_CONTACT_CLEAR_SKIP_TOL_M < BK_CONTACT_CLEAR_WANT_M)
            moved = bk_min(BK_CONTACT_CLEAR_MAX_M, moved + BK_CONTACT_CLEAR_STEP_M);
        t.y += bk_mul(out_sign, moved);
        pose(ctx, &t, &yaw);
        p->target = t;
        r->target.z = yaw;
        rc = 0;
        if (have_at)
            run = at_contact;
        else
            rc = bk_swing_clearance_run_motion(&run, rm, m, pts, n);
        if (rc == 0)
            rc = bk_swing_clearance_run_until(&run, pts, n, stop_end);
        if (rc < 0) {
            failed = 1; /* points that applied before apply moved: cannot happen; reverted below */
            break;
        }
        gap = run.out.phase_gap_m[contact];
    }
    if (!failed && gap >= BK_CONTACT_CLEAR_GAP_M && finish(&run, pts, n) == 0 && run.out.frames > 0) {
        /* kept, unless the move put the swing sole below the floor plane where the kick as
         * planned was not */
        int keep = run.out.floor_m >= -BK_SWING_CLEARANCE_FLOOR_TOL_M;
        if (!keep) {
            if (finish(&first, pts, n) != 0)
                return -1; /* cannot happen: its points applied */
            keep = !(first.out.floor_m >= -BK_SWING_CLEARANCE_FLOOR_TOL_M);
        }
        if (keep) {
            *out = run.out;
            *moved_m = bk_fabs(bk_mul(out_sign, p->target.y - start.y));
            return 0;
        }
    }
    /* not cleared within the bound: the kick as planned (its touch is its motion's), or one
     * that would dig into the floor */
    p->target = start;
    r->target = start_rot;
    rc = finish(&first, pts, n);
    *out = first.out;
    return rc;
}
