/* bk_lola_output.c - the bridge's output stage and silence policy (bk_lola_output.h). */
#include "bk_lola_output.h"

#include <math.h>
#include <string.h>

#include "bk_robot_model.h"

void bk_lola_output_default_cfg(bk_lola_output_cfg *cfg)
{
    memset(cfg, 0, sizeof *cfg);
    cfg->cycle_s = 0.012;
    cfg->between = BK_LOLA_INTERPOLATE; /* measured: closest to the direct kick (docs/robot.md) */
    cfg->silence_cycles = 8;  /* 96 ms: about 5 firmware frames */
    cfg->hold_cycles = 42;    /* 504 ms */
    cfg->stiffness_rate = 0.5;
    cfg->stiffness_floor = 0.0;
    cfg->stiffness_max = 1.0;
    cfg->speed_scale = 1.0;
    cfg->sit_down = 1;
    cfg->crouch_speed = 0.5;   /* rad/s: knee 0.9 -> 2.0 rad in about 2 s */
    cfg->crouch_settle_s = 0.5;
    cfg->crouch_stiffness = 0.1;
    /* A deep crouch with the torso upright: hip + knee + ankle pitch = 0 keeps the torso
     * parallel to the soles, and the hip ends about 2 cm ahead of the ankle (thigh 100 mm,
     * tibia 102.9 mm: docs/NAO_FACTS.md), over the foot; HipRoll/AnkleRoll 0 puts the centre
     * of mass between the feet. Arms hang forward beside the knees (ShoulderPitch 1.4 rad,
     * elbows bent a little), clear of the thighs. */
    static const float crouch[BK_LOLA_OUT_JOINTS] = {
        0.0f, 0.0f,                                  /* HeadYaw, HeadPitch */
        1.4f, 0.15f, -1.2f, -0.5f, 0.0f,             /* LShoulderPitch, Roll, LElbowYaw, Roll, LWristYaw */
        0.0f,                                        /* HipYawPitch */
        0.0f, -1.05f, 2.1f, -1.18f, 0.0f,            /* LHipRoll, Pitch, LKneePitch, LAnklePitch, Roll */
        0.0f, -1.05f, 2.1f, -1.18f, 0.0f,            /* R leg */
        1.4f, -0.15f, 1.2f, 0.5f, 0.0f,              /* R arm */
        0.0f, 0.0f};                                 /* hands: closed */
    memcpy(cfg->crouch_pose, crouch, sizeof crouch);
    const bk_robot_model *rm = bk_robot_model_by_name("nao_v5");
    for (int j = 0; j < BK_LOLA_OUT_JOINTS; ++j) {
        cfg->joint_min[j] = (float)rm->joint_min[j];
        cfg->joint_max[j] = (float)rm->joint_max[j];
        cfg->joint_max_speed[j] = (float)rm->joint_max_speed[j];
    }
}

void bk_lola_output_init(bk_lola_output *o, const bk_lola_output_cfg *cfg)
{
    memset(o, 0, sizeof *o);
    o->cfg = *cfg;
    o->state = BK_LOLA_OUT_WAITING;
}

void bk_lola_output_restart(bk_lola_output *o)
{
    o->started = 0;
    if (o->state != BK_LOLA_OUT_WAITING)
        o->state = BK_LOLA_OUT_HOLD;  /* until the firmware answers the reconnected robot */
    o->silent_since = o->cycle;
    o->have_prev = 0;
}

void bk_lola_output_command(bk_lola_output *o, const float pos[BK_LOLA_OUT_JOINTS],
                            const float stiff[BK_LOLA_OUT_JOINTS])
{
    if (o->have_cmd) {
        memcpy(o->prev_pos, o->cmd_pos, sizeof o->prev_pos);
        o->prev_cycle = o->cmd_cycle;
        /* Interpolation starts from where the output is, not where the last command was. */
        o->have_prev = o->state == BK_LOLA_OUT_ACTIVE;
    }
    memcpy(o->cmd_pos, pos, sizeof o->cmd_pos);
    memcpy(o->cmd_stiff, stiff, sizeof o->cmd_stiff);
    o->have_cmd = 1;
    o->cmd_cycle = o->cycle;
    o->crouch_done = 0;
    if (o->state != BK_LOLA_OUT_ACTIVE && o->started)
        o->have_prev = 0;
    o->state = BK_LOLA_OUT_ACTIVE;
}

static float clampf(float v, float lo, float hi) { return v < lo ? lo : v > hi ? hi : v; }

/* Leg joints in LoLA order: HipRoll, HipPitch, KneePitch, AnklePitch, AnkleRoll. */
static const int kLeftLeg[5] = {8, 9, 10, 11, 12}, kRightLeg[5] = {13, 14, 15, 16, 17};
#define KNEE_L 10
#define KNEE_R 15
#define LIFTED_KNEE_DIFF 0.15f /* rad: more knee bend than the other leg means lifted */

static void crouch_segment(bk_lola_output *o, const float *to)
{
    double d = 0;
    for (int j = 0; j < BK_LOLA_OUT_JOINTS; ++j) {
        o->crouch_from[j] = o->out_pos[j];
        o->crouch_to[j] = clampf(to[j], o->cfg.joint_min[j], o->cfg.joint_max[j]);
        const double dj = fabs((double)o->crouch_to[j] - (double)o->crouch_from[j]);
        if (dj > d)
            d = dj;
    }
    o->crouch_t0 = o->cycle;
    o->crouch_dur = d / (o->cfg.crouch_speed * o->cfg.cycle_s); /* cycles */
}

/* CROUCH's phases: 0 the lifted leg to the standing leg's angles (skipped when neither is
 * lifted), 1 everything to crouch_pose, 2 settle. */
static void crouch_begin(bk_lola_output *o, int phase)
{
    float to[BK_LOLA_OUT_JOINTS];
    memcpy(to, o->out_pos, sizeof to);
    o->crouch_phase = phase;
    if (phase == 0) {
        const float kl = o->out_pos[KNEE_L], kr = o->out_pos[KNEE_R];
        if (kl - kr > LIFTED_KNEE_DIFF || kr - kl > LIFTED_KNEE_DIFF) {
            /* Both legs at the standing leg's angles: parallel legs of equal length, so the
             * lifted foot comes down flat beside the standing one while the standing leg - and
             * the centre of mass over it - does not move. */
            const int *stand = kl < kr ? kLeftLeg : kRightLeg, *lift = kl < kr ? kRightLeg : kLeftLeg;
            for (int i = 0; i < 5; ++i)
                to[lift[i]] = o->out_pos[stand[i]];
            crouch_segment(o, to);
            return;
        }
        o->crouch_phase = phase = 1;
    }
    if (phase == 1)
        crouch_segment(o, o->cfg.crouch_pose);
    else
        crouch_segment(o, o->out_pos); /* settle: stay */
    if (phase == 2)
        o->crouch_dur = o->cfg.crouch_settle_s / o->cfg.cycle_s;
}

int bk_lola_output_step(bk_lola_output *o, const float *measured_pos, const float *measured_stiff,
                        int cycles, double scale, float pos[BK_LOLA_OUT_JOINTS], float stiff[BK_LOLA_OUT_JOINTS])
{
    const bk_lola_output_cfg *c = &o->cfg;
    if (cycles < 1)
        cycles = 1;
    if (!(scale > 0.0) || scale > 1.0)
        scale = 1.0; /* NaN or out of range: one full cycle */
    if (!o->started) {
        if (!measured_pos || !measured_stiff)
            return -1; /* the robot's pose is unknown: send nothing */
        for (int j = 0; j < BK_LOLA_OUT_JOINTS; ++j)
            if (!isfinite(measured_pos[j]) || !isfinite(measured_stiff[j]))
                return -1;
        for (int j = 0; j < BK_LOLA_OUT_JOINTS; ++j) {
            o->out_pos[j] = clampf(measured_pos[j], c->joint_min[j], c->joint_max[j]);
            o->out_stiff[j] = clampf(measured_stiff[j], 0.0f, 1.0f);
        }
        o->started = 1;
        if (o->state == BK_LOLA_OUT_ACTIVE)
            o->have_prev = 0;
    }
    /* The clock: this answer covers `cycles` LoLA cycles; the timers see all of them, the
     * step limits below one cycle's worth. */
    o->cycle += cycles - 1;

    /* Silence: no new command for silence_cycles. */
    if (o->state == BK_LOLA_OUT_ACTIVE && o->cycle - o->cmd_cycle > c->silence_cycles) {
        o->state = BK_LOLA_OUT_HOLD;
        o->silent_since = o->cycle;
        ++o->silences;
    }
    if (o->state == BK_LOLA_OUT_HOLD && o->cycle - o->silent_since >= c->hold_cycles) {
        if (c->sit_down) {
            o->state = BK_LOLA_OUT_CROUCH;
            crouch_begin(o, 0);
        } else {
            o->state = BK_LOLA_OUT_LOWER;
        }
    }
    if (o->state == BK_LOLA_OUT_CROUCH && (double)(o->cycle - o->crouch_t0) >= o->crouch_dur) {
        /* A phase is over when its time is up and the output has arrived (the step limit may
         * lag the line a little). */
        float err = 0;
        for (int j = 0; j < BK_LOLA_OUT_JOINTS; ++j)
            err = fmaxf(err, fabsf(o->out_pos[j] - o->crouch_to[j]));
        if (err < 1e-4f) {
            if (o->crouch_phase < 2) {
                crouch_begin(o, o->crouch_phase + 1);
            } else {
                o->state = BK_LOLA_OUT_LOWER;
                o->crouch_done = o->cycle;
            }
        }
    }

    float tgt_pos[BK_LOLA_OUT_JOINTS], tgt_stiff[BK_LOLA_OUT_JOINTS];
    for (int j = 0; j < BK_LOLA_OUT_JOINTS; ++j) {
        tgt_pos[j] = o->out_pos[j];
        tgt_stiff[j] = o->out_stiff[j];
    }
    if (o->state == BK_LOLA_OUT_ACTIVE) {
        double alpha = 1.0;
        if (c->between == BK_LOLA_INTERPOLATE && o->have_prev && o->cmd_cycle > o->prev_cycle) {
            /* From the previous command to the newest over the interval between them, reaching
             * the newest one cycle before the next command is due. */
            alpha = (double)(o->cycle - o->cmd_cycle + 1) / (double)(o->cmd_cycle - o->prev_cycle);
            if (alpha > 1.0)
                alpha = 1.0;
        }
        for (int j = 0; j < BK_LOLA_OUT_JOINTS; ++j) {
            tgt_pos[j] = alpha >= 1.0 ? o->cmd_pos[j]
                                      : (float)(o->prev_pos[j] + alpha * (o->cmd_pos[j] - o->prev_pos[j]));
            tgt_stiff[j] = o->cmd_stiff[j];
        }
    } else if (o->state == BK_LOLA_OUT_CROUCH) {
        double a = o->crouch_dur > 0 ? (double)(o->cycle - o->crouch_t0 + 1) / o->crouch_dur : 1.0;
        if (a > 1.0)
            a = 1.0;
        for (int j = 0; j < BK_LOLA_OUT_JOINTS; ++j)
            tgt_pos[j] = (float)(o->crouch_from[j] + a * (o->crouch_to[j] - o->crouch_from[j]));
    } else if (o->state == BK_LOLA_OUT_LOWER) {
        const float floor = (float)(o->crouch_done > 0 ? c->crouch_stiffness : c->stiffness_floor);
        for (int j = 0; j < BK_LOLA_OUT_JOINTS; ++j)
            if (tgt_stiff[j] > floor)
                tgt_stiff[j] = floor;
    }
    /* HOLD and WAITING keep the last output. */

    const float dstiff = (float)(c->stiffness_rate * c->cycle_s * scale);
    for (int j = 0; j < BK_LOLA_OUT_JOINTS; ++j) {
        const float lim = (float)(c->joint_max_speed[j] * c->cycle_s * c->speed_scale * scale);
        float t = clampf(isfinite(tgt_pos[j]) ? tgt_pos[j] : o->out_pos[j], c->joint_min[j], c->joint_max[j]);
        float d = t - o->out_pos[j];
        /* Counted when the cut is real, not float rounding at the limit. */
        if (d > lim * 1.0001f || d < -lim * 1.0001f)
            ++o->limited_steps;
        if (d > lim || d < -lim)
            d = d > 0 ? lim : -lim;
        const float np = clampf(o->out_pos[j] + d, c->joint_min[j], c->joint_max[j]);
        const float step = fabsf(np - o->out_pos[j]);
        if (step > o->max_step)
            o->max_step = step;
        if (lim > 0 && step / lim > o->max_step_ratio)
            o->max_step_ratio = step / lim;
        float ts = clampf(isfinite(tgt_stiff[j]) ? tgt_stiff[j] : o->out_stiff[j], 0.0f, (float)c->stiffness_max);
        float ds = ts - o->out_stiff[j];
        if (ds > dstiff)
            ds = dstiff;
        else if (ds < -dstiff)
            ds = -dstiff;
        const float ns = clampf(o->out_stiff[j] + ds, 0.0f, 1.0f);
        if (fabsf(ns - o->out_stiff[j]) > o->max_stiff_step)
            o->max_stiff_step = fabsf(ns - o->out_stiff[j]);
        o->out_pos[j] = np;
        o->out_stiff[j] = ns;
        pos[j] = np;
        stiff[j] = ns;
    }
    ++o->cycle;
    return 0;
}

void bk_lola_output_lower_now(bk_lola_output *o)
{
    o->state = BK_LOLA_OUT_LOWER;
    o->crouch_done = 0;
    o->cfg.stiffness_floor = 0.0;
}

float bk_lola_output_max_stiffness(const bk_lola_output *o)
{
    float m = 0.0f;
    for (int j = 0; j < BK_LOLA_OUT_JOINTS; ++j)
        if (o->out_stiff[j] > m)
            m = o->out_stiff[j];
    return m;
}

const char *bk_lola_output_state_name(int state)
{
    switch (state) {
    case BK_LOLA_OUT_WAITING: return "waiting";
    case BK_LOLA_OUT_ACTIVE: return "active";
    case BK_LOLA_OUT_HOLD: return "hold";
    case BK_LOLA_OUT_LOWER: return "lower";
    case BK_LOLA_OUT_CROUCH: return "crouch";
    default: return "?";
    }
}
