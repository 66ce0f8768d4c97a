/* bk_sensor_health.c - per-sensor fault handling (rules and reasons: bk_sensor_health.h). */
#include "bk_sensor_health.h"

#include <stddef.h>

/* The band of bk_sense_imu as (|a| / 50 m/s^2)^2 (the header's bounds). */
#define BK_SENSE_ACCEL_LOW_SQ ((BK_SENSE_ACCEL_LOW_M_S2 / 50.0) * (BK_SENSE_ACCEL_LOW_M_S2 / 50.0))
#define BK_SENSE_ACCEL_HIGH_SQ ((BK_SENSE_ACCEL_HIGH_M_S2 / 50.0) * (BK_SENSE_ACCEL_HIGH_M_S2 / 50.0))

void bk_sensor_health_init(bk_sensor_health *h, const bk_real q0[BK_NUM_JOINTS])
{
    int j;
    if (h == NULL)
        return;
    for (j = 0; j < BK_NUM_JOINTS; ++j) {
        bk_real v = q0 != NULL && bk_is_sane(q0[j]) ? q0[j] : BK_R(0.0);
        h->joints[j] = h->com_joints[j] = h->filtered[j] = h->last_raw[j] = v;
        h->raw_age[j] = 1;
    }
    h->joint_known = 0;
    h->joint_bad = 0;
    h->gyro = h->gyro_prev_raw = bk_v3(BK_R(0.0), BK_R(0.0), BK_R(0.0));
    h->gyro_have_prev = 0;
    h->gyro_same_frames = 0;
    h->gyro_bad_frames_left = 0;
    h->gyro_ok = 0;
    h->have_frame = 0;
    h->accel_over_frames = h->accel_odd_frames = 0;
    h->impact_frames = 0;
    h->last_frame_time_s = BK_R(0.0);
    h->joint_fault_frames = h->joint_deviation_frames = h->gyro_fault_frames = 0;
    h->imu_fault_frames = h->fsr_fault_frames = h->no_frame_frames = 0;
}

static int bk_abs_le(bk_real v, bk_real lim)
{
    return bk_fabs(v) <= lim; /* NaN fails */
}

/* Distance of v from the interval spanned by the recent commands of joint j. */
static bk_real bk_cmd_distance(const bk_real cmd_hist[][BK_NUM_JOINTS], int n, int j, bk_real v)
{
    bk_real lo = cmd_hist[0][j], hi = cmd_hist[0][j];
    int k;
    for (k = 1; k < n; ++k) {
        lo = bk_min(lo, cmd_hist[k][j]);
        hi = bk_max(hi, cmd_hist[k][j]);
    }
    return v < lo ? lo - v : (v > hi ? v - hi : BK_R(0.0));
}

/* Robot-clock time since the last frame beyond this step's dt (the frames lost in between;
 * issue 22: 20 % packet loss raised JOINT_FAULT with no encoder fault), 0..
 * BK_SENSE_JUMP_MAX_GAP_S. The step's dt is bounded by the runtime to one robot cycle, so
 * it does not say how long the joints had to move. A clock that went back, or the first frame:
 * nothing added. */
static bk_real bk_sense_lost_time_s(const bk_sensor_health *h, const bk_sensor_frame *s,
                                    bk_real dt_s)
{
    bk_real gap;
    if (!h->have_frame)
        return BK_R(0.0);
    gap = s->time_s - h->last_frame_time_s - dt_s;
    if (!(gap > BK_R(0.0)))
        return BK_R(0.0);
    return gap < BK_SENSE_JUMP_MAX_GAP_S ? gap : BK_SENSE_JUMP_MAX_GAP_S;
}

/* 1 when every joint passes every rule of bk_sense_joints at once: known, plausible, its step
 * within the jump floor (BK_SENSE_JUMP_MIN_RAD: below every jump bound) and within the
 * deviation of the newest command (n > 0). The same comparisons as the per-joint rules, joined
 * without branches so the compiler can test several joints per instruction. */
static int bk_sense_joints_all_pass(const bk_sensor_health *h, const bk_robot_model *rm,
                                    const bk_sensor_frame *s, const bk_real cmd0[BK_NUM_JOINTS])
{
    int j, ok = h->joint_known == (((uint32_t)1 << BK_NUM_JOINTS) - 1u);
    for (j = 0; j < BK_NUM_JOINTS; ++j) {
        const bk_real v = s->joints[j];
        ok &= (v >= rm->joint_min[j] - BK_SENSE_JOINT_MARGIN_RAD) & (v <= rm->joint_max[j] + BK_SENSE_JOINT_MARGIN_RAD) &
              bk_abs_le(v - h->last_raw[j], BK_SENSE_JUMP_MIN_RAD) & bk_abs_le(v - cmd0[j], BK_SENSE_DEVIATION_RAD);
    }
    return ok;
}

static uint32_t bk_sense_joints(bk_sensor_health *h, const bk_robot_model *rm,
                                const bk_sensor_frame *s, const bk_real cmd_hist[][BK_NUM_JOINTS],
                                int n, bk_real dt_s)
{
    const bk_real lost_s = bk_sense_lost_time_s(h, s, dt_s);
    uint32_t faults = 0;
    bk_real a = bk_div(dt_s, dt_s + BK_SENSE_FILTER_TAU_S);
    int j;
    h->joint_bad = 0;
    if (n > 0 && bk_sense_joints_all_pass(h, rm, s, cmd_hist[0])) {
        /* The common frame (issue 25: ~40 instructions a joint in the loop below): what that
         * loop does for a joint that passes, for all of them (the same values, bit for bit:
         * each joint's filter step is the same expression; known and bad stay as they are;
         * tests/unit/test_sensor_joints.c). */
        for (j = 0; j < BK_NUM_JOINTS; ++j) {
            const bk_real v = s->joints[j];
            h->last_raw[j] = v;
            h->raw_age[j] = 1;
            h->joints[j] = v;
            h->filtered[j] += bk_mul(a, v - h->filtered[j]);
            h->com_joints[j] = v;
        }
        return 0;
    }
    for (j = 0; j < BK_NUM_JOINTS; ++j) {
        bk_real v = s->joints[j];
        uint32_t bit = (uint32_t)1 << j;
        int plausible = v >= rm->joint_min[j] - BK_SENSE_JOINT_MARGIN_RAD &&
                        v <= rm->joint_max[j] + BK_SENSE_JOINT_MARGIN_RAD;
        /* The jump bound is at least BK_SENSE_JUMP_MIN_RAD: a step within it is no jump, and
         * the bound itself (4 products) is only formed for a larger one (issue 25; the same
         * verdict for every finite dt). */
        if (plausible && (h->joint_known & bit) && !bk_abs_le(v - h->last_raw[j], BK_SENSE_JUMP_MIN_RAD) &&
            !bk_abs_le(v - h->last_raw[j],
                       bk_max(BK_SENSE_JUMP_MIN_RAD,
                              bk_mul(bk_mul(BK_SENSE_JUMP_SPEED_FACTOR, rm->joint_max_speed[j]),
                                     bk_mul(dt_s, bk_from_int(h->raw_age[j])) + lost_s)))) {
            /* A jump: the new value is remembered (the next frame's jump test starts from it),
             * but not used; if it stays, the deviation rule takes over. */
            h->last_raw[j] = v;
            h->raw_age[j] = 0;
            plausible = 0;
        }
        if (!plausible) {
            if (h->raw_age[j] < 50)
                h->raw_age[j]++;
            faults |= BK_SENSE_JOINT_FAULT;
            h->joint_bad |= bit;
            if (n > 0)
                h->joints[j] = cmd_hist[0][j];
            h->com_joints[j] = h->joints[j];
            continue;
        }
        h->last_raw[j] = v;
        h->raw_age[j] = 1;
        if (!(h->joint_known & bit))
            h->filtered[j] = v;
        h->joint_known |= bit;
        h->joints[j] = v;
        h->filtered[j] += bk_mul(a, v - h->filtered[j]);
        /* (within the deviation of the newest command: no need to look at the others) */
        if (n > 0 && !bk_abs_le(v - cmd_hist[0][j], BK_SENSE_DEVIATION_RAD) &&
            bk_cmd_distance(cmd_hist, n, j, v) > BK_SENSE_DEVIATION_RAD) {
            faults |= BK_SENSE_JOINT_DEVIATION;
            h->joint_bad |= bit;
            h->com_joints[j] = cmd_hist[0][j];
        } else {
            h->com_joints[j] = v;
        }
    }
    return faults;
}

static uint32_t bk_sense_gyro(bk_sensor_health *h, bk_vec3 g)
{
    int bad = !bk_abs_le(g.x, BK_SENSE_GYRO_MAX_RAD_S) || !bk_abs_le(g.y, BK_SENSE_GYRO_MAX_RAD_S) ||
              !bk_abs_le(g.z, BK_SENSE_GYRO_MAX_RAD_S);
    if (!bad && h->gyro_have_prev) {
        bk_vec3 d = bk_v3_sub(g, h->gyro_prev_raw);
        if (!bk_abs_le(d.x, BK_SENSE_GYRO_JUMP_RAD_S) || !bk_abs_le(d.y, BK_SENSE_GYRO_JUMP_RAD_S))
            bad = 1;
        if (g.x == h->gyro_prev_raw.x && g.y == h->gyro_prev_raw.y && g.z == h->gyro_prev_raw.z &&
            (g.x != BK_R(0.0) || g.y != BK_R(0.0) || g.z != BK_R(0.0)))
            h->gyro_same_frames++;
        else
            h->gyro_same_frames = 0;
        if (h->gyro_same_frames >= BK_SENSE_GYRO_STUCK_FRAMES)
            bad = 1;
    }
    if (bk_abs_le(g.x, BK_SENSE_GYRO_MAX_RAD_S) && bk_abs_le(g.y, BK_SENSE_GYRO_MAX_RAD_S) &&
        bk_abs_le(g.z, BK_SENSE_GYRO_MAX_RAD_S)) {
        h->gyro_prev_raw = g;
        h->gyro_have_prev = 1;
    }
    if (bad) {
        h->gyro_bad_frames_left = BK_SENSE_GYRO_RECOVER_FRAMES;
        h->gyro_ok = 0;
        return BK_SENSE_GYRO_FAULT;
    }
    if (h->gyro_bad_frames_left > 0) {
        h->gyro_bad_frames_left--;
        h->gyro_ok = 0;
        return BK_SENSE_GYRO_RECOVERING;
    }
    h->gyro = g;
    h->gyro_ok = 1;
    return 0;
}

/* The IMU rule (header): impact vs fault. Returns IMU_FAULT, IMPACT or 0. */
static uint32_t bk_sense_imu(bk_sensor_health *h, const bk_sensor_frame *s)
{
    const bk_vec3 a = s->accel;
    bk_real n2;
    int over;
    if (!bk_abs_le(a.x, BK_SENSE_ACCEL_ABSURD_M_S2) || !bk_abs_le(a.y, BK_SENSE_ACCEL_ABSURD_M_S2) ||
        !bk_abs_le(a.z, BK_SENSE_ACCEL_ABSURD_M_S2) ||
        !bk_abs_le(s->torso_roll, BK_SENSE_TILT_MAX_RAD) ||
        !bk_abs_le(s->torso_pitch, BK_SENSE_TILT_MAX_RAD)) {
        /* Not finite or absurd: the counters start afresh when the values come back. */
        h->accel_over_frames = h->accel_odd_frames = 0;
        return BK_SENSE_IMU_FAULT;
    }
    over = !bk_abs_le(a.x, BK_SENSE_ACCEL_MAX_M_S2) || !bk_abs_le(a.y, BK_SENSE_ACCEL_MAX_M_S2) ||
           !bk_abs_le(a.z, BK_SENSE_ACCEL_MAX_M_S2);
    h->accel_over_frames = over ? (h->accel_over_frames < 1000 ? h->accel_over_frames + 1 : 1000) : 0;
    /* The squared magnitude of a / 50 against the squared band: no sqrt, and no overflow in
     * the fixed-point build (3 * (2000 / 50)^2 = 4800 < 32768). */
    {
        const bk_real k = BK_R(0.02);
        bk_real ax = bk_mul(a.x, k), ay = bk_mul(a.y, k), az = bk_mul(a.z, k);
        n2 = bk_mul(ax, ax) + bk_mul(ay, ay) + bk_mul(az, az);
    }
    if (n2 < BK_R(BK_SENSE_ACCEL_LOW_SQ) || n2 > BK_R(BK_SENSE_ACCEL_HIGH_SQ))
        h->accel_odd_frames = h->accel_odd_frames < 1000 ? h->accel_odd_frames + 1 : 1000;
    else
        h->accel_odd_frames = 0;
    if (h->accel_over_frames > BK_SENSE_IMPACT_FRAMES ||
        h->accel_odd_frames >= BK_SENSE_ACCEL_ODD_FRAMES)
        return BK_SENSE_IMU_FAULT;
    return over ? BK_SENSE_IMPACT : 0;
}

uint32_t bk_sensor_health_update(bk_sensor_health *h, const bk_robot_model *rm,
                                 const bk_sensor_frame *s,
                                 const bk_real cmd_hist[][BK_NUM_JOINTS], int n, bk_real dt_s)
{
    uint32_t faults;
    int j;
    if (h == NULL || rm == NULL)
        return BK_SENSE_NO_FRAME;
    if (s == NULL || !bk_is_sane(s->time_s)) {
        for (j = 0; j < BK_NUM_JOINTS; ++j)
            if (h->raw_age[j] < 50)
                h->raw_age[j]++;
        h->no_frame_frames++;
        h->gyro_ok = 0;
        return BK_SENSE_NO_FRAME;
    }
    if (cmd_hist == NULL)
        n = 0;
    faults = bk_sense_joints(h, rm, s, cmd_hist, n, dt_s);
    faults |= bk_sense_gyro(h, s->gyro);
    h->have_frame = 1;
    h->last_frame_time_s = s->time_s;
    faults |= bk_sense_imu(h, s);
    for (j = 0; j < 8; ++j)
        if (!(s->fsr[j] >= BK_SENSE_FSR_MIN_KG && s->fsr[j] <= BK_SENSE_FSR_MAX_KG))
            faults |= BK_SENSE_FSR_FAULT;
    if (faults & BK_SENSE_JOINT_FAULT)
        h->joint_fault_frames++;
    if (faults & BK_SENSE_JOINT_DEVIATION)
        h->joint_deviation_frames++;
    if (faults & (BK_SENSE_GYRO_FAULT | BK_SENSE_GYRO_RECOVERING))
        h->gyro_fault_frames++;
    if (faults & BK_SENSE_IMU_FAULT)
        h->imu_fault_frames++;
    if (faults & BK_SENSE_FSR_FAULT)
        h->fsr_fault_frames++;
    if (faults & BK_SENSE_IMPACT)
        h->impact_frames++;
    return faults;
}

void bk_sensor_health_start_pose(const bk_sensor_health *h, const bk_real *last_cmd,
                                 bk_real q[BK_NUM_JOINTS])
{
    int j;
    for (j = 0; j < BK_NUM_JOINTS; ++j) {
        uint32_t bit = (uint32_t)1 << j;
        int trusted = (h->joint_known & bit) && !(h->joint_bad & bit);
        if (last_cmd == NULL)
            q[j] = h->filtered[j];
        else if (!trusted || bk_abs_le(h->filtered[j] - last_cmd[j], BK_SENSE_FOLLOW_RAD))
            q[j] = last_cmd[j];
        else
            q[j] = h->filtered[j];
    }
}
