// test_sim_options.cpp - nao_sim's physics options act as documented (docs/sim.md "Model options"):
// - backlash: a leg joint's free play, measured in the sim (torso pinned, gravity off, the joint
//   held by its servo and pushed by a small external torque one way and then the other), is
//   B-Human's figure (1.4 deg hip and knee pitch, 1.0 deg ankle pitch) on top of the servo's
//   own elastic give, and 0 where it is off and on joints without a figure (hip roll);
// - the V3.3 mass model: total 5.006 kg (Aldebaran's V3.3 sum), the head's 0.52065 kg at its
//   COM, the torso's inertia about its COM equal to the V5 file's where the two robots' torsos
//   agree (the V3.3 file gives inertia about the link origin); the default stays V5;
// - sole friction and bob restitution: the contact pairs take the values; the bob's direct
//   solref for 0.5 is the generator's (scene.xml); out-of-range values are refused.
#include <cmath>
#include <string>

#include "contact_options.hpp"
#include "mass_model.hpp"
#include "servo.hpp"
#include "sim_check.hpp"
#include "sim_world.hpp"

using namespace naosim;

namespace {

constexpr double kDeg = M_PI / 180.0;

double total_mass(const mjModel *m)
{
    double s = 0;
    const int torso = mj_name2id(m, mjOBJ_BODY, "torso");
    for (int b = 1; b < m->nbody; ++b) {
        int r = b;
        while (r != 0 && r != torso)
            r = m->body_parentid[r];
        if (r == torso)
            s += m->body_mass[b];
    }
    return s;
}

// Range (rad) the joint covers when pushed by +tau and then -tau (0.5 s each), held at `at`.
double push_range(int joint, double play_scale, double tau, double at, double *act_in_band)
{
    SimParams p;
    p.command_delay_frames = 0;
    for (int j = 0; j < kNumJoints; ++j)
        p.servo[j].backlash_rad = bhuman_joint_play_rad(j, play_scale);
    std::string err;
    auto w = SimWorld::load("sim_host/models/scene.xml", p, &err);
    if (!w) {
        std::printf("%s\n", err.c_str());
        return -1;
    }
    mjModel *m = w->model();
    mjData *d = w->data();
    m->opt.gravity[2] = 0;
    JointVec q = rest_pose();
    q[joint] = at;
    w->reset(q);
    d->qpos[2] += 0.3;
    double root[7];
    for (int i = 0; i < 7; ++i)
        root[i] = d->qpos[i];
    JointCommand c;
    c.position = q;
    c.stiffness.fill(1.0);
    w->push_command(c);
    w->take_due_command();
    const int dof = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, kJointNames[joint])];
    const int act = mj_name2id(m, mjOBJ_ACTUATOR, kJointNames[joint]);
    auto step = [&](double t_ext) {
        for (int i = 0; i < 7; ++i)
            d->qpos[i] = root[i];
        for (int i = 0; i < 6; ++i)
            d->qvel[i] = 0;
        d->qfrc_applied[dof] = t_ext;
        w->step_physics();
    };
    for (int k = 0; k < 100; ++k)
        step(0);
    for (int k = 0; k < 250; ++k)
        step(tau);
    const double q_plus = w->joint_angle(joint);
    for (int k = 0; k < 250; ++k)
        step(-tau);
    const double q_minus = w->joint_angle(joint);
    // Back to the middle of the band: the servo gives nothing there.
    *act_in_band = -1;
    if (play_scale > 0) {
        d->qpos[m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, kJointNames[joint])]] = at;
        d->qvel[dof] = 0;
        step(0);
        *act_in_band = std::fabs(d->actuator_force[act]);
    }
    return q_plus - q_minus;
}

}  // namespace

int main()
{
    // Backlash: free play measured in the sim.
    struct Case { int joint; double at, deg; };
    const Case cases[] = {{kLKneePitch, 1.0, kJointPlayKneePitchDeg}, {kLHipPitch, -0.4, kJointPlayHipPitchDeg},
                          {kRAnklePitch, -0.5, kJointPlayAnklePitchDeg}, {kLHipRoll, 0.1, 0.0}};
    const double tau = 0.3;  // Nm: small against the servo (elastic give tau / kp, 0.1 deg)
    for (const Case &k : cases) {
        double a0, a1;
        const double off = push_range(k.joint, 0.0, tau, k.at, &a0);
        const double on = push_range(k.joint, 1.0, tau, k.at, &a1);
        std::printf("%s: range under +/-%.1f Nm without play %.3f deg, with B-Human's %.3f deg (play %.3f deg, figure %.1f)\n",
                    kJointNames[k.joint], tau, off / kDeg, on / kDeg, (on - off) / kDeg, k.deg);
        CHECK_NEAR("free play = B-Human's figure (deg)", (on - off) / kDeg, k.deg, 0.05 * k.deg + 0.02);
        CHECK_TRUE("without play only the servo's elastic give (< 0.3 deg)", off / kDeg < 0.3 && off > 0);
        if (k.deg > 0)
            CHECK_NEAR("no servo torque inside the band (Nm)", a1, 0.0, 1e-12);
    }
    double b2;
    const double twice = push_range(kLKneePitch, 2.0, tau, 1.0, &b2) - push_range(kLKneePitch, 0.0, tau, 1.0, &b2);
    CHECK_NEAR("--backlash 2 doubles the knee's play (deg)", twice / kDeg, 2 * kJointPlayKneePitchDeg, 0.1);

    // Mass models.
    std::string err;
    SimParams p5;
    auto w5 = SimWorld::load("sim_host/models/scene.xml", p5, &err);
    SimParams p33;
    p33.mass_model = "v33";
    auto w33 = SimWorld::load("sim_host/models/scene.xml", p33, &err);
    if (!w5 || !w33) {
        std::printf("load: %s\n", err.c_str());
        return 1;
    }
    CHECK_NEAR("V5 robot mass (kg), the default", total_mass(w5->model()), 5.30535, 0.01);
    CHECK_NEAR("V3.3 robot mass (kg), Aldebaran's 5.0060", total_mass(w33->model()), 5.0060, 0.002);
    const mjModel *m33 = w33->model();
    const int head = mj_name2id(m33, mjOBJ_BODY, "Head");
    CHECK_NEAR("V3.3 head mass (kg)", m33->body_mass[head], 0.52065, 1e-9);
    CHECK_NEAR("V3.3 head COM z (m)", m33->body_ipos[3 * head + 2], 0.05353, 1e-9);
    // The torsos of V3.3 and V5 are nearly the same part (1.03948 / 1.04956 kg, COM 1 mm apart):
    // their inertias about the COM agree once the V3.3 origin values are moved to the COM.
    const int torso = mj_name2id(m33, mjOBJ_BODY, "torso");
    double s33 = 0, s5 = 0;
    for (int k = 0; k < 3; ++k) {
        s33 += m33->body_inertia[3 * torso + k];
        s5 += w5->model()->body_inertia[3 * torso + k];
    }
    CHECK_NEAR("V3.3 torso inertia trace about the COM / V5's", s33 / s5, 1.0, 0.05);
    // The V3.3 hips' tabled inertia is not physical: they keep the V5 inertia, with V3.3 mass.
    const int hip = mj_name2id(m33, mjOBJ_BODY, "LHip");
    CHECK_NEAR("V3.3 LHip mass (kg)", m33->body_mass[hip], 0.1353, 1e-9);
    CHECK_NEAR("V3.3 LHip keeps V5's inertia (kg m^2)", m33->body_inertia[3 * hip + 2],
               w5->model()->body_inertia[3 * hip + 2], 1e-15);
    // Standing still on both feet with the V3.3 masses (the servos hold the lighter robot).
    for (int f = 0; f < 250; ++f)
        w33->step_frame();
    CHECK_TRUE("V3.3 robot stands 5 s (tilt < 2 deg)", w33->torso_tilt() < 2 * kDeg);
    SimParams bad;
    bad.mass_model = "v4";
    CHECK_TRUE("unknown mass model refused", !SimWorld::load("sim_host/models/scene.xml", bad, &err));

    // Contacts.
    double k, b;
    solref_direct(kBobContactS, 0.5, &k, &b);
    CHECK_NEAR("bob solref K for e 0.5 = scene.xml's", k, -414002.297, 0.01);
    CHECK_NEAR("bob solref B for e 0.5 = scene.xml's", b, -277.258872, 1e-5);
    SimParams pc;
    pc.sole_friction = 0.6;
    pc.bob_restitution = 0.9;
    auto wc = SimWorld::load("sim_host/models/scene.xml", pc, &err);
    if (!wc) {
        std::printf("load: %s\n", err.c_str());
        return 1;
    }
    const mjModel *mc = wc->model();
    const int floor = mj_name2id(mc, mjOBJ_GEOM, "floor"), bob = mj_name2id(mc, mjOBJ_GEOM, "pendulum_bob");
    int soles = 0, bobs = 0;
    double k9, b9;
    solref_direct(kBobContactS, 0.9, &k9, &b9);
    for (int i = 0; i < mc->npair; ++i) {
        const bool fl = mc->pair_geom1[i] == floor || mc->pair_geom2[i] == floor;
        const bool ball = mc->pair_geom1[i] == mj_name2id(mc, mjOBJ_GEOM, "ball") ||
            mc->pair_geom2[i] == mj_name2id(mc, mjOBJ_GEOM, "ball");
        if (fl && !ball && mc->pair_friction[5 * i] == 0.6 && mc->pair_friction[5 * i + 1] == 0.6)
            ++soles;
        if ((mc->pair_geom1[i] == bob || mc->pair_geom2[i] == bob) && mc->pair_solref[2 * i] == k9 &&
            mc->pair_solref[2 * i + 1] == b9)
            ++bobs;
    }
    CHECK_TRUE("both sole-floor pairs at mu 0.6", soles == 2);
    CHECK_TRUE("every bob pair (14) at e 0.9", bobs == 14);
    SimParams pb;
    pb.bob_restitution = 1.5;
    CHECK_TRUE("bob restitution 1.5 refused", !SimWorld::load("sim_host/models/scene.xml", pb, &err));
    pb.bob_restitution = -1;
    pb.sole_friction = 5;
    CHECK_TRUE("sole friction 5 refused", !SimWorld::load("sim_host/models/scene.xml", pb, &err));
    return simcheck::finish("test_sim_options");
}
