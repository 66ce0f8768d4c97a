// scenario.hpp - what nao_sim does with the simulated robot: stand, kick, pendulum. The
// firmware is reached through FirmwareLink (nao_sim puts the bus behind it; tests can put a
// local controller behind it), so the scenarios know no transport.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "sim_world.hpp"

namespace naosim {

// The firmware's status, as much as the scenarios and the trace use (engine_status_t).
struct FirmwareStatus {
    bool valid = false;
    int64_t sequence = -1;
    int state = 0;                 // 0 stand, 1 running, 2 done, 3 hold
    int phase = -1;
    int64_t request_id = 0;        // the request last_request_result answers (last_request_id)
    int last_request_result = 0;   // REQUEST_* of engine_status_t
    double com_tilt[2] = {0, 0};   // rad
    double gyro_offset[2] = {0, 0};// rad: hip roll, hip pitch
    int64_t flags = 0;             // FLAG_* of engine_status_t
    std::string motion, last_error;
    std::string reason;            // the whole reason text (engine_status_t.reason, issue 22)
    int reason_code = 0;           // REASON_*
    // issue 13: who answers, and what became of the accepted request
    int64_t instance_id = 0;       // the firmware instance that sent this status
    int64_t accepted_id = -1;      // request_id: the last accepted request
    int request_state = 0;         // REQ_* of accepted_id
    int abort_reason = 0;          // ABORT_*
    int kicking_foot = -1;         // FOOT_* of the running (or last) motion
};

struct KickRequest {
    int64_t request_id = 0;
    std::string motion;
    int kicking_foot = 1;          // 0 left, 1 right, 2 either (the firmware picks)
    double ball[3] = {0, 0, 0};    // robot frame, m
    double target_direction = 0;   // rad
    double target_distance = 0;    // m, 0 = full power
    bool use_ball = false, com_balance = true, gyro_balance = true;
    int64_t firmware_instance = 0; // 0: any firmware; an update names the one that accepted
};

class FirmwareLink {
public:
    virtual ~FirmwareLink() = default;
    // Send this frame's sensors and get the command to act on. Lockstep: blocks for the answer
    // with the frame's sequence number; real time: waits for the next 20 ms tick and returns
    // the newest command (*fresh false when the answer to this frame was late). Returns false
    // with a message on a fatal error (timeout, transport failure).
    virtual bool exchange(const SensorFrame &s, JointCommand *cmd, bool *fresh, std::string *err) = 0;
    virtual bool send_kick_request(const KickRequest &r, std::string *err) = 0;
    // A frame lost on the wire (sim_fault.hpp): it never reaches the firmware, but its 20 ms
    // still pass in real time (the firmware's watchdog sees the silence, the deadline is
    // missed) and whatever command arrives meanwhile is applied. Lockstep: nothing to wait
    // for, no command (cmd->sequence -1).
    virtual bool skip_frame(const SensorFrame &s, JointCommand *cmd, bool *fresh, std::string *err)
    {
        (void)s;
        (void)err;
        cmd->sequence = -1;
        *fresh = false;
        return true;
    }
    // Put an old frame on the wire now, with no wait for an answer (a reordered packet that
    // arrives late). Links without a wire of their own (LoLA) ignore it.
    virtual bool send_late(const SensorFrame &s, std::string *err)
    {
        (void)s;
        (void)err;
        return true;
    }
    virtual const FirmwareStatus &status() const = 0;
    virtual int64_t missed_deadlines() const { return 0; }
    // Frames whose sensor data were answered by commands of two or more firmware instances,
    // and how many instances were heard (a robot has one firmware).
    virtual int64_t double_answered_frames() const { return 0; }
    virtual int firmware_instances() const { return 1; }
};

struct ScenarioConfig {
    std::string scenario = "stand";  // stand | kick | pendulum
    std::string motion;              // default per scenario (docs/sim.md)
    int foot = 1;                    // kicking foot (kick) / lifted foot (pendulum): 0 L, 1 R;
                                     // 2 (kick only): either, the firmware picks
    bool ball_given = false;
    double ball_x = 0, ball_y = 0;   // robot frame, m
    double target_deg = 0;
    double target_distance_m = 0;  // --distance: requested ball distance, 0 = full power
    bool balance = true;
    double duration_s = -1;          // <0: scenario default
    double pendulum_dir_deg = 0;     // swing direction in the robot frame: 0 = from behind
    double pendulum_wait_s = 3.0;    // after the one-leg request, before the release
    double pendulum_mass_kg = 0.5;   // the paper's rig (section 5.2): 500 g bob,
    double pendulum_rope_m = 0.45;   // 45 cm rope (pivot to bob centre) from the 80 cm rack,
    double pendulum_angle_deg = 90;  // released with the rope horizontal
    bool pendulum_in_kick = false;   // kick: release the bob pendulum_wait_s after the request too
    bool realtime = false;
    std::string transport = "lcm";
    int64_t request_id = 1;          // distinct per trial, so the status echo is unambiguous
    // Perception of the ball (docs/sim.md "Perception"): --ball-noise SD overrides the model's
    // sigma (< 0: the model's); --ball-offset adds a fixed error to the request's ball;
    // --ball-updates N re-sends the request (same id) every N frames while the kick runs and
    // the ball has not moved, each with a fresh perception without the offset (a behaviour
    // correcting its estimate: the planner re-applies the points at the next phase start).
    double ball_noise_sd_m = -1;
    double ball_offset_x = 0, ball_offset_y = 0;
    int ball_update_frames = 0;
};

struct Outcome {
    std::string scenario, motion, error, request_error;
    uint64_t seed = 0;
    bool fell = false, settled = false, realtime = false;
    double fall_time_s = -1, max_torso_tilt_deg = 0, final_torso_tilt_deg = 0;
    double ball_distance_m = 0, ball_direction_deg = 0, target_direction_deg = 0;
    double target_distance_m = 0;  // the request's distance (0 = full power)
    double ball_start[2] = {0, 0}, ball_perceived[3] = {0, 0, 0}, ball_final[2] = {0, 0};
    double ball_speed_max_m_s = 0;
    int ball_updates = 0;            // update requests sent (--ball-updates)
    double ball_last_update[2] = {0, 0};  // the last update's perceived ball
    int request_result = 0;          // the firmware's answer; -4 (ABORTED) when it was abandoned
    std::string request_state;       // this run's request: done, aborted, refused, running, unanswered
    int kicked_with = -1;            // the foot the firmware ran the request with (0 L, 1 R; -1 none)
    int64_t two_instance_frames = 0; // frames answered by two firmware instances
    // frames (sampled at each frame's start) with a left-leg geom in contact with a right-leg
    // one, and the deepest such contact, m
    int64_t legs_contact_frames = 0;
    double legs_contact_depth_max_m = 0;
    std::string legs_contact_geoms;  // the deepest contact's two geoms, "a/b"
    int firmware_instances = 0;
    bool has_ball = false, has_pendulum = false, has_direction = false;
    int64_t impact_frame = -1, release_frame = -1, kick_frame = -1;
    double impact_speed_m_s = 0, pendulum_dir_deg = 0;
    double pendulum_mass_kg = 0, pendulum_rope_m = 0, pendulum_angle_deg = 0;
    int64_t frames = 0, missed_deadlines = 0;
    double sim_seconds = 0, wall_seconds = 0, physics_wall_seconds = 0;
    double exchange_wall_seconds = 0;  // in FirmwareLink::exchange: transport + firmware
    double coupling_error_max_rad = 0;
    int64_t status_flags_seen = 0;     // OR of the firmware status' FLAG_* bits over the trial
    double substepped_share = 0;       // share of the physics steps run in sub-steps
    double frame_dt_s = kFrameDt;      // s per frame (sim_params.hpp)
    std::string transport;
    std::string physics;               // the model options in force, a JSON object (docs/sim.md)
    int exit_code = 0;                 // nao_sim's exit code for this trial (nao_sim --help)
};

// Run one scenario from a reset. Writes one trace row per frame when trace != nullptr.
// Returns false (and sets out->error) when the run could not be completed.
bool run_scenario(SimWorld &w, FirmwareLink &link, const ScenarioConfig &c, FILE *trace,
                  Outcome *out);

// Least-squares line through the ball's ground path (total least squares, Eigen), oriented
// along the net displacement; angle in the world, rad. Needs >= 2 distinct points.
bool fit_direction(const std::vector<Eigen::Vector2d> &path, double *angle_rad);

// The outcome as JSON, one key per line, in a fixed order (wall-clock keys last: wall_seconds,
// realtime_factor, outside_physics_share, firmware_wait_share).
std::string outcome_json(const Outcome &o);

}  // namespace naosim
