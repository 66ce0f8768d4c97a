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
// The torque the motor can give at the joint speed qd and stiffness 0..1: [*lo, *hi], Nm.
// Current limit: |tau| <= s e tau_stall. Voltage (torque-speed line of a DC motor):
// e tau_stall (-1 - qd / w0) <= tau <= e tau_stall (1 - qd / w0).
void servo_torque_limits(const ServoParams &p, double qd, double stiffness, double *lo, double *hi);
// Torque for the measured angle q and velocity qd at stiffness 0..1 (clamped), Nm: the PD,
// limited by servo_torque_limits. With backlash_rad > 0 the PD acts on the error beyond half
// the play either side and gives 0 inside it (a dead band in the position loop: the joint is
// free there, docs/sim.md "Backlash").
double servo_torque(const ServoParams &p, const ServoState &s, double q, double qd,
                    double stiffness);

}  // namespace naosim
