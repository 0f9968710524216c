// Numerical stability of the estimates at the extremes of their input: the fewest particles,
// the smallest h that still has a neighbour, an h that spans the whole domain, strongly
// graded and jittered layouts. Each case must give a correct bounded answer or the
// documented error, never a silent NaN.
#include <cmath>
#include <doctest/doctest.h>

#include "sph.hpp"

namespace {
double max_abs_diff(const sph::Vec& a, const sph::Vec& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}
sph::Vec sample(const sph::Vec& x, double (*u)(double)) {
  sph::Vec v;
  for (double xj : x) v.push_back(u(xj));
  return v;
}
double linear(double x) { return 3 - 2 * x; }
double quadratic(double x) { return 1 + x - 4 * x * x; }
bool all_finite(const sph::Vec& v) {
  for (double y : v)
    if (!std::isfinite(y)) return false;
  return true;
}
}  // namespace

TEST_CASE("two particles: Eq. 10 gives the chord slope, Eq. 12 is 0, MSPH reports too few neighbours") {
  const sph::Particles P({0.0, 0.5}, 0.4);  // 2h = 0.8 covers the other particle
  const sph::Vec u = {1.0, 2.0};              // slope (2 − 1)/0.5 = 2 at both particles
  const sph::Vec u_x = sph::apply(sph::cspm_dx(P), u);
  CHECK(u_x[0] == doctest::Approx(2).epsilon(1e-15));
  CHECK(u_x[1] == doctest::Approx(2).epsilon(1e-15));
  // Both particles are end particles: Eq. 12's numerator cancels there (PAPER.md, 4.2).
  const sph::Vec u_xx = sph::apply(sph::cspm_dxx(P), u);
  CHECK(std::abs(u_xx[0]) < 1e-12);
  CHECK(std::abs(u_xx[1]) < 1e-12);
  CHECK_THROWS_WITH_AS(sph::msph_dx_dxx(P), doctest::Contains("MSPH needs 2"), std::invalid_argument);
  CHECK(sph::cspm_value(P, {5.0, 5.0}, 0.25) == doctest::Approx(5).epsilon(1e-15));
}

TEST_CASE("h at the edge of having a neighbour: exact just above, the documented error at 2h = spacing") {
  const sph::Vec x = sph::uniform_layout(0, 4, 5);  // spacing 1
  // 2h = 1 + 2e-9: each neighbour sits at s = 2 − 2e-9, where ∂w/∂s ≈ −(2 − s)²/2 ≈ 2e-18,
  // tiny but not zero; Eq. 10 is a ratio of such numbers and stays exact for a linear field.
  const sph::Particles tight(x, 0.5 + 1e-9);
  const sph::Vec u = sample(x, linear);
  const sph::Vec u_x = sph::apply(sph::cspm_dx(tight), u);
  INFO("max |u_x + 2| = " << max_abs_diff(u_x, sph::Vec(5, -2.0)));
  CHECK(max_abs_diff(u_x, sph::Vec(5, -2.0)) < 1e-12);
  // 2h = spacing exactly: the neighbour lies on the edge of the support, where w = ∂w/∂x = 0.
  const sph::Particles edge(x, 0.5);
  CHECK_THROWS_WITH_AS(sph::cspm_dx(edge), doctest::Contains("particle 0 at x = 0 has 0 neighbour(s)"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(sph::cspm_dxx(edge), doctest::Contains("use a larger h"), std::invalid_argument);
}

TEST_CASE("an h spanning the whole domain: every particle sees all others and consistency holds") {
  const sph::Vec x = sph::jittered_layout(0, 1, 15, 0.4, 3);
  const sph::Particles P(x, 10.0);  // 2h = 20 times the domain
  CHECK(P.near(0.5).first == 0);
  CHECK(P.near(0.5).second == x.size());
  const sph::Vec u_x = sph::apply(sph::cspm_dx(P), sample(x, linear));
  CHECK(max_abs_diff(u_x, sph::Vec(x.size(), -2.0)) < 1e-13);
  const auto M = sph::msph_dx_dxx(P);  // (no structured binding: INFO captures it)
  const sph::Operator &Dx = M.first, &Dxx = M.second;
  const sph::Vec q = sample(x, quadratic);
  sph::Vec q_x;
  for (double xj : x) q_x.push_back(1 - 8 * xj);
  INFO("MSPH u_x max diff " << max_abs_diff(sph::apply(Dx, q), q_x));
  CHECK(max_abs_diff(sph::apply(Dx, q), q_x) < 1e-12);
  CHECK(max_abs_diff(sph::apply(Dxx, q), sph::Vec(x.size(), -8.0)) < 1e-11);
}

TEST_CASE("strongly graded and jittered layouts keep the consistency of Eq. 10 and MSPH") {
  // end spacing 2% of the mean (beta = 0.98), and a jitter of 0.49 spacings
  for (const sph::Vec& x : {sph::graded_layout(0, 1, 41, 0.98), sph::jittered_layout(0, 1, 41, 0.49, 11)}) {
    // h from the largest gap, so that every particle has two neighbours on some side
    double gap = 0;
    for (std::size_t i = 1; i < x.size(); ++i) gap = std::max(gap, x[i] - x[i - 1]);
    const sph::Particles P(x, 1.1 * gap);
    const sph::Vec u_x = sph::apply(sph::cspm_dx(P), sample(x, linear));
    CHECK(all_finite(u_x));
    CHECK(max_abs_diff(u_x, sph::Vec(x.size(), -2.0)) < 1e-12);
    const auto [Dx, Dxx] = sph::msph_dx_dxx(P);
    const sph::Vec u_xx = sph::apply(Dxx, sample(x, quadratic));
    INFO("MSPH u_xx max diff " << max_abs_diff(u_xx, sph::Vec(x.size(), -8.0)));
    // u_xx divides by Σ r² W Δx ~ (end spacing)³: with 2% spacing the round-off grows to ~1e-10
    CHECK(max_abs_diff(u_xx, sph::Vec(x.size(), -8.0)) < 1e-9);
  }
}

TEST_CASE("a non-finite value is refused, not propagated") {
  const sph::Particles P(sph::uniform_layout(0, 1, 5), 0.4);
  sph::Vec u(5, 1.0);
  u[2] = NAN;
  CHECK_THROWS_WITH_AS(sph::apply(sph::cspm_dx(P), u), doctest::Contains("u[2] = nan"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(sph::cspm_value(P, u, 0.5), doctest::Contains("u[2] = nan at x = 0.5"),
                       std::invalid_argument);
}

TEST_CASE("compress keeps a uniform layout's interior rows as one stencil and changes no result beyond round-off") {
  const sph::Vec x = sph::uniform_layout(0, 2, 41);
  const sph::Particles P(x, 1.3 * sph::mean_spacing(x));  // 2h = 2.6 Δx: rows reach 2 neighbours per side
  sph::Vec u;
  for (double xj : x) u.push_back(std::sin(3 * xj) + xj * xj);
  const auto [Mx, Mxx] = sph::msph_dx_dxx(P);
  for (const sph::Operator& D : {sph::sph_dx(P), sph::cspm_dx(P), sph::sph_dxx(P), sph::cspm_dxx(P), Mx, Mxx}) {
    const sph::Operator C = sph::compress(D);
    // the rows whose support holds an end particle, with its half cell, stay explicit (I = 0, 1, 2
    // and their mirror images: x_2 − x_0 = 2Δx < 2h); all the others are one stencil
    CHECK(C.run_first == 3);
    CHECK(C.run_last == 38);
    CHECK(C.col.size() < D.col.size() / 5);
    const sph::Vec a = sph::apply(D, u), b = sph::apply(C, u);
    double worst = 0, scale = 0;
    for (std::size_t I = 0; I < a.size(); ++I) worst = std::max(worst, std::abs(a[I] - b[I])), scale = std::max(scale, std::abs(a[I]));
    INFO("max |compressed - explicit| = " << worst << " of max |D u| = " << scale);
    CHECK(worst <= 1e-12 * scale);
  }
  // a jittered layout has no two equal rows: nothing to compress
  const sph::Particles J(sph::jittered_layout(0, 2, 41, 0.3, 5), 1.3 * 0.05);
  const sph::Operator D = sph::cspm_dx(J), C = sph::compress(D);
  CHECK(C.run_last == C.run_first);
  CHECK(C.c == D.c);
  CHECK_THROWS_WITH_AS(sph::fold_ghosts(sph::compress(sph::cspm_dx(P)), 1, 1, sph::Reflect::odd, sph::Reflect::odd),
                       doctest::Contains("before compress()"), std::invalid_argument);
}

TEST_CASE("leapfrog keeping its last rate between steps gives bit for bit the same march with one P per step") {
  // ṗ = −q, q̇ = p (a harmonic oscillator per entry), counting the evaluations of P
  int evaluations = 0;
  sph::TwoFields S;
  S.P = [&](double, const sph::Vec& q, sph::Vec& p_dot) {
    ++evaluations;
    p_dot.resize(q.size());
    for (std::size_t i = 0; i < q.size(); ++i) p_dot[i] = -q[i];
  };
  S.Q = [](double, const sph::Vec& p, sph::Vec& q_dot) { q_dot = p; };
  sph::Vec p1 = {1, 0.5}, q1 = {0, 2}, p2 = p1, q2 = q1, p_rate;
  for (int n = 0; n < 100; ++n) sph::step(sph::Integrator::leapfrog, S, 0.1 * n, 0.1, p1, q1);
  CHECK(evaluations == 200);
  evaluations = 0;
  for (int n = 0; n < 100; ++n) sph::step(sph::Integrator::leapfrog, S, 0.1 * n, 0.1, p2, q2, p_rate);
  CHECK(evaluations == 101);
  CHECK(p1 == p2);
  CHECK(q1 == q2);
}
