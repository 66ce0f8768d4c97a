// sim_world.cpp - MuJoCo scene, servos and sensor models of the simulated Nao.
#include "sim_world.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "contact_options.hpp"
#include "mass_model.hpp"

namespace naosim {

namespace {

constexpr double kThigh = 0.100, kTibia = 0.1029, kFootHeight = 0.04519;  // m, NAO_FACTS
constexpr double kRestSoleZ = -0.225;  // sole below the hip midpoint: the motion files' stand pose, m

Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> mat3(const mjtNum *p)
{
    return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(p);
}

}  // namespace

JointVec rest_pose()
{
    // Thigh angle a from vertical (forward) and tibia angle b (backward) with the ankle under
    // the hip: thigh sin a = tibia sin b, thigh cos a + tibia cos b = hip-to-ankle height.
    const double h = -kRestSoleZ - kFootHeight;
    double lo = 0, hi = 1.2;
    for (int i = 0; i < 60; ++i) {  // bisection: the height falls monotonically with a
        const double a = 0.5 * (lo + hi);
        const double b = std::asin(kThigh * std::sin(a) / kTibia);
        if (kThigh * std::cos(a) + kTibia * std::cos(b) > h)
            lo = a;
        else
            hi = a;
    }
    const double a = 0.5 * (lo + hi);
    const double b = std::asin(kThigh * std::sin(a) / kTibia);
    JointVec q{};
    q[kLHipPitch] = q[kRHipPitch] = -a;
    q[kLKneePitch] = q[kRKneePitch] = a + b;
    q[kLAnklePitch] = q[kRAnklePitch] = -b;
    q[kLShoulderPitch] = q[kRShoulderPitch] = 1.45;  // arms hanging, slightly forward
    q[kLShoulderRoll] = 0.2;
    q[kRShoulderRoll] = -0.2;
    q[kLElbowRoll] = -0.1;
    q[kRElbowRoll] = 0.1;
    return q;
}

std::unique_ptr<SimWorld> SimWorld::load(const std::string &scene_xml, const SimParams &p,
                                         std::string *err)
{
    char buf[1024] = "";
    mjModel *m = mj_loadXML(scene_xml.c_str(), nullptr, buf, sizeof buf);
    if (!m) {
        *err = "cannot load " + scene_xml + ": " + buf;
        return nullptr;
    }
    mjData *d = mj_makeData(m);
    if (!d) {
        mj_deleteModel(m);
        *err = "mj_makeData failed";
        return nullptr;
    }
    // Model options (docs/sim.md "Model options"): only what was asked for is touched, so the
    // default simulation is the scene's exactly.
    bool ok = apply_mass_model(m, d, p.mass_model, err);
    if (ok && p.sole_friction >= 0)
        ok = set_sole_friction(m, p.sole_friction, err);
    if (ok && p.bob_restitution >= 0)
        ok = set_bob_restitution(m, p.bob_restitution, err);
    if (!ok) {
        mj_deleteData(d);
        mj_deleteModel(m);
        return nullptr;
    }
    std::unique_ptr<SimWorld> w(new SimWorld(m, d, p));
    if (!w->resolve(err))
        return nullptr;
    w->reset(rest_pose());
    return w;
}

SimWorld::SimWorld(mjModel *m, mjData *d, const SimParams &p) : m_(m), d_(d), p_(p), rng_(p.seed)
{
}

SimWorld::~SimWorld()
{
    mj_deleteData(d_);
    mj_deleteModel(m_);
}

bool SimWorld::resolve(std::string *err)
{
    const double steps = p_.frame_dt_s / m_->opt.timestep;
    steps_per_frame_ = static_cast<int>(std::lround(steps));
    if (steps_per_frame_ < 1 || std::fabs(steps - steps_per_frame_) > 1e-9) {
        *err = "timestep must divide the frame (" + std::to_string(p_.frame_dt_s) + " s)";
        return false;
    }
    auto need = [&](int type, const char *name, int *id) {
        *id = mj_name2id(m_, type, name);
        if (*id < 0)
            *err = std::string("model lacks ") + name;
        return *id >= 0;
    };
    for (int j = 0; j < kNumJoints; ++j) {
        if (!need(mjOBJ_JOINT, kJointNames[j], &jnt_[j]) ||
            !need(mjOBJ_ACTUATOR, kJointNames[j], &act_[j]))
            return false;
        qadr_[j] = m_->jnt_qposadr[jnt_[j]];
        dadr_[j] = m_->jnt_dofadr[jnt_[j]];
    }
    int id;
    if (!need(mjOBJ_JOINT, "RHipYawPitch", &id))
        return false;
    r_hyp_qadr_ = m_->jnt_qposadr[id];
    if (!need(mjOBJ_JOINT, "root", &id))
        return false;
    root_qadr_ = m_->jnt_qposadr[id];
    root_dadr_ = m_->jnt_dofadr[id];
    if (!need(mjOBJ_BODY, "torso", &torso_body_) || !need(mjOBJ_SITE, "hip_mid", &hip_mid_site_))
        return false;
    if (!need(mjOBJ_SENSOR, "gyro", &id))
        return false;
    gyro_adr_ = m_->sensor_adr[id];
    if (!need(mjOBJ_SENSOR, "accel", &id))
        return false;
    accel_adr_ = m_->sensor_adr[id];
    if (!need(mjOBJ_JOINT, "ball_free", &id))
        return false;
    ball_qadr_ = m_->jnt_qposadr[id];
    ball_dadr_ = m_->jnt_dofadr[id];
    if (!need(mjOBJ_JOINT, "pendulum_swing", &id))
        return false;
    pend_qadr_ = m_->jnt_qposadr[id];
    pend_dadr_ = m_->jnt_dofadr[id];
    if (!need(mjOBJ_BODY, "pendulum_rig", &rig_body_) ||
        !need(mjOBJ_GEOM, "pendulum_bob", &bob_geom_) || !need(mjOBJ_GEOM, "ball", &ball_geom_) ||
        !need(mjOBJ_GEOM, "floor", &floor_geom_) || !need(mjOBJ_GEOM, "rope", &rope_geom_) ||
        !need(mjOBJ_BODY, "pendulum", &pend_body_) || !need(mjOBJ_BODY, "ball", &ball_body_))
        return false;

    const char *feet[2] = {"l_ankle", "r_ankle"}, *soles[2] = {"l_ankle_box", "r_ankle_box"};
    for (int f = 0; f < 2; ++f)
        if (!need(mjOBJ_BODY, feet[f], &foot_body_[f]) || !need(mjOBJ_GEOM, soles[f], &sole_geom_[f]) ||
            !need(mjOBJ_SITE, f == 0 ? "l_sole" : "r_sole", &sole_site_[f]))
            return false;
    const char *fsr[8] = {"LFsrFL", "LFsrFR", "LFsrRL", "LFsrRR",
                          "RFsrFL", "RFsrFR", "RFsrRL", "RFsrRR"};
    for (int i = 0; i < 8; ++i) {
        if (!need(mjOBJ_SITE, fsr[i], &id))
            return false;
        fsr_xy_[i] = Eigen::Vector2d(m_->site_pos[3 * id], m_->site_pos[3 * id + 1]);
    }
    return true;
}

void SimWorld::reset(const JointVec &pose)
{
    mj_resetData(m_, d_);
    frame_ = 0;
    max_coupling_error_ = 0;
    JointVec q = pose;
    for (int j = 0; j < kNumJoints; ++j) {
        const int jid = jnt_[j];
        q[j] = std::clamp(q[j], m_->jnt_range[2 * jid], m_->jnt_range[2 * jid + 1]);
        d_->qpos[qadr_[j]] = q[j];
        servo_[j] = ServoState{q[j], 0.0};
    }
    d_->qpos[r_hyp_qadr_] = q[kHipYawPitch];
    // Torso upright at the origin; lift it so the lower sole touches the floor.
    mjtNum *root = d_->qpos + root_qadr_;
    root[0] = root[1] = 0;
    root[2] = 1.0;
    root[3] = 1;
    root[4] = root[5] = root[6] = 0;
    park_pendulum();
    place_ball(-3.0, 3.0);  // out of the way until a scenario places it
    mj_kinematics(m_, d_);
    double lowest = 1e9;
    for (int f = 0; f < 2; ++f) {
        const int s = sole_site_[f];
        lowest = std::min(lowest, d_->site_xpos[3 * s + 2]);
    }
    root[2] += -lowest;
    mj_forward(m_, d_);

    active_.sequence = -1;
    active_.position = q;
    active_.stiffness.fill(1.0);
    queue_.clear();
    gyro_hist_.clear();
    gyro_lag_.setZero();
    for (int i = 0; i < 3; ++i)
        gyro_bias_[i] = rng_.gauss(p_.sensors.gyro_bias_rad_s);
}

bool SimWorld::push_command(const JointCommand &c)
{
    JointCommand k = c;
    for (int j = 0; j < kNumJoints; ++j) {
        if (!std::isfinite(c.position[j]) || !std::isfinite(c.stiffness[j]))
            return false;
        const int jid = jnt_[j];
        k.position[j] = std::clamp(c.position[j], m_->jnt_range[2 * jid], m_->jnt_range[2 * jid + 1]);
        k.stiffness[j] = std::clamp(c.stiffness[j], 0.0, 1.0);
    }
    queue_.push_back(k);
    return true;
}

bool SimWorld::set_timestep(double dt_s)
{
    const double steps = p_.frame_dt_s / dt_s;
    const int n = static_cast<int>(std::lround(steps));
    if (!(dt_s > 0) || n < 1 || std::fabs(steps - n) > 1e-9)
        return false;
    m_->opt.timestep = dt_s;
    steps_per_frame_ = n;
    return true;
}

int SimWorld::substeps_needed() const
{
    if (p_.contact_substeps > 1 && contact_substeps_needed())
        return p_.contact_substeps;
    if (p_.swing_substeps > 1 && p_.fast_joint_rad_s > 0) {
        for (int j = kHipYawPitch; j <= kRAnkleRoll; ++j)
            if (std::fabs(d_->qvel[dadr_[j]]) > p_.fast_joint_rad_s ||
                std::fabs(servo_[j].ref_vel) > p_.fast_joint_rad_s)
                return p_.swing_substeps;
    }
    return 1;
}

bool SimWorld::contact_substeps_needed() const
{
    // The ball's and the bob's contact pairs report contacts up to 2 cm apart (margin = gap in
    // scene.xml: reported, not acting). A contact needs sub-steps when it is on, or when the two
    // surfaces can close the gap within the next two steps.
    const double horizon = 2.0 * m_->opt.timestep;
    for (int i = 0; i < d_->ncon; ++i) {
        const mjContact &c = d_->contact[i];
        const bool ball = c.geom1 == ball_geom_ || c.geom2 == ball_geom_;
        const bool bob = c.geom1 == bob_geom_ || c.geom2 == bob_geom_;
        if (!ball && !bob)
            continue;
        if (ball && (c.geom1 == floor_geom_ || c.geom2 == floor_geom_)) {
            // Lying or rolling on the floor needs nothing; falling onto it or bouncing does.
            // (A ball rolling at the plain step chatters up to about 0.05 m/s vertically on its
            // stiff contact; a bounce of 0.1 m/s rises 0.5 mm.)
            if (std::fabs(ball_vel().z()) > 0.1)
                return true;
            continue;
        }
        if (c.dist <= 0.001)
            return true;
        mjtNum v1[6], v2[6];  // angular, linear at the geom centres, world frame
        mj_objectVelocity(m_, d_, mjOBJ_GEOM, c.geom1, v1, 0);
        mj_objectVelocity(m_, d_, mjOBJ_GEOM, c.geom2, v2, 0);
        double closing = 0;  // normal (frame row 0) points from geom1 to geom2
        for (int k = 0; k < 3; ++k)
            closing -= (v2[3 + k] - v1[3 + k]) * c.frame[k];
        const double spin = m_->geom_rbound[c.geom1] * std::sqrt(v1[0] * v1[0] + v1[1] * v1[1] + v1[2] * v1[2]) +
            m_->geom_rbound[c.geom2] * std::sqrt(v2[0] * v2[0] + v2[1] * v2[1] + v2[2] * v2[2]);
        if (c.dist < (std::max(0.0, closing) + spin) * horizon + 0.001)
            return true;
    }
    return false;
}

void SimWorld::physics_step(bool sensors)
{
    const double dt = m_->opt.timestep;
    for (int j = 0; j < kNumJoints; ++j) {
        servo_reference_step(p_.servo[j], active_.position[j], dt, &servo_[j]);
        d_->ctrl[act_[j]] = servo_torque(p_.servo[j], servo_[j], d_->qpos[qadr_[j]],
                                         d_->qvel[dadr_[j]], active_.stiffness[j]);
    }
    if (pend_hold_) {
        d_->qpos[pend_qadr_] = pend_hold_angle_;
        d_->qvel[pend_dadr_] = 0;
    }
    // MuJoCo evaluates the sensors (the accelerometer) at the start of a step; only the last
    // step of a frame's are read, so the others skip them (bit-identical results).
    if (sensors)
        m_->opt.disableflags &= ~mjDSBL_SENSOR;
    else
        m_->opt.disableflags |= mjDSBL_SENSOR;
    const auto t0 = std::chrono::steady_clock::now();
    mj_step(m_, d_);
    mj_wall_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    m_->opt.disableflags &= ~mjDSBL_SENSOR;
}

void SimWorld::step_physics()
{
    step_physics_sensors(true);
}

void SimWorld::step_physics_sensors(bool sensors_at_end)
{
    const double dt = m_->opt.timestep;
    const int n = substeps_needed();
    if (n > 1) {
        // Same servo and sensor pipeline, the physics in n sub-steps of dt / n.
        m_->opt.timestep = dt / n;
        for (int i = 0; i < n; ++i)
            physics_step(sensors_at_end && i == n - 1);
        m_->opt.timestep = dt;
        ++substepped_steps_;
    } else {
        physics_step(sensors_at_end);
    }

    // The gyro sensor was evaluated at the start of this step's state; after mj_step the
    // sensordata belong to the previous state, so sample the angular velocity afresh.
    gyro_hist_.push_back(true_gyro());
    const size_t keep = static_cast<size_t>(std::lround(p_.sensors.gyro_delay_s / dt)) + 1;
    while (gyro_hist_.size() > keep)
        gyro_hist_.pop_front();
    // Delayed sample (the oldest kept), then the first-order lag (exact discretisation).
    const double tau = p_.sensors.gyro_lag_s;
    const double alpha = tau > 0 ? 1.0 - std::exp(-dt / tau) : 1.0;
    gyro_lag_ += alpha * (gyro_hist_.front() - gyro_lag_);
    max_coupling_error_ = std::max(max_coupling_error_, hip_yaw_pitch_coupling_error());
}

void SimWorld::take_due_command()
{
    const size_t delay = static_cast<size_t>(std::max(0, p_.command_delay_frames));
    while (queue_.size() > delay) {
        active_ = queue_.front();
        queue_.pop_front();
    }
}

void SimWorld::step_frame()
{
    take_due_command();
    for (int i = 0; i < steps_per_frame_; ++i)
        step_physics_sensors(i == steps_per_frame_ - 1);
    ++frame_;
}

SensorFrame SimWorld::sensor_frame()
{
    SensorFrame s;
    s.timestamp_us = static_cast<int64_t>(std::llround(d_->time * 1e6));
    s.sequence = frame_;
    const double res = 2.0 * M_PI / std::pow(2.0, p_.sensors.encoder_bits);
    for (int j = 0; j < kNumJoints; ++j) {
        // Hands report 0..1 on the same 12-bit scale of their range.
        const double r = (j == kLHand || j == kRHand) ? 1.0 / std::pow(2.0, p_.sensors.encoder_bits) : res;
        s.joint_position[j] = std::round(d_->qpos[qadr_[j]] / r) * r;
        s.joint_current[j] = 0;  // not modelled (the contract allows 0 where not measured)
        s.joint_stiffness[j] = active_.stiffness[j];
    }
    // Until the delay line has filled (just after reset), the filter holds the first sample.
    const Eigen::Vector3d g = gyro_hist_.empty() ? true_gyro() : gyro_lag_;
    for (int i = 0; i < 3; ++i) {
        s.gyro[i] = g[i] + gyro_bias_[i] + rng_.gauss(p_.sensors.gyro_noise_rad_s);
        s.accel[i] = d_->sensordata[accel_adr_ + i] + rng_.gauss(p_.sensors.accel_noise_m_s2);
    }
    const Eigen::Matrix3d R = torso_rot();
    s.torso_angle[0] = std::atan2(R(2, 1), R(2, 2)) + rng_.gauss(p_.sensors.angle_noise_rad);
    s.torso_angle[1] = std::asin(std::clamp(-R(2, 0), -1.0, 1.0)) + rng_.gauss(p_.sensors.angle_noise_rad);
    read_fsr(&s.fsr);
    for (double &f : s.fsr)
        f = std::clamp(f + rng_.gauss(p_.sensors.fsr_noise_kg), 0.0, p_.sensors.fsr_max_kg);
    return s;
}

void SimWorld::read_fsr(std::array<double, 8> *kg) const
{
    kg->fill(0);
    for (int c = 0; c < d_->ncon; ++c) {
        const mjContact &con = d_->contact[c];
        for (int f = 0; f < 2; ++f) {
            if (con.geom1 != sole_geom_[f] && con.geom2 != sole_geom_[f])
                continue;
            mjtNum force[6];
            mj_contactForce(m_, d_, c, force);
            const double n = std::fabs(force[0]);  // normal component, N
            const int b = foot_body_[f];
            const Eigen::Vector3d p = mat3(d_->xmat + 9 * b).transpose() *
                (Eigen::Vector3d(con.pos[0], con.pos[1], con.pos[2]) -
                 Eigen::Vector3d(d_->xpos[3 * b], d_->xpos[3 * b + 1], d_->xpos[3 * b + 2]));
            // Bilinear split over the four sensors of this foot (FL, FR, RL, RR): the contact
            // point's place in the rectangle spanned by the mean front/rear x and left/right y.
            const Eigen::Vector2d *s = &fsr_xy_[4 * f];
            const double xf = 0.5 * (s[0].x() + s[1].x()), xr = 0.5 * (s[2].x() + s[3].x());
            const double yl = 0.5 * (s[0].y() + s[2].y()), yr = 0.5 * (s[1].y() + s[3].y());
            const double u = std::clamp((p.x() - xr) / (xf - xr), 0.0, 1.0);
            const double v = std::clamp((p.y() - yr) / (yl - yr), 0.0, 1.0);
            double *o = kg->data() + 4 * f;
            o[0] += n * u * v / kGravity;
            o[1] += n * u * (1 - v) / kGravity;
            o[2] += n * (1 - u) * v / kGravity;
            o[3] += n * (1 - u) * (1 - v) / kGravity;
        }
    }
}

void SimWorld::place_ball(double x, double y, double vx, double vy)
{
    const double r = m_->geom_size[3 * mj_name2id(m_, mjOBJ_GEOM, "ball")];
    mjtNum *q = d_->qpos + ball_qadr_;
    q[0] = x;
    q[1] = y;
    q[2] = r;
    q[3] = 1;
    q[4] = q[5] = q[6] = 0;
    mjtNum *v = d_->qvel + ball_dadr_;
    v[0] = vx;
    v[1] = vy;
    v[2] = 0;
    // Rolling without slipping: omega = z x v / r... with z up: omega = (-vy, vx, 0) / r.
    v[3] = -vy / r;
    v[4] = vx / r;
    v[5] = 0;
}

Eigen::Vector3d SimWorld::ball_pos() const
{
    return Eigen::Vector3d(d_->qpos[ball_qadr_], d_->qpos[ball_qadr_ + 1], d_->qpos[ball_qadr_ + 2]);
}

Eigen::Vector4d SimWorld::ball_quat() const
{
    const mjtNum *q = d_->qpos + ball_qadr_ + 3;
    return Eigen::Vector4d(q[0], q[1], q[2], q[3]);
}

Eigen::Vector3d SimWorld::pendulum_rig_pose() const
{
    const mjtNum *p = m_->body_pos + 3 * rig_body_, *q = m_->body_quat + 4 * rig_body_;
    return Eigen::Vector3d(p[0], p[1], 2.0 * std::atan2(q[3], q[0]));
}

double SimWorld::pendulum_angle() const { return d_->qpos[pend_qadr_]; }

double SimWorld::ball_radius() const { return m_->geom_size[3 * ball_geom_]; }

double SimWorld::ball_clearance(double x, double y) const
{
    const double r = ball_radius();
    const Eigen::Vector3d c = hip_mid_pos() + torso_rot() * Eigen::Vector3d(x, y, 0);
    const Eigen::Vector3d centre(c.x(), c.y(), r);
    double gap = 1e9;
    for (int f = 0; f < 2; ++f) {
        const int g = sole_geom_[f];
        const Eigen::Vector3d p(d_->geom_xpos[3 * g], d_->geom_xpos[3 * g + 1], d_->geom_xpos[3 * g + 2]);
        const Eigen::Vector3d local = mat3(d_->geom_xmat + 9 * g).transpose() * (centre - p);
        Eigen::Vector3d out;
        for (int k = 0; k < 3; ++k) {
            const double h = m_->geom_size[3 * g + k];
            out[k] = std::max(0.0, std::fabs(local[k]) - h);
        }
        gap = std::min(gap, out.norm() - r);  // centre inside the box: -r at most (enough here)
    }
    return gap;
}

double SimWorld::toe_x() const
{
    double x = -1e9;
    for (int f = 0; f < 2; ++f) {
        const int g = sole_geom_[f];
        const Eigen::Vector3d p(d_->geom_xpos[3 * g], d_->geom_xpos[3 * g + 1], d_->geom_xpos[3 * g + 2]);
        const Eigen::Vector3d front = p + mat3(d_->geom_xmat + 9 * g) * Eigen::Vector3d(m_->geom_size[3 * g], 0, 0);
        x = std::max(x, to_robot_frame(front).x());
    }
    return x;
}

Eigen::Vector3d SimWorld::ball_vel() const
{
    return Eigen::Vector3d(d_->qvel[ball_dadr_], d_->qvel[ball_dadr_ + 1], d_->qvel[ball_dadr_ + 2]);
}

void SimWorld::place_pendulum(double x, double y, double yaw)
{
    mjtNum *p = m_->body_pos + 3 * rig_body_, *q = m_->body_quat + 4 * rig_body_;
    p[0] = x;
    p[1] = y;
    p[2] = 0;
    q[0] = std::cos(yaw / 2);
    q[1] = q[2] = 0;
    q[3] = std::sin(yaw / 2);
    d_->qpos[pend_qadr_] = 0;
    d_->qvel[pend_dadr_] = 0;
    pend_hold_ = false;
    mj_kinematics(m_, d_);
}

bool SimWorld::set_pendulum(double bob_mass_kg, double rope_m)
{
    if (!(bob_mass_kg > 0 && bob_mass_kg <= 5.0) || !(rope_m >= 0.10 && rope_m <= 0.70))
        return false;
    const double r = m_->geom_size[3 * bob_geom_];
    const double m_rope = 0.001;  // kg, the rope capsule's nominal mass (scene.xml)
    const double half = 0.5 * (rope_m - r);  // rope from the pivot to the bob's surface
    m_->geom_pos[3 * bob_geom_ + 2] = -rope_m;
    m_->geom_pos[3 * rope_geom_ + 2] = -half;
    m_->geom_size[3 * rope_geom_ + 1] = half;
    m_->geom_rbound[rope_geom_] = half + m_->geom_size[3 * rope_geom_];
    // Body inertia about its COM (principal axes = body axes): solid bob + thin rope.
    const double mt = bob_mass_kg + m_rope;
    const double zc = (bob_mass_kg * -rope_m + m_rope * -half) / mt;
    const double ib = 0.4 * bob_mass_kg * r * r;
    const double ixx = ib + bob_mass_kg * (rope_m + zc) * (rope_m + zc) +
        m_rope * (4 * half * half / 12.0 + (half + zc) * (half + zc));
    m_->body_mass[pend_body_] = mt;
    m_->body_ipos[3 * pend_body_] = m_->body_ipos[3 * pend_body_ + 1] = 0;
    m_->body_ipos[3 * pend_body_ + 2] = zc;
    m_->body_iquat[4 * pend_body_] = 1;
    m_->body_iquat[4 * pend_body_ + 1] = m_->body_iquat[4 * pend_body_ + 2] = m_->body_iquat[4 * pend_body_ + 3] = 0;
    m_->body_inertia[3 * pend_body_] = m_->body_inertia[3 * pend_body_ + 1] = ixx;
    m_->body_inertia[3 * pend_body_ + 2] = ib;
    // mj_setConst uses the data as scratch: keep the state.
    std::vector<mjtNum> qpos(d_->qpos, d_->qpos + m_->nq), qvel(d_->qvel, d_->qvel + m_->nv);
    const double t = d_->time;
    mj_setConst(m_, d_);
    std::copy(qpos.begin(), qpos.end(), d_->qpos);
    std::copy(qvel.begin(), qvel.end(), d_->qvel);
    d_->time = t;
    mj_forward(m_, d_);
    return true;
}

double SimWorld::pendulum_rope() const { return -m_->geom_pos[3 * bob_geom_ + 2]; }

void SimWorld::park_pendulum()
{
    // Far from everything, hanging still; the bob never meets the robot or the ball.
    place_pendulum(20.0, 20.0, 0.0);
}

void SimWorld::hold_pendulum(double angle)
{
    pend_hold_ = true;
    pend_hold_angle_ = angle;
    d_->qpos[pend_qadr_] = angle;
    d_->qvel[pend_dadr_] = 0;
}

void SimWorld::release_pendulum() { pend_hold_ = false; }

Eigen::Vector3d SimWorld::pendulum_bob_pos() const
{
    const mjtNum *x = d_->geom_xpos + 3 * bob_geom_;
    return Eigen::Vector3d(x[0], x[1], x[2]);
}

Eigen::Vector3d SimWorld::pendulum_bob_vel() const
{
    mjtNum v[6];
    mj_objectVelocity(m_, d_, mjOBJ_GEOM, bob_geom_, v, 0);  // world frame: angular, linear
    return Eigen::Vector3d(v[3], v[4], v[5]);
}

double SimWorld::time() const { return d_->time; }

Eigen::Matrix3d SimWorld::torso_rot() const { return mat3(d_->xmat + 9 * torso_body_); }

Eigen::Vector3d SimWorld::torso_pos() const
{
    const mjtNum *x = d_->xpos + 3 * torso_body_;
    return Eigen::Vector3d(x[0], x[1], x[2]);
}

Eigen::Vector3d SimWorld::hip_mid_pos() const
{
    const mjtNum *x = d_->site_xpos + 3 * hip_mid_site_;
    return Eigen::Vector3d(x[0], x[1], x[2]);
}

double SimWorld::torso_tilt() const
{
    return std::acos(std::clamp(torso_rot()(2, 2), -1.0, 1.0));
}

double SimWorld::torso_height() const { return torso_pos().z(); }

Eigen::Vector3d SimWorld::true_gyro() const
{
    // Free joint angular velocity is in the body (torso) frame; the IMU is rigid on the torso.
    const mjtNum *w = d_->qvel + root_dadr_ + 3;
    return Eigen::Vector3d(w[0], w[1], w[2]);
}

double SimWorld::joint_angle(int j) const { return d_->qpos[qadr_[j]]; }
double SimWorld::joint_velocity(int j) const { return d_->qvel[dadr_[j]]; }

double SimWorld::hip_yaw_pitch_coupling_error() const
{
    return std::fabs(d_->qpos[r_hyp_qadr_] - d_->qpos[qadr_[kHipYawPitch]]);
}

Eigen::Vector3d SimWorld::to_robot_frame(const Eigen::Vector3d &world) const
{
    return torso_rot().transpose() * (world - hip_mid_pos());
}

}  // namespace naosim
