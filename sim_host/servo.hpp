// servo.hpp - the Nao's position servo: second-order reference with velocity cap, tracked by
// a torque-limited PD (docs/sim.md "Servo model").
#pragma once

#include "sim_params.hpp"

namespace naosim {

struct ServoState {
    double ref = 0;      // reference angle r, rad
    double ref_vel = 0;  // r', rad/s
};

// Advance the reference by dt towards the command u (semi-implicit Euler, velocity capped).
void servo_reference_step(const ServoParams &p, double u, double dt, ServoState *s);
// Torque for the measured angle q and velocity qd at stiffness 0..1 (clamped), Nm.
double servo_torque(const ServoParams &p, const ServoState &s, double q, double qd,
                    double stiffness);

}  // namespace naosim
