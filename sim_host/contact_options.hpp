// contact_options.hpp - the unsourced contact parameters as options (nao_sim --sole-friction,
// --bob-restitution; docs/sim.md "Model options"): the scene's explicit contact pairs changed
// after loading, so the default simulation is the scene's exactly.
#pragma once

#include <string>

#include <mujoco/mujoco.h>

namespace naosim {

// The bob's contact time in the scene (tools/gen_mjcf.py PEND_CONTACT_S), s.
constexpr double kBobContactS = 0.005;

// MuJoCo's direct solref (-K, -B) of a damped spring with half period contact_s and velocity
// ratio `restitution` over one bounce (the generator's solref_direct, docs/sim.md "Contacts").
void solref_direct(double contact_s, double restitution, double *k, double *b);

// Sliding friction (both tangential directions) of the sole-floor pairs; false and a reason for
// mu outside (0, 3] or a model without them.
bool set_sole_friction(mjModel *m, double mu, std::string *err);
// Restitution of every bob-robot pair (contact time kept); false for e outside [0.05, 0.99].
bool set_bob_restitution(mjModel *m, double e, std::string *err);

}  // namespace naosim
