// scenario.cpp - the stand, kick and pendulum scenarios, the outcome and the per-frame trace.
#include "scenario.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <vector>

namespace naosim {

namespace {

constexpr double kDeg = 180.0 / M_PI;
constexpr double kSettleMin_s = 1.0;      // stand at least this long before a kick / lift
constexpr double kSettleMax_s = 5.0;      // then kick anyway (outcome "settled": false)
constexpr double kStillGyro = 0.05;       // rad/s: "stands still" below this...
constexpr double kStillSpeed = 0.01;      // m/s torso speed...
constexpr double kStill_s = 0.5;           // ...for 0.5 s
constexpr double kBallStill_s = 0.2;       // ball below kBallStopped this long: stopped
constexpr double kBallStopped = 0.005;    // m/s
constexpr double kBallMoved = 0.02;       // m: path points closer to the start are not fitted
constexpr double kBobRadius = 0.03;       // m, scene.xml pendulum_bob
constexpr double kAfterFall_s = 1.0;      // keep simulating this long after a fall
// and this long after a refused kick request: the firmware keeps standing, so nothing is left
// to measure (the region experiments' refused balls ran the whole 20 s, twice a kick's time)
constexpr double kAfterRefusal_s = 1.0;

double wrap_deg(double a)
{
    a = std::fmod(a + 180.0, 360.0);
    if (a < 0)
        a += 360.0;
    return a - 180.0;
}

double yaw_of(const Eigen::Matrix3d &R) { return std::atan2(R(1, 0), R(0, 0)); }

void trace_header(FILE *f)
{
    std::fprintf(f, "frame,time_s,gyro_true_x,gyro_true_y,gyro_true_z,gyro_meas_x,gyro_meas_y,"
                    "gyro_meas_z,torso_roll,torso_pitch,torso_tilt_deg,com_tilt_x,com_tilt_y,"
                    "gyro_offset_roll,gyro_offset_pitch,state,phase,ball_x,ball_y,pendulum_contact");
    for (const char *n : kJointNames)
        std::fprintf(f, ",cmd_%s", n);
    for (const char *n : kJointNames)
        std::fprintf(f, ",meas_%s", n);
    // Poses for replay (tools/nao_replay): torso origin and orientation (world, quaternion
    // w x y z), ball centre and orientation, the pendulum rig's place and yaw and the rope angle.
    std::fprintf(f, ",torso_x,torso_y,torso_z,torso_qw,torso_qx,torso_qy,torso_qz,ball_z,ball_qw,"
                    "ball_qx,ball_qy,ball_qz,rig_x,rig_y,rig_yaw,pendulum_angle");
    std::fprintf(f, "\n");
}

bool bob_touches_robot(SimWorld &w)
{
    const mjModel *m = w.model();
    const mjData *d = w.data();
    const int bob = mj_name2id(m, mjOBJ_GEOM, "pendulum_bob");
    const int torso = mj_name2id(m, mjOBJ_BODY, "torso");
    for (int i = 0; i < d->ncon; ++i) {
        const int g1 = d->contact[i].geom1, g2 = d->contact[i].geom2;
        if (g1 != bob && g2 != bob)
            continue;
        const int other = g1 == bob ? g2 : g1;
        // Any body of the robot: the robot's bodies are the torso and its descendants.
        int b = m->geom_bodyid[other];
        while (b > 0 && b != torso)
            b = m->body_parentid[b];
        if (b == torso)
            return true;
    }
    return false;
}

// The deepest contact between a left-leg and a right-leg geom now, m (0: none). The legs
// collide in the model (docs/sim.md "Collision geometry"): this is what the physics met when
// the swing foot passes the standing one, beside the engine's own, deliberately larger,
// outline check (bezkick-motion feet: the standing foot's solid plus a 10 mm margin). legs:
// the two legs' root bodies (leg_roots), looked up once per run.
void leg_roots(SimWorld &w, int legs[2])
{
    legs[0] = mj_name2id(w.model(), mjOBJ_BODY, "LPelvis");
    legs[1] = mj_name2id(w.model(), mjOBJ_BODY, "RPelvis");
}

double legs_contact_depth(SimWorld &w, const int legs[2], std::string *pair)
{
    const mjModel *m = w.model();
    const mjData *d = w.data();
    auto side = [&](int geom) {
        for (int b = m->geom_bodyid[geom]; b > 0; b = m->body_parentid[b])
            for (int s = 0; s < 2; ++s)
                if (b == legs[s])
                    return s;
        return -1;
    };
    double depth = 0;
    if (legs[0] < 0 || legs[1] < 0)
        return 0;
    for (int i = 0; i < d->ncon; ++i) {
        const int a = side(d->contact[i].geom1), b = side(d->contact[i].geom2);
        if (a >= 0 && b >= 0 && a != b && -d->contact[i].dist > depth) {
            depth = -d->contact[i].dist;
            const char *n1 = mj_id2name(m, mjOBJ_GEOM, d->contact[i].geom1);
            const char *n2 = mj_id2name(m, mjOBJ_GEOM, d->contact[i].geom2);
            *pair = std::string(n1 ? n1 : "?") + "/" + (n2 ? n2 : "?");
        }
    }
    return depth;
}

}  // namespace

bool fit_direction(const std::vector<Eigen::Vector2d> &path, double *angle_rad)
{
    if (path.size() < 2)
        return false;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto &p : path)
        mean += p;
    mean /= static_cast<double>(path.size());
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (const auto &p : path)
        cov += (p - mean) * (p - mean).transpose();
    if (cov.trace() < 1e-12)
        return false;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
    Eigen::Vector2d dir = es.eigenvectors().col(1);  // largest eigenvalue: the line's direction
    if (dir.dot(path.back() - path.front()) < 0)
        dir = -dir;
    *angle_rad = std::atan2(dir.y(), dir.x());
    return true;
}

namespace {
// The per-frame trace (--trace), kept as numbers during the run and formatted in blocks of
// kRows frames (issue 25: its fprintf calls were two thirds of nao_sim's cost outside mj_step,
// inside the lockstep loop). Each frame's columns are those of trace_header, each with its
// printf conversion; the file's bytes are what the per-frame fprintf wrote. Whatever is left
// is written when the run ends (the destructor: on every return of run_scenario).
class TraceBuffer {
public:
    enum Kind : char { I64, F3, G5, G6, G7, INT };
    explicit TraceBuffer(FILE *f) : f_(f) {}
    ~TraceBuffer() { flush(); }
    TraceBuffer(const TraceBuffer &) = delete;
    TraceBuffer &operator=(const TraceBuffer &) = delete;
    void put(double v, Kind k)
    {
        vals_.push_back(v);
        if (rows_ == 0)
            kinds_.push_back(k);  // the same columns every frame: kinds of the first
    }
    void end_row()
    {
        if (rows_ == 0)
            width_ = vals_.size();
        if (++rows_ % kRows == 0)
            flush();
    }
    void flush()
    {
        if (!f_ || width_ == 0)
            return;
        for (size_t i = 0; i + width_ <= vals_.size(); i += width_) {
            for (size_t c = 0; c < width_; ++c) {
                const double v = vals_[i + c];
                const char *sep = c == 0 ? "" : ",";
                switch (kinds_[c]) {
                case I64: std::fprintf(f_, "%s%lld", sep, static_cast<long long>(v)); break;
                case F3: std::fprintf(f_, "%s%.3f", sep, v); break;
                case G5: std::fprintf(f_, "%s%.5g", sep, v); break;
                case G6: std::fprintf(f_, "%s%.6g", sep, v); break;
                case G7: std::fprintf(f_, "%s%.7g", sep, v); break;
                case INT: std::fprintf(f_, "%s%d", sep, static_cast<int>(v)); break;
                }
            }
            std::fputc('\n', f_);
        }
        vals_.clear();
    }

private:
    static constexpr size_t kRows = 4096;  // frames per block: 80 s of trace, ~3 MB
    FILE *f_;
    std::vector<double> vals_;
    std::vector<Kind> kinds_;
    size_t width_ = 0, rows_ = 0;
};
}  // namespace

bool run_scenario(SimWorld &w, FirmwareLink &link, const ScenarioConfig &c, FILE *trace,
                  Outcome *out)
{
    TraceBuffer tb(trace);
    Outcome &o = *out;
    o = Outcome{};
    o.scenario = c.scenario;
    o.seed = w.params().seed;
    o.realtime = c.realtime;
    o.transport = c.transport;
    {
        // The physics options of this run (nao_sim "Model options"): null = the scene's own.
        const SimParams &sp = w.params();
        char b[320];
        std::snprintf(b, sizeof b,
                      "{\"mass_model\": \"%s\", \"backlash_scale\": %.4g, \"servo_kp_scale\": %.4g, "
                      "\"servo_kd_scale\": %.4g, \"gear_efficiency\": %.4g, \"sole_friction\": %s, "
                      "\"bob_restitution\": %s}",
                      sp.mass_model.c_str(), sp.backlash_scale, sp.servo_kp_scale, sp.servo_kd_scale,
                      sp.servo[kLKneePitch].gear_efficiency,
                      sp.sole_friction >= 0 ? std::to_string(sp.sole_friction).c_str() : "null",
                      sp.bob_restitution >= 0 ? std::to_string(sp.bob_restitution).c_str() : "null");
        o.physics = b;
    }
    o.target_direction_deg = c.target_deg;
    o.target_distance_m = c.target_distance_m;
    const bool kick = c.scenario == "kick", pendulum = c.scenario == "pendulum";
    const bool bob = pendulum || (kick && c.pendulum_in_kick);  // the rig is used (a push in a kick too)
    if (!kick && !pendulum && c.scenario != "stand") {
        o.error = "unknown scenario '" + c.scenario + "' (stand, kick, pendulum)";
        return false;
    }
    // stand_left is authored with the right foot lifted; for --foot left the firmware runs it
    // mirrored (the request's kicking_foot is the lifted foot), standing on the right foot.
    o.motion = !c.motion.empty() ? c.motion : kick ? "kick_forward" : pendulum ? "stand_left" : "";
    const double duration = c.duration_s > 0 ? c.duration_s : kick ? 20.0 : pendulum ? 12.0 : 10.0;

    if (bob && !w.set_pendulum(c.pendulum_mass_kg, c.pendulum_rope_m)) {
        o.error = "pendulum rig: bob mass must be in (0, 5] kg and the rope in [0.10, 0.70] m";
        return false;
    }
    if (bob && !(c.pendulum_angle_deg > 0 && c.pendulum_angle_deg <= 90)) {
        o.error = "pendulum rig: release angle must be in (0, 90] deg";
        return false;
    }
    w.reset(rest_pose());
    if (kick) {
        // Robot frame at reset: hip midpoint above the origin, axes = world axes.
        const double bx = c.ball_given ? c.ball_x : 0.17;  // the kick planner's straight kick position (docs/engine.md)
        const double by = c.ball_given ? c.ball_y : (c.foot == 0 ? 0.05 : -0.05);  // either: the right's
        const Eigen::Vector3d hip = w.hip_mid_pos();
        w.place_ball(hip.x() + bx, hip.y() + by);
        o.has_ball = true;
    }
    o.has_pendulum = bob;
    o.pendulum_dir_deg = c.pendulum_dir_deg;
    o.pendulum_mass_kg = c.pendulum_mass_kg;
    o.pendulum_rope_m = c.pendulum_rope_m;
    o.pendulum_angle_deg = c.pendulum_angle_deg;
    if (trace)
        trace_header(trace);

    // Frame counts from times: a frame is 20 ms on the bus, 12 ms with LoLA's cycle.
    const double frame_dt = w.params().frame_dt_s;
    const int still_frames = static_cast<int>(std::lround(kStill_s / frame_dt));
    const int ball_still_frames = static_cast<int>(std::lround(kBallStill_s / frame_dt));
    o.frame_dt_s = frame_dt;
    const auto wall0 = std::chrono::steady_clock::now();
    const int64_t sub0 = w.substepped_steps();
    const double phys0 = w.mj_step_wall_seconds();
    int still = 0, request_tries = 0;
    bool requested = false, accepted = false, saw_running = false, motion_done = false;
    bool released = false, hit = false;
    int ball_still = 0;
    double request_time = -1, fall_time = -1, bob_speed = 0, refusal_time = -1;
    Eigen::Vector2d ball_start(0, 0);
    std::vector<Eigen::Vector2d> path;
    KickRequest req;
    double kick_yaw = 0;
    int64_t req_instance = 0;  // the firmware instance that accepted this run's request
    int legs_root[2];
    leg_roots(w, legs_root);

    for (;;) {
        const double t = w.time();
        if (t >= duration - 1e-9)
            break;
        if (fall_time >= 0 && t > fall_time + kAfterFall_s)
            break;
        if (refusal_time >= 0 && t > refusal_time + kAfterRefusal_s)
            break;
        SensorFrame s = w.sensor_frame();
        JointCommand cmd;
        bool fresh = false;
        std::string err;
        const auto x0 = std::chrono::steady_clock::now();
        const bool exchanged = link.exchange(s, &cmd, &fresh, &err);
        o.exchange_wall_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - x0).count();
        if (!exchanged) {
            o.error = err;
            break;
        }
        if (cmd.sequence >= 0 && !w.push_command(cmd))
            o.error = "frame " + std::to_string(s.sequence) + ": non-finite joint command refused";
        const FirmwareStatus &st = link.status();
        // In lockstep the robot clock is sim time, not a wall clock: the firmware's sensor
        // age (FLAG_SENSOR_DELAYED, 512) then measures this host's load, not the link, and
        // would make two identical lockstep runs differ; it counts in real time only.
        o.status_flags_seen |= c.realtime ? st.flags : (st.flags & ~static_cast<int64_t>(512));

        // Truth for the outcome, measured at the frame's start.
        const double tilt = w.torso_tilt() * kDeg;
        o.max_torso_tilt_deg = std::max(o.max_torso_tilt_deg, tilt);
        if (fall_time < 0 && (tilt > w.params().fall_tilt_deg || w.torso_height() < w.params().fall_height_m)) {
            o.fell = true;
            fall_time = t;
        }
        std::string legs_pair;
        const double legs = legs_contact_depth(w, legs_root, &legs_pair);
        if (legs > 0) {
            o.legs_contact_frames++;
            if (legs > o.legs_contact_depth_max_m) {
                o.legs_contact_depth_max_m = legs;
                o.legs_contact_geoms = legs_pair;
            }
        }
        const bool contact = bob && released && bob_touches_robot(w);
        if (contact && !hit) {
            hit = true;
            o.impact_frame = w.frame();
            o.impact_speed_m_s = bob_speed;  // the frame before the contact slowed it
        }
        if (released)
            bob_speed = w.pendulum_bob_vel().norm();
        if (trace) {
            const Eigen::Vector3d g = w.true_gyro();
            const Eigen::Vector3d b = w.ball_pos();
            const Eigen::Matrix3d R = w.torso_rot();
            using K = TraceBuffer;
            const double head[20] = {static_cast<double>(s.sequence), t, g.x(), g.y(), g.z(),
                                     s.gyro[0], s.gyro[1], s.gyro[2], std::atan2(R(2, 1), R(2, 2)),
                                     std::asin(std::clamp(-R(2, 0), -1.0, 1.0)), tilt, st.com_tilt[0],
                                     st.com_tilt[1], st.gyro_offset[0], st.gyro_offset[1],
                                     static_cast<double>(st.state), static_cast<double>(st.phase),
                                     b.x(), b.y(), contact ? 1.0 : 0.0};
            static const K::Kind head_kind[20] = {K::I64, K::F3, K::G6, K::G6, K::G6, K::G6, K::G6,
                                                  K::G6, K::G6, K::G6, K::G5, K::G6, K::G6, K::G6,
                                                  K::G6, K::INT, K::INT, K::G6, K::G6, K::INT};
            for (int i = 0; i < 20; ++i)
                tb.put(head[i], head_kind[i]);
            const JointCommand &a = cmd.sequence >= 0 ? cmd : w.active_command();
            for (int j = 0; j < kNumJoints; ++j)
                tb.put(a.position[j], K::G6);
            for (int j = 0; j < kNumJoints; ++j)
                tb.put(s.joint_position[j], K::G6);
            const Eigen::Vector3d tp = w.torso_pos();
            const Eigen::Quaterniond tq(R);
            const Eigen::Vector4d bq = w.ball_quat();
            const Eigen::Vector3d rig = w.pendulum_rig_pose();
            const double tail[16] = {tp.x(), tp.y(), tp.z(), tq.w(), tq.x(), tq.y(), tq.z(), b.z(),
                                     bq[0], bq[1], bq[2], bq[3], rig.x(), rig.y(), rig.z(),
                                     w.pendulum_angle()};
            static const K::Kind tail_kind[16] = {K::G6, K::G6, K::G6, K::G7, K::G7, K::G7, K::G7,
                                                  K::G6, K::G7, K::G7, K::G7, K::G7, K::G6, K::G6,
                                                  K::G6, K::G6};
            for (int i = 0; i < 16; ++i)
                tb.put(tail[i], tail_kind[i]);
            tb.end_row();
        }

        // Scenario logic.
        if (!requested && (kick || pendulum)) {
            const bool calm = w.true_gyro().norm() < kStillGyro &&
                Eigen::Vector3d(w.data()->qvel[0], w.data()->qvel[1], w.data()->qvel[2]).norm() < kStillSpeed;
            still = calm ? still + 1 : 0;
            if ((t >= kSettleMin_s && still >= still_frames) || t >= kSettleMax_s) {
                o.settled = still >= still_frames;
                req.request_id = c.request_id;
                req.motion = o.motion;
                req.kicking_foot = c.foot;
                req.com_balance = req.gyro_balance = c.balance;
                req.target_direction = c.target_deg / kDeg;
                req.target_distance = c.target_distance_m;
                if (kick) {
                    // What the robot would perceive: true centre in the robot frame plus noise.
                    const Eigen::Vector3d p = w.to_robot_frame(w.ball_pos());
                    const double sigma = c.ball_noise_sd_m >= 0 ? c.ball_noise_sd_m :
                        w.params().perception.ball_noise_m +
                        w.params().perception.ball_noise_per_m * p.head<2>().norm();
                    req.ball[0] = p.x() + w.rng().gauss(sigma) + c.ball_offset_x;
                    req.ball[1] = p.y() + w.rng().gauss(sigma) + c.ball_offset_y;
                    req.ball[2] = p.z();
                    req.use_ball = true;
                    for (int i = 0; i < 3; ++i)
                        o.ball_perceived[i] = req.ball[i];
                    o.ball_start[0] = p.x();
                    o.ball_start[1] = p.y();
                    ball_start = w.ball_pos().head<2>();
                    kick_yaw = yaw_of(w.torso_rot());
                }
                requested = true;
                request_time = t;
                o.kick_frame = w.frame();
            }
        }
        if (requested && !accepted) {
            if (st.valid && st.request_id == req.request_id && st.last_request_result != 0) {
                accepted = true;
                o.request_result = st.last_request_result;
                req_instance = st.instance_id;
                o.request_state = st.last_request_result < 0 ? "refused" : "accepted";
                if (st.last_request_result > 0)
                    o.kicked_with = st.kicking_foot;  // the foot it runs with (--foot either: its pick)
                if (kick && st.last_request_result < 0)
                    refusal_time = t;
                if (st.last_request_result < 0)
                    o.request_error = !st.reason.empty() ? st.reason
                        : (st.last_error.empty() ? "request refused" : st.last_error);
            } else if (request_tries < 10) {
                // Re-send until the status echoes it (a datagram can be lost at start-up).
                if (!link.send_kick_request(req, &err)) {
                    o.error = err;
                    break;
                }
                ++request_tries;
            } else {
                o.request_error = "the firmware never acknowledged the request";
                o.request_state = "unanswered";
                accepted = true;
            }
        }
        // --ball-updates: while the kick runs and the ball is still where it was, re-send the
        // request with a fresh perception (no offset).
        if (kick && accepted && o.request_result > 0 && c.ball_update_frames > 0 && st.valid &&
            st.state == 1 && o.ball_speed_max_m_s < 0.05 &&
            (w.frame() - o.kick_frame) % c.ball_update_frames == 0) {
            const Eigen::Vector3d p = w.to_robot_frame(w.ball_pos());
            const double sigma = c.ball_noise_sd_m >= 0 ? c.ball_noise_sd_m :
                w.params().perception.ball_noise_m +
                w.params().perception.ball_noise_per_m * p.head<2>().norm();
            KickRequest u = req;
            // An update is the same request addressed to the instance that accepted it: the
            // firmware lets only that pair re-plan a running kick (docs/runtime.md).
            u.firmware_instance = req_instance;
            u.ball[0] = p.x() + w.rng().gauss(sigma);
            u.ball[1] = p.y() + w.rng().gauss(sigma);
            u.ball[2] = p.z();
            if (!link.send_kick_request(u, &err)) {
                o.error = err;
                break;
            }
            o.ball_updates++;
            o.ball_last_update[0] = u.ball[0];
            o.ball_last_update[1] = u.ball[1];
        }
        // What became of this run's request, from the instance that accepted it only.
        if (accepted && o.request_result > 0 && st.valid && o.request_state != "aborted" &&
            o.request_state != "done") {
            char id[40];
            if (st.instance_id != req_instance) {
                std::snprintf(id, sizeof id, "%016llx -> %016llx", static_cast<unsigned long long>(req_instance),
                              static_cast<unsigned long long>(st.instance_id));
                o.request_state = "aborted";
                o.request_result = -4;
                o.request_error = std::string("firmware restarted before the kick ended (instance ") + id + ")";
            } else if (st.accepted_id == req.request_id) {
                if (st.request_state == 4)
                    o.request_state = "done";
                else if (st.request_state == 5) {
                    o.request_state = "aborted";
                    o.request_result = -4;
                    const std::string &why = !st.reason.empty() ? st.reason : st.last_error;
                    o.request_error = "aborted by the firmware (reason " + std::to_string(st.abort_reason) +
                        (why.empty() ? "" : ": " + why) + ")";
                } else if (st.request_state == 3)
                    o.request_state = "running";
            }
        }
        if (accepted && st.valid) {
            if (st.state == 1)
                saw_running = true;
            else if (saw_running)
                motion_done = true;
        }
        if (bob && requested && !released && t >= request_time + c.pendulum_wait_s) {
            // Stand the rig so the hanging bob just touches the torso shell on the side it
            // comes from, at 0.35 m height; hold the rope horizontal for one frame, release.
            const Eigen::Matrix3d R = w.torso_rot();
            const double yaw = yaw_of(R) + c.pendulum_dir_deg / kDeg;
            const Eigen::Vector2d dir(std::cos(yaw), std::sin(yaw));  // swing direction
            // Torso box (nao_v5.xml torso_box): centre (-0.01, 0, 0.04), half (0.045, 0.06).
            const Eigen::Vector3d centre = w.torso_pos() + R * Eigen::Vector3d(-0.01, 0, 0.04);
            const Eigen::Vector2d dl = (R.transpose() * Eigen::Vector3d(dir.x(), dir.y(), 0)).head<2>();
            const double reach = std::min(std::fabs(dl.x()) > 1e-9 ? 0.045 / std::fabs(dl.x()) : 1e9,
                                          std::fabs(dl.y()) > 1e-9 ? 0.06 / std::fabs(dl.y()) : 1e9);
            const Eigen::Vector2d at = centre.head<2>() - dir * (reach + kBobRadius + 0.002);
            w.place_pendulum(at.x(), at.y(), yaw);
            w.hold_pendulum(c.pendulum_angle_deg / kDeg);  // at the release angle, at rest...
            w.release_pendulum();       // ...and let go: it swings from the next physics step
            released = true;
            o.release_frame = w.frame();
        }

        w.step_frame();

        if (kick && requested) {
            const Eigen::Vector2d b = w.ball_pos().head<2>();
            const double v = w.ball_vel().head<2>().norm();
            o.ball_speed_max_m_s = std::max(o.ball_speed_max_m_s, v);
            if ((b - ball_start).norm() > kBallMoved)
                path.push_back(b);
            ball_still = v < kBallStopped ? ball_still + 1 : 0;
            // Done: the motion has ended and the ball has stopped (or never moved 1 s after).
            if (motion_done && ball_still >= ball_still_frames && (!path.empty() || w.time() > request_time + 6.0))
                break;
        }
    }

    const auto wall = std::chrono::steady_clock::now() - wall0;
    o.wall_seconds = std::chrono::duration<double>(wall).count();
    o.physics_wall_seconds = w.mj_step_wall_seconds() - phys0;
    o.frames = w.frame();
    o.sim_seconds = w.time();
    o.missed_deadlines = link.missed_deadlines();
    o.two_instance_frames = link.double_answered_frames();
    o.firmware_instances = link.firmware_instances();
    if (o.request_state == "accepted" || o.request_state == "running")
        o.request_state = "running";  // the run ended before the firmware reported its end
    o.final_torso_tilt_deg = w.torso_tilt() * kDeg;
    o.fall_time_s = fall_time;
    o.coupling_error_max_rad = w.max_coupling_error();
    o.substepped_share = o.frames > 0 ? static_cast<double>(w.substepped_steps() - sub0) /
        (static_cast<double>(o.frames) * (frame_dt / w.model()->opt.timestep)) : 0.0;
    if (kick) {
        const Eigen::Vector2d b = w.ball_pos().head<2>();
        const Eigen::Vector3d pr = w.to_robot_frame(w.ball_pos());
        o.ball_final[0] = pr.x();
        o.ball_final[1] = pr.y();
        o.ball_distance_m = (b - ball_start).norm();
        double a = 0;
        if (fit_direction(path, &a)) {
            o.ball_direction_deg = wrap_deg((a - kick_yaw) * kDeg);
            o.has_direction = true;
        }
    }
    if (!requested && (kick || pendulum) && o.error.empty())
        o.error = "the scenario ended before the request was sent";
    return o.error.empty();
}

namespace {

std::string num(double v, int prec = 6)
{
    if (!std::isfinite(v))
        return "null";
    char b[64];
    std::snprintf(b, sizeof b, "%.*f", prec, v);
    return b;
}

std::string str(const std::string &s)
{
    std::string r = "\"";
    for (char ch : s) {
        if (ch == '"' || ch == '\\')
            r += '\\', r += ch;
        else if (static_cast<unsigned char>(ch) < 0x20)
            r += ' ';
        else
            r += ch;
    }
    return r + "\"";
}

}  // namespace

std::string outcome_json(const Outcome &o)
{
    std::ostringstream j;
    auto key = [&](const char *k, const std::string &v, bool last = false) {
        j << "  \"" << k << "\": " << v << (last ? "\n" : ",\n");
    };
    j << "{\n";
    key("scenario", str(o.scenario));
    key("seed", std::to_string(o.seed));
    key("motion", o.motion.empty() ? "null" : str(o.motion));
    key("transport", str(o.transport));
    key("mode", str(o.realtime ? "realtime" : "lockstep"));
    key("physics", o.physics.empty() ? "null" : o.physics);
    key("error", o.error.empty() ? "null" : str(o.error));
    key("fell", o.fell ? "true" : "false");
    key("fall_time_s", o.fall_time_s >= 0 ? num(o.fall_time_s, 3) : "null");
    key("max_torso_tilt_deg", num(o.max_torso_tilt_deg, 4));
    key("final_torso_tilt_deg", num(o.final_torso_tilt_deg, 4));
    key("settled", o.settled ? "true" : "false");
    key("request_result", std::to_string(o.request_result));
    key("request_error", o.request_error.empty() ? "null" : str(o.request_error));
    key("request_state", o.request_state.empty() ? "null" : str(o.request_state));
    key("kicked_with", o.kicked_with == 0 ? str("left") : o.kicked_with == 1 ? str("right") : "null");
    key("exit_code", std::to_string(o.exit_code));
    key("two_instance_frames", std::to_string(o.two_instance_frames));
    key("firmware_instances", std::to_string(o.firmware_instances));
    key("kick_frame", o.kick_frame >= 0 ? std::to_string(o.kick_frame) : "null");
    key("legs_contact_frames", std::to_string(o.legs_contact_frames));
    key("legs_contact_depth_max_m", num(o.legs_contact_depth_max_m, 4));
    key("legs_contact_geoms", o.legs_contact_geoms.empty() ? "null" : str(o.legs_contact_geoms));
    // A distance only for a kick the firmware took: a refused or unanswered request (or no
    // firmware) moved no ball, and where the ball lies is not a distance (issue 22).
    const bool taken = o.request_state == "accepted" || o.request_state == "running" ||
        o.request_state == "done" || o.request_state == "aborted";
    if (o.has_ball && !taken) {
        key("ball_start_m", "[" + num(o.ball_start[0]) + ", " + num(o.ball_start[1]) + "]");
        key("ball_perceived_m", "[" + num(o.ball_perceived[0]) + ", " + num(o.ball_perceived[1]) +
            ", " + num(o.ball_perceived[2]) + "]");
        key("ball_distance_m", "null");
        key("ball_direction_deg", "null");
    } else if (o.has_ball) {
        key("ball_start_m", "[" + num(o.ball_start[0]) + ", " + num(o.ball_start[1]) + "]");
        key("ball_perceived_m", "[" + num(o.ball_perceived[0]) + ", " + num(o.ball_perceived[1]) +
            ", " + num(o.ball_perceived[2]) + "]");
        key("ball_final_m", "[" + num(o.ball_final[0]) + ", " + num(o.ball_final[1]) + "]");
        key("ball_distance_m", num(o.ball_distance_m));
        key("ball_direction_deg", o.has_direction ? num(o.ball_direction_deg, 4) : "null");
        key("ball_speed_max_m_s", num(o.ball_speed_max_m_s, 4));
        key("ball_updates", std::to_string(o.ball_updates));
    } else {
        key("ball_distance_m", "null");
        key("ball_direction_deg", "null");
    }
    key("target_direction_deg", num(o.target_direction_deg, 4));
    key("target_distance_m", num(o.target_distance_m, 4));
    if (o.has_pendulum) {
        key("pendulum_direction_deg", num(o.pendulum_dir_deg, 2));
        key("pendulum_mass_kg", num(o.pendulum_mass_kg, 4));
        key("pendulum_rope_m", num(o.pendulum_rope_m, 4));
        key("pendulum_angle_deg", num(o.pendulum_angle_deg, 2));
        key("release_frame", o.release_frame >= 0 ? std::to_string(o.release_frame) : "null");
        key("impact_frame", o.impact_frame >= 0 ? std::to_string(o.impact_frame) : "null");
        key("impact_time_s", o.impact_frame >= 0 ? num(o.impact_frame * o.frame_dt_s, 3) : "null");
        key("impact_speed_m_s", o.impact_frame >= 0 ? num(o.impact_speed_m_s, 4) : "null");
    }
    key("hip_yaw_pitch_coupling_error_max_rad", num(o.coupling_error_max_rad, 8));
    key("status_flags_seen", std::to_string(o.status_flags_seen));
    key("frames", std::to_string(o.frames));
    key("missed_deadlines", std::to_string(o.missed_deadlines));
    key("sim_seconds", num(o.sim_seconds, 3));
    key("substepped_share", num(o.substepped_share, 4));
    // Wall-clock keys last (they differ between otherwise identical runs).
    key("wall_seconds", num(o.wall_seconds, 4));
    key("realtime_factor", o.wall_seconds > 0 ? num(o.sim_seconds / o.wall_seconds, 3) : "null");
    key("outside_physics_share", o.wall_seconds > 0
        ? num(std::clamp(1.0 - o.physics_wall_seconds / o.wall_seconds, 0.0, 1.0), 4) : "null");
    // Of that, the time spent sending each frame and waiting for the firmware's answer
    // (transport + firmware); the rest is the sim's own servo, sensor and scenario code.
    key("firmware_wait_share", o.wall_seconds > 0
        ? num(std::clamp(o.exchange_wall_seconds / o.wall_seconds, 0.0, 1.0), 4) : "null", true);
    j << "}\n";
    return j.str();
}

}  // namespace naosim
