// answer/test_scene.cpp — exercise 13's reference tests (docs/answers.md): the starter's TODOs
// in test_scene.cpp written out for the string, run with the starter's own tests against the
// answer's header (scripts/skeleton makes it from scene.hpp and answer/scene.fill).
#include <doctest/doctest.h>

#include <cmath>

#include "examples/scenes/scene.hpp"
#include "sph.hpp"

TEST_CASE("scene (answer): the exact solution satisfies the equation and starts at rest") {
  const scene::Config cfg;
  // u_tt = c² u_xx by central differences (δ = 1e-3: truncation δ²/12·|u''''|·(1 + c²) ≈ 2e-8,
  // round-off 4ε|u|/δ² ≈ 1e-11, against terms of size π²A ≈ 0.1), and u_t(x, 0) = 0.
  const double d = 1e-3;
  for (double x : {0.13, 0.5, 0.77})
    for (double t : {0.2, 0.9}) {
      const auto u = [&](double xx, double tt) { return scene::u_exact(cfg, xx, tt); };
      const double u_tt = (u(x, t + d) - 2 * u(x, t) + u(x, t - d)) / (d * d);
      const double u_xx = (u(x + d, t) - 2 * u(x, t) + u(x - d, t)) / (d * d);
      CAPTURE(x);
      CAPTURE(t);
      CHECK(std::abs(u_tt - cfg.c * cfg.c * u_xx) <= 1e-6);
      CHECK(std::abs(u(x, d) - u(x, -d)) / (2 * d) <= 1e-12);
      CHECK(std::abs(u(x, t)) > 0);  // not the starter's placeholder
    }
}

TEST_CASE("scene (answer): c^2 D2 is exact for quadratics inside, the run converges at second order, the limit holds") {
  scene::Config cfg;
  cfg.n = 41;
  {
    const scene::System S(cfg);
    sph::Vec u, out;
    for (double x : S.x) u.push_back(x * x);
    S.K.apply(u, out, 0, 0);
    for (std::size_t I = 4; I + 4 < cfg.n; ++I) CHECK(out[I] == doctest::Approx(2 * cfg.c * cfg.c).epsilon(1e-9));
  }
  // Taylor: Eq. 12 and leapfrog are both second order, so the error falls four times when the
  // spacing halves (Δt with it, at a fixed c·Δt/Δx).
  double previous = 0;
  for (std::size_t n : {21, 41, 81}) {
    cfg.n = n;
    const scene::Result R = scene::run(cfg);
    REQUIRE_FALSE(R.blew_up);
    if (previous > 0) {
      CAPTURE(n);
      CHECK(std::log2(previous / R.max_error) == doctest::Approx(2).epsilon(0.05));
    }
    previous = R.max_error;
  }
  cfg.n = 41;
  const double limit = scene::stable_cfl(scene::System(cfg));
  cfg.cfl = 0.98 * limit;
  CHECK_FALSE(scene::run(cfg).blew_up);
  cfg.cfl = 1.05 * limit;
  cfg.t_end = 20;
  CHECK(scene::run(cfg).blew_up);
}

// The damping −γ u_t is a term in the kicked field itself (recipes.md, step 3): solved exactly in
// the kick it keeps the march second order in time; added as p += a(c² D2 q − γ p), sph::march's
// merged kick reads p half a step late and the march falls to first order. Measured against a
// run at a sixteenth of the step (the same particles: only the time error differs), at t = 1 s
// with γ = 2 (underdamped: γ/2 < ω = π).
TEST_CASE("scene (answer): damping solved in the kick stays second order in time; added to the rate, first order") {
  scene::Config cfg;
  cfg.n = 51;
  cfg.gamma = 2;
  cfg.t_end = 1;
  const auto march = [&](double cfl, bool added) {  // u at t_end
    scene::Config c = cfg;
    c.cfl = cfl;
    const scene::System S(c);
    sph::TwoFields F = S.fields();
    if (added)
      F.kick = [&S](double, const sph::Vec& q, double a, sph::Vec& p) {
        sph::Vec rate(p.size());
        S.K.apply(q, rate, 0, 0);
        for (std::size_t I = 0; I < p.size(); ++I) p[I] += a * (rate[I] - S.cfg.gamma * p[I]);
      };
    sph::Vec p(c.n, 0), q(c.n);
    for (std::size_t I = 0; I < c.n; ++I) q[I] = scene::u0(c, S.x[I]);
    const std::size_t steps = std::size_t(std::floor(c.t_end / S.dt * (1 + 1e-12)));
    REQUIRE(std::abs(double(steps) * S.dt - c.t_end) < 1e-12);
    sph::march(c.integrator, F, 0, S.dt, steps, p, q, [](std::size_t, double, const sph::Vec&, const sph::Vec&) { return true; });
    return q;
  };
  const sph::Vec ref = march(0.025, false);
  const auto error = [&](const sph::Vec& u) {
    double e = 0;
    for (std::size_t I = 0; I < u.size(); ++I) e = std::max(e, std::abs(u[I] - ref[I]));
    return e;
  };
  for (const bool added : {false, true}) {
    const double e1 = error(march(0.4, added)), e2 = error(march(0.2, added));
    const double order = std::log2(e1 / e2);
    INFO(std::string(added ? "added to the rate" : "solved in the kick") << ": errors " << e1 << ", " << e2 << ", order " << order);
    if (added) CHECK(order == doctest::Approx(1).epsilon(0.15));
    else CHECK(order == doctest::Approx(2).epsilon(0.1));
  }
  // And the damped exact solution: the run against it keeps the undamped run's space error
  // (measured 6.1e-6 against 8.1e-6 without damping, A = 1e-2); a wrong decay (no e^{−γt/2}, or
  // no sin term) misses by 1e-3 and more.
  cfg.cfl = 0.1;
  CHECK(scene::run(cfg).max_error < 2e-5);
}
