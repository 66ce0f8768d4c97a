// test_sim_gyro.cpp - the reported gyro lags the true angular velocity by the configured
// transport delay, within one physics step; the first-order lag has its configured time
// constant. The truth here is MuJoCo's own gyro sensor at the IMU site (mj_forward after each
// step), not the sim's internal copy.
#include <algorithm>
#include <string>
#include <vector>

#include "sim_check.hpp"
#include "sim_world.hpp"

using namespace naosim;

namespace {

// Torso spun about x with a chirp, in the air; returns the measured delay in s.
double measured_delay(double delay_s)
{
    SimParams p;
    p.sensors.gyro_delay_s = delay_s;
    p.sensors.gyro_lag_s = 0;
    p.sensors.gyro_noise_rad_s = p.sensors.gyro_bias_rad_s = 0;
    std::string err;
    auto w = SimWorld::load("sim_host/models/scene.xml", p, &err);
    if (!w) {
        std::printf("%s\n", err.c_str());
        return -1;
    }
    mjModel *m = w->model();
    mjData *d = w->data();
    const int adr = m->sensor_adr[mj_name2id(m, mjOBJ_SENSOR, "gyro")];
    const int root = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, "root")];
    d->qpos[2] += 1.0;  // in the air: nothing but the drive below moves the torso
    const double dt = m->opt.timestep;
    std::vector<double> truth;  // MuJoCo's gyro x after every physics step
    std::vector<std::pair<size_t, double>> meas;  // (step index, reported gyro x) per frame
    for (int frame = 0; frame < 100; ++frame) {
        const SensorFrame s = w->sensor_frame();
        if (!truth.empty())
            meas.emplace_back(truth.size() - 1, s.gyro[0]);
        for (int k = 0; k < 10; ++k) {
            const double t = d->time;
            d->qvel[root + 3] = 2.0 * std::sin(2 * M_PI * (1.0 + 2.0 * t) * t);  // chirp 1..5 Hz
            w->step_physics();
            mj_forward(m, d);
            truth.push_back(d->sensordata[adr]);
        }
    }
    // The delay (in steps) that best explains the reports.
    int best = -1;
    double best_err = 1e300;
    for (int lagsteps = 0; lagsteps < 60; ++lagsteps) {
        double e = 0;
        for (const auto &[i, g] : meas) {
            if (i < static_cast<size_t>(lagsteps) + 1)
                continue;
            const double x = truth[i - lagsteps] - g;
            e += x * x;
        }
        if (e < best_err) {
            best_err = e;
            best = lagsteps;
        }
    }
    return best * dt;
}

}  // namespace

int main()
{
    for (double delay : {0.0, 0.020, 0.034}) {
        const double got = measured_delay(delay);
        std::printf("configured gyro delay %.3f s: measured %.3f s\n", delay, got);
        CHECK_NEAR("gyro delay within one 2 ms step, s", got, delay, 0.002 + 1e-9);
    }
    // First-order lag: a step of the true rate reaches 63 % after the time constant.
    SimParams p;
    p.sensors.gyro_delay_s = 0;
    p.sensors.gyro_lag_s = 0.010;
    p.sensors.gyro_noise_rad_s = p.sensors.gyro_bias_rad_s = 0;
    std::string err;
    auto w = SimWorld::load("sim_host/models/scene.xml", p, &err);
    CHECK_TRUE("loads", w != nullptr);
    if (!w)
        return simcheck::finish("test_sim_gyro");
    mjData *d = w->data();
    mjModel *m = w->model();
    const int root = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, "root")];
    d->qpos[2] += 1.0;
    double t63 = -1;
    for (int k = 0; k < 50 && t63 < 0; ++k) {
        d->qvel[root + 3] = 1.0;
        w->step_physics();
        if (w->sensor_frame().gyro[0] >= 1.0 - std::exp(-1.0) - 1e-9)
            t63 = (k + 1) * m->opt.timestep;
    }
    std::printf("gyro lag 0.010 s: 63 %% reached after %.3f s\n", t63);
    CHECK_NEAR("lag time constant within one step, s", t63, 0.010, 0.002 + 1e-9);
    return simcheck::finish("test_sim_gyro");
}
