// rng.hpp - the sim's one noise source: std::mt19937_64 seeded with --seed, Gaussian samples by
// Box-Muller written out here (std::normal_distribution is not specified bit for bit, and the
// outcome files must be identical for the same seed on every standard library).
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace naosim {

class Rng {
public:
    explicit Rng(uint64_t seed) : gen_(seed) {}
    double uniform()  // (0, 1)
    {
        return (static_cast<double>(gen_() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
    }
    double gauss(double sigma)
    {
        if (sigma <= 0)
            return 0;
        if (have_spare_) {
            have_spare_ = false;
            return spare_ * sigma;
        }
        const double u1 = uniform(), u2 = uniform();
        const double r = std::sqrt(-2.0 * std::log(u1));
        spare_ = r * std::sin(2.0 * M_PI * u2);
        have_spare_ = true;
        return r * std::cos(2.0 * M_PI * u2) * sigma;
    }

private:
    std::mt19937_64 gen_;
    double spare_ = 0;
    bool have_spare_ = false;
};

}  // namespace naosim
