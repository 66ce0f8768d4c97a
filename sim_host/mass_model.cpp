// mass_model.cpp - the V3.3 mass model (the paper's robot) for the simulated Nao.
#include "mass_model.hpp"

#include <cmath>

#include <Eigen/Dense>

namespace naosim {

namespace {

// ros-naoqi/nao_robot, nao_description/urdf/naoV33_generated_urdf/nao.urdf (BSD licence,
// generated from Aldebaran's V3.3 data; commit 863f125b), the <inertial> of each link as it
// stands there. Its link names differ from the V5 file below the ankle: the V3.3 "l_ankle" is
// the ankle-pitch link (MJCF LAnklePitch) and "l_sole" the foot (MJCF l_ankle). Total 5.00591 kg
// (NAO_FACTS: V3.3 5.0060 kg; V5 5.30535 kg). The 2 mg grippers are the V5 model's already.
const LinkInertial kV33[] = {
    {"torso", 1.03948, {-0.00415, 0, 0.04258}, 0.00496742, 1.2474e-05, 0.000164468, 0.00479135, -2.47767e-05, 0.00159785},
    {"Neck", 0.0593, {-2e-05, 0, -0.02556}, 6.18031e-05, -2.05e-09, -4.948e-08, 6.28186e-05, -5.067e-08, 5.43977e-06},
    {"Head", 0.52065, {0.0012, 0, 0.05353}, 0.00226587, 7.87181e-06, -1.19265e-05, 0.00226421, -2.31846e-06, 0.000873733},
    {"LPelvis", 0.07117, {-0.00766, -0.012, 0.02717}, 8.99716e-05, -5.00214e-06, 1.27355e-05, 0.000105523, 2.77007e-05, 6.68838e-05},
    {"LHip", 0.1353, {-0.01649, 0.00029, -0.00475}, 2.79131e-05, 4.982e-08, -5.30968e-06, 0.000101469, 0, 0.000292094},
    {"LThigh", 0.39798, {0.00131, 0.00201, -0.05386}, 0.00166559, 4.3251e-07, 8.25051e-05, 0.001625, 3.17428e-05, 0.000304929},
    {"LTibia", 0.29159, {0.00422, 0.00252, -0.04868}, 0.00115383, 7.7529e-07, 3.23128e-05, 0.00110378, 4.39673e-05, 0.00018861},
    {"LAnklePitch", 0.13892, {0.00142, 0.00028, 0.00638}, 3.88258e-05, -4.942e-08, 2.21321e-06, 7.21158e-05, 6.74e-09, 5.35199e-05},
    {"l_ankle", 0.16175, {0.0254, 0.00332, -0.03241}, 0.000269612, -5.8769e-06, 0.000139244, 0.000643878, 1.8871e-05, 0.000525192},
    {"RPelvis", 0.07117, {-0.00766, 0.012, 0.02717}, 8.99716e-05, 5.00214e-06, 1.27355e-05, 0.000105523, -2.77007e-05, 6.68838e-05},
    {"RHip", 0.1353, {-0.01649, -0.00029, -0.00475}, 2.79131e-05, -4.982e-08, -5.30968e-06, 0.000101469, 0, 0.000292094},
    {"RThigh", 0.39798, {0.00131, -0.00201, -0.05386}, 0.00166559, -4.3251e-07, 8.25051e-05, 0.001625, -3.17428e-05, 0.000304929},
    {"RTibia", 0.29159, {0.00422, -0.00252, -0.04868}, 0.00115383, -7.7529e-07, 3.23128e-05, 0.00110378, -4.39673e-05, 0.00018861},
    {"RAnklePitch", 0.13892, {0.00142, -0.00028, 0.00638}, 3.88258e-05, 4.942e-08, 2.21321e-06, 7.21158e-05, -6.74e-09, 5.35199e-05},
    {"r_ankle", 0.16175, {0.0254, -0.00332, -0.03241}, 0.000269612, 5.8769e-06, 0.000139244, 0.000643878, -1.8871e-05, 0.000525192},
    {"LShoulder", 0.06996, {-0.00178, -0.02496, 0.00018}, 7.1025e-05, -2.02467e-06, 1.722e-08, 1.4058e-05, 8.41e-09, 7.3166e-05},
    {"LBicep", 0.12309, {0.01885, 0.00577, 0.00065}, 8.22841e-05, -3.97806e-05, -7.52601e-06, 0.000290014, -1.52945e-06, 0.000268423},
    {"LElbow", 0.05971, {-0.0256, -1e-05, -0.00019}, 5.50319e-06, -2.243e-08, 1.534e-08, 6.2254e-05, 5.59e-09, 6.32512e-05},
    {"LForeArm", 0.07724, {0.02556, 0.00273, 0.00096}, 2.51948e-05, -2.16293e-06, -7.1846e-07, 8.89032e-05, -1.0809e-07, 8.68687e-05},
    {"l_wrist", 0.16653, {0.0318, 0.00083, 0.00477}, 6.10568e-05, -5.0364e-06, -3.89537e-05, 0.000279474, -2.93076e-06, 0.000279988},
    {"RShoulder", 0.06996, {-0.00178, 0.02496, 0.00018}, 7.1025e-05, 2.02467e-06, 1.722e-08, 1.4058e-05, -8.41e-09, 7.3166e-05},
    {"RBicep", 0.12309, {0.01885, -0.00577, 0.00065}, 8.22841e-05, 3.97806e-05, -7.52601e-06, 0.000290014, 1.52945e-06, 0.000268423},
    {"RElbow", 0.05971, {-0.0256, 1e-05, -0.00019}, 5.50319e-06, 2.243e-08, 1.534e-08, 6.2254e-05, -5.59e-09, 6.32512e-05},
    {"RForeArm", 0.07724, {0.02556, -0.00273, 0.00096}, 2.51948e-05, 2.16293e-06, -7.1846e-07, 8.89032e-05, 1.0809e-07, 8.68687e-05},
    {"r_wrist", 0.16653, {0.0318, -0.00083, 0.00477}, 6.10568e-05, 5.0364e-06, -3.89537e-05, 0.000279474, 2.93076e-06, 0.000279988},
};

}  // namespace

const LinkInertial *v33_links(int *n)
{
    *n = static_cast<int>(sizeof kV33 / sizeof kV33[0]);
    return kV33;
}

bool apply_mass_model(mjModel *m, mjData *d, const std::string &name, std::string *err)
{
    if (name == "v5")
        return true;  // the scene is the V5 URDF's
    if (name != "v33") {
        *err = "unknown mass model '" + name + "' (v5 or v33)";
        return false;
    }
    int n = 0;
    const LinkInertial *links = v33_links(&n);
    for (int i = 0; i < n; ++i) {
        const LinkInertial &l = links[i];
        const int b = mj_name2id(m, mjOBJ_BODY, l.body);
        if (b < 0) {
            *err = std::string("mass model v33: the model lacks body ") + l.body;
            return false;
        }
        const Eigen::Vector3d c(l.com[0], l.com[1], l.com[2]);
        Eigen::Matrix3d io;
        io << l.ixx, l.ixy, l.ixz, l.ixy, l.iyy, l.iyz, l.ixz, l.iyz, l.izz;
        // About the COM (parallel-axis theorem): I_c = I_o - m (|c|^2 E - c c^T).
        const Eigen::Matrix3d ic = io - l.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(ic);
        const Eigen::Vector3d ev = es.eigenvalues();
        m->body_mass[b] = l.mass;
        for (int k = 0; k < 3; ++k)
            m->body_ipos[3 * b + k] = c[k];
        // A physical inertia has positive principal moments obeying the triangle inequality.
        // The V3.3 file's hip links (LHip, RHip: izz 2.92e-4 against ixx + iyy 1.29e-4 kg m^2,
        // about the origin as about the COM) break it: there the source gives no usable
        // figure, so the link keeps the V5 model's inertia (docs/sim.md "Mass models").
        if (es.info() != Eigen::Success || ev.minCoeff() <= 0 || ev[0] + ev[1] < ev[2])
            continue;
        Eigen::Matrix3d v = es.eigenvectors();
        if (v.determinant() < 0)
            v.col(2) = -v.col(2);  // a rotation: the principal frame in the body frame
        const Eigen::Quaterniond q(v);
        for (int k = 0; k < 3; ++k)
            m->body_inertia[3 * b + k] = ev[k];
        m->body_iquat[4 * b] = q.w();
        m->body_iquat[4 * b + 1] = q.x();
        m->body_iquat[4 * b + 2] = q.y();
        m->body_iquat[4 * b + 3] = q.z();
    }
    mj_setConst(m, d);  // derived quantities (subtree masses, dof weights) from the new masses
    return true;
}

}  // namespace naosim
