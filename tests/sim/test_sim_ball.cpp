// test_sim_ball.cpp - the ball's rolling-resistance model: rolled at 2 m/s on the carpet it
// stops where the documented model predicts (constant deceleration a = 0.35 m/s^2, distance
// v^2 / 2a = 5.71 m), within 10 %, decelerates at that rate, and does stop.
#include <string>

#include "sim_check.hpp"
#include "sim_world.hpp"

using namespace naosim;

int main()
{
    SimParams p;
    std::string err;
    auto w = SimWorld::load("sim_host/models/scene.xml", p, &err);
    CHECK_TRUE("loads", w != nullptr);
    if (!w)
        return simcheck::finish("test_sim_ball");
    const double v0 = 2.0, decel = 0.35;  // docs/sim.md "Ball"
    const double want = v0 * v0 / (2 * decel);
    w->place_ball(-1.0, 2.0, v0, 0);  // beside the robot, rolling along +x
    const Eigen::Vector3d start = w->ball_pos();
    double t_stop = -1, t15 = -1, t05 = -1;
    for (int frame = 0; frame < 1500 && t_stop < 0; ++frame) {  // at most 30 s
        w->step_frame();
        const double v = w->ball_vel().norm();
        if (t15 < 0 && v < 1.5)
            t15 = w->time();
        if (t05 < 0 && v < 0.5)
            t05 = w->time();
        if (v < 1e-3)
            t_stop = w->time();
    }
    const double dist = (w->ball_pos() - start).head<2>().norm();
    std::printf("ball from 2 m/s: stopped after %.2f s and %.3f m (model %.3f m, %.2f s)\n", t_stop,
                dist, want, v0 / decel);
    CHECK_TRUE("the ball stops within 30 s", t_stop > 0);
    CHECK_NEAR("rolling distance, m", dist, want, 0.1 * want);
    // The deceleration while rolling (the last centimetres creep: MuJoCo's soft contact).
    const double a = 1.0 / (t05 - t15);
    std::printf("deceleration between 1.5 and 0.5 m/s: %.3f m/s^2\n", a);
    CHECK_NEAR("rolling deceleration, m/s^2", a, decel, 0.1 * decel);
    CHECK_NEAR("stays on the floor (centre height), m", w->ball_pos().z(), 0.0325, 0.002);
    return simcheck::finish("test_sim_ball");
}
