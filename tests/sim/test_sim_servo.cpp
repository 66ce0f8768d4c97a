// test_sim_servo.cpp - a 0.2 rad step on the left knee (robot hanging in the air by its fixed
// torso, so the step is the servo's alone) follows the configured second-order response: the
// 10-90 % rise time matches the reference model's within 10 %, and with a low velocity cap the
// joint's peak speed matches the cap within 10 %.
#include <algorithm>
#include <string>
#include <vector>

#include "sim_check.hpp"
#include "sim_world.hpp"

using namespace naosim;

namespace {

// Rise time of the configured model alone (the same equation, fine steps, no cap).
double model_rise_time(const ServoParams &p, double step)
{
    ServoState s;
    const double dt = 1e-5;
    double t10 = -1, t90 = -1;
    for (double t = 0; t < 1.0; t += dt) {
        servo_reference_step(p, step, dt, &s);
        if (t10 < 0 && s.ref >= 0.1 * step)
            t10 = t;
        if (t90 < 0 && s.ref >= 0.9 * step) {
            t90 = t;
            break;
        }
    }
    return t90 - t10;
}

struct StepResult {
    double rise, peak_vel;
};

StepResult knee_step(SimParams p, double step)
{
    std::string err;
    p.command_delay_frames = 0;
    auto w = SimWorld::load("sim_host/models/scene.xml", p, &err);
    if (!w) {
        std::printf("%s\n", err.c_str());
        return {-1, -1};
    }
    // Hold the torso in the air: gravity still loads the leg, the foot touches nothing.
    mjModel *m = w->model();
    JointCommand c;
    c.position = rest_pose();
    c.stiffness.fill(1);
    c.position[kLKneePitch] = 0.5;
    w->reset(c.position);
    w->data()->qpos[2] += 0.3;
    const int root = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, "root")];
    auto pin = [&]() {  // keep the torso where it is (a test rig, not physics)
        for (int i = 0; i < 6; ++i)
            w->data()->qvel[root + i] = 0;
    };
    const double qpos_root[7] = {w->data()->qpos[0], w->data()->qpos[1], w->data()->qpos[2],
                                 w->data()->qpos[3], w->data()->qpos[4], w->data()->qpos[5],
                                 w->data()->qpos[6]};
    w->push_command(c);
    for (int k = 0; k < 250; ++k) {  // settle 0.5 s at the start angle
        for (int i = 0; i < 7; ++i)
            w->data()->qpos[i] = qpos_root[i];
        pin();
        w->step_physics();
    }
    const double q0 = w->joint_angle(kLKneePitch);
    c.position[kLKneePitch] = 0.5 + step;
    w->push_command(c);
    w->take_due_command();  // delay 0: acts from now
    double t10 = -1, t90 = -1, vmax = 0;
    const double t0 = w->time();
    for (int k = 0; k < 500; ++k) {
        for (int i = 0; i < 7; ++i)
            w->data()->qpos[i] = qpos_root[i];
        pin();
        w->step_physics();
        const double q = w->joint_angle(kLKneePitch) - q0;
        vmax = std::max(vmax, w->joint_velocity(kLKneePitch));
        if (t10 < 0 && q >= 0.1 * step)
            t10 = w->time() - t0;
        if (t90 < 0 && q >= 0.9 * step)
            t90 = w->time() - t0;
    }
    return {t90 - t10, vmax};
}

}  // namespace

int main()
{
    SimParams p;
    const double step = 0.2;
    const double want = model_rise_time(p.servo[kLKneePitch], step);
    const StepResult r = knee_step(p, step);
    std::printf("knee step 0.2 rad: rise time %.4f s (model %.4f s), peak speed %.3f rad/s\n",
                r.rise, want, r.peak_vel);
    CHECK_NEAR("rise time 10-90 %, s", r.rise, want, 0.1 * want);

    SimParams slow = p;
    slow.servo[kLKneePitch].vel_cap_rad_s = 1.5;  // below the step's natural peak speed
    const double want_slow = model_rise_time(slow.servo[kLKneePitch], step);
    const StepResult rs = knee_step(slow, step);
    std::printf("with a 1.5 rad/s cap: rise time %.4f s (model %.4f s), peak speed %.3f rad/s\n",
                rs.rise, want_slow, rs.peak_vel);
    CHECK_NEAR("velocity cap, rad/s", rs.peak_vel, 1.5, 0.15);
    CHECK_NEAR("capped rise time, s", rs.rise, want_slow, 0.1 * want_slow);
    return simcheck::finish("test_sim_servo");
}
