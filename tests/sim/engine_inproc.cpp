// engine_inproc.cpp - diagnostic: run a nao_sim scenario with the engine (bk_engine) in the same
// process instead of bezkickd over the bus, so balancing can be studied frame by frame without
// a transport. Not a test; `make build/sim/engine_inproc`.
//   engine_inproc [--scenario kick|pendulum] [--com on|off] [--gyro on|off] [--ball X,Y]
//                 [--trace FILE] [--seed N] [--pendulum-direction DEG] [--substeps N]
//                 [--swing-substeps N] [--fast-joint W] [--motion FILE] [--foot left|right]
//                 [--pendulum-mass KG] [--pendulum-wait S] [--pendulum-in-kick 1]
//                 [--debug FILE] [--capture NAME=VALUE ...]
// The motion comes from motions/kick_forward.json or motions/stand_left.json (--motion: any
// motion file). --debug writes the engine's balance internals per frame (CSV: the one-leg
// stage's capture point, push e and offsets, the capture step's capture point, excess, phase).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

extern "C" {
#include "bk_engine.h"
#include "bk_motion_loader.h"
}
#include "scenario.hpp"

using namespace naosim;

namespace {

class EngineLink : public FirmwareLink {
public:
    EngineLink() { bk_engine_init(&e_, &bk_robot_nao_v5); }
    bool load(const char *path)
    {
        char err[256];
        if (bk_motion_load_file(path, &motion_, err, sizeof err) != 0) {
            std::fprintf(stderr, "engine_inproc: %s\n", err);
            return false;
        }
        return true;
    }
    bool exchange(const SensorFrame &s, JointCommand *cmd, bool *fresh, std::string *) override
    {
        bk_sensors in;
        std::memset(&in, 0, sizeof in);
        in.time_s = static_cast<bk_real>(s.timestamp_us * 1e-6);
        for (int j = 0; j < kNumJoints; ++j)
            in.joints[j] = static_cast<bk_real>(s.joint_position[j]);
        in.gyro = bk_v3(static_cast<bk_real>(s.gyro[0]), static_cast<bk_real>(s.gyro[1]), static_cast<bk_real>(s.gyro[2]));
        in.accel = bk_v3(static_cast<bk_real>(s.accel[0]), static_cast<bk_real>(s.accel[1]), static_cast<bk_real>(s.accel[2]));
        in.torso_roll = static_cast<bk_real>(s.torso_angle[0]);
        in.torso_pitch = static_cast<bk_real>(s.torso_angle[1]);
        for (int i = 0; i < 8; ++i)
            in.fsr[i] = static_cast<bk_real>(s.fsr[i]);
        bk_joint_command c;
        bk_engine_status es;
        bk_engine_step(&e_, &in, BK_FRAME_DT_S, &c, &es);
        if (debug_ != nullptr)
            write_debug(s, es);
        cmd->sequence = s.sequence;
        for (int j = 0; j < kNumJoints; ++j) {
            cmd->position[j] = c.position[j];
            cmd->stiffness[j] = c.stiffness[j];
        }
        *fresh = true;
        st_.valid = true;
        st_.sequence = s.sequence;
        st_.state = es.state;
        st_.phase = es.phase;
        for (int i = 0; i < 2; ++i) {
            st_.com_tilt[i] = es.com_tilt[i];
            st_.gyro_offset[i] = es.gyro_offset[i];
        }
        return true;
    }
    bool send_kick_request(const KickRequest &r, std::string *) override
    {
        bk_kick_request q;
        std::memset(&q, 0, sizeof q);
        q.motion = &motion_;
        q.kicking_foot = r.kicking_foot;
        q.use_ball = r.use_ball;
        q.ball = bk_v3(static_cast<bk_real>(r.ball[0]), static_cast<bk_real>(r.ball[1]), static_cast<bk_real>(r.ball[2]));
        q.direction_rad = static_cast<bk_real>(r.target_direction);
        q.com_balance = com_;
        q.gyro_balance = gyro_;
        const int rc = bk_engine_start(&e_, &q);
        st_.request_id = r.request_id;
        st_.last_request_result = rc == BK_START_OK ? 1 : rc == BK_START_UPDATED ? 2 : rc;
        return true;
    }
    const FirmwareStatus &status() const override { return st_; }
    // --capture NAME=VALUE: one capture step parameter (bk_capture_params) for a study.
    bool set_capture(const std::string &kv)
    {
        const size_t eq = kv.find('=');
        if (eq == std::string::npos)
            return false;
        const std::string k = kv.substr(0, eq);
        const double v = std::atof(kv.c_str() + eq + 1);
        bk_capture_params &cp = e_.capture_params;
        struct { const char *n; bk_real *f; } reals[] = {
            {"margin_m", &cp.margin_m}, {"lead", &cp.lead}, {"step_time_s", &cp.step_time_s},
            {"lift_m", &cp.lift_m}, {"hold_s", &cp.hold_s}, {"settle_s", &cp.settle_s},
            {"reach_back_m", &cp.reach_back_m}, {"reach_front_m", &cp.reach_front_m},
            {"shift_x", &cp.shift_x}, {"shift_y", &cp.shift_y}, {"shift_s", &cp.shift_s},
            {"min_width_m", &cp.min_width_m}, {"max_width_m", &cp.max_width_m},
            {"margin_one_leg_m", &cp.margin_one_leg_m}, {"push_min_m", &cp.push_min_m},
            {"land_tilt_share", &cp.land_tilt_share}, {"rebound_margin_m", &cp.rebound_margin_m}};
        for (auto &r : reals)
            if (k == r.n) {
                *r.f = static_cast<bk_real>(v);
                return bk_capture_params_valid(&cp);
            }
        if (k == "trigger_frames") {
            cp.trigger_frames = static_cast<int>(v);
            return bk_capture_params_valid(&cp);
        }
        if (k == "rebound_frames") {
            cp.rebound_frames = static_cast<int>(v);
            return bk_capture_params_valid(&cp);
        }
        return false;
    }
    int com_ = 1, gyro_ = 1;
    FILE *debug_ = nullptr;

    void write_debug(const SensorFrame &s, const bk_engine_status &es)
    {
        const bk_one_leg_balancer &b = e_.one_leg;
        const bk_capture_step &k = e_.capture;
        if (!debug_header_) {
            std::fprintf(debug_, "time_s,state,phase,flags,torso_roll,torso_pitch,gyro_x,gyro_y,"
                                 "ol_cp_x,ol_cp_y,ol_err_x,ol_err_y,ol_active,ol_fade,ol_hip_r,"
                                 "ol_hip_p,ol_ankle_x,ol_ankle_y,cs_phase,cs_cp_x,cs_cp_y,"
                                 "cs_excess,cs_gated,cs_push,cs_over,cs_target_x,cs_target_y,"
                                 "cs_target_z,com_x,com_y,com_z,l_ankle_x,l_ankle_y,l_ankle_z,"
                                 "r_ankle_x,r_ankle_y,r_ankle_z,com_w_x,com_w_y,cs_tilt_roll,cs_tilt_pitch,"
                                 "ol_push_phase,ol_push_x,ol_push_y\n");
            debug_header_ = true;
        }
        std::fprintf(debug_,
                     "%.3f,%d,%d,%u,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%.3f,%.4f,%.4f,"
                     "%.4f,%.4f,%d,%.4f,%.4f,%.4f,%d,%.4f,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,",
                     s.timestamp_us * 1e-6, es.state, es.phase, static_cast<unsigned>(es.flags),
                     s.torso_angle[0], s.torso_angle[1], s.gyro[0], s.gyro[1], (double)b.cp.x,
                     (double)b.cp.y, (double)b.err[0], (double)b.err[1], b.active,
                     (double)b.fade, (double)b.hip[0], (double)b.hip[1], (double)b.ankle[0],
                     (double)b.ankle[1], k.phase, (double)k.cp.x, (double)k.cp.y,
                     (double)k.excess_m, k.gated, (double)k.push_m, k.over_frames,
                     (double)k.target_in_sole.x, (double)k.target_in_sole.y,
                     (double)k.target_in_sole.z, (double)e_.com.measured.x,
                     (double)e_.com.measured.y, (double)e_.com.measured.z);
        // The true ankles and whole-body COM in the world (the sim's, for the study only).
        double la[3] = {0, 0, 0}, ra[3] = {0, 0, 0}, cw[2] = {0, 0};
        if (world_ != nullptr) {
            const mjModel *m = world_->model();
            const mjData *d = world_->data();
            const int l = mj_name2id(m, mjOBJ_BODY, "l_ankle"), r = mj_name2id(m, mjOBJ_BODY, "r_ankle");
            const int t = mj_name2id(m, mjOBJ_BODY, "torso");
            for (int i = 0; i < 3; ++i) {
                la[i] = l >= 0 ? d->xpos[3 * l + i] : 0;
                ra[i] = r >= 0 ? d->xpos[3 * r + i] : 0;
            }
            for (int i = 0; i < 2; ++i)
                cw[i] = t >= 0 ? d->subtree_com[3 * t + i] : 0;
        }
        std::fprintf(debug_, "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%.4f,%.4f\n", la[0],
                     la[1], la[2], ra[0], ra[1], ra[2], cw[0], cw[1], (double)e_.capture.sole_tilt[0],
                     (double)e_.capture.sole_tilt[1], e_.one_leg.push.phase,
                     (double)e_.one_leg.push.shift[0], (double)e_.one_leg.push.shift[1]);
    }
    SimWorld *world_ = nullptr;

private:
    bk_engine e_;
    bk_motion motion_;
    FirmwareStatus st_;
    bool debug_header_ = false;
};

}  // namespace

int main(int argc, char **argv)
{
    ScenarioConfig c;
    c.scenario = "kick";
    SimParams p;
    EngineLink link;
    std::string trace_path, motion_path, debug_path;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string a = argv[i], v = argv[i + 1];
        if (a == "--scenario")
            c.scenario = v;
        else if (a == "--com")
            link.com_ = v == "on";
        else if (a == "--gyro")
            link.gyro_ = v == "on";
        else if (a == "--trace")
            trace_path = v;
        else if (a == "--pendulum-direction")
            c.pendulum_dir_deg = std::atof(v.c_str());
        else if (a == "--seed")
            p.seed = std::strtoull(v.c_str(), nullptr, 10);
        else if (a == "--ball" && std::sscanf(v.c_str(), "%lf,%lf", &c.ball_x, &c.ball_y) == 2)
            c.ball_given = true;
        else if (a == "--substeps")
            p.contact_substeps = std::atoi(v.c_str());
        else if (a == "--swing-substeps")
            p.swing_substeps = std::atoi(v.c_str());
        else if (a == "--fast-joint")
            p.fast_joint_rad_s = std::atof(v.c_str());
        else if (a == "--motion")
            motion_path = v;
        else if (a == "--foot" && (v == "left" || v == "right"))
            c.foot = v == "left" ? 0 : 1;
        else if (a == "--pendulum-mass")
            c.pendulum_mass_kg = std::atof(v.c_str());
        else if (a == "--pendulum-wait")
            c.pendulum_wait_s = std::atof(v.c_str());
        else if (a == "--pendulum-in-kick")
            c.pendulum_in_kick = v == "1";
        else if (a == "--duration")
            c.duration_s = std::atof(v.c_str());
        else if (a == "--debug")
            debug_path = v;
        else if (a == "--capture") {
            if (!link.set_capture(v)) {
                std::fprintf(stderr, "engine_inproc: bad --capture %s\n", v.c_str());
                return 2;
            }
        }
        else {
            std::fprintf(stderr, "engine_inproc: bad option %s %s\n", argv[i], argv[i + 1]);
            return 2;
        }
    }
    if (c.scenario != "kick" && c.scenario != "pendulum") {
        std::fprintf(stderr, "engine_inproc: --scenario kick or pendulum\n");
        return 2;
    }
    if (motion_path.empty())
        motion_path = c.scenario == "kick" ? "motions/kick_forward.json" : "motions/stand_left.json";
    if (!link.load(motion_path.c_str()))
        return 1;
    if (!debug_path.empty() && (link.debug_ = std::fopen(debug_path.c_str(), "w")) == nullptr) {
        std::fprintf(stderr, "engine_inproc: cannot write %s\n", debug_path.c_str());
        return 1;
    }
    std::string err;
    auto w = SimWorld::load("sim_host/models/scene.xml", p, &err);
    if (!w) {
        std::fprintf(stderr, "engine_inproc: %s\n", err.c_str());
        return 1;
    }
    link.world_ = w.get();
    FILE *trace = trace_path.empty() ? nullptr : std::fopen(trace_path.c_str(), "w");
    Outcome o;
    const bool ok = run_scenario(*w, link, c, trace, &o);
    if (trace)
        std::fclose(trace);
    if (link.debug_)
        std::fclose(link.debug_);
    std::fputs(outcome_json(o).c_str(), stdout);
    return ok ? 0 : 1;
}
