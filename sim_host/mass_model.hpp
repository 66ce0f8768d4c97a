// mass_model.hpp - the robot's link masses, COMs and inertias by Nao version: the scene's own
// (V5, sim_host/models/source/naoV50.urdf) or the V3.3 robot of the paper (nao_sim
// --mass-model v33; docs/sim.md "Mass models"). Geometry, joints and motors stay the V5 model's.
#pragma once

#include <string>

#include <mujoco/mujoco.h>

namespace naosim {

// One link's inertial data as Aldebaran's generated URDF gives it: mass (kg), COM in the link
// frame (m) and the inertia tensor about the LINK ORIGIN (kg m^2; the V3.3 file's convention,
// checked with the parallel-axis theorem against the V5 file, docs/sim.md "Mass models").
struct LinkInertial {
    const char *body;  // MJCF body of the link (nao_v5.xml)
    double mass, com[3], ixx, ixy, ixz, iyy, iyz, izz;
};

// The V3.3 table (25 links); *n set to its length.
const LinkInertial *v33_links(int *n);

// Put the named mass model into m ("v5": nothing changes; "v33": every listed body's mass, COM
// and principal inertia from the table, then mj_setConst; a link whose tabled inertia is not
// physical - the V3.3 hips - keeps the model's). False and a reason for an unknown name or a
// body missing from the model.
bool apply_mass_model(mjModel *m, mjData *d, const std::string &name, std::string *err);

}  // namespace naosim
