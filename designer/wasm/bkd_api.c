/* bkd_api.c - the kick designer's WebAssembly entry points (mk/designer.mk builds this file
 * with the engine and the motion loader into build/designer/site/bezkick.{js,wasm}).
 *
 * Thin glue only: every number the page shows comes from the firmware's own functions -
 * bk_motion_file_parse (validation, the same messages as `bezkick-motion check`),
 * bk_trajectory_* (curves, equation 6 joins, dynamic points), bk_kick_plan (region and
 * refusals), bk_leg_ik / bk_arm_ik (joint angles, the same calls as `bezkick-motion sample
 * --joints`, firmware/cli/bk_cli_joints.c) and bk_fk (the link origins the 3D view draws).
 * Results go back to JavaScript as one JSON text per call (JSON numbers, %.9g: a float
 * prints exactly).
 *
 * State: one caller-owned bkd_ctx (bkd_create / bkd_destroy) holding the parsed motion and
 * the output text, so no globals. Outside the pure engine (like the loader), so malloc and
 * snprintf are fine here. tests/unit/test_designer_api.c runs the same file natively (under
 * ASan/UBSan and as a 32-bit build). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef __EMSCRIPTEN__
#include <emscripten/emscripten.h>
#else /* the native build of tests/unit/test_designer_api.c (ASan, 32-bit) */
#define EMSCRIPTEN_KEEPALIVE
#endif

#include "bk_kick_planner.h"
#include "bk_kinematics.h"
#include "bk_motion_loader.h"
#include "bk_trajectory.h"
#include "bk_version.h"

#define BKD_MAX_FRAMES 2000 /* 40 s at 20 ms: far above any motion (16 phases of <= 10 s are
                               capped by the sample period the page asks for) */
#define BKD_GRID_MAX 4096   /* region grid cells per call */

typedef struct {
    char *buf; /* output JSON text */
    size_t len, cap;
    int oom;
    bk_motion_file file; /* the last parsed motion */
    bk_motion run;       /* as it runs (mirrored or not) */
    bk_trajectory authored, bent;
    char err[512];
} bkd_ctx;

/* ------------------------------------------------------------------ output text */

static void out_reset(bkd_ctx *c)
{
    c->len = 0;
    c->oom = 0;
    if (c->buf != NULL)
        c->buf[0] = '\0';
}

static void out_printf(bkd_ctx *c, const char *fmt, ...)
{
    va_list ap;
    int n;
    if (c->oom)
        return;
    for (;;) {
        size_t room = c->cap - c->len;
        va_start(ap, fmt);
        n = vsnprintf(c->buf != NULL ? c->buf + c->len : NULL, room, fmt, ap);
        va_end(ap);
        if (n < 0) {
            c->oom = 1;
            return;
        }
        if ((size_t)n < room) {
            c->len += (size_t)n;
            return;
        }
        {
            size_t cap = c->cap == 0 ? 65536 : c->cap * 2;
            char *b;
            while (cap - c->len <= (size_t)n)
                cap *= 2;
            b = realloc(c->buf, cap);
            if (b == NULL) {
                c->oom = 1;
                return;
            }
            c->buf = b;
            c->cap = cap;
        }
    }
}

/* A JSON string literal (the loader allows only UTF-8 text; control characters escaped). */
static void out_str(bkd_ctx *c, const char *s)
{
    out_printf(c, "\"");
    for (; *s != '\0'; ++s) {
        const unsigned char ch = (unsigned char)*s;
        if (ch == '"' || ch == '\\')
            out_printf(c, "\\%c", ch);
        else if (ch < 0x20)
            out_printf(c, "\\u%04x", ch);
        else
            out_printf(c, "%c", ch);
    }
    out_printf(c, "\"");
}

static void out_num(bkd_ctx *c, double v)
{
    if (isfinite(v))
        out_printf(c, "%.9g", v);
    else
        out_printf(c, "null");
}

static void out_vec(bkd_ctx *c, bk_vec3 v)
{
    out_printf(c, "[");
    out_num(c, (double)v.x);
    out_printf(c, ",");
    out_num(c, (double)v.y);
    out_printf(c, ",");
    out_num(c, (double)v.z);
    out_printf(c, "]");
}

static const char *finish(bkd_ctx *c)
{
    if (c->oom || c->buf == NULL)
        return "{\"error\":\"designer: out of memory\"}";
    return c->buf;
}

static const char *out_error(bkd_ctx *c, const char *msg)
{
    out_reset(c);
    out_printf(c, "{\"error\":");
    out_str(c, msg);
    out_printf(c, "}");
    return finish(c);
}

/* ------------------------------------------------------------------ parsing */

/* Parse into a scratch copy first: a bad text leaves the context's motion as it was. */
static int parse_motion(bkd_ctx *c, const char *json, int mirror)
{
    bk_motion_file *mf = malloc(sizeof *mf);
    if (mf == NULL) {
        snprintf(c->err, sizeof c->err, "designer: out of memory");
        return -1;
    }
    if (json == NULL || bk_motion_file_parse("<designer>", json, strlen(json), mf, c->err,
                                             sizeof c->err) != 0) {
        if (json == NULL)
            snprintf(c->err, sizeof c->err, "designer: no motion text");
        free(mf);
        return -1;
    }
    c->file = *mf;
    free(mf);
    if (mirror)
        bk_motion_mirror(&c->run, &c->file.motion);
    else
        c->run = c->file.motion;
    return 0;
}

/* ------------------------------------------------------------------ API */

EMSCRIPTEN_KEEPALIVE bkd_ctx *bkd_create(void)
{
    return calloc(1, sizeof(bkd_ctx));
}

EMSCRIPTEN_KEEPALIVE void bkd_destroy(bkd_ctx *c)
{
    if (c == NULL)
        return;
    free(c->buf);
    free(c);
}

EMSCRIPTEN_KEEPALIVE const char *bkd_version(void)
{
    return BEZKICK_VERSION;
}

/* {"ok": "<summary as bezkick-motion check prints it>"} or {"error": "<loader message>"}. */
EMSCRIPTEN_KEEPALIVE const char *bkd_validate(bkd_ctx *c, const char *json)
{
    if (c == NULL)
        return "{\"error\":\"designer: no context\"}";
    if (parse_motion(c, json, 0) != 0)
        return out_error(c, c->err);
    out_reset(c);
    snprintf(c->err, sizeof c->err, "ok (%s, %d phases, %.3f s)", c->file.motion.name,
             c->file.motion.num_phases, (double)bk_motion_duration(&c->file.motion));
    out_printf(c, "{\"ok\":");
    out_str(c, c->err);
    out_printf(c, "}");
    return finish(c);
}

/* Largest difference between the engine's bk_motion_mirror(a) and b over every control
 * point, duration, stand case, dynamic bit, the kicking foot and the nominal ball (the
 * page's own mirror of the file text is checked against the engine's with this). -1 when a
 * text does not parse, 1e9 when the phase count, foot, stand cases or dynamic curves differ. */
EMSCRIPTEN_KEEPALIVE double bkd_mirror_difference(bkd_ctx *c, const char *a, const char *b)
{
    /* Parsed into scratch copies: the context's motion (for bkd_region_grid) stays. */
    bk_motion_file *fa = malloc(sizeof *fa), *fb = malloc(sizeof *fb);
    bk_motion ma, mb;
    double d = -1.0;
    int i, l;
    if (c == NULL || a == NULL || b == NULL || fa == NULL || fb == NULL ||
        bk_motion_file_parse("<a>", a, strlen(a), fa, c->err, sizeof c->err) != 0 ||
        bk_motion_file_parse("<b>", b, strlen(b), fb, c->err, sizeof c->err) != 0)
        goto done;
    bk_motion_mirror(&ma, &fa->motion);
    mb = fb->motion;
    d = 1e9;
    if (ma.num_phases != mb.num_phases || ma.kicking_foot != mb.kicking_foot)
        goto done;
    d = 0.0;
    d = fmax(d, fabs((double)(ma.nominal_ball.x - mb.nominal_ball.x)));
    d = fmax(d, fabs((double)(ma.nominal_ball.y - mb.nominal_ball.y)));
    d = fmax(d, fabs((double)(ma.nominal_ball.z - mb.nominal_ball.z)));
    for (i = 0; i < ma.num_phases; ++i) {
        const bk_phase *pa = &ma.phases[i], *pb = &mb.phases[i];
        if (pa->stand != pb->stand || pa->dynamic_limbs != pb->dynamic_limbs) {
            d = 1e9;
            goto done;
        }
        d = fmax(d, fabs((double)(pa->duration_s - pb->duration_s)));
        for (l = 0; l < BK_NUM_LIMBS; ++l) {
            d = fmax(d, fabs((double)(pa->p2[l].x - pb->p2[l].x)));
            d = fmax(d, fabs((double)(pa->p2[l].y - pb->p2[l].y)));
            d = fmax(d, fabs((double)(pa->p2[l].z - pb->p2[l].z)));
            d = fmax(d, fabs((double)(pa->p3[l].x - pb->p3[l].x)));
            d = fmax(d, fabs((double)(pa->p3[l].y - pb->p3[l].y)));
            d = fmax(d, fabs((double)(pa->p3[l].z - pb->p3[l].z)));
        }
    }
done:
    free(fa);
    free(fb);
    return d;
}

static void out_control_points(bkd_ctx *c, const bk_trajectory *tr)
{
    int i, l, k;
    out_printf(c, "[");
    for (i = 0; i < tr->num_phases; ++i) {
        out_printf(c, "%s[", i ? "," : "");
        for (l = 0; l < BK_NUM_LIMBS; ++l) {
            bk_vec3 p[4];
            bk_trajectory_control_points(tr, i, l, p);
            out_printf(c, "%s[", l ? "," : "");
            for (k = 0; k < 4; ++k) {
                out_printf(c, "%s", k ? "," : "");
                out_vec(c, p[k]);
            }
            out_printf(c, "]");
        }
        out_printf(c, "]");
    }
    out_printf(c, "]");
}

static void out_robot(bkd_ctx *c, const bk_robot_model *rm)
{
    int j;
    out_printf(c, "{\"name\":");
    out_str(c, rm->name);
    out_printf(c, ",\"joint_names\":[");
    for (j = 0; j < BK_NUM_JOINTS; ++j) {
        out_printf(c, "%s", j ? "," : "");
        out_str(c, bk_joint_name(j));
    }
    out_printf(c, "],\"joint_min\":[");
    for (j = 0; j < BK_NUM_JOINTS; ++j) {
        out_printf(c, "%s", j ? "," : "");
        out_num(c, (double)rm->joint_min[j]);
    }
    out_printf(c, "],\"joint_max\":[");
    for (j = 0; j < BK_NUM_JOINTS; ++j) {
        out_printf(c, "%s", j ? "," : "");
        out_num(c, (double)rm->joint_max[j]);
    }
    out_printf(c, "],\"joint_max_speed\":[");
    for (j = 0; j < BK_NUM_JOINTS; ++j) {
        out_printf(c, "%s", j ? "," : "");
        out_num(c, (double)rm->joint_max_speed[j]);
    }
    out_printf(c, "],\"sole\":[%.9g,%.9g,%.9g,%.9g],\"foot_height\":%.9g}", (double)rm->sole_front,
               (double)rm->sole_back, (double)rm->sole_inner, (double)rm->sole_outer,
               (double)rm->foot_height);
}

/* The kick region for one direction, as `bezkick-motion region` computes it. */
static void out_region(bkd_ctx *c, const bk_robot_model *rm, double dir)
{
    bk_dynamic_point pts[BK_MAX_DYNAMIC_POINTS];
    bk_kick_plan_info info;
    int n = 0, flags;
    memset(&info, 0, sizeof info);
    flags = bk_kick_plan(rm, &c->run, c->run.nominal_ball, (bk_real)dir, pts, &n, &info);
    if (!(flags & BK_PLAN_BAD_INPUT) && info.refusal != BK_PLAN_REFUSE_DIRECTION &&
        info.refusal != BK_PLAN_REFUSE_STANDING_FOOT)
        flags = bk_kick_plan(rm, &c->run, info.kick_position, (bk_real)dir, pts, &n, &info);
    if ((flags & BK_PLAN_BAD_INPUT) ||
        ((flags & BK_PLAN_REFUSED) && (info.refusal == BK_PLAN_REFUSE_DIRECTION ||
                                       info.refusal == BK_PLAN_REFUSE_STANDING_FOOT))) {
        out_printf(c, "{\"refused\":");
        out_str(c, (flags & BK_PLAN_BAD_INPUT) ? "motion has no kick to plan"
                                               : bk_kick_plan_refusal_text(info.refusal));
        out_printf(c, "}");
        return;
    }
    out_printf(c, "{\"kick_position\":");
    out_vec(c, info.kick_position);
    out_printf(c, ",\"stand_yaw\":%.9g,\"back\":%.9g,\"forward\":%.9g,\"side\":%.9g}",
               (double)info.stand_yaw_rad, (double)info.back_m, (double)BK_PLAN_REGION_FORWARD_M,
               (double)BK_PLAN_REGION_SIDE_M);
}

/* One frame's joints exactly as bk_cli_joints_row computes them. */
static void frame_joints(const bk_robot_model *rm, const bk_vec3 pos[BK_NUM_LIMBS], int stand,
                         bk_real q[BK_NUM_JOINTS], bk_ik_report *rep)
{
    bk_pose sole[2];
    memset(q, 0, sizeof(bk_real) * BK_NUM_JOINTS);
    memset(rep, 0, sizeof *rep);
    sole[BK_FOOT_LEFT].pos = pos[BK_LIMB_LEFT_FOOT_POS];
    sole[BK_FOOT_LEFT].rot = bk_m3_from_rpy(pos[BK_LIMB_LEFT_FOOT_ROT]);
    sole[BK_FOOT_RIGHT].pos = pos[BK_LIMB_RIGHT_FOOT_POS];
    sole[BK_FOOT_RIGHT].rot = bk_m3_from_rpy(pos[BK_LIMB_RIGHT_FOOT_ROT]);
    bk_leg_ik(rm, &sole[BK_FOOT_LEFT], &sole[BK_FOOT_RIGHT],
              stand == BK_STAND_RIGHT ? BK_FOOT_RIGHT : BK_FOOT_LEFT, q, rep);
    bk_arm_ik(rm, BK_FOOT_LEFT, pos[BK_LIMB_LEFT_HAND_POS], q, rep);
    bk_arm_ik(rm, BK_FOOT_RIGHT, pos[BK_LIMB_RIGHT_HAND_POS], q, rep);
}

/* Everything the page draws for one motion text:
 *   json        the motion file text (parsed by the firmware's loader)
 *   mirror      1: run it for the other foot (bk_motion_mirror, as `sample --foot left`)
 *   use_ball    1: plan dynamic points for ball (robot frame, m) and direction (rad)
 *   dt          sample period, s (0.02 = the engine's frame)
 *   robot       model name (nao_v5, nao_v4, nao_v33)
 * Returns {"error": msg} or {"motion", "phases", "robot", "region", "plan", "cp_authored",
 * "cp", "frames": [{"t", "phase", "pos"[6], "q"[25], "ik"[4], "yaw_res", "links"[25],
 * "sole"[2], "hand"[2], "com"}], "authored_pos": [[t, pos[6]], ...] (only when bent)}. Frames sample the bent curves when the ball was accepted,
 * else the authored ones, from the reference pose (the end of the last phase), every dt plus
 * the exact end, as `bezkick-motion sample` does. */
EMSCRIPTEN_KEEPALIVE const char *bkd_evaluate(bkd_ctx *c, const char *json, int mirror,
                                              int use_ball, double bx, double by, double bz,
                                              double dir_rad, double dt, const char *robot)
{
    const bk_robot_model *rm = bk_robot_model_by_name(robot != NULL ? robot : "nao_v5");
    bk_robot_model origins; /* link COMs at the frame origins: bk_fk then returns the origins */
    bk_dynamic_point pts[BK_MAX_DYNAMIC_POINTS];
    bk_kick_plan_info info;
    int n = 0, flags = 0, i, l, bent = 0;
    double start_t = 0.0, total;
    long rows, r;
    if (c == NULL)
        return "{\"error\":\"designer: no context\"}";
    if (rm == NULL)
        return out_error(c, "designer: unknown robot model (nao_v5, nao_v4, nao_v33)");
    if (!(dt >= 1e-3 && dt <= 1.0))
        return out_error(c, "designer: sample period must be within [0.001, 1] s");
    if (use_ball && !(isfinite(bx) && isfinite(by) && isfinite(bz) && isfinite(dir_rad)))
        return out_error(c, "designer: ball and direction must be finite numbers");
    if (parse_motion(c, json, mirror) != 0)
        return out_error(c, c->err);
    if (bk_trajectory_init(&c->authored, &c->run, c->run.phases[c->run.num_phases - 1].p3) != 0)
        return out_error(c, "designer: cannot start the trajectory");
    c->bent = c->authored;
    memset(&info, 0, sizeof info);
    if (use_ball) {
        int k;
        flags = bk_kick_plan(rm, &c->run, bk_v3((bk_real)bx, (bk_real)by, (bk_real)bz),
                             (bk_real)dir_rad, pts, &n, &info);
        if (!(flags & (BK_PLAN_BAD_INPUT | BK_PLAN_REFUSED))) {
            bent = 1;
            for (k = 0; k < n; ++k)
                if (bk_trajectory_apply_dynamic_point(&c->bent, &pts[k]) != 0)
                    return out_error(c, "designer: a dynamic point was rejected");
        }
    }

    out_reset(c);
    out_printf(c, "{\"version\":");
    out_str(c, BEZKICK_VERSION);
    out_printf(c, ",\"motion\":{\"name\":");
    out_str(c, c->run.name);
    out_printf(c, ",\"description\":");
    out_str(c, c->file.description);
    out_printf(c, ",\"kicking_foot\":\"%s\",\"duration\":%.9g,\"nominal_ball\":",
               c->run.kicking_foot == BK_FOOT_LEFT ? "left" : "right",
               (double)bk_motion_duration(&c->run));
    out_vec(c, c->run.nominal_ball);
    out_printf(c, "},\"phases\":[");
    for (i = 0; i < c->run.num_phases; ++i) {
        const bk_phase *ph = &c->run.phases[i];
        int first = 1;
        out_printf(c, "%s{\"name\":", i ? "," : "");
        out_str(c, ph->name);
        out_printf(c, ",\"description\":");
        out_str(c, c->file.phase_description[i]);
        out_printf(c, ",\"duration\":%.9g,\"start\":%.9g,\"stand\":\"%s\",\"dynamic\":[",
                   (double)ph->duration_s, start_t, bk_stand_case_name(ph->stand));
        for (l = 0; l < BK_NUM_LIMBS; ++l)
            if (ph->dynamic_limbs & (1u << l)) {
                out_printf(c, "%s", first ? "" : ",");
                out_str(c, bk_limb_name(l));
                first = 0;
            }
        out_printf(c, "]}");
        start_t += (double)ph->duration_s;
    }
    out_printf(c, "],\"robot\":");
    out_robot(c, rm);
    out_printf(c, ",\"region\":");
    out_region(c, rm, use_ball ? dir_rad : 0.0);
    out_printf(c, ",\"plan\":");
    if (!use_ball) {
        out_printf(c, "null");
    } else {
        out_printf(c, "{\"flags\":%d,\"bad_input\":%d,\"refused\":%d,\"ball_clamped\":%d,"
                      "\"swing_clamped\":%d,\"refusal\":%d,\"refusal_text\":",
                   flags, !!(flags & BK_PLAN_BAD_INPUT), !!(flags & BK_PLAN_REFUSED),
                   !!(flags & BK_PLAN_BALL_CLAMPED), !!(flags & BK_PLAN_SWING_CLAMPED), info.refusal);
        out_str(c, (flags & BK_PLAN_BAD_INPUT) ? "the planner rejected the ball or direction"
                                                : bk_kick_plan_refusal_text(info.refusal));
        out_printf(c, ",\"kick_position\":");
        out_vec(c, info.kick_position);
        out_printf(c, ",\"along\":%.9g,\"side\":%.9g,\"back\":%.9g,\"stand_yaw\":%.9g,"
                      "\"foot_yaw\":%.9g,\"swing_fraction\":%.9g,\"ball_clamp\":%.9g,"
                      "\"swing_clamp\":%.9g,\"points\":[",
                   (double)info.along_m, (double)info.side_m, (double)info.back_m,
                   (double)info.stand_yaw_rad, (double)info.foot_yaw_rad,
                   (double)info.swing_fraction, (double)info.ball_clamp_m,
                   (double)info.swing_clamp_m);
        for (i = 0; bent && i < n; ++i) {
            out_printf(c, "%s{\"phase\":%d,\"limb\":", i ? "," : "", pts[i].phase);
            out_str(c, bk_limb_name(pts[i].limb));
            out_printf(c, ",\"target\":");
            out_vec(c, pts[i].target);
            out_printf(c, ",\"direction\":%.9g}", (double)pts[i].direction_rad);
        }
        out_printf(c, "]}");
    }
    out_printf(c, ",\"cp_authored\":");
    out_control_points(c, &c->authored);
    out_printf(c, ",\"cp\":");
    out_control_points(c, &c->bent);

    origins = *rm;
    memset(origins.link_com, 0, sizeof origins.link_com);
    total = (double)bk_trajectory_duration(&c->bent);
    rows = (long)floor(total / dt + 1e-9) + 1;
    if (rows > BKD_MAX_FRAMES)
        return out_error(c, "designer: too many frames for this sample period");
    out_printf(c, ",\"frames\":[");
    for (r = 0; r <= rows; ++r) {
        bk_vec3 pos[BK_NUM_LIMBS];
        bk_real q[BK_NUM_JOINTS];
        bk_ik_report rep;
        bk_fk_result fk, com;
        double t = (double)r * dt;
        int phase, j, f;
        if (r == rows) { /* the exact end unless the grid hit it (bezkick_motion.c) */
            if (total - (double)(rows - 1) * dt <= 1e-6)
                break;
            t = total;
        }
        phase = bk_trajectory_sample(&c->bent, (bk_real)t, pos, NULL);
        frame_joints(rm, pos, c->run.phases[phase].stand, q, &rep);
        bk_fk(&origins, q, &fk);
        bk_fk(rm, q, &com);
        out_printf(c, "%s{\"t\":%.9g,\"phase\":%d,\"pos\":[", r ? "," : "", t, phase);
        for (l = 0; l < BK_NUM_LIMBS; ++l) {
            out_printf(c, "%s", l ? "," : "");
            out_vec(c, pos[l]);
        }
        out_printf(c, "],\"q\":[");
        for (j = 0; j < BK_NUM_JOINTS; ++j) {
            out_printf(c, "%s", j ? "," : "");
            out_num(c, (double)q[j]);
        }
        out_printf(c, "],\"ik\":[%d,%d,%d,%d],\"yaw_res\":%.9g,\"links\":[", rep.flags[0],
                   rep.flags[1], rep.flags[2], rep.flags[3], (double)rep.yaw_residual_rad);
        for (j = 0; j < BK_NUM_LINKS; ++j) {
            out_printf(c, "%s", j ? "," : "");
            out_vec(c, fk.link_com[j]);
        }
        out_printf(c, "],\"sole\":[");
        for (f = 0; f < 2; ++f) {
            int a;
            out_printf(c, "%s{\"pos\":", f ? "," : "");
            out_vec(c, fk.sole[f].pos);
            out_printf(c, ",\"rot\":[");
            for (a = 0; a < 3; ++a) {
                out_printf(c, "%s", a ? "," : "");
                out_vec(c, bk_v3(fk.sole[f].rot.m[a][0], fk.sole[f].rot.m[a][1], fk.sole[f].rot.m[a][2]));
            }
            out_printf(c, "]}");
        }
        out_printf(c, "],\"hand\":[");
        out_vec(c, fk.hand[0]);
        out_printf(c, ",");
        out_vec(c, fk.hand[1]);
        out_printf(c, "],\"com\":");
        out_vec(c, com.com);
        out_printf(c, "}");
    }
    out_printf(c, "]");
    /* The authored curves under the bent ones (the page draws both), every dt. */
    out_printf(c, ",\"authored_pos\":[");
    for (r = 0; bent && r < rows; ++r) {
        bk_vec3 pos[BK_NUM_LIMBS];
        bk_trajectory_sample(&c->authored, (bk_real)((double)r * dt), pos, NULL);
        out_printf(c, "%s[%.9g", r ? "," : "", (double)r * dt);
        for (l = 0; l < BK_NUM_LIMBS; ++l) {
            out_printf(c, ",");
            out_vec(c, pos[l]);
        }
        out_printf(c, "]");
    }
    out_printf(c, "]}");
    return finish(c);
}

/* The planner's verdict for a grid of balls (robot frame, z fixed) for one direction: one
 * bk_plan_refusal code per cell (0 = accepted, -1 = bad input), row by row (y outer, x
 * inner), for the page's region map. {"error"} or {"codes": [...], "texts": [...]}. The
 * motion is the one of the last bkd_evaluate / bkd_validate call (mirror as there). */
EMSCRIPTEN_KEEPALIVE const char *bkd_region_grid(bkd_ctx *c, double x0, double x1, int nx,
                                                 double y0, double y1, int ny, double z,
                                                 double dir_rad, const char *robot)
{
    const bk_robot_model *rm = bk_robot_model_by_name(robot != NULL ? robot : "nao_v5");
    int ix, iy, code;
    if (c == NULL)
        return "{\"error\":\"designer: no context\"}";
    if (rm == NULL)
        return out_error(c, "designer: unknown robot model");
    if (nx < 2 || ny < 2 || (long)nx * ny > BKD_GRID_MAX || !isfinite(x0) || !isfinite(x1) ||
        !isfinite(y0) || !isfinite(y1) || !isfinite(z) || !isfinite(dir_rad))
        return out_error(c, "designer: bad region grid");
    if (!bk_motion_valid(&c->run))
        return out_error(c, "designer: no motion evaluated yet");
    out_reset(c);
    out_printf(c, "{\"codes\":[");
    for (iy = 0; iy < ny; ++iy)
        for (ix = 0; ix < nx; ++ix) {
            bk_dynamic_point pts[BK_MAX_DYNAMIC_POINTS];
            bk_kick_plan_info info;
            int n = 0;
            const double x = x0 + (x1 - x0) * ix / (nx - 1), y = y0 + (y1 - y0) * iy / (ny - 1);
            const int flags = bk_kick_plan(rm, &c->run, bk_v3((bk_real)x, (bk_real)y, (bk_real)z),
                                           (bk_real)dir_rad, pts, &n, &info);
            code = (flags & BK_PLAN_BAD_INPUT) ? -1 : (flags & BK_PLAN_REFUSED) ? info.refusal : 0;
            out_printf(c, "%s%d", (ix || iy) ? "," : "", code);
        }
    out_printf(c, "],\"texts\":[");
    for (code = 0; code <= BK_PLAN_REFUSE_STANDING_FOOT; ++code) {
        out_printf(c, "%s", code ? "," : "");
        out_str(c, bk_kick_plan_refusal_text(code));
    }
    out_printf(c, "]}");
    return finish(c);
}
