// test_time_updates.cpp — the explicit updates of sph::step on problems solved by hand: a
// harmonic oscillator (two fields) and u̇ = λu (one field). Each integrator's one-step map is
// known in closed form, so its result after n steps is too.
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

#include "sph.hpp"
#include "helpers.hpp"

using namespace helpers;

namespace {
// ṗ = −q, q̇ = p, one oscillator per entry, as a kick p += a·(−q) and a drift q += a·p; counts
// the kicks (the evaluations of P).
sph::TwoFields oscillator(int& kicks) {
  sph::TwoFields S;
  S.kick = [&kicks](double, const Vec& q, double a, Vec& p) {
    ++kicks;
    for (std::size_t i = 0; i < q.size(); ++i) p[i] -= a * q[i];
  };
  S.drift = [](double, const Vec& p, double a, Vec& q) {
    for (std::size_t i = 0; i < p.size(); ++i) q[i] += a * p[i];
  };
  return S;
}
}  // namespace

TEST_CASE("march: leapfrog's closing and opening half kicks merged give the steps' result with n + 1 kicks for n steps") {
  int kicks = 0;
  const sph::TwoFields S = oscillator(kicks);
  Vec p1 = {1, 0.5}, q1 = {0, 2}, p2 = p1, q2 = q1;
  for (int n = 0; n < 100; ++n) sph::step(sph::Integrator::leapfrog, S, 0.1 * n, 0.1, p1, q1);
  CHECK(kicks == 200);
  kicks = 0;
  std::size_t levels = 0;
  const std::size_t last = sph::march(sph::Integrator::leapfrog, S, 0, 0.1, 100, p2, q2,
                                      [&](std::size_t, double, const Vec&, const Vec&) { ++levels; return true; });
  CHECK(last == 100);
  CHECK(levels == 101);  // levels 0..100
  CHECK(kicks == 101);
  // a/2 + a/2 against a: the same map up to the rounding of the merged kicks
  CHECK(max_abs_diff(p1, p2) <= 1e-13);
  CHECK(max_abs_diff(q1, q2) <= 1e-13);
  // a stop at level 10 returns it
  Vec p3 = {1, 0.5}, q3 = {0, 2};
  CHECK(sph::march(sph::Integrator::symplectic, S, 0, 0.1, 100, p3, q3,
                   [](std::size_t n, double, const Vec&, const Vec&) { return n < 10; }) == 10);
}

TEST_CASE("one step of each integrator on the oscillator, by hand") {
  // From (p, q) = (1, 0), Δt = τ:
  //   euler:      p = 1 − τ·0 = 1,         q = 0 + τ·1 = τ;
  //   symplectic: p = 1,                   q = τ·p = τ;   from (0, 1): p = −τ, q = 1 − τ²;
  //   leapfrog:   p½ = 1, q = τ, p = 1 − (τ/2)τ = 1 − τ²/2.
  int n = 0;
  const sph::TwoFields S = oscillator(n);
  const double tau = 0.3;
  Vec p = {1, 0}, q = {0, 1};
  sph::step(sph::Integrator::euler, S, 0, tau, p, q);
  CHECK(p == Vec{1, -tau});
  CHECK(q == Vec{tau, 1});
  p = {1, 0};
  q = {0, 1};
  sph::step(sph::Integrator::symplectic, S, 0, tau, p, q);
  CHECK(p[0] == 1);
  CHECK(q[0] == doctest::Approx(tau).epsilon(1e-15));
  CHECK(p[1] == doctest::Approx(-tau).epsilon(1e-15));
  CHECK(q[1] == doctest::Approx(1 - tau * tau).epsilon(1e-15));
  p = {1, 0};
  q = {0, 1};
  sph::step(sph::Integrator::leapfrog, S, 0, tau, p, q);
  CHECK(p[0] == doctest::Approx(1 - tau * tau / 2).epsilon(1e-15));
  CHECK(q[0] == doctest::Approx(tau).epsilon(1e-15));
}

TEST_CASE("on the oscillator forward Euler gains energy by (1 + dt^2) a step; leapfrog keeps its modified energy; both converge at their orders") {
  // Euler: (p, q) ↦ (p − τq, q + τp) multiplies p² + q² by 1 + τ² exactly. Leapfrog conserves
  // p² + (1 − τ²/4) q² exactly (its modified energy) and is 2nd order: the error at t = 1 falls 4×
  // when τ halves; symplectic Euler is 1st order (2×).
  int n = 0;
  const sph::TwoFields S = oscillator(n);
  {
    Vec p = {1}, q = {0.5};
    const double tau = 0.05;
    for (int k = 0; k < 200; ++k) sph::step(sph::Integrator::euler, S, k * tau, tau, p, q);
    CHECK(p[0] * p[0] + q[0] * q[0] == doctest::Approx(1.25 * std::pow(1 + tau * tau, 200)).epsilon(1e-12));
  }
  {
    Vec p = {1}, q = {0.5};
    const double tau = 0.05, E0 = 1 + (1 - tau * tau / 4) * 0.25;
    for (int k = 0; k < 2000; ++k) sph::step(sph::Integrator::leapfrog, S, k * tau, tau, p, q);
    CHECK(p[0] * p[0] + (1 - tau * tau / 4) * q[0] * q[0] == doctest::Approx(E0).epsilon(1e-12));
  }
  for (sph::Integrator I : {sph::Integrator::symplectic, sph::Integrator::leapfrog}) {
    double e[2];
    for (int r = 0; r < 2; ++r) {
      const int steps = 100 << r;
      const double tau = 1.0 / steps;
      Vec p = {1}, q = {0};
      for (int k = 0; k < steps; ++k) sph::step(I, S, k * tau, tau, p, q);
      e[r] = std::hypot(p[0] - std::cos(1.0), q[0] - std::sin(1.0));  // exact: p = cos t, q = sin t
    }
    const double expected = I == sph::Integrator::leapfrog ? 4 : 2;
    CHECK_MESSAGE(e[0] / e[1] == doctest::Approx(expected).epsilon(0.02), "error ratio " << e[0] / e[1]);
  }
}

TEST_CASE("one field, u' = lambda u: Euler gives (1 + lambda dt)^n; Richardson's leapfrog starts with Euler and grows for any dt") {
  const double lambda = -3, dt = 0.1;
  sph::OneField F;
  F.F = [lambda](double, const Vec& u, Vec& u_dot) { u_dot = {lambda * u[0]}; };
  Vec u = {1}, prev;
  for (int k = 0; k < 20; ++k) sph::step(sph::Integrator::euler, F, k * dt, dt, u, prev);
  CHECK(u[0] == doctest::Approx(std::pow(1 + lambda * dt, 20)).epsilon(1e-13));
  CHECK(prev.empty());  // Euler keeps no history
  // leapfrog: u¹ = 1 + λΔt (Euler start), then u^{n+1} = u^{n−1} + 2Δtλu^n; the roots of
  // ζ² − 2λΔt ζ − 1 = 0 are λΔt ± √((λΔt)² + 1), one of modulus > 1 for every λΔt ≠ 0.
  u = {1};
  prev.clear();
  double a = 1, b = 1 + lambda * dt;  // u^{n−1}, u^n by hand
  sph::step(sph::Integrator::leapfrog, F, 0, dt, u, prev);
  CHECK(u[0] == doctest::Approx(b).epsilon(1e-15));
  for (int k = 1; k < 60; ++k) {
    sph::step(sph::Integrator::leapfrog, F, k * dt, dt, u, prev);
    const double c = a + 2 * dt * lambda * b;
    a = b;
    b = c;
  }
  CHECK(u[0] == doctest::Approx(b).epsilon(1e-12));
  // the growing root ζ = λΔt − √((λΔt)² + 1) = −1.344 dominates: the other, 0.744, is
  // (0.744/1.344)^60 ≈ 1e-15 of it by n = 60, so u^60/u^59 = ζ to round-off.
  const double zeta = lambda * dt - std::sqrt(lambda * dt * lambda * dt + 1);
  REQUIRE(prev.size() == 1);
  CHECK(u[0] / prev[0] == doctest::Approx(zeta).epsilon(1e-12));
  // fix is applied after each step
  F.fix = [](double, Vec& v) { v[0] = 7; };
  u = {1};
  prev.clear();
  sph::step(sph::Integrator::euler, F, 0, dt, u, prev);
  CHECK(u[0] == 7);
}

TEST_CASE("one field, heun: (1 + z + z^2/2)^n on u' = lambda u, second order, Euler's stable interval, and not for two fields") {
  // One step of u̇ = λu with z = λΔt: u* = (1 + z)u, u^{n+1} = ½(u + u* + z u*) = (1 + z + z²/2)u.
  const double lambda = -3;
  sph::OneField F;
  F.F = [lambda](double, const Vec& u, Vec& u_dot) { u_dot = {lambda * u[0]}; };
  Vec u = {1}, prev;
  const double dt = 0.1, z = lambda * dt;
  for (int k = 0; k < 20; ++k) sph::step(sph::Integrator::heun, F, k * dt, dt, u, prev);
  CHECK(u[0] == doctest::Approx(std::pow(1 + z + z * z / 2, 20)).epsilon(1e-13));
  // Second order: the error at t = 1 falls 4× when Δt halves (Euler's 2×, the control).
  for (sph::Integrator I : {sph::Integrator::heun, sph::Integrator::euler}) {
    double e[2];
    for (int r = 0; r < 2; ++r) {
      const int steps = 100 << r;
      Vec v = {1}, p;
      for (int k = 0; k < steps; ++k) sph::step(I, F, k * (1.0 / steps), 1.0 / steps, v, p);
      e[r] = std::abs(v[0] - std::exp(lambda));
    }
    CHECK(e[0] / e[1] == doctest::Approx(I == sph::Integrator::heun ? 4 : 2).epsilon(0.03));
  }
  // Stable exactly while |λ|Δt ≤ 2: at 2 the factor is 1 − 2 + 2 = 1; at 2.1 it is 1.105.
  for (double zz : {-2.0, -2.1}) {
    Vec v = {1}, p;
    for (int k = 0; k < 100; ++k) sph::step(sph::Integrator::heun, F, 0, zz / lambda, v, p);
    if (zz == -2.0) CHECK(std::abs(v[0]) == doctest::Approx(1).epsilon(1e-12));
    else CHECK(std::abs(v[0]) > 1e4);
  }
  // fix holds a prescribed value through the step
  F.fix = [](double, Vec& v) { v[0] = 7; };
  u = {7};
  sph::step(sph::Integrator::heun, F, 0, dt, u, prev);
  CHECK(u[0] == 7);
  // the bar's two fields: refused (its wave would grow slowly under heun)
  int kicks = 0;
  Vec p = {1}, q = {0};
  CHECK_THROWS_AS(sph::step(sph::Integrator::heun, oscillator(kicks), 0, 0.1, p, q), std::invalid_argument);
}
