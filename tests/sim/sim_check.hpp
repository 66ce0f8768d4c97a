// sim_check.hpp - the few assertions the sim tests need: each CHECK prints what it compared,
// failures are counted and the program's exit code says whether all passed.
#pragma once

#include <cmath>
#include <cstdio>

namespace simcheck {
inline int &failures() { static int n = 0; return n; }
inline int &checks() { static int n = 0; return n; }
inline void check(bool ok, const char *what, double got, double want, double tol)
{
    ++checks();
    if (!ok)
        ++failures();
    std::printf("%s %s: got %.6g, want %.6g (tolerance %.3g)\n", ok ? "ok  " : "FAIL", what, got, want, tol);
}
inline int finish(const char *name)
{
    std::printf("%s: %d checks, %d failed\n", name, checks(), failures());
    return failures() ? 1 : 0;
}
}  // namespace simcheck

// |got - want| <= tol
#define CHECK_NEAR(what, got, want, tol) \
    simcheck::check(std::fabs((got) - (want)) <= (tol), (what), (got), (want), (tol))
#define CHECK_TRUE(what, cond) simcheck::check((cond), (what), (cond) ? 1 : 0, 1, 0)
