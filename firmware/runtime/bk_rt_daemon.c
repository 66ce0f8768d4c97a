/* bk_rt_daemon.c - see bk_rt_daemon.h for the policy; this file implements it. */
#define _POSIX_C_SOURCE 200809L
#include "bk_rt_daemon.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "bk_rt_arith.h"
#include "bk_rt_foot.h"
#include "bk_rt_log.h"
#include "bk_rt_request.h"

#define ST(x) BEZKICK_ENGINE_STATUS_T_##x

int64_t bk_rt_now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

int64_t bk_rt_random_instance(void)
{
    uint64_t v = 0;
    FILE *f = fopen("/dev/urandom", "rb");
    if (!f || fread(&v, sizeof v, 1, f) != 1) {
        struct timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        v = ((uint64_t)ts.tv_sec * 1000000007u) ^ (uint64_t)ts.tv_nsec ^ ((uint64_t)getpid() << 40);
    }
    if (f)
        fclose(f);
    v &= 0x7fffffffffffffffull; /* positive: printable the same everywhere */
    return v == 0 ? 1 : (int64_t)v;
}

/* The reason of a refusal, abort or failed reload: whole in reason (255 bytes: the longest
 * message here, a planner refusal with its numbers and the request id, is under 160), its
 * first 95 bytes in last_error (the older field, kept for its readers). */
static void set_reason(bk_rt *rt, int code, const char *msg)
{
    size_t n = strlen(msg);
    if (n > sizeof rt->reason - 1)
        n = sizeof rt->reason - 1;
    memcpy(rt->reason, msg, n);
    rt->reason[n] = '\0';
    if (n > sizeof rt->last_error - 1)
        n = sizeof rt->last_error - 1;
    memcpy(rt->last_error, msg, n);
    rt->last_error[n] = '\0';
    rt->reason_code = code;
}

int bk_rt_init(bk_rt *rt, const bk_robot_model *rm, const char *motions_dir, char *err,
               size_t errlen)
{
    memset(rt, 0, sizeof *rt);
    rt->rm = rm;
    rt->motions_dir = motions_dir;
    rt->kicking_foot = BK_FOOT_RIGHT;
    rt->last_seq = -1;
    bk_rt_stream_init(&rt->stream);
    rt->instance_id = bk_rt_random_instance();
    rt->request_id = -1;
    rt->last_request_id = -1;
    if (bk_motion_set_load_dir(&rt->sets[0], motions_dir, err, errlen) != 0)
        return -1;
    rt->active = 0;
    bk_engine_init(&rt->engine, rm);
    bk_latency_reset(&rt->latency);
    rt->last_beat_us = bk_rt_now_us();
    rt->last_drops_us = rt->last_beat_us;
    return 0;
}

void bk_rt_attach(bk_rt *rt, bk_bus *bus) { rt->bus = bus; }

static void h_sensors(void *c, const bezkick_sensor_frame_t *m) { bk_rt_on_sensors(c, m); }
static void h_request(void *c, const bezkick_kick_request_t *m) { bk_rt_on_kick_request(c, m); }
static void h_drop(void *c, int channel, int reason) { bk_rt_on_drop(c, channel, reason); }
static void h_bad_request(void *c, int64_t id, int64_t inst) { bk_rt_on_bad_request(c, id, inst); }
static void h_command(void *c, const bezkick_joint_command_t *m) { bk_rt_on_command(c, m); }
static void h_status(void *c, const bezkick_engine_status_t *m) { bk_rt_on_status(c, m); }

bk_bus_handlers bk_rt_handlers(bk_rt *rt)
{
    bk_bus_handlers h;
    memset(&h, 0, sizeof h);
    h.ctx = rt;
    h.on_sensors = h_sensors;
    h.on_kick_request = h_request;
    h.on_drop = h_drop;
    h.on_bad_kick_request = h_bad_request;
    h.on_command = h_command;
    h.on_status = h_status;
    return h;
}

static int32_t clamp_count(uint64_t v) { return v > INT32_MAX ? INT32_MAX : (int32_t)v; }

void bk_rt_fill_status(const bk_rt *rt, int64_t sequence, bezkick_engine_status_t *st)
{
    int i;
    uint32_t flags, lat_med_us, lat_p99_us;
    memset(st, 0, sizeof *st);
    st->timestamp_us = bk_rt_now_us();
    st->sequence = sequence;
    if (rt->passive)
        st->state = ST(STATE_PASSIVE);
    else if (rt->stale)
        st->state = BEZKICK_ENGINE_STATUS_T_STATE_HOLD;
    else
        st->state = (int8_t)rt->engine_state;
    for (i = 0; i < 31 && rt->motion[i]; ++i)
        st->motion[i] = (int8_t)rt->motion[i];
    st->kicking_foot = (int8_t)rt->kicking_foot;
    st->request_id = rt->request_id;
    st->last_request_id = rt->last_request_id;
    st->last_request_result = (int8_t)rt->last_request_result;
    st->phase = (int8_t)rt->est.phase;
    /* bk_real_to_float / bk_real_from_float: identity in the float build, the Q16.16
     * conversion in bezkickd-fixed (bk_real.h). */
    st->phase_time = bk_real_to_float(rt->est.phase_time_s);
    st->motion_time = bk_real_to_float(rt->est.motion_time_s);
    st->com_error[0] = bk_real_to_float(rt->est.com_error.x);
    st->com_error[1] = bk_real_to_float(rt->est.com_error.y);
    st->com_error[2] = bk_real_to_float(rt->est.com_error.z);
    st->com_tilt[0] = bk_real_to_float(rt->est.com_tilt[0]);
    st->com_tilt[1] = bk_real_to_float(rt->est.com_tilt[1]);
    st->gyro_offset[0] = bk_real_to_float(rt->est.gyro_offset[0]);
    st->gyro_offset[1] = bk_real_to_float(rt->est.gyro_offset[1]);
    st->yaw_residual = bk_real_to_float(rt->est.yaw_residual_rad);
    /* The engine's bits 0..5 are the wire's FLAG_ bits 1..32 by design (same values); its
     * bits 6..18 (safety, sensor faults, capture step, fallen, the feet rule) are the wire's
     * 65536.. (shifted by 10). */
    flags = (rt->est.flags & 0x3fu) | ((rt->est.flags & 0x7ffc0u) << 10);
    if (rt->request_rejected)
        flags |= BEZKICK_ENGINE_STATUS_T_FLAG_REQUEST_REJECTED;
    else
        flags &= ~(uint32_t)BEZKICK_ENGINE_STATUS_T_FLAG_REQUEST_REJECTED;
    if (rt->stale || !rt->have_frame)
        flags |= BEZKICK_ENGINE_STATUS_T_FLAG_STALE_SENSORS;
    if (rt->reload_failed)
        flags |= BEZKICK_ENGINE_STATUS_T_FLAG_RELOAD_FAILED;
    if (rt->foreign_instance != 0)
        flags |= ST(FLAG_FOREIGN_FIRMWARE);
    if (rt->have_age && rt->age_us > BK_RT_SENSOR_AGE_LIMIT_US)
        flags |= ST(FLAG_SENSOR_DELAYED);
    if (rt->restarted_frame)
        flags |= ST(FLAG_ROBOT_RESTARTED);
    st->flags = (int32_t)flags;
    st->sensor_frames = clamp_count(rt->sensor_frames);
    st->dropped_packets = clamp_count(rt->dropped_packets);
    st->rejected_frames = clamp_count((uint64_t)rt->rejected_frames_bus + rt->est.bad_sensor_frames);
    st->sequence_gaps = clamp_count(rt->stream.gaps);
    st->out_of_order = clamp_count(rt->stream.out_of_order);
    st->rejected_requests = clamp_count(rt->rejected_requests);
    st->watchdog_trips = clamp_count(rt->watchdog_trips);
    bk_latency_summary(&rt->latency, &lat_med_us, &lat_p99_us); /* computed once a second */
    st->latency_median = (float)lat_med_us * 1e-6f;
    st->latency_p99 = (float)lat_p99_us * 1e-6f;
    st->latency_max = (float)rt->latency.max_us * 1e-6f;
    for (i = 0; i < 95 && rt->last_error[i]; ++i)
        st->last_error[i] = (int8_t)rt->last_error[i];
    for (i = 0; i < BK_RT_REASON_LEN - 1 && rt->reason[i]; ++i)
        st->reason[i] = (int8_t)rt->reason[i];
    st->reason_code = (int16_t)rt->reason_code;
    st->robot_session = rt->robot_session;
    st->robot_restarts = clamp_count(rt->robot_restarts);
    st->sensor_age = (float)rt->age_us * 1e-6f;
    st->sensor_age_max = (float)rt->age_max_us * 1e-6f;
    st->delayed_frames = clamp_count(rt->delayed_frames);
    st->instance_id = rt->instance_id;
    st->request_state = (int8_t)rt->request_state;
    st->abort_reason = (int8_t)rt->abort_reason;
    st->fallen = (int32_t)rt->est.fall_state;
    st->foreign_instance = rt->foreign_instance;
    st->foreign_packets = clamp_count(rt->foreign_packets);
    st->queue_drops = clamp_count(rt->queue_drops);
    st->resyncs = clamp_count(rt->stream.resyncs);
    st->speed_limited_joints = clamp_count(rt->est.speed_limited_joints);
    st->accel_limited_joints = clamp_count(rt->est.accel_limited_joints);
    st->swing_limited_frames = clamp_count((uint64_t)rt->est.swing_scaled_frames +
                                           rt->est.swing_floor_frames);
    st->sensor_fault_frames[0] = clamp_count(rt->est.gyro_fault_frames);
    st->sensor_fault_frames[1] = clamp_count(rt->est.joint_fault_frames);
    st->sensor_fault_frames[2] = clamp_count(rt->est.joint_deviation_frames);
    {
        const bk_kick_plan_info *pi = bk_engine_plan_info(&rt->engine);
        if (pi != NULL) {
            st->plan_refusal = (int8_t)pi->refusal;
            st->ball_clamp_m = bk_real_to_float(pi->contact_reach_m);
            st->swing_clamp_m = bk_real_to_float(pi->swing_clamp_m);
            st->kick_position[0] = bk_real_to_float(pi->kick_position.x);
            st->kick_position[1] = bk_real_to_float(pi->kick_position.y);
        }
        if (rt->other_foot_refused)
            st->plan_refusal = ST(PLAN_OTHER_FOOT);
    }
}

static void publish_status(bk_rt *rt, int64_t sequence)
{
    bezkick_engine_status_t st;
    bk_rt_fill_status(rt, sequence, &st);
    if (bk_bus_publish_status(rt->bus, &st) != 0) {
        if (rt->publish_errors++ == 0)
            bk_log(BK_LOG_WARN, "status publish failed: %s", strerror(errno));
    }
}

/* The running request ended without its DONE. */
static void abort_request(bk_rt *rt, int reason, int code, const char *why)
{
    if (rt->request_state != ST(REQ_ACCEPTED) && rt->request_state != ST(REQ_UPDATED) &&
        rt->request_state != ST(REQ_RUNNING))
        return;
    rt->request_state = ST(REQ_ABORTED);
    rt->abort_reason = reason;
    if (rt->last_request_id == rt->request_id)
        rt->last_request_result = ST(REQUEST_ABORTED);
    {
        char msg[BK_RT_REASON_LEN];
        snprintf(msg, sizeof msg, "request %lld aborted: %s", (long long)rt->request_id, why);
        set_reason(rt, code, msg);
        bk_log(BK_LOG_WARN, "%s", msg);
    }
}

/* A restarted robot side: what the engine knew about the old one (its pose, sensor health
 * histories, the running motion, the clock) is gone; start as at bezkickd's start. */
static void robot_restarted(bk_rt *rt, const bezkick_sensor_frame_t *m, int64_t prev_seq,
                            int new_session)
{
    char why[160];
    snprintf(why, sizeof why, "the robot side restarted (%s, frame %lld after %lld)",
             new_session ? "new robot session" : "its sequence or clock went back",
             (long long)m->sequence, (long long)prev_seq);
    abort_request(rt, ST(ABORT_ROBOT_RESTART), ST(REASON_ABORT_ROBOT_RESTART), why);
    bk_log(BK_LOG_WARN, "%s: engine and sensor health reset", why);
    bk_engine_init(&rt->engine, rt->rm);
    memset(&rt->est, 0, sizeof rt->est);
    rt->engine_state = BK_ENGINE_STAND;
    rt->first_ts_us = m->timestamp_us;
    rt->engine_clock_us = 0;
    rt->have_age = 0;
    rt->robot_restarts = bk_rt_add_sat_u32(rt->robot_restarts, 1);
    rt->restarted_frame = 1;
}

/* Sensor age of an accepted frame received at rx_us (our clock); see bk_rt_daemon.h. */
static void sensor_age(bk_rt *rt, int64_t rx_us, int64_t ts_us)
{
    const int64_t off = bk_rt_sub_sat(rx_us, ts_us);
    if (!rt->have_age || off < rt->age_base_us) {
        rt->age_base_us = off;
        rt->have_age = 1;
    } else {
        rt->age_base_us = bk_rt_sub_sat(rt->age_base_us, -BK_RT_AGE_DRIFT_US);
        if (rt->age_base_us > off)
            rt->age_base_us = off;
    }
    rt->age_us = bk_rt_sub_sat(off, rt->age_base_us);
    if (rt->age_us > rt->age_max_us)
        rt->age_max_us = rt->age_us;
    if (rt->age_us > BK_RT_SENSOR_AGE_LIMIT_US)
        rt->delayed_frames = bk_rt_add_sat_u32(rt->delayed_frames, 1);
}

void bk_rt_on_sensors(bk_rt *rt, const bezkick_sensor_frame_t *m)
{
    int64_t t0 = bk_rt_now_us(), t1;
    bk_sensors s;
    bk_joint_command cmd;
    bezkick_joint_command_t out;
    int i, resumed, kind, was_running, new_session;
    int64_t dt_us, prev_seq, prev_ts;
    bk_real dt;

    if (rt->passive)
        return; /* another instance commands this robot */
    rt->restarted_frame = 0;
    new_session = m->robot_session != 0 && m->robot_session != rt->robot_session;
    if (new_session && rt->have_frame && !rt->stale) {
        /* A live stream is not handed to another robot side: that one waits for the
         * watchdog (a restart is never quicker than 60 ms). */
        rt->session_drops = bk_rt_add_sat_u32(rt->session_drops, 1);
        rt->stream.out_of_order = bk_rt_add_sat_u32(rt->stream.out_of_order, 1);
        bk_log(BK_LOG_DEBUG, "frame %lld of robot session %016llx dropped: session %016llx is live",
               (long long)m->sequence, (unsigned long long)m->robot_session,
               (unsigned long long)rt->robot_session);
        return;
    }
    prev_seq = rt->last_seq;
    prev_ts = rt->stream.last_ts_us;
    if (new_session && rt->have_frame)
        bk_rt_stream_forget(&rt->stream); /* a new robot side: its first frame starts the stream */
    kind = bk_rt_stream_accept(&rt->stream, m->sequence, rt->stale);
    if (kind == BK_RT_FRAME_DROP) {
        bk_log(BK_LOG_DEBUG, "frame %lld dropped: not after %lld", (long long)m->sequence,
               (long long)rt->last_seq);
        return;
    }
    if (kind == BK_RT_FRAME_RESYNC)
        bk_log(BK_LOG_WARN, "sequence jumped (%lld after %lld) and was continued for %d frames: resynchronised",
               (long long)m->sequence, (long long)rt->last_seq, BK_RT_RESYNC_RUN);
    if (rt->have_frame && (new_session || (kind == BK_RT_FRAME_RESYNC &&
                                           (m->sequence < prev_seq || m->timestamp_us < prev_ts))))
        robot_restarted(rt, m, prev_seq, new_session);
    if (m->robot_session != 0)
        rt->robot_session = m->robot_session;
    resumed = rt->stale;
    if (!rt->have_frame)
        rt->first_ts_us = m->timestamp_us;
    if (resumed)
        bk_log(BK_LOG_INFO, "sensor frames resumed at %lld", (long long)m->sequence);

    memset(&s, 0, sizeof s);
    /* time since the first frame, saturated: a forged timestamp cannot overflow it (wrapped
     * every 2048 s in the fixed build, bk_real.h) */
    s.time_s = bk_real_time_from_us(bk_rt_sub_sat(m->timestamp_us, rt->first_ts_us));
    for (i = 0; i < BK_NUM_JOINTS; ++i)
        s.joints[i] = bk_real_from_float(m->joint_position[i]);
    s.gyro = bk_v3(bk_real_from_float(m->gyro[0]), bk_real_from_float(m->gyro[1]),
                   bk_real_from_float(m->gyro[2]));
    s.accel = bk_v3(bk_real_from_float(m->accel[0]), bk_real_from_float(m->accel[1]),
                    bk_real_from_float(m->accel[2]));
    s.torso_roll = bk_real_from_float(m->torso_angle[0]);
    s.torso_pitch = bk_real_from_float(m->torso_angle[1]);
    for (i = 0; i < 8; ++i)
        s.fsr[i] = bk_real_from_float(m->fsr[i]);

    was_running = rt->engine_state == BK_ENGINE_RUNNING;
    /* dt from two readings of the engine's own clock (the sum of the steps' dt): in Q16.16
     * 20 ms is 1310.72 LSB, and rounding the readings instead of each dt keeps the rounding
     * from accumulating (bk_real.h, bk_real_dt_from_us); in float it is dt_us * 1e-6. */
    dt_us = bk_rt_stream_dt_us(&rt->stream, kind, m->timestamp_us);
    dt = bk_real_dt_from_us(rt->engine_clock_us, rt->engine_clock_us + dt_us);
    rt->engine_clock_us += dt_us;
    if (rt->engine_clock_us >= BK_RT_ENGINE_CLOCK_WRAP_US)
        rt->engine_clock_us -= BK_RT_ENGINE_CLOCK_WRAP_US;
    bk_engine_step(&rt->engine, &s, dt, &cmd, &rt->est);

    memset(&out, 0, sizeof out);
    out.sequence = m->sequence;
    out.instance_id = rt->instance_id;
    for (i = 0; i < BK_NUM_JOINTS; ++i) {
        out.joint_position[i] = bk_real_to_float(cmd.position[i]);
        out.joint_stiffness[i] = bk_real_to_float(cmd.stiffness[i]);
    }
    out.timestamp_us = bk_rt_now_us();
    if (bk_bus_publish_command(rt->bus, &out) != 0) {
        if (rt->publish_errors++ == 0)
            bk_log(BK_LOG_WARN, "command publish failed: %s", strerror(errno));
    } else {
        rt->commands++;
    }
    t1 = bk_rt_now_us();
    sensor_age(rt, t0, m->timestamp_us);
    bk_latency_add(&rt->latency, (uint32_t)(t1 - t0 < 0 ? 0 : (t1 - t0 > 100000000 ? 100000000 : t1 - t0)));

    rt->have_frame = 1;
    rt->stale = 0;
    rt->last_seq = m->sequence;
    rt->last_rx_us = t1;
    rt->sensor_frames = bk_rt_add_sat_u32(rt->sensor_frames, 1);
    rt->engine_state = rt->est.state;
    if (rt->est.state == BK_ENGINE_DONE) {
        if (rt->request_state != ST(REQ_ABORTED))
            rt->request_state = ST(REQ_DONE);
        bk_log(BK_LOG_INFO, "motion '%s' done at frame %lld", rt->motion, (long long)m->sequence);
    } else if (rt->est.state == BK_ENGINE_RUNNING) {
        if (rt->request_state == ST(REQ_ACCEPTED) || rt->request_state == ST(REQ_UPDATED))
            rt->request_state = ST(REQ_RUNNING);
    } else if (was_running) {
        if (rt->est.abort_reason == BK_ABORT_FELL)
            abort_request(rt, ST(ABORT_FELL), ST(REASON_ABORT_FELL), "fell");
        else
            abort_request(rt, ST(ABORT_ENGINE), ST(REASON_ABORT_ENGINE),
                          "the engine ended the motion before its end");
    }
    publish_status(rt, m->sequence);
}

/* Another instance heard: count it; yield to an active one that has answered more frames
 * (equal: the smaller id). */
static void foreign(bk_rt *rt, int64_t id, const bezkick_engine_status_t *st)
{
    int yield;
    if (id == rt->instance_id)
        return; /* our own echo */
    rt->foreign_packets = bk_rt_add_sat_u32(rt->foreign_packets, 1);
    if (rt->foreign_instance != id) {
        rt->foreign_instance = id;
        bk_log(BK_LOG_WARN, "another firmware instance %016llx is on the bus (we are %016llx)",
               (unsigned long long)id, (unsigned long long)rt->instance_id);
    }
    if (!st || rt->passive || st->state == ST(STATE_PASSIVE))
        return;
    yield = (uint32_t)(st->sensor_frames < 0 ? 0 : st->sensor_frames) > rt->sensor_frames ||
            ((uint32_t)(st->sensor_frames < 0 ? 0 : st->sensor_frames) == rt->sensor_frames &&
             (uint64_t)id < (uint64_t)rt->instance_id);
    if (!yield)
        return;
    rt->passive = 1;
    bk_log(BK_LOG_ERROR,
           "firmware instance %016llx commands this robot (%d frames answered, we %u): "
           "we stop commanding; restart us when it is gone",
           (unsigned long long)id, (int)st->sensor_frames, rt->sensor_frames);
    abort_request(rt, ST(ABORT_FOREIGN_FIRMWARE), ST(REASON_ABORT_FOREIGN),
                  "another firmware instance commands the robot");
    rt->last_beat_us = bk_rt_now_us();
    publish_status(rt, rt->last_seq);
}

void bk_rt_on_command(bk_rt *rt, const bezkick_joint_command_t *m) { foreign(rt, m->instance_id, NULL); }
void bk_rt_on_status(bk_rt *rt, const bezkick_engine_status_t *m) { foreign(rt, m->instance_id, m); }

/* Refuse request id (already last_request_id): result REQUEST_*, code REASON_*; why starts
 * with "request <id>: " (every message here and in bk_rt_request.c does). */
static void refuse(bk_rt *rt, int64_t id, int result, int code, const char *why)
{
    rt->last_request_result = result;
    rt->rejected_requests = bk_rt_add_sat_u32(rt->rejected_requests, 1);
    rt->request_rejected = 1;
    set_reason(rt, code, why);
    bk_log(BK_LOG_WARN, "request %lld refused (result %d, reason %d): %s", (long long)id, result,
           code, why);
}

/* A motion of an accepted request is under way (until its DONE or abort). */
static int running(const bk_rt *rt)
{
    return rt->engine_state == BK_ENGINE_RUNNING &&
           (rt->request_state == ST(REQ_ACCEPTED) || rt->request_state == ST(REQ_UPDATED) ||
            rt->request_state == ST(REQ_RUNNING));
}

static void bk_rt_on_kick_request_foot(bk_rt *rt, const bezkick_kick_request_t *m);

void bk_rt_on_kick_request(bk_rt *rt, const bezkick_kick_request_t *m)
{
    char err[256];
    if (m->firmware_instance != 0 && m->firmware_instance != rt->instance_id)
        return; /* addressed to another instance: not ours to answer (that one does) */
    rt->last_request_id = m->request_id;
    if (m->kicking_foot == BK_RT_FOOT_EITHER) {
        /* The planner's foot (bk_rt_foot.h); a running kick keeps its own. */
        bezkick_kick_request_t q = *m;
        q.kicking_foot = (int8_t)(running(rt) ? rt->kicking_foot
                                              : bk_rt_choose_foot(rt->rm, &rt->sets[rt->active], m, err, sizeof err));
        if (q.kicking_foot < 0) {
            rt->other_foot_refused = 0;
            refuse(rt, m->request_id, ST(REQUEST_OUT_OF_REGION), ST(REASON_OUT_OF_REGION), err);
            publish_status(rt, rt->last_seq);
            return;
        }
        bk_rt_on_kick_request_foot(rt, &q);
        return;
    }
    bk_rt_on_kick_request_foot(rt, m);
}

/* A request with its foot given (0 or 1; anything else is refused by the conversion). */
static void bk_rt_on_kick_request_foot(bk_rt *rt, const bezkick_kick_request_t *m)
{
    bk_kick_request req;
    char err[256];
    int rc;
    rc = bk_rt_request_convert(m, &rt->sets[rt->active], &req, err, sizeof err);
    rt->other_foot_refused = rc == ST(REQUEST_OUT_OF_REGION); /* the only conversion refusal so */
    if (rc != 0) {
        refuse(rt, m->request_id, rc,
               rc == ST(REQUEST_UNKNOWN_MOTION)   ? ST(REASON_UNKNOWN_MOTION)
               : rc == ST(REQUEST_OUT_OF_REGION) ? ST(REASON_OUT_OF_REGION)
                                                  : ST(REASON_INVALID_FIELD),
               err);
    } else if (rt->passive) {
        snprintf(err, sizeof err, "request %lld: firmware instance %016llx commands this robot",
                 (long long)m->request_id, (unsigned long long)rt->foreign_instance);
        refuse(rt, m->request_id, ST(REQUEST_BUSY), ST(REASON_PASSIVE), err);
    } else if (!rt->have_frame || rt->stale) {
        /* A kick needs the measured pose to start from and sensors to balance on. */
        snprintf(err, sizeof err, "request %lld: no sensor stream (%s)", (long long)m->request_id,
                 rt->have_frame ? "stale" : "no frame yet");
        refuse(rt, m->request_id, ST(REQUEST_BUSY), ST(REASON_NO_SENSORS), err);
    } else if (running(rt) && (m->request_id != rt->request_id ||
                               m->firmware_instance != rt->instance_id)) {
        /* The running kick belongs to its request: only that request, addressed to us, may
         * re-plan it; anyone else is told so and changes nothing. */
        snprintf(err, sizeof err,
                 "request %lld: busy: motion '%s' of request %lld is running (only request %lld "
                 "with firmware_instance %016llx may update it)",
                 (long long)m->request_id, rt->motion, (long long)rt->request_id,
                 (long long)rt->request_id, (unsigned long long)rt->instance_id);
        refuse(rt, m->request_id, ST(REQUEST_BUSY), ST(REASON_BUSY), err);
    } else {
        rc = bk_engine_start(&rt->engine, &req);
        if (rc == BK_START_OK || rc == BK_START_UPDATED) {
            int i;
            rt->last_request_result = rc == BK_START_OK ? BEZKICK_ENGINE_STATUS_T_REQUEST_STARTED
                                                        : BEZKICK_ENGINE_STATUS_T_REQUEST_UPDATED;
            rt->request_id = m->request_id;
            rt->request_state = rc == BK_START_OK ? ST(REQ_ACCEPTED) : ST(REQ_UPDATED);
            rt->abort_reason = ST(ABORT_NONE);
            rt->request_rejected = 0;
            rt->reason_code = ST(REASON_NONE);
            rt->reason[0] = '\0';
            rt->kicking_foot = m->kicking_foot;
            for (i = 0; i < 31 && req.motion->name[i]; ++i) /* the chosen one for "kick" */
                rt->motion[i] = req.motion->name[i];
            rt->motion[i] = '\0';
            if (rc == BK_START_OK)
                rt->engine_state = BK_ENGINE_RUNNING;
            bk_log(BK_LOG_INFO, "request %lld: motion '%s' %s (foot %s, ball %.3f %.3f %.3f, dir %.1f deg)",
                   (long long)m->request_id, rt->motion, rc == BK_START_OK ? "started" : "updated",
                   m->kicking_foot ? "right" : "left", (double)m->ball_position[0],
                   (double)m->ball_position[1], (double)m->ball_position[2],
                   (double)m->target_direction * 57.29577951308232); /* deg out as deg in */
        } else if (rc == BK_START_BUSY) {
            snprintf(err, sizeof err, "request %lld: busy: motion '%s' is running",
                     (long long)m->request_id, rt->motion);
            refuse(rt, m->request_id, ST(REQUEST_BUSY), ST(REASON_BUSY), err);
        } else if (rc == BK_START_FALLEN) {
            snprintf(err, sizeof err, "request %lld: the robot is falling or down",
                     (long long)m->request_id);
            refuse(rt, m->request_id, ST(REQUEST_FALLEN), ST(REASON_FALLEN), err);
        } else if (rc == BK_START_OUT_OF_REGION) {
            const bk_kick_plan_info *pi = bk_engine_plan_info(&rt->engine);
            snprintf(err, sizeof err, "request %lld: %s (%.0f mm along, %.0f mm across the kick line)",
                     (long long)m->request_id, bk_kick_plan_refusal_text(pi->refusal),
                     1000.0 * (double)bk_real_to_float(pi->along_m), 1000.0 * (double)bk_real_to_float(pi->side_m));
            refuse(rt, m->request_id, ST(REQUEST_OUT_OF_REGION), ST(REASON_OUT_OF_REGION), err);
        } else {
            snprintf(err, sizeof err,
                     "request %lld: engine refused it (motion, foot, ball or points invalid)",
                     (long long)m->request_id);
            refuse(rt, m->request_id, ST(REQUEST_INVALID), ST(REASON_ENGINE), err);
        }
    }
    /* Answer at once (sequence of the last frame), so the sender need not wait a frame. */
    publish_status(rt, rt->last_seq);
}

void bk_rt_on_drop(bk_rt *rt, int channel, int reason)
{
    if (reason == BK_BUS_DROP_NON_FINITE && channel == BK_BUS_SENSORS) {
        rt->rejected_frames_bus++;
        bk_log(BK_LOG_DEBUG, "sensor frame with a non-finite value dropped");
    } else {
        rt->dropped_packets++;
        bk_log(BK_LOG_DEBUG, "packet dropped on channel %d (reason %d)", channel, reason);
    }
}

void bk_rt_on_bad_request(bk_rt *rt, int64_t request_id, int64_t firmware_instance)
{
    char err[128];
    if (firmware_instance != 0 && firmware_instance != rt->instance_id)
        return; /* another instance's, as in bk_rt_on_kick_request */
    rt->last_request_id = request_id;
    snprintf(err, sizeof err, "request %lld: a field is NaN or infinite", (long long)request_id);
    refuse(rt, request_id, ST(REQUEST_INVALID), ST(REASON_NON_FINITE), err);
    publish_status(rt, rt->last_seq);
}

void bk_rt_tick(bk_rt *rt, int64_t now_us)
{
    if (now_us - rt->last_drops_us >= 1000000) {
        uint64_t d = bk_bus_queue_drops(rt->bus);
        rt->last_drops_us = now_us;
        if (d > rt->queue_drops) {
            bk_log(BK_LOG_WARN, "%llu packets lost before decoding (receive queue full)",
                   (unsigned long long)(d - rt->queue_drops));
            rt->queue_drops = d > UINT32_MAX ? UINT32_MAX : (uint32_t)d;
        }
    }
    if (rt->passive) {
        /* say so once a second; nothing else to do */
        if (now_us - rt->last_beat_us >= 1000000) {
            rt->last_beat_us = now_us;
            publish_status(rt, rt->last_seq);
        }
        return;
    }
    if (rt->have_frame && !rt->stale && now_us - rt->last_rx_us > BK_RT_WATCHDOG_US) {
        rt->stale = 1;
        rt->watchdog_trips++;
        rt->last_beat_us = now_us;
        bk_log(BK_LOG_WARN, "no sensor frame for %lld ms after %lld: holding the last command",
               (long long)((now_us - rt->last_rx_us) / 1000), (long long)rt->last_seq);
        publish_status(rt, rt->last_seq);
        return;
    }
    if ((rt->stale || !rt->have_frame) && now_us - rt->last_beat_us >= BK_RT_FRAME_US) {
        rt->last_beat_us = now_us;
        publish_status(rt, rt->last_seq);
    }
}

int bk_rt_next_timeout_ms(const bk_rt *rt, int64_t now_us)
{
    int64_t due;
    if (rt->passive)
        return 20;
    if (rt->have_frame && !rt->stale)
        due = rt->last_rx_us + BK_RT_WATCHDOG_US + 1000 - now_us;
    else
        due = rt->last_beat_us + BK_RT_FRAME_US - now_us;
    if (due <= 0)
        return 0;
    due = (due + 999) / 1000;
    return due > 20 ? 20 : (int)due;
}

int bk_rt_reload(bk_rt *rt)
{
    char err[512];
    int next = 1 - rt->active;
    /* The inactive set may be the one a running motion came from: the engine keeps its own
     * copy and only compares the pointer, so overwriting it is safe. */
    if (bk_motion_set_load_dir(&rt->sets[next], rt->motions_dir, err, sizeof err) != 0) {
        rt->reload_failed = 1;
        set_reason(rt, ST(REASON_RELOAD_FAILED), err);
        bk_log(BK_LOG_ERROR, "motion reload failed, keeping the old set: %s", err);
        return -1;
    }
    rt->active = next;
    rt->reload_failed = 0;
    bk_log(BK_LOG_INFO, "motions reloaded from %s: %d motion(s)", rt->motions_dir,
           rt->sets[next].count);
    return 0;
}
