// sim_params.hpp - every tunable number of the simulated Nao: servo, sensors, perception.
// Defaults are documented with their source or reason in docs/sim.md ("Servo model",
// "Sensor model"); a test or a CLI flag may change them.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace naosim {

constexpr int kNumJoints = 25;       // LoLA order, one HipYawPitch (lcmtypes/sensor_frame_t.lcm)
constexpr double kFrameDt = 0.020;   // s, one sensor frame / command (50 Hz, the paper's rate)
constexpr double kGravity = 9.81;    // m/s^2, as in scene.xml

// LoLA joint names, also the MJCF joint and actuator names.
extern const std::array<const char *, kNumJoints> kJointNames;

// Index constants used by the sim itself.
enum Joint : int {
    kHeadYaw = 0, kHeadPitch, kLShoulderPitch, kLShoulderRoll, kLElbowYaw, kLElbowRoll,
    kLWristYaw, kHipYawPitch, kLHipRoll, kLHipPitch, kLKneePitch, kLAnklePitch, kLAnkleRoll,
    kRHipRoll, kRHipPitch, kRKneePitch, kRAnklePitch, kRAnkleRoll, kRShoulderPitch,
    kRShoulderRoll, kRElbowYaw, kRElbowRoll, kRWristYaw, kLHand, kRHand
};

// One joint's servo: a second-order reference model (the identified response, NAO_FACTS
// "Motors and servo behaviour") tracked by a PD controller whose torque is limited like the
// real DC motor's: by the current limit, stiffness x gear efficiency x stall torque, and by
// the motor's torque-speed line, efficiency x stall torque x (+/-1 - qd / no-load speed).
struct ServoParams {
    double time_constant_s;   // T of T^2 r'' + 2 D T r' + r = u
    double damping;           // D
    double vel_cap_rad_s;     // |r'| limit
    double kp_nm_rad;         // PD stiffness on (r - q)
    double kd_nm_s_rad;       // PD damping on (r' - q')
    double tau_max_nm;        // stall torque at the joint: motor stall x gear (no efficiency)
    double gear_efficiency;   // 0..1, multiplies every torque the motor gives at the joint
    double no_load_rad_s;     // joint speed of the unloaded motor: motor no-load / gear
    // Joint play (backlash), total width of the free band, rad: inside it the gear is not
    // engaged and the servo gives no torque (docs/sim.md "Backlash"). 0 = none (default).
    double backlash_rad = 0;
};

// Gear efficiency of the Nao's multi-stage gear trains (docs/sim.md "Parameters").
constexpr double kGearEfficiency = 0.65;

// Default servo of a joint (by motor class; docs/sim.md table).
ServoParams default_servo(int joint);

// B-Human's joint play figures (code release, Config/Robots/Default/jointPlayProvider.cfg):
// hip and knee pitch 1.4 deg, ankle pitch 1.0 deg; every other joint 0. `scale` multiplies
// them (nao_sim --backlash). docs/sim.md "Backlash".
constexpr double kJointPlayHipPitchDeg = 1.4, kJointPlayKneePitchDeg = 1.4, kJointPlayAnklePitchDeg = 1.0;
double bhuman_joint_play_rad(int joint, double scale);

struct SensorParams {
    double encoder_bits = 12;            // magnetic encoders: 4096 steps per turn
    double gyro_delay_s = 0.020;         // transport delay (assumed: one frame)
    double gyro_lag_s = 0.010;           // first-order lag time constant (assumed)
    double gyro_noise_rad_s = 1.97e-3;   // white noise sigma: sqrt(3.87e-6), BH filter variance
    double gyro_bias_rad_s = 3.0e-3;     // sigma of the per-run constant bias per axis (assumed)
    double accel_noise_m_s2 = 0.148;     // sigma: sqrt(0.022), BH filter variance
    double angle_noise_rad = 1.0e-3;     // torso angle sigma (fused IMU angle, assumed)
    double fsr_noise_kg = 0.01;          // FSR sigma (assumed, 0.4 % of range)
    double fsr_max_kg = 25.0 / kGravity; // 0-25 N range (Aldebaran), reported in kg
};

// Perceived ball position: true position in the robot frame plus Gaussian noise,
// sigma = ball_noise_m + ball_noise_per_m * distance (a camera's error grows with range).
struct PerceptionParams {
    double ball_noise_m = 0.005;
    double ball_noise_per_m = 0.02;
};

struct SimParams {
    std::array<ServoParams, kNumJoints> servo;
    SensorParams sensors;
    PerceptionParams perception;
    int command_delay_frames = 1;   // the DCM acts one cycle late (NAO_FACTS "Control cycle")
    // While the ball or the pendulum bob can touch something, each physics step is split into
    // this many sub-steps, so their short, stiff contacts are resolved (docs/sim.md "Timestep").
    int contact_substeps = 4;
    // While a leg joint moves faster than fast_joint_rad_s (measured or servo reference), and
    // no such contact needs more, this many: the explicit servo PD needs a finer step in a fast
    // swing (docs/sim.md "Timestep"). fast_joint_rad_s 0 = contacts only.
    int swing_substeps = 2;
    double fast_joint_rad_s = 1.0;
    double frame_dt_s = kFrameDt;   // one frame: 20 ms (bus), 12 ms (--transport lola: LoLA's cycle)
    uint64_t seed = 1;
    // Fall criteria for the outcome (docs/sim.md).
    double fall_tilt_deg = 45.0;
    double fall_height_m = 0.20;    // torso origin below this: down (standing ~0.32 m)
    // Model options applied at load (docs/sim.md "Model options"); a negative value keeps the
    // scene's own (the default simulation, bit-identical).
    std::string mass_model = "v5";  // "v5" (the URDF of the scene) | "v33" (the paper's robot)
    double sole_friction = -1;      // sliding friction of both sole-floor pairs (scene: 1.0)
    double bob_restitution = -1;    // bob-robot contacts' restitution (scene: 0.5, 5 ms contact)
    // What nao_sim's options did to the servos (for the outcome's "physics" record; the
    // servo table above holds the values in force).
    double backlash_scale = 0, servo_kp_scale = 1, servo_kd_scale = 1;
    SimParams();
};

}  // namespace naosim
