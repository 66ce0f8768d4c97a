/* bk_kick_follow.c - the wind-up's share of the ball offset (bk_kick_follow.h). */
#include "bk_kick_follow.h"

/* o with its part along the line (cos, sin)(theta_rad) times forward_gain beyond the centre,
 * back_gain nearer; across in full. */
static bk_vec3 scale_along_cs(bk_vec3 o, bk_real ux, bk_real uy, bk_real forward_gain, bk_real back_gain)
{
    const bk_real along = bk_mul(o.x, ux) + bk_mul(o.y, uy);
    const bk_real across = bk_mul(o.y, ux) - bk_mul(o.x, uy); /* + to the line's left */
    const bk_real a = bk_mul(along > BK_R(0.0) ? forward_gain : back_gain, along);
    return bk_v3(bk_mul(a, ux) - bk_mul(across, uy), bk_mul(a, uy) + bk_mul(across, ux), BK_R(0.0));
}

static bk_vec3 scale_along(bk_vec3 o, bk_real theta_rad, bk_real forward_gain, bk_real back_gain)
{
    return scale_along_cs(o, bk_cos(theta_rad), bk_sin(theta_rad), forward_gain, back_gain);
}

bk_vec3 bk_kick_follow_windup(bk_vec3 o, bk_real theta_rad)
{
    return scale_along(o, theta_rad, BK_FOLLOW_WINDUP_FORWARD_GAIN, BK_FOLLOW_WINDUP_BACK_GAIN);
}

bk_vec3 bk_kick_follow_windup_reach(bk_vec3 o, bk_real theta_rad, bk_real lost_m)
{
    const bk_real ux = bk_cos(theta_rad), uy = bk_sin(theta_rad);
    const bk_vec3 w = bk_kick_follow_windup(o, theta_rad);
    const bk_real along = bk_mul(w.x, ux) + bk_mul(w.y, uy);
    bk_real cut;
    if (!(along > BK_R(0.0)) || !(lost_m > BK_R(0.0)))
        return w;
    cut = bk_min(lost_m, along); /* never behind the centre's wind-up */
    return bk_v3(w.x - bk_mul(cut, ux), w.y - bk_mul(cut, uy), BK_R(0.0));
}

bk_vec3 bk_kick_follow_contact(bk_vec3 o, bk_real theta_rad)
{
    return scale_along(o, theta_rad, BK_R(1.0), BK_FOLLOW_CONTACT_BACK_GAIN);
}

bk_vec3 bk_kick_follow_contact_cs(bk_vec3 o, bk_real cos_theta, bk_real sin_theta)
{
    return scale_along_cs(o, cos_theta, sin_theta, BK_R(1.0), BK_FOLLOW_CONTACT_BACK_GAIN);
}
