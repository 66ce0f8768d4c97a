// contact_options.cpp - sole friction and bob restitution of the loaded scene.
#include "contact_options.hpp"

#include <cmath>

namespace naosim {

void solref_direct(double contact_s, double restitution, double *k, double *b)
{
    const double ln_e = std::log(restitution);
    const double zeta = -ln_e / std::sqrt(M_PI * M_PI + ln_e * ln_e);
    const double wn = M_PI / (contact_s * std::sqrt(1 - zeta * zeta));
    *k = -wn * wn;
    *b = -2 * zeta * wn;
}

namespace {
bool pair_has(const mjModel *m, int i, int g)
{
    return m->pair_geom1[i] == g || m->pair_geom2[i] == g;
}
}  // namespace

bool set_sole_friction(mjModel *m, double mu, std::string *err)
{
    if (!(mu > 0 && mu <= 3)) {
        *err = "sole friction must be in (0, 3]";
        return false;
    }
    const int floor = mj_name2id(m, mjOBJ_GEOM, "floor");
    const int soles[2] = {mj_name2id(m, mjOBJ_GEOM, "l_ankle_box"), mj_name2id(m, mjOBJ_GEOM, "r_ankle_box")};
    int found = 0;
    for (int i = 0; i < m->npair; ++i)
        for (int s : soles)
            if (floor >= 0 && s >= 0 && pair_has(m, i, floor) && pair_has(m, i, s)) {
                m->pair_friction[5 * i] = m->pair_friction[5 * i + 1] = mu;
                ++found;
            }
    if (found != 2) {
        *err = "the model lacks its two sole-floor contact pairs";
        return false;
    }
    return true;
}

bool set_bob_restitution(mjModel *m, double e, std::string *err)
{
    if (!(e >= 0.05 && e <= 0.99)) {
        *err = "bob restitution must be in [0.05, 0.99]";
        return false;
    }
    const int bob = mj_name2id(m, mjOBJ_GEOM, "pendulum_bob");
    double k, b;
    solref_direct(kBobContactS, e, &k, &b);
    int found = 0;
    for (int i = 0; i < m->npair; ++i)
        if (bob >= 0 && pair_has(m, i, bob)) {
            m->pair_solref[mjNREF * i] = k;
            m->pair_solref[mjNREF * i + 1] = b;
            ++found;
        }
    if (found == 0) {
        *err = "the model has no bob contact pairs";
        return false;
    }
    return true;
}

}  // namespace naosim
