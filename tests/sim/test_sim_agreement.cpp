// test_sim_agreement.cpp - the engine's robot model and the MJCF describe the same robot: for
// 1,000 random joint vectors inside the limits, MuJoCo's sole and hand sites and whole-body COM
// agree with bk_fk / bk_com_eq7 (firmware/engine, float) within 0.5 mm, and the sole frames'
// orientations within 1 mrad. Robot frame: hip midpoint, torso axes (bk_kinematics.h).
#include <algorithm>
#include <string>

extern "C" {
#include "bk_kinematics.h"
}
#include "rng.hpp"
#include "sim_check.hpp"
#include "sim_params.hpp"

#include <Eigen/Dense>
#include <mujoco/mujoco.h>

using namespace naosim;

int main()
{
    char err[1024] = "";
    mjModel *m = mj_loadXML("sim_host/models/scene.xml", nullptr, err, sizeof err);
    CHECK_TRUE("scene loads", m != nullptr);
    if (!m) {
        std::printf("%s\n", err);
        return simcheck::finish("test_sim_agreement");
    }
    mjData *d = mj_makeData(m);
    const int torso = mj_name2id(m, mjOBJ_BODY, "torso");
    const int root = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "root")];
    const int rhyp = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "RHipYawPitch")];
    const int hip_mid = mj_name2id(m, mjOBJ_SITE, "hip_mid");
    const int sites[4] = {mj_name2id(m, mjOBJ_SITE, "l_sole"), mj_name2id(m, mjOBJ_SITE, "r_sole"),
                          mj_name2id(m, mjOBJ_SITE, "l_hand"), mj_name2id(m, mjOBJ_SITE, "r_hand")};
    int jid[kNumJoints];
    for (int j = 0; j < kNumJoints; ++j)
        jid[j] = mj_name2id(m, mjOBJ_JOINT, kJointNames[j]);
    const bk_robot_model *rm = &bk_robot_nao_v5;
    CHECK_NEAR("robot mass: engine vs MJCF, kg", rm->total_mass, m->body_subtreemass[torso], 1e-3);

    Rng rng(12345);
    double worst_site = 0, worst_com = 0, worst_rot = 0;
    for (int trial = 0; trial < 1000; ++trial) {
        bk_real q[BK_NUM_JOINTS];
        mj_resetData(m, d);
        d->qpos[root + 3] = 1;  // torso at the origin, upright
        for (int j = 0; j < kNumJoints; ++j) {
            const double lo = m->jnt_range[2 * jid[j]], hi = m->jnt_range[2 * jid[j] + 1];
            const double v = lo + (hi - lo) * rng.uniform();
            q[j] = static_cast<bk_real>(v);
            d->qpos[m->jnt_qposadr[jid[j]]] = q[j];  // the same float value on both sides
        }
        d->qpos[rhyp] = q[BK_J_HIP_YAW_PITCH];
        mj_kinematics(m, d);
        mj_comPos(m, d);
        bk_fk_result fk;
        if (bk_fk(rm, q, &fk) != 0) {
            CHECK_TRUE("bk_fk succeeds", false);
            break;
        }
        const Eigen::Vector3d origin(d->site_xpos[3 * hip_mid], d->site_xpos[3 * hip_mid + 1],
                                     d->site_xpos[3 * hip_mid + 2]);
        const bk_vec3 eng[4] = {fk.sole[0].pos, fk.sole[1].pos, fk.hand[0], fk.hand[1]};
        for (int s = 0; s < 4; ++s) {
            const Eigen::Vector3d mj = Eigen::Vector3d(d->site_xpos[3 * sites[s]], d->site_xpos[3 * sites[s] + 1],
                                                       d->site_xpos[3 * sites[s] + 2]) - origin;
            worst_site = std::max(worst_site, (mj - Eigen::Vector3d(eng[s].x, eng[s].y, eng[s].z)).norm());
        }
        for (int f = 0; f < 2; ++f) {
            Eigen::Matrix3d Rm, Re;
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 3; ++c) {
                    Rm(r, c) = d->site_xmat[9 * sites[f] + 3 * r + c];
                    Re(r, c) = fk.sole[f].rot.m[r][c];
                }
            // ||Rm - Re||_F / sqrt 2 is the rotation angle between them for small angles (and,
            // unlike acos of the trace, not swamped by float rounding).
            worst_rot = std::max(worst_rot, (Rm - Re).norm() / std::sqrt(2.0));
        }
        const bk_vec3 com = bk_com_eq7(rm, q);
        const Eigen::Vector3d mjcom = Eigen::Vector3d(d->subtree_com[3 * torso], d->subtree_com[3 * torso + 1],
                                                      d->subtree_com[3 * torso + 2]) - origin;
        worst_com = std::max(worst_com, (mjcom - Eigen::Vector3d(com.x, com.y, com.z)).norm());
        worst_com = std::max(worst_com, (mjcom - Eigen::Vector3d(fk.com.x, fk.com.y, fk.com.z)).norm());
    }
    std::printf("1000 random joint vectors: worst sole/hand site error %.4f mm, worst COM error %.4f mm, "
                "worst sole rotation error %.4f mrad\n", worst_site * 1e3, worst_com * 1e3, worst_rot * 1e3);
    CHECK_NEAR("sole and hand sites vs bk_fk, m", worst_site, 0, 0.0005);
    CHECK_NEAR("whole-body COM vs bk_com_eq7, m", worst_com, 0, 0.0005);
    CHECK_NEAR("sole orientation vs bk_fk, rad", worst_rot, 0, 0.001);
    mj_deleteData(d);
    mj_deleteModel(m);
    return simcheck::finish("test_sim_agreement");
}
