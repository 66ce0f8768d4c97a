/* bk_engine.c - the motion engine: the paper's Algorithm 1 with the balancers of section 4,
 * the stand behaviour, the request policy and the output safety rules. docs/engine.md has the
 * full description; the short version:
 *
 * Algorithm 1 per frame (bk_engine_step): advance the time; at each phase start (the time
 * overshoot carries into the new phase) apply that phase's dynamic points; sample the six
 * limb targets; COM balancing turns the foot targets (eq. 7-9); leg IK with the standing foot
 * as HipYawPitch yaw master, arm IK; gyro balancing adds to the standing hip roll and pitch
 * (eq. 10-13); after the last phase the status says DONE once and the stand behaviour takes
 * over. Every frame the output is clamped into the joint limits and each joint's change is
 * limited to its maximum speed times dt.
 *
 * Requests (bk_engine_start): standing -> the motion starts (BK_START_OK); the same motion
 * (same bk_motion pointer and kicking foot) running -> its dynamic points are re-planned and
 * replace those of the phases that have not started yet (BK_START_UPDATED; points for the
 * running or past phases are dropped, balancing switches stay as they are); another motion
 * running -> refused (BK_START_BUSY); a malformed request -> refused (BK_START_INVALID). A
 * refusal changes nothing but BK_STATUS_REQUEST_REJECTED (kept until a request is accepted)
 * and the rejected_requests counter.
 *
 * Sensors are judged per sensor (bk_sensor_health.h): a bad encoder is replaced by its
 * command, a bad gyro disables the gyro PID, each fault kind has its status flag; one bad value
 * no longer throws away the whole frame.
 *
 * bk_engine_step reads as Algorithm 1, one named stage per step, each in the file of its
 * concept: sense (bk_sensor_health.c), advance the time and apply the dynamic points (here),
 * sample the six curves (bk_trajectory.c), the capture step (beyond the paper,
 * bk_capture_step.c), COM balancing (bk_com_balancer.c), the swing-foot
 * floor rule (bk_output_safety.c), IK (bk_leg_ik.c, bk_arm_ik.c), gyro balancing with its leg
 * assignment (bk_gyro_balancer.c), the safety stage (bk_output_safety.c), the status. */
#include "bk_engine.h"

#include <stddef.h>
#include <string.h>

/* Frame length bounds: outside, dt is clamped (NaN: the nominal 20 ms). */
#define BK_DT_MIN_S BK_R(0.001)
#define BK_DT_MAX_S BK_R(0.1)

static int bk_engine_ok(const bk_engine *e)
{
    return e != NULL && e->magic == BK_ENGINE_MAGIC && e->rm != NULL;
}

/* memo (may be NULL): the last rotations, [BK_FOOT_LEFT] / [BK_FOOT_RIGHT] (bk_ik_cache.h). */
static void bk_poses_from_limbs_memo(bk_rpy_memo *memo, const bk_vec3 limbs[BK_NUM_LIMBS],
                                     bk_pose soles[2])
{
    soles[BK_FOOT_LEFT].pos = limbs[BK_LIMB_LEFT_FOOT_POS];
    soles[BK_FOOT_LEFT].rot = bk_m3_from_rpy_memo(memo != NULL ? &memo[BK_FOOT_LEFT] : NULL,
                                                  limbs[BK_LIMB_LEFT_FOOT_ROT]);
    soles[BK_FOOT_RIGHT].pos = limbs[BK_LIMB_RIGHT_FOOT_POS];
    soles[BK_FOOT_RIGHT].rot = bk_m3_from_rpy_memo(memo != NULL ? &memo[BK_FOOT_RIGHT] : NULL,
                                                   limbs[BK_LIMB_RIGHT_FOOT_ROT]);
}

static void bk_poses_from_limbs(const bk_vec3 limbs[BK_NUM_LIMBS], bk_pose soles[2])
{
    bk_poses_from_limbs_memo(NULL, limbs, soles);
}

/* Limb targets (bk_limb.h) of a joint vector, by forward kinematics. */
static void bk_limbs_from_joints(const bk_robot_model *rm, const bk_real q[BK_NUM_JOINTS],
                                 bk_vec3 limbs[BK_NUM_LIMBS])
{
    bk_fk_result fk;
    (void)bk_fk(rm, q, &fk);
    limbs[BK_LIMB_LEFT_FOOT_POS] = fk.sole[BK_FOOT_LEFT].pos;
    limbs[BK_LIMB_RIGHT_FOOT_POS] = fk.sole[BK_FOOT_RIGHT].pos;
    limbs[BK_LIMB_LEFT_FOOT_ROT] = bk_m3_to_rpy(&fk.sole[BK_FOOT_LEFT].rot);
    limbs[BK_LIMB_RIGHT_FOOT_ROT] = bk_m3_to_rpy(&fk.sole[BK_FOOT_RIGHT].rot);
    limbs[BK_LIMB_LEFT_HAND_POS] = fk.hand[BK_FOOT_LEFT];
    limbs[BK_LIMB_RIGHT_HAND_POS] = fk.hand[BK_FOOT_RIGHT];
}

/* IK of six limb targets into q (legs and arms); returns bk_status_flags of the IK. */
static uint32_t bk_engine_ik(const bk_robot_model *rm, bk_arm_consts arm_k[2], const bk_pose soles[2],
                             int yaw_master, const bk_vec3 limbs[BK_NUM_LIMBS], bk_real q[BK_NUM_JOINTS],
                             bk_real *yaw_residual)
{
    bk_ik_report rep;
    uint32_t flags = 0;
    int i;
    memset(&rep, 0, sizeof rep);
    (void)bk_leg_ik(rm, &soles[BK_FOOT_LEFT], &soles[BK_FOOT_RIGHT], yaw_master, q, &rep);
    for (i = 0; i < 2; ++i) {
        const bk_vec3 hand = limbs[i == BK_FOOT_LEFT ? BK_LIMB_LEFT_HAND_POS : BK_LIMB_RIGHT_HAND_POS];
        if (arm_k == NULL) {
            (void)bk_arm_ik(rm, i, hand, q, &rep);
            continue;
        }
        if (arm_k[i].rm != rm) /* the model's constants, once (bk_arm_consts) */
            bk_arm_consts_init(&arm_k[i], rm, i);
        (void)bk_arm_ik_k(&arm_k[i], hand, q, &rep);
    }
    for (i = 0; i < 4; ++i) {
        if (rep.flags[i] & (BK_IK_OUT_OF_REACH | BK_IK_BAD_INPUT))
            flags |= BK_STATUS_UNREACHABLE;
        if (rep.flags[i] & BK_IK_JOINT_LIMIT)
            flags |= BK_STATUS_JOINT_LIMIT;
        if (rep.flags[i] & BK_IK_YAW_RESIDUAL)
            flags |= BK_STATUS_YAW_RESIDUAL;
    }
    if (yaw_residual != NULL)
        *yaw_residual = bk_is_sane(rep.yaw_residual_rad) ? rep.yaw_residual_rad : BK_R(0.0);
    return flags;
}

/* The stand pose's joints (used before any sensor frame arrived). */
static void bk_stand_joints(const bk_robot_model *rm, bk_real q[BK_NUM_JOINTS])
{
    bk_vec3 limbs[BK_NUM_LIMBS];
    bk_pose soles[2];
    int j;
    for (j = 0; j < BK_NUM_JOINTS; ++j)
        q[j] = BK_R(0.0);
    bk_stand_pose(limbs);
    bk_poses_from_limbs(limbs, soles);
    (void)bk_engine_ik(rm, NULL, soles, BK_FOOT_LEFT, limbs, q, NULL);
    (void)bk_robot_clamp_joints(rm, q);
}

/* Begin the move to the stand from the last command (or the measured joints). */
static void bk_engine_begin_stand(bk_engine *e)
{
    bk_vec3 from[BK_NUM_LIMBS];
    const bk_real *q = e->have_cmd ? e->last_cmd.position : e->meas_joints;
    bk_limbs_from_joints(e->rm, q, from);
    bk_stand_begin(&e->stand, from, q);
    e->state = BK_ENGINE_STAND;
    e->phase = -1;
    e->phase_time_s = BK_R(0.0);
    e->phase_start_s = BK_R(0.0);
    e->num_points = 0;
    e->motion_flags = 0;
    bk_capture_step_reset(&e->capture);
    bk_swing_floor_reset(&e->swing_floor);
    bk_swing_clear_reset(&e->swing_clear);
}

void bk_engine_init(bk_engine *e, const bk_robot_model *rm)
{
    bk_vec3 pose[BK_NUM_LIMBS];
    if (e == NULL)
        return;
    memset(e, 0, sizeof *e);
    e->magic = BK_ENGINE_MAGIC;
    e->rm = rm != NULL ? rm : &bk_robot_nao_v5; /* bk_robot_model.h: V5 is the default */
    e->state = BK_ENGINE_STAND;
    e->phase = -1;
    e->kicking_foot = BK_FOOT_RIGHT;
    e->support_foot = BK_FOOT_LEFT;
    bk_com_balancer_reset(&e->com);
    bk_gyro_balancer_reset(&e->gyro);
    bk_capture_params_default(&e->capture_params);
    bk_capture_step_init(&e->capture);
    bk_one_leg_balancer_reset(&e->one_leg);
    bk_output_safety_init(&e->safety);
    bk_swing_floor_reset(&e->swing_floor);
    bk_swing_clear_reset(&e->swing_clear);
    bk_fall_detect_init(&e->fall);
    e->abort_reason = BK_ABORT_NONE;
    /* Until a sensor frame arrives, the robot is assumed to be in the stand pose (it is not
     * driven there: a joint never measured gets stiffness 0, bk_output_safety.h). */
    bk_stand_joints(e->rm, e->meas_joints);
    bk_sensor_health_init(&e->sense, e->meas_joints);
    e->meas_gyro = bk_v3(BK_R(0.0), BK_R(0.0), BK_R(0.0));
    bk_stand_pose(pose);
    bk_stand_begin(&e->stand, pose, e->meas_joints);
}

/* ------------------------------------------------------------------ requests */

static int bk_point_valid(const bk_dynamic_point *p, int num_phases)
{
    return p->phase >= 0 && p->phase < num_phases && p->limb >= 0 && p->limb < BK_NUM_LIMBS &&
           bk_v3_is_sane(p->target) && bk_is_sane(p->direction_rad);
}

static int bk_engine_reject(bk_engine *e, int code)
{
    e->sticky_flags |= BK_STATUS_REQUEST_REJECTED;
    e->rejected_requests++;
    return code;
}

/* Planned then explicit points for the motion m as it runs; checks every point by applying
 * it to a scratch copy of tr. Returns 0, -1 (invalid) or -2 (ball outside the planner's
 * region, *info says why); writes the plan's status flags. */
static int bk_engine_points(const bk_robot_model *rm, const bk_kick_request *req,
                            const bk_motion *m, const bk_trajectory *tr,
                            bk_dynamic_point out[2 * BK_MAX_DYNAMIC_POINTS], int *count,
                            uint32_t *flags, bk_kick_plan_info *info)
{
    bk_trajectory scratch;
    int n = 0, i, planned = 0;
    *flags = 0;
    memset(info, 0, sizeof *info);
    if (req->use_ball) {
        int pf = bk_kick_plan_distance(rm, m, req->ball, req->direction_rad, req->distance_m, out,
                                       &planned, info);
        if (pf & BK_PLAN_REFUSED)
            return -2;
        if ((pf & BK_PLAN_BAD_INPUT) || planned < 0 || planned > BK_MAX_DYNAMIC_POINTS)
            return -1;
        if (pf & BK_PLAN_CONTACT_REACH)
            *flags |= BK_STATUS_CONTACT_REACH;
        n = planned;
    }
    for (i = 0; i < req->num_points; ++i)
        out[n++] = req->points[i];
    scratch = *tr;
    for (i = 0; i < n; ++i)
        if (!bk_point_valid(&out[i], m->num_phases) ||
            bk_trajectory_apply_dynamic_point(&scratch, &out[i]) != 0)
            return -1;
    *count = n;
    return 0;
}

static void bk_engine_apply_points(bk_engine *e, int phase)
{
    int i;
    for (i = 0; i < e->num_points && i < 2 * BK_MAX_DYNAMIC_POINTS; ++i)
        if (e->points[i].phase == phase)
            (void)bk_trajectory_apply_dynamic_point(&e->traj, &e->points[i]);
}

int bk_engine_start(bk_engine *e, const bk_kick_request *req)
{
    bk_motion m;
    bk_trajectory tr;
    bk_vec3 start[BK_NUM_LIMBS];
    bk_dynamic_point pts[2 * BK_MAX_DYNAMIC_POINTS];
    int n = 0, i, j, rc;
    uint32_t flags = 0;
    bk_kick_plan_info info;

    if (!bk_engine_ok(e))
        return BK_START_INVALID;
    if (req == NULL || req->motion == NULL || !bk_motion_valid(req->motion) ||
        (req->kicking_foot != BK_FOOT_LEFT && req->kicking_foot != BK_FOOT_RIGHT) ||
        req->num_points < 0 || req->num_points > BK_MAX_DYNAMIC_POINTS ||
        (req->use_ball && (!bk_v3_is_sane(req->ball) || !bk_is_sane(req->direction_rad) ||
                           !(req->distance_m >= BK_R(0.0) && req->distance_m <= BK_R(20.0)))))
        return bk_engine_reject(e, BK_START_INVALID);
    if (e->fall.state != BK_FALL_UP)
        return bk_engine_reject(e, BK_START_FALLEN); /* no kick from the ground */

    if (e->state == BK_ENGINE_RUNNING) {
        if (req->motion != e->request_motion || req->kicking_foot != e->kicking_foot)
            return bk_engine_reject(e, BK_START_BUSY);
        /* Same motion: re-plan against the running (mirrored) copy and its trajectory. */
        rc = bk_engine_points(e->rm, req, &e->motion, &e->traj, pts, &n, &flags, &info);
        e->plan_info = info;
        if (rc != 0)
            return bk_engine_reject(e, rc == -2 ? BK_START_OUT_OF_REGION : BK_START_INVALID);
        for (i = 0, j = 0; i < n; ++i)
            if (pts[i].phase > e->phase)
                e->points[j++] = pts[i];
        e->num_points = j;
        e->motion_flags = flags;
        e->preview_reuse = 0; /* the points of later phases changed */
        e->sticky_flags &= ~(uint32_t)BK_STATUS_REQUEST_REJECTED;
        return BK_START_UPDATED;
    }

    /* A new motion: mirror it for the kicking foot it was not authored for. */
    m = *req->motion;
    if (m.kicking_foot != req->kicking_foot)
        bk_motion_mirror(&m, &m);
    /* Phase 0 starts where the robot is, never from a single frame: per joint the last
     * command where the robot follows it, else the filtered readings (bk_sensor_health.h). */
    {
        bk_real q0[BK_NUM_JOINTS];
        if (e->have_meas)
            bk_sensor_health_start_pose(&e->sense, e->have_cmd ? e->last_cmd.position : NULL, q0);
        else
            memcpy(q0, e->have_cmd ? e->last_cmd.position : e->meas_joints, sizeof q0);
        bk_limbs_from_joints(e->rm, q0, start);
    }
    if (bk_trajectory_init(&tr, &m, start) != 0)
        return bk_engine_reject(e, BK_START_INVALID);
    rc = bk_engine_points(e->rm, req, &m, &tr, pts, &n, &flags, &info);
    e->plan_info = info;
    if (rc != 0)
        return bk_engine_reject(e, rc == -2 ? BK_START_OUT_OF_REGION : BK_START_INVALID);

    e->motion = m;
    e->traj = tr;
    e->request_motion = req->motion;
    e->kicking_foot = req->kicking_foot;
    e->support_foot = req->kicking_foot == BK_FOOT_LEFT ? BK_FOOT_RIGHT : BK_FOOT_LEFT;
    e->com_on = req->com_balance != 0;
    e->gyro_on = req->gyro_balance != 0;
    for (i = 0; i < n; ++i)
        e->points[i] = pts[i];
    e->num_points = n;
    e->motion_flags = flags;
    e->sticky_flags &= ~(uint32_t)BK_STATUS_REQUEST_REJECTED;
    for (i = 0; i < BK_STAND_NUM_FREE; ++i) {
        int jn = bk_stand_free_joints[i];
        e->run_free[i] = e->have_cmd ? e->last_cmd.position[jn] : e->meas_joints[jn];
    }
    bk_com_balancer_reset(&e->com); /* its output fades in from 0: no step (header) */
    e->preview_reuse = 0;
    bk_gyro_balancer_reset(&e->gyro);
    bk_capture_step_reset(&e->capture);
    bk_swing_floor_reset(&e->swing_floor);
    bk_swing_clear_reset(&e->swing_clear);
    bk_one_leg_balancer_reset(&e->one_leg);
    e->com_tilt[0] = e->com_tilt[1] = BK_R(0.0);
    e->gyro_offset[0] = e->gyro_offset[1] = BK_R(0.0);
    e->state = BK_ENGINE_RUNNING;
    e->abort_reason = BK_ABORT_NONE;
    e->phase = 0;
    e->phase_time_s = BK_R(0.0);
    e->phase_start_s = BK_R(0.0);
    bk_engine_apply_points(e, 0); /* Algorithm 1, line 4 */
    return BK_START_OK;
}

void bk_engine_abort(bk_engine *e)
{
    if (!bk_engine_ok(e) || e->state != BK_ENGINE_RUNNING)
        return;
    e->abort_reason = BK_ABORT_CALLER;
    bk_engine_begin_stand(e);
}

const bk_kick_plan_info *bk_engine_plan_info(const bk_engine *e)
{
    return bk_engine_ok(e) ? &e->plan_info : NULL;
}

/* ------------------------------------------------------------------ step */

/* Sensor faults of bk_sensor_health mapped onto the status flags. */
static uint32_t bk_engine_fault_flags(uint32_t faults)
{
    uint32_t f = 0;
    if (faults & (BK_SENSE_NO_FRAME | BK_SENSE_JOINT_FAULT | BK_SENSE_GYRO_FAULT |
                  BK_SENSE_IMU_FAULT | BK_SENSE_FSR_FAULT))
        f |= BK_STATUS_BAD_SENSORS;
    if (faults & (BK_SENSE_GYRO_FAULT | BK_SENSE_GYRO_RECOVERING))
        f |= BK_STATUS_GYRO_FAULT; /* the gyro is not used */
    if (faults & BK_SENSE_JOINT_FAULT)
        f |= BK_STATUS_JOINT_FAULT;
    if (faults & BK_SENSE_JOINT_DEVIATION)
        f |= BK_STATUS_JOINT_DEVIATION;
    if (faults & BK_SENSE_IMU_FAULT)
        f |= BK_STATUS_IMU_FAULT;
    if (faults & BK_SENSE_FSR_FAULT)
        f |= BK_STATUS_FSR_FAULT;
    return f;
}

/* Stage "sense": judge every sensor of the frame against the recent commands. */
static uint32_t bk_engine_sense(bk_engine *e, const bk_sensors *s, bk_real dt_s)
{
    uint32_t faults = bk_sensor_health_update(&e->sense, e->rm, s,
                                              (const bk_real(*)[BK_NUM_JOINTS])e->cmd_hist,
                                              e->num_cmd_hist, dt_s);
    uint32_t flags = bk_engine_fault_flags(faults);
    if (flags & BK_STATUS_BAD_SENSORS)
        e->bad_sensor_frames++;
    if (!(faults & BK_SENSE_NO_FRAME)) {
        memcpy(e->meas_joints, e->sense.joints, sizeof e->meas_joints);
        if (e->sense.joint_known != 0)
            e->have_meas = 1;
    }
    e->meas_gyro = e->sense.gyro;
    return flags;
}

/* Algorithm 1 lines 7-14: advance the time, switch phases carrying the overshoot, apply
 * each new phase's dynamic points. Returns 1 when the last phase has ended. */
static int bk_engine_advance(bk_engine *e, bk_real dt_s)
{
    int guard;
    e->phase_time_s += dt_s;
    for (guard = 0; guard <= BK_MAX_PHASES; ++guard) {
        bk_real d = e->traj.duration_s[e->phase];
        if (e->phase_time_s < d - BK_PHASE_TIE_S) /* a frame on the end is the next phase's */
            return 0;
        if (e->phase + 1 >= e->traj.num_phases) {
            e->phase_time_s = d;
            return 1;
        }
        /* Never negative: within BK_PHASE_TIE_S before the end counts as the end. */
        e->phase_time_s = bk_max(e->phase_time_s - d, BK_R(0.0));
        e->phase_start_s += d;
        e->phase++;
        bk_engine_apply_points(e, e->phase);
    }
    return 0;
}

static void bk_engine_limp(bk_joint_command *cmd)
{
    int j;
    for (j = 0; j < BK_NUM_JOINTS; ++j) {
        cmd->position[j] = bk_clamp(BK_R(0.0), bk_robot_nao_v5.joint_min[j],
                                    bk_robot_nao_v5.joint_max[j]);
        cmd->stiffness[j] = BK_R(0.0);
    }
}

/* Stage "sample": the six curves at this frame's time (Algorithm 1 line 15). */
static int bk_engine_sample(bk_engine *e, bk_vec3 limbs[BK_NUM_LIMBS], bk_pose soles[2])
{
    (void)bk_trajectory_sample_phase(&e->traj, e->phase, e->phase_time_s, limbs, NULL);
    bk_poses_from_limbs_memo(e->sole_rot_memo, limbs, soles);
    return e->traj.stand[e->phase];
}

/* Stage "safety": clamp, swing leg as a whole, speed, acceleration, safe start (all in
 * bk_output_safety.c); the swing factor slows the motion's time. */
static uint32_t bk_engine_safety(bk_engine *e, int running, int stand_case, bk_real clearance,
                                 bk_real dt_s, bk_real q[BK_NUM_JOINTS],
                                 bk_real stiffness[BK_NUM_JOINTS])
{
    uint32_t sf, flags = 0;
    bk_real scale = BK_R(1.0);
    int swing = !running ? -1 : stand_case == BK_STAND_LEFT ? BK_FOOT_RIGHT
                          : stand_case == BK_STAND_RIGHT ? BK_FOOT_LEFT : -1;
    sf = bk_output_safety_apply(&e->safety, e->rm, dt_s, e->sense.joints, e->sense.joint_known,
                                swing, clearance, q, stiffness, &scale);
    if (sf & BK_SAFETY_JOINT_LIMIT)
        flags |= BK_STATUS_JOINT_LIMIT;
    if (sf & BK_SAFETY_SPEED_LIMITED)
        flags |= BK_STATUS_SPEED_LIMITED;
    if (sf & BK_SAFETY_ACCEL_LIMITED)
        flags |= BK_STATUS_ACCEL_LIMITED;
    if (sf & BK_SAFETY_SAFE_START)
        flags |= BK_STATUS_SAFE_START;
    if (sf & BK_SAFETY_SWING_FLOOR) /* the command's swing sole lifted (bk_swing_step_floor.h) */
        flags |= BK_STATUS_SWING_FLOOR;
    if (sf & BK_SAFETY_SWING_SCALED) {
        flags |= BK_STATUS_SWING_SCALED;
        /* The motion's clock advanced only scale * dt this frame (the COM preview's window
         * starts afresh). */
        e->preview_reuse = 0;
        e->phase_time_s = bk_max(BK_R(0.0), e->phase_time_s - bk_mul(dt_s, BK_R(1.0) - scale));
        bk_capture_step_slow(&e->capture, dt_s, scale);
    }
    e->clamped_joints = e->safety.clamped_joints;
    e->rate_limited_joints = e->safety.speed_limited_joints;
    return flags;
}

/* The command history the sense stage compares with, newest first. */
static void bk_engine_remember(bk_engine *e, const bk_real q[BK_NUM_JOINTS])
{
    /* one move of the older entries (not one copy each) */
    memmove(e->cmd_hist[1], e->cmd_hist[0], (BK_SENSE_CMD_HISTORY - 1) * sizeof e->cmd_hist[0]);
    memcpy(e->cmd_hist[0], q, sizeof e->cmd_hist[0]);
    if (e->num_cmd_hist < BK_SENSE_CMD_HISTORY)
        e->num_cmd_hist++;
}

static void bk_engine_report(const bk_engine *e, int running, int finished, uint32_t flags,
                             bk_engine_status *st)
{
    if (st == NULL)
        return;
    st->state = finished ? BK_ENGINE_DONE : e->state;
    st->phase = e->phase;
    st->phase_time_s = running ? e->phase_time_s : BK_R(0.0);
    st->motion_time_s = running ? e->phase_start_s + e->phase_time_s : BK_R(0.0);
    st->flags = flags;
    st->com_error = running && e->com_on ? e->com.error : bk_v3(BK_R(0.0), BK_R(0.0), BK_R(0.0));
    st->com_tilt[0] = e->com_tilt[0];
    st->com_tilt[1] = e->com_tilt[1];
    st->gyro_offset[0] = e->gyro_offset[0];
    st->gyro_offset[1] = e->gyro_offset[1];
    st->yaw_residual_rad = e->yaw_residual_rad;
    st->bad_sensor_frames = e->bad_sensor_frames;
    st->speed_limited_joints = e->safety.speed_limited_joints;
    st->accel_limited_joints = e->safety.accel_limited_joints;
    st->swing_scaled_frames = e->safety.swing_scaled_frames;
    st->swing_floor_frames = e->swing_floor_frames;
    st->gyro_fault_frames = e->sense.gyro_fault_frames;
    st->joint_fault_frames = e->sense.joint_fault_frames;
    st->joint_deviation_frames = e->sense.joint_deviation_frames;
    st->capture_steps = e->capture.steps;
    st->fall_state = e->fall.state;
    st->abort_reason = e->abort_reason;
    st->falls = e->fall.falls;
}

/* Stage "capture step" (beyond section 4, bk_capture_step.c): on a one-leg stand case with
 * balancing on and good gyro and IMU, step when the capture point leaves the standing sole
 * (last frame's measured COM); while a step runs it replaces the motion's targets (the motion's
 * clock stands still). Returns the stand case of this frame. */
static int bk_engine_capture(bk_engine *e, const bk_sensors *s, uint32_t flags, int stand_case,
                             bk_real dt_s, bk_vec3 limbs[BK_NUM_LIMBS], bk_pose soles[2])
{
    if (e->capture.phase == BK_CAPTURE_IDLE) {
        int sf = stand_case == BK_STAND_LEFT ? BK_FOOT_LEFT : BK_FOOT_RIGHT;
        int ok = s != NULL && e->sense.gyro_ok &&
                 !(flags & (BK_STATUS_IMU_FAULT | BK_STATUS_BAD_SENSORS));
        /* Behind the one-leg stage the step is the last resort (bk_capture_step_gate); last
         * frame's push estimate. */
        {
            int gated = e->motion.balance.one_leg == BK_ONE_LEG_CAPTURE_POINT &&
                        e->one_leg.fade > BK_R(0.0);
            /* push_m is read only when gated (bk_capture_step.c): no root otherwise. */
            bk_capture_step_gate(&e->capture, gated,
                                 gated ? bk_sqrt(bk_mul(e->one_leg.err[0], e->one_leg.err[0]) +
                                                 bk_mul(e->one_leg.err[1], e->one_leg.err[1]))
                                       : BK_R(0.0));
        }
        /* ...and whether it goes on after a step (balance.capture_resume). */
        bk_capture_step_resume(&e->capture, e->motion.balance.capture_resume);
        /* The motion may switch the step off (bk_balance_params.capture_step). */
        if (!bk_capture_step_check(&e->capture, &e->capture_params, e->rm, stand_case,
                                   e->com_on && e->motion.balance.capture_step,
                                   ok, s != NULL ? s->torso_roll : BK_R(0.0),
                                   s != NULL ? s->torso_pitch : BK_R(0.0), e->sense.gyro,
                                   e->com.has_measured && e->com.measured_ref == sf,
                                   e->com.measured, limbs, soles, e->gyro_offset))
            return stand_case;
    }
    stand_case = bk_capture_step_sample(&e->capture, &e->capture_params, dt_s, limbs);
    bk_poses_from_limbs(limbs, soles);
    return stand_case;
}

/* Stage "fall" (bk_fall_detect.h): a falling or lying robot ends its motion (aborted,
 * reason FELL, never DONE) and holds its last command at low stiffness; upright again for
 * BK_FALL_UP_FRAMES, the stand behaviour starts from where the robot is. Returns 1 while the
 * joints are held (no motion, no stand behaviour, no IK this frame). */
static int bk_engine_fall(bk_engine *e, const bk_sensors *s, uint32_t flags)
{
    const int before = e->fall.state;
    const int now = bk_fall_detect_update(&e->fall, s != NULL && !(flags & BK_STATUS_IMU_FAULT),
                                          s != NULL ? s->torso_roll : BK_R(0.0),
                                          s != NULL ? s->torso_pitch : BK_R(0.0));
    if (now != BK_FALL_UP && e->state == BK_ENGINE_RUNNING) {
        bk_engine_begin_stand(e);
        e->abort_reason = BK_ABORT_FELL;
    }
    if (now == BK_FALL_UP && before != BK_FALL_UP) {
        bk_vec3 from[BK_NUM_LIMBS];
        bk_limbs_from_joints(e->rm, e->meas_joints, from);
        bk_stand_begin(&e->stand, from, e->meas_joints);
    }
    return now != BK_FALL_UP;
}

void bk_engine_step(bk_engine *e, const bk_sensors *s, bk_real dt_s, bk_joint_command *cmd,
                    bk_engine_status *st)
{
    bk_vec3 limbs[BK_NUM_LIMBS];
    bk_pose soles[2];
    bk_real q[BK_NUM_JOINTS];
    uint32_t flags, ik_flags;
    int j, running, finished = 0, stand_case = BK_STAND_BOTH, phase_changed = 0, had_meas;
    int capturing = 0, held;
    bk_real clearance = BK_R(0.0);

    if (st != NULL)
        memset(st, 0, sizeof *st);
    if (cmd == NULL)
        return;
    if (!bk_engine_ok(e)) {
        /* No model, no limits of its own: a limp command inside the default model's limits. */
        bk_engine_limp(cmd);
        if (st != NULL) {
            st->phase = -1;
            st->flags = BK_STATUS_REQUEST_REJECTED;
        }
        return;
    }
    if (!bk_is_sane(dt_s))
        dt_s = BK_FRAME_DT_S;
    dt_s = bk_clamp(dt_s, BK_DT_MIN_S, BK_DT_MAX_S);
    e->frames++;

    /* Sense. */
    had_meas = e->have_meas;
    flags = bk_engine_sense(e, s, dt_s);
    if (!had_meas && e->have_meas && e->state == BK_ENGINE_STAND) {
        /* The first frame with readings (the first frames may have none): the stand move
         * begins where the robot really is. */
        bk_vec3 from[BK_NUM_LIMBS];
        bk_limbs_from_joints(e->rm, e->meas_joints, from);
        bk_stand_begin(&e->stand, from, e->meas_joints);
    }
    for (j = 0; j < BK_NUM_JOINTS; ++j)
        q[j] = e->have_cmd ? e->last_cmd.position[j] : e->meas_joints[j];
    held = bk_engine_fall(e, s, flags);
    if (held)
        flags |= BK_STATUS_FALLEN;

    running = e->state == BK_ENGINE_RUNNING;
    if (held) {
        /* Falling or down: q keeps the last command (nothing is driven anywhere). */
        e->com_tilt[0] = e->com_tilt[1] = BK_R(0.0);
    } else if (running) {
        int ref, phase_before = e->phase;
        if (e->capture.phase == BK_CAPTURE_IDLE) {
            /* Algorithm 1 lines 7-14: time, phase switch, dynamic points. */
            finished = bk_engine_advance(e, dt_s);
            phase_changed = e->phase != phase_before;
            /* Line 15: the six curves. */
            stand_case = bk_engine_sample(e, limbs, soles);
        }
        /* Beyond section 4: the capture step. */
        if (!finished)
            stand_case = bk_engine_capture(e, s, flags, stand_case, dt_s, limbs, soles);
        if (e->capture.phase != BK_CAPTURE_IDLE)
            flags |= BK_STATUS_CAPTURE_STEP;
        /* The step replaces balancing until the landed foot returns on one leg (resume). */
        capturing = bk_capture_step_holds_balance(&e->capture);
        ref = stand_case == BK_STAND_LEFT ? BK_FOOT_LEFT
              : stand_case == BK_STAND_RIGHT ? BK_FOOT_RIGHT : e->support_foot;
        /* Swing foot: out of the standing foot, measured before the balancers
         * (bk_swing_clear.h), shifted after them (-DBK_SWING_CLEAR_OFF: a build without it, for
         * comparing in SIL). */
#ifndef BK_SWING_CLEAR_OFF
        {
            const int hold = bk_swing_clear_holds(&e->traj, e->motion.kicking_foot, e->phase);
            bk_pose unbalanced[2];
            unbalanced[0] = soles[0];
            unbalanced[1] = soles[1];
            if (bk_swing_clear_apply(&e->swing_clear, e->rm, stand_case, hold,
                                     bk_swing_clear_to_contact(&e->traj, e->motion.kicking_foot, e->phase,
                                                               e->phase_time_s),
                                     dt_s, unbalanced))
                flags |= BK_STATUS_SWING_CLEAR;
        }
#endif
        /* Section 4.1: COM balancing turns the standing leg(s) (fading out during a step). */
        bk_com_balancer_stage(&e->com, &e->motion.balance, e->rm, &e->traj,
                              e->phase_start_s + e->phase_time_s, stand_case, ref,
                              e->com_on && !capturing, e->preview_reuse && !phase_changed,
                              e->sense.com_joints, dt_s, soles, e->com_tilt);
        e->preview_reuse = 1;
        /* Beyond section 4: the one-leg balance stage (ankle lean here, hips after IK); a
         * motion on the paper's PIDs whose stage is idle skips it (no output either way). */
        if (e->motion.balance.one_leg == BK_ONE_LEG_CAPTURE_POINT ||
            !bk_one_leg_balancer_idle(&e->one_leg)) {
            bk_one_leg_balancer_motion_com(&e->one_leg, e->com.stance);
            bk_one_leg_balancer_stage(&e->one_leg, &e->motion.balance.one_leg_gains, e->rm,
                                      e->com_on && e->gyro_on && !capturing &&
                                          e->motion.balance.one_leg == BK_ONE_LEG_CAPTURE_POINT,
                                      s != NULL && e->sense.gyro_ok &&
                                          !(flags & (BK_STATUS_IMU_FAULT | BK_STATUS_BAD_SENSORS)),
                                      stand_case, e->sense.com_joints,
                                      s != NULL ? s->torso_roll : BK_R(0.0),
                                      s != NULL ? s->torso_pitch : BK_R(0.0), e->sense.gyro, dt_s,
                                      soles);
        }
        bk_swing_clear_shift(&e->swing_clear, soles);
        /* Swing foot: never below the floor plane. */
        if (bk_swing_floor_apply(&e->swing_floor, stand_case, dt_s, soles, &clearance)) {
            flags |= BK_STATUS_SWING_FLOOR;
            e->swing_floor_frames++;
        }
        for (j = 0; j < BK_STAND_NUM_FREE; ++j)
            q[bk_stand_free_joints[j]] = e->run_free[j];
    } else {
        bk_stand_step(&e->stand, dt_s, limbs, q);
        e->com_tilt[0] = e->com_tilt[1] = BK_R(0.0);
    }

    /* Lines 16-17: leg IK (the standing foot is the HipYawPitch master) and arm IK. Standing,
     * a pose held is not solved again: the same limb targets give the same joints
     * (bk_ik_cache.h; the sole poses are only formed when the IK runs). Fallen: no IK, the
     * joints are held (bk_engine_fall). */
    if (held) {
        /* q is the last command */
    } else if (running) {
        flags |= bk_engine_ik(e->rm, e->arm_k, soles, e->support_foot, limbs, q, &e->yaw_residual_rad);
    } else if (!bk_ik_cache_lookup(&e->ik_cache, e->rm, limbs, q, &ik_flags, &e->yaw_residual_rad)) {
        bk_poses_from_limbs(limbs, soles);
        ik_flags = bk_engine_ik(e->rm, e->arm_k, soles, BK_FOOT_LEFT, limbs, q, &e->yaw_residual_rad);
        bk_ik_cache_store(&e->ik_cache, e->rm, limbs, q, ik_flags, e->yaw_residual_rad);
        flags |= ik_flags;
    } else {
        flags |= ik_flags;
    }
    /* Section 4.2: gyro balancing on the standing hip(s). */
    if (running)
        bk_gyro_balancer_stage(&e->gyro, &e->motion.balance, stand_case,
                               e->gyro_on && (e->capture.phase <= BK_CAPTURE_STEPPING ||
                                              e->capture.phase == BK_CAPTURE_RETURNING),
                               e->sense.gyro_ok, limbs[e->support_foot == BK_FOOT_LEFT
                                                       ? BK_LIMB_LEFT_FOOT_ROT
                                                       : BK_LIMB_RIGHT_FOOT_ROT],
                               e->sense.gyro, dt_s, q, e->gyro_offset);
    else
        e->gyro_offset[0] = e->gyro_offset[1] = BK_R(0.0);
    if (running && !bk_one_leg_balancer_idle(&e->one_leg))
        bk_one_leg_balancer_apply_joints(&e->one_leg, q);

    /* Safety. */
    bk_stand_stiffness(running, cmd->stiffness);
    if (held)
        for (j = 0; j < BK_NUM_JOINTS; ++j)
            cmd->stiffness[j] = bk_mul(cmd->stiffness[j], bk_fall_stiffness(e->fall.state));
    flags |= bk_engine_safety(e, running, stand_case, clearance, dt_s, q, cmd->stiffness);
    for (j = 0; j < BK_NUM_JOINTS; ++j) {
        cmd->position[j] = q[j];
        e->last_cmd.position[j] = q[j];
        e->last_cmd.stiffness[j] = cmd->stiffness[j];
    }
    e->have_cmd = 1;
    bk_engine_remember(e, q);

    /* Status. */
    if (running)
        flags |= e->motion_flags;
    flags |= e->sticky_flags;
    bk_engine_report(e, running, finished, flags, st);
    if (finished)
        bk_engine_begin_stand(e); /* Algorithm 1 lines 20-22: back to stand */
    else if (e->capture.phase == BK_CAPTURE_OVER) {
        bk_engine_begin_stand(e); /* the motion was given up: the firmware says aborted */
        e->abort_reason = BK_ABORT_CAPTURE;
    }
}
