// servo.cpp - reference model and PD of one joint servo.
#include "servo.hpp"

#include <algorithm>
#include <cmath>

namespace naosim {

void servo_reference_step(const ServoParams &p, double u, double dt, ServoState *s)
{
    const double T = p.time_constant_s;
    // T^2 r'' + 2 D T r' + r = u
    const double acc = (u - s->ref - 2.0 * p.damping * T * s->ref_vel) / (T * T);
    s->ref_vel = std::clamp(s->ref_vel + acc * dt, -p.vel_cap_rad_s, p.vel_cap_rad_s);
    s->ref += s->ref_vel * dt;
}

void servo_torque_limits(const ServoParams &p, double qd, double stiffness, double *lo, double *hi)
{
    const double k = std::clamp(stiffness, 0.0, 1.0);
    const double stall = p.gear_efficiency * p.tau_max_nm;
    const double current = k * stall;  // stiffness scales the current limit on the Nao
    const double w = p.no_load_rad_s > 0 ? qd / p.no_load_rad_s : 0.0;
    *hi = std::clamp(stall * (1.0 - w), -current, current);
    *lo = std::clamp(stall * (-1.0 - w), -current, current);
}

double servo_torque(const ServoParams &p, const ServoState &s, double q, double qd,
                    double stiffness)
{
    // Stiffness scales the current limit on the Nao; here it scales gains and limit alike, so
    // 0 is limp and 1 is the full servo.
    const double k = std::clamp(stiffness, 0.0, 1.0);
    double err = s.ref - q;
    if (p.backlash_rad > 0) {
        // Joint play: within half the play either side of the gear's position the teeth do not
        // touch and the motor moves nothing; beyond it the servo acts on the error past the band.
        const double half = 0.5 * p.backlash_rad;
        if (std::fabs(err) <= half)
            return 0.0;
        err -= std::copysign(half, err);
    }
    const double tau = k * (p.kp_nm_rad * err + p.kd_nm_s_rad * (s.ref_vel - qd));
    double lo, hi;
    servo_torque_limits(p, qd, k, &lo, &hi);
    return std::clamp(tau, lo, hi);
}

}  // namespace naosim
