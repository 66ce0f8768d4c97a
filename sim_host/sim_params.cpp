// sim_params.cpp - default servo parameters per motor class (docs/sim.md "Servo model").
#include "sim_params.hpp"

#include <cmath>

namespace naosim {

const std::array<const char *, kNumJoints> kJointNames = {
    "HeadYaw", "HeadPitch", "LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll",
    "LWristYaw", "LHipYawPitch", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch",
    "LAnkleRoll", "RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll",
    "RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw", "LHand", "RHand"};

ServoParams default_servo(int j)
{
    // Time constants, damping and velocity caps inside the identified ranges (19-31 ms,
    // 0.64-0.97, 4.1-8.4 rad/s; B-Human's PT2 model of the leg servos): the 201.3:1 roll
    // motors are the slowest, the 130.85:1 pitch motors faster, the arm motors fastest.
    // kp saturates the stall torque at 0.05 rad of error; kd makes the PD about critically
    // damped on the armature plus the link (docs/sim.md). Stall torques and no-load speeds:
    // Aldebaran's motor pages (RE-max 24: 59.5 mNm, 8000 rpm; RE-max 17: 15.1 mNm, 11900 rpm)
    // through the gear ratios; the no-load speeds are the URDF's velocity limits.
    const double e = kGearEfficiency;
    switch (j) {
    case kHipYawPitch: case kLHipRoll: case kRHipRoll: case kLAnkleRoll: case kRAnkleRoll:
        return {0.031, 0.80, 4.1, 240.0, 2.0, 11.97, e, 4.16174};   // RE-max 24, 201.3:1
    case kLHipPitch: case kRHipPitch: case kLKneePitch: case kRKneePitch:
    case kLAnklePitch: case kRAnklePitch:
        return {0.022, 0.70, 6.4, 155.0, 1.6, 7.78, e, 6.40239};    // RE-max 24, 130.85:1
    case kLWristYaw: case kRWristYaw:
        return {0.019, 0.64, 8.0, 15.0, 0.2, 0.764, e, 24.6229};    // RE-max 17, 50.61:1
    case kLHand: case kRHand:
        return {0.031, 0.97, 4.0, 10.0, 0.3, 0.5, e, 8.33};         // hand (0..1), guessed torque
    case kHeadPitch: case kLShoulderRoll: case kRShoulderRoll: case kLElbowRoll: case kRElbowRoll:
        return {0.019, 0.64, 7.1, 52.0, 0.6, 2.61, e, 7.19407};     // RE-max 17, 173.22:1
    default:  // HeadYaw, ShoulderPitch, ElbowYaw
        return {0.019, 0.64, 8.0, 45.0, 0.6, 2.27, e, 8.26797};     // RE-max 17, 150.27:1
    }
}

double bhuman_joint_play_rad(int j, double scale)
{
    double deg = 0;
    switch (j) {
    case kLHipPitch: case kRHipPitch: deg = kJointPlayHipPitchDeg; break;
    case kLKneePitch: case kRKneePitch: deg = kJointPlayKneePitchDeg; break;
    case kLAnklePitch: case kRAnklePitch: deg = kJointPlayAnklePitchDeg; break;
    default: break;
    }
    return scale * deg * M_PI / 180.0;
}

SimParams::SimParams()
{
    for (int j = 0; j < kNumJoints; ++j)
        servo[j] = default_servo(j);
}

}  // namespace naosim
