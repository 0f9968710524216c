// test_stability.cpp — the two scenes of Sec. 5 (examples/bar.hpp, examples/rod.hpp) at the
// extremes of their input: h/Δx just large enough for one neighbour, h spanning the whole rod,
// the fewest particles the programs accept, a large N, and Δt on either side of the predicted
// limit. Each case gives a correct bounded answer or the documented error, never a silent NaN.
// Expected values come from hand computations (the h = Δx operators and their spectra, the
// three-particle systems) or properties (finite stencils, the maximum principle, summation by
// parts); the core-level extremes (graded and jittered layouts, two particles) are in
// tests/test_extremes.cpp, the heat equivalent of the Δt test in tests/test_dynamics.cpp.
#include <cmath>
#include <doctest/doctest.h>
#include <stdexcept>
#include <string>
#include <vector>

#include "examples/bar.hpp"
#include "examples/rod.hpp"
#include "sph.hpp"

namespace {

const double pi = 3.14159265358979323846;

std::vector<double> dense_row(const sph::Operator& D, std::size_t I, std::size_t n) {
  std::vector<double> r(n, 0);
  for (std::size_t k = D.start[I]; k < D.start[I + 1]; ++k) r[D.col[k]] += D.c[k];
  return r;
}
// max over all entries (boundary weights included) of |A − B|
double max_diff(const sph::Operator& A, const sph::Operator& B, std::size_t n) {
  double m = 0;
  for (std::size_t I = 0; I < n; ++I) {
    const std::vector<double> a = dense_row(A, I, n), b = dense_row(B, I, n);
    for (std::size_t J = 0; J < n; ++J) m = std::max(m, std::abs(a[J] - b[J]));
    m = std::max({m, std::abs(A.bL[I] - B.bL[I]), std::abs(A.bR[I] - B.bR[I])});
  }
  return m;
}
bool all_finite(const std::vector<double>& v) {
  for (double y : v)
    if (!std::isfinite(y)) return false;
  return true;
}
// The summation-by-parts residual of the bar (tests/test_dynamics.cpp): max |H_v D_σ + (H_σ D_v)ᵀ| Δx
// on the unknowns v_1..v_{N−1}, σ_2..σ_N, H the cells (½ at the end that carries an unknown).
double sbp_residual(const bar::System& S) {
  const std::size_t N = S.x.size();
  double worst = 0;
  for (std::size_t I = 0; I + 1 < N; ++I) {
    const std::vector<double> row = dense_row(S.D_sigma, I, N);
    for (std::size_t J = 1; J < N; ++J) {
      const double Hv = I == 0 ? 0.5 : 1, Hs = J == N - 1 ? 0.5 : 1;
      worst = std::max(worst, std::abs(Hv * row[J] + Hs * dense_row(S.D_v, J, N)[I]) * S.dx);
    }
  }
  return worst;
}
double transit(const bar::Config& cfg) { return cfg.L / bar::wave_speed(cfg); }

}  // namespace

// ---- h/Δx just above 1/2 ----------------------------------------------------------------

TEST_CASE("h/dx just above 1/2: one neighbour on each side gives the h = dx operators; at 1/2 the documented error") {
  // With 2h = (1 + 2e-6) Δx each particle sees only x_{I±1}, at s = 2 − 4e-6 where ∂w/∂s is tiny
  // but not zero; Eq. 10 and Eq. 12 are ratios of such numbers, the kernel cancels, and what is left
  // is (u_{I+1} − u_{I−1})/2Δx and (u_{I−1} − 2u_I + u_{I+1})/Δx²: the operators of h = Δx. Not to
  // the last digit: the weights go as (2 − s)², so the positions' round-off (~3e-15 Δx at N = 21)
  // enters them magnified by 2/(2 − s) = 5e5: 1.4e-9 relative, hence the tolerance 1e-8.
  const std::size_t n = 21;
  bar::Config b;
  b.n = n, b.modes = 0, b.t_end = 3 * transit(b);
  b.h_ratio = 1;
  const bar::System B1(b);
  b.h_ratio = 0.5 + 1e-6;
  const bar::System B(b);
  const double dx = B.dx;
  for (std::size_t I = 1; I + 1 < n; ++I) {  // interior rows, by hand: ∓1/(2Δx) at I ∓ 1, nothing else
    std::vector<double> expected(n, 0), row = dense_row(B.D_v, I, n);
    expected[I - 1] = -1 / (2 * dx), expected[I + 1] = 1 / (2 * dx);
    double diff = 0;
    for (std::size_t J = 0; J < n; ++J) diff = std::max(diff, std::abs(row[J] - expected[J]) * dx);
    INFO("bar, row " << I << ": max |D_v - central difference| dx = " << diff);
    CHECK(diff < 1e-8);
  }
  CHECK_MESSAGE(max_diff(B.D_sigma, B1.D_sigma, n) * dx < 1e-8, "D_sigma vs h = dx: " << max_diff(B.D_sigma, B1.D_sigma, n) * dx);
  CHECK_MESSAGE(max_diff(B.D_v, B1.D_v, n) * dx < 1e-8, "D_v vs h = dx: " << max_diff(B.D_v, B1.D_v, n) * dx);
  // Its spectrum by hand: the fixed–free modes v = cos kx, σ = sin kx, k = (2m − 1)π/2L, are
  // eigenvectors of the central difference with these mirrors, ω = (c/Δx) sin kΔx; with N − 1 = 20
  // the largest is sin(19π/40) = cos(π/40): the limit c·Δt/Δx = 2/cos(π/40).
  b.integrator = sph::Integrator::leapfrog;
  const double limit = bar::stable_cfl(b), exact = 2 / std::cos(pi / 40);
  CHECK_MESSAGE(limit == doctest::Approx(exact).epsilon(1e-6), "stable_cfl " << limit << ", by hand " << exact);
  const bar::Result R = bar::run(b);
  b.h_ratio = 1;
  const bar::Result R1 = bar::run(b);
  REQUIRE(R.sigma.size() == R1.sigma.size());
  double diff = 0;
  for (std::size_t k = 0; k < R.sigma.size(); ++k) diff = std::max(diff, std::abs(R.sigma[k] - R1.sigma[k]));
  CHECK_FALSE(R.blew_up);
  CHECK_MESSAGE(diff < 1e-8 * std::abs(b.p0), "probe history vs h = dx: max diff " << diff << " Pa");

  // The rod: interior rows (1, −2, 1)/Δx²; both ends hot, the Dirichlet 3-point Laplacian has the
  // eigenvalues −(4/Δx²) sin²(mπ/2(N − 1)), m = 1..N − 2: κΔt/Δx² = 1/(2 cos²(π/40)).
  rod::Config r;
  r.n = n, r.h_ratio = 0.5 + 1e-6, r.times = {1e-3};
  const rod::System S(r);
  for (std::size_t I = 1; I + 1 < n; ++I) {
    const std::vector<double> row = dense_row(S.D2, I, n);
    double d = 0;
    for (std::size_t J = 0; J < n; ++J) {
      const double expected = J == I ? -2 : (J + 1 == I || J == I + 1) ? 1 : 0;
      d = std::max(d, std::abs(row[J] * S.dx * S.dx - expected));
    }
    INFO("rod, row " << I << ": max |D2 dx^2 - (1, -2, 1)| = " << d);
    CHECK(d < 1e-8);
  }
  const double D = rod::dt_stable(r) * r.kappa / (S.dx * S.dx), D_exact = 0.5 / std::pow(std::cos(pi / 40), 2);
  CHECK_MESSAGE(D == doctest::Approx(D_exact).epsilon(1e-6), "kappa dt/dx^2 = " << D << ", by hand " << D_exact);
  const rod::Result T = rod::run(r);
  r.h_ratio = 1;
  const rod::Result T1 = rod::run(r);
  REQUIRE(T.profiles.size() == 1);
  REQUIRE(T1.profiles.size() == 1);
  double dT = 0;
  for (std::size_t I = 0; I < n; ++I) dT = std::max(dT, std::abs(T.profiles[0].T[I] - T1.profiles[0].T[I]));
  CHECK_MESSAGE(dT < 1e-8, "rod profile at t = 1e-3 vs h = dx: max diff " << dT);

  // 2h = Δx exactly: the neighbour sits on the edge of the support, where w = ∂w/∂x = 0 (the programs
  // refuse --h-ratio 0.5 before this). With mirrors the first particle named is the outermost mirror.
  for (bar::Boundary boundary : {bar::Boundary::ghost, bar::Boundary::paper}) {
    b.h_ratio = 0.5, b.boundary = boundary;
    CHECK_THROWS_WITH_AS(bar::System{b}, doctest::Contains("has 0 neighbour(s) within 2h"), std::invalid_argument);
  }
  for (rod::Boundary boundary : {rod::Boundary::ghost, rod::Boundary::paper}) {
    r.h_ratio = 0.5, r.boundary = boundary;
    CHECK_THROWS_WITH_AS(rod::System{r}, doctest::Contains("Eq. 12 needs 1; use a larger h"), std::invalid_argument);
  }
}

// ---- h as long as the domain ----------------------------------------------------------------

TEST_CASE("h as long as the domain: mirrors cover 2h = L exactly; beyond, the documented error, and the paper's ends still run") {
  // 2h = L (n = 11, h/Δx = 5): the N − 1 mirrors per end cover the support of every particle,
  // and the summation-by-parts identity, with it the conserved energy, holds.
  bar::Config b;
  b.n = 11, b.h_ratio = 5, b.modes = 0;  // t_end: the paper's 150 µs, 8 transits
  const double covered = sbp_residual(bar::System(b));
  INFO("SBP residual at 2h = L: " << covered);
  CHECK(covered < 1e-12);
  const bar::Result R = bar::run(b);
  CHECK_MESSAGE(!R.blew_up, "ghost ends, 2h = L: grew at step " << R.blowup_step);
  CHECK(all_finite(R.sigma));
  // h = L (h/Δx = 10, the largest ratio the programs accept): one reflection cannot cover the
  // support; cutting it short once broke the identity (residual 3e-2) and the bar grew after 62
  // transits. Now the mirrors are refused with the remedy.
  b.h_ratio = 10;
  CHECK_THROWS_WITH_AS(bar::System{b}, doctest::Contains("mirror particles cannot cover it; use h <= 0.05"),
                       std::invalid_argument);
  // The paper's one-sided ends need no mirrors; they grow for h/Δx > 1 (tests/test_dynamics.cpp),
  // here too, and the run stops on |σ| > 10|p0| before anything is non-finite.
  b.boundary = bar::Boundary::paper;
  const bar::Result P = bar::run(b);
  CHECK(P.blew_up);
  CHECK(all_finite(P.sigma));

  // The rod: with mirrors at 2h = L and with the paper's ends at h = L, bounded, and at t = 10 s
  // (1000 L²/κ) at the exact steady state T = 1. (The paper's one-sided ends get there slowly:
  // their slowest mode decays ~40 times slower than the exact e^{−π²κt/L²}, an error 0.6 at
  // t = 0.02 s with both ends hot.)
  for (rod::Boundary boundary : {rod::Boundary::ghost, rod::Boundary::paper})
    for (rod::Case ends : {rod::Case::both_hot, rod::Case::insulated}) {
      rod::Config r;
      r.n = 11, r.h_ratio = boundary == rod::Boundary::ghost ? 5 : 10, r.boundary = boundary, r.ends = ends;
      r.times = {0.02, 10};
      const rod::Result T = rod::run(r);
      INFO(std::string(boundary == rod::Boundary::ghost ? "ghost" : "paper") << (ends == rod::Case::both_hot ? ", both hot" : ", insulated")
           << ": kappa dt_stable/dx^2 = " << T.dt_stable / (rod::spacing(r) * rod::spacing(r)) << ", blew up " << T.blew_up);
      REQUIRE_FALSE(T.blew_up);
      REQUIRE(T.profiles.size() == 2);
      CHECK(std::isfinite(T.dt_stable));
      CHECK(all_finite(T.profiles[0].T));
      CHECK_MESSAGE(T.profiles[1].max_error < 1e-9, "t = 10 s: max |T - 1| = " << T.profiles[1].max_error);
    }
  rod::Config r;
  r.n = 11, r.h_ratio = 10;
  CHECK_THROWS_WITH_AS(rod::System{r}, doctest::Contains("mirror particles cannot cover it"), std::invalid_argument);
}

// ---- the fewest particles ---------------------------------------------------------------------

TEST_CASE("n = 3, the fewest the programs accept: the limits by hand, bounded below them, growing above") {
  // The bar, h = Δx, mirrors: unknowns v_1, v_2, σ_2, σ_3 (σ_1 = p, v_3 = 0). With zero data,
  //   v̇_1 = (σ_2 − σ_ghost)/(2ρΔx), σ_ghost = −σ_2:  σ_2/(ρΔx);   σ̇_2 = E(v_3 − v_1)/(2Δx) = −E v_1/(2Δx);
  //   v̇_2 = (σ_3 − σ_1)/(2ρΔx) = σ_3/(2ρΔx);   σ̇_3 = E(v_ghost − v_2)/(2Δx), v_ghost = −v_2: −E v_2/Δx;
  // two oscillators, both ω² = c²/(2Δx²): the limit c·Δt/Δx = 2c/(ωΔx) = 2√2. Below it the orbit
  // of each oscillator is an ellipse that stretches as Δt nears the limit, more for symplectic
  // Euler than for leapfrog (largest |σ| 9.8|p0| and 4.9|p0| at 0.98 times the limit, against the
  // growth test's 10|p0|), so the margins here are 0.9 (4.1|p0| and 2.0|p0|) and 1.1, over 200
  // transits (140 steps: at n = 3 a step is 1.4 transits).
  bar::Config b;
  b.n = 3, b.h_ratio = 1, b.modes = 0, b.t_end = 200 * transit(b);
  for (sph::Integrator integrator : {sph::Integrator::symplectic, sph::Integrator::leapfrog}) {
    b.integrator = integrator;
    const double limit = bar::stable_cfl(b);
    CHECK_MESSAGE(limit == doctest::Approx(2 * std::sqrt(2.0)).epsilon(1e-12), "stable_cfl " << limit << ", by hand 2 sqrt 2");
    b.cfl = 0.9 * limit;
    const bar::Result below = bar::run(b);
    b.cfl = 1.1 * limit;
    const bar::Result above = bar::run(b);
    INFO(std::string(integrator == sph::Integrator::leapfrog ? "leapfrog" : "symplectic") << ": below grew " << below.blew_up
         << " (largest |sigma| " << below.max_bar / std::abs(b.p0) << " |p0|), above grew at step " << above.blowup_step);
    CHECK_FALSE(below.blew_up);
    CHECK(all_finite(below.sigma));
    CHECK(above.blew_up);
  }
  // The default h = 1.2Δx: 2h = 2.4Δx is longer than the bar (2Δx), which one reflection cannot
  // cover: the documented error, with the largest h that works.
  b.h_ratio = 1.2;
  CHECK_THROWS_WITH_AS(bar::run(b), doctest::Contains("mirror particles cannot cover it; use h <= 0.05"),
                       std::invalid_argument);

  // The rod, both ends hot: one unknown, T_2. h = Δx: Ṫ_2 = (T_1 − 2T_2 + T_3)/Δx², λ = −2/Δx², Δt = Δx².
  // (h = 1.5Δx: 2h = 3Δx is longer than the rod, the documented error again.)
  rod::Config r;
  r.n = 3, r.times = {1};
  const double dx2 = rod::spacing(r) * rod::spacing(r);
  r.h_ratio = 1;
  CHECK_MESSAGE(rod::dt_stable(r) / dx2 == doctest::Approx(1).epsilon(1e-12), "h = dx: dt/dx^2 = " << rod::dt_stable(r) / dx2);
  r.h_ratio = 1.5;
  CHECK_THROWS_WITH_AS(rod::dt_stable(r), doctest::Contains("mirror particles cannot cover it"), std::invalid_argument);
  r.h_ratio = 1;
  // Forward Euler from T_2 = 0: T_2^k = 1 − (1 + λΔt)^k = 1 − (1 − 2f)^k at Δt = f·2/|λ|.
  // f = 1/2 lands on the steady state in one step; f = 1.02 gives 1 + 1.04^k for odd k, which first
  // passes 10 at k = 57 (1.04^57 = 9.35; even k give 1.04^k − 1, still 7.1 at k = 56).
  r.dt_factor = 0.5;
  const rod::Result half = rod::run(r);
  REQUIRE(half.profiles.size() == 1);
  CHECK_MESSAGE(half.profiles[0].T[1] == doctest::Approx(1).epsilon(1e-14), "T_2 = " << half.profiles[0].T[1]);
  r.dt_factor = 1.02;
  const rod::Result above = rod::run(r);
  CHECK(above.blew_up);
  CHECK_MESSAGE(above.blowup_step == 57, "grew past 10 at step " << above.blowup_step << ", by hand 57");
  r.dt_factor = 0.98;  // (−0.96)^k: bounded, decaying (the shortened last step multiplies by |1 − 1.96τ| ≤ 1)
  const rod::Result below = rod::run(r);
  REQUIRE_FALSE(below.blew_up);
  const double bound = std::pow(0.96, double(below.steps - 1)) * (1 + 1e-9);
  CHECK_MESSAGE(std::abs(below.profiles[0].T[1] - 1) <= bound,
                "T_2(1 s) - 1 = " << below.profiles[0].T[1] - 1 << ", bound 0.96^(steps - 1) = " << bound);
}

// ---- many particles -------------------------------------------------------------------------

TEST_CASE("n = 10^5: the systems build, and a few steps stay finite, bounded and inside the stencil's reach") {
  // (The programs accept up to 10^6; building both systems there takes about 5 s, too long here.)
  const std::size_t n = 100000;
  // The bar, h = 1.2Δx: each row reaches 2 particles (2h = 2.4Δx). A leapfrog step kicks v from σ,
  // drifts σ from the new v, kicks v again: σ's support grows by 4 particles a step, v's lies 2
  // beyond it. From σ_1 = p0 alone, after 5 steps σ_I = 0 for I > 20 and v_I = 0 for I > 22.
  bar::Config b;
  b.n = n;
  const bar::System B(b);
  const sph::TwoFields F = B.fields();
  sph::Vec v(n, 0), sigma(n, 0);
  sigma[0] = bar::p(b, 0);
  for (int k = 0; k < 5; ++k) sph::step(b.integrator, F, k * B.dt, B.dt, v, sigma);
  double largest = 0, beyond_sigma = 0, beyond_v = 0;
  for (std::size_t I = 0; I < n; ++I) {
    largest = std::max(largest, std::abs(sigma[I]));
    if (I > 20) beyond_sigma = std::max(beyond_sigma, std::abs(sigma[I]));
    if (I > 22) beyond_v = std::max(beyond_v, std::abs(v[I]));
  }
  CHECK(all_finite(sigma));
  CHECK(all_finite(v));
  CHECK_MESSAGE(largest <= 3 * std::abs(b.p0), "largest |sigma| " << largest);
  CHECK_MESSAGE(sigma[20] != 0, "the front reaches particle 20");
  CHECK_MESSAGE(beyond_sigma == 0, "sigma beyond particle 20: " << beyond_sigma);
  CHECK_MESSAGE(beyond_v == 0, "v beyond particle 22: " << beyond_v);

  // The rod, h = 1.4Δx, both ends hot. If every off-diagonal entry and boundary weight of κ D2 is
  // ≥ 0 (checked first), forward Euler at Δt ≤ 1/max|K_II| is a convex combination of the old values
  // and T_hot: 0 ≤ T ≤ 1 (maximum principle). Each row reaches 2 particles (2h = 2.8Δx; h = 1.5Δx
  // would put the third at s = 2 up to round-off, inside by 1e-16 with a weight of 1e-32): after 5
  // steps T_I = 0 for 10 < I < N − 11.
  rod::Config r;
  r.n = n, r.h_ratio = 1.4;
  const rod::System S(r);
  double diag = 0, negative = 0;
  for (std::size_t I = 1; I + 1 < n; ++I) {
    for (std::size_t k = S.D2.start[I]; k < S.D2.start[I + 1]; ++k)
      if (S.D2.col[k] == I) diag = std::max(diag, std::abs(S.D2.c[k]) * r.kappa);
      else negative = std::min(negative, S.D2.c[k]);
    negative = std::min({negative, S.D2.bL[I], S.D2.bR[I]});
  }
  REQUIRE_MESSAGE(negative >= 0, "most negative off-diagonal entry or boundary weight of D2: " << negative);
  const sph::OneField G = S.field();
  sph::Vec T(n, 0), T_prev;
  S.fix(T);
  for (int k = 0; k < 5; ++k) sph::step(sph::Integrator::euler, G, k / diag, 1 / diag, T, T_prev);
  double lo = 1, hi = 0, inside = 0;
  for (std::size_t I = 0; I < n; ++I) {
    lo = std::min(lo, T[I]), hi = std::max(hi, T[I]);
    if (I > 10 && I + 11 < n) inside = std::max(inside, std::abs(T[I]));
  }
  CHECK(all_finite(T));
  CHECK_MESSAGE(lo >= 0, "min T = " << lo);
  CHECK_MESSAGE(hi <= 1, "max T = " << hi);
  CHECK_MESSAGE(T[10] > 0, "the heat reaches particle 10: T = " << T[10]);
  CHECK_MESSAGE(inside == 0, "T beyond particle 10 from either end: " << inside);
}

// ---- Δt on either side of the predicted limit ----------------------------------------------

TEST_CASE("bar, h/dx = 1.3: bounded at 0.98 x the predicted limit, growing at 1.02 x at the rate of the stability polynomial") {
  // Symplectic Euler and leapfrog on a mode ±iω: ζ² − (2 − θ²)ζ + 1 = 0, θ = Δtω. At θ = 2.04 the
  // roots are real, ζ = (2 − θ² − √((2 − θ²)² − 4))/2 = −1.4908: growth 1.49 per step, so even
  // from round-off (1e-16 |p0|) the top mode passes 10|p0| within ln(1e17)/ln 1.4908 = 98 steps.
  bar::Config b;
  b.n = 51, b.h_ratio = 1.3, b.modes = 0, b.t_end = 20 * transit(b);
  const double theta = 2.04, q = 2 - theta * theta, zeta = std::abs((q - std::sqrt(q * q - 4)) / 2);
  const std::size_t within = std::size_t(std::ceil(std::log(1e17) / std::log(zeta)));
  for (sph::Integrator integrator : {sph::Integrator::symplectic, sph::Integrator::leapfrog}) {
    b.integrator = integrator;
    const double limit = bar::stable_cfl(b);
    b.cfl = 0.98 * limit;
    const bar::Result below = bar::run(b);
    b.cfl = 1.02 * limit;
    const bar::Result above = bar::run(b);
    INFO(std::string(integrator == sph::Integrator::leapfrog ? "leapfrog" : "symplectic") << ", limit c dt/dx = " << limit
         << ": below grew " << below.blew_up << " (largest |sigma| " << below.max_bar / std::abs(b.p0)
         << " |p0| over " << below.steps << " steps); above grew at step " << above.blowup_step << " (bound " << within << ")");
    CHECK_FALSE(below.blew_up);
    CHECK(all_finite(below.sigma));
    REQUIRE(above.blew_up);
    CHECK(above.blowup_step <= within);
    // Let it grow to 1e30 |p0|: once the top mode dominates, |σ| at the probe grows by |ζ| a step.
    b.blowup = 1e30;
    const bar::Result far = bar::run(b);
    b.blowup = 10;
    const std::size_t k = far.sigma.size() - 1;
    REQUIRE(k >= 20);
    const double rate = std::pow(std::abs(far.sigma[k] / far.sigma[k - 20]), 1.0 / 20);
    CHECK_MESSAGE(rate == doctest::Approx(zeta).epsilon(0.01), "growth per step over the last 20 of " << k << ": " << rate
                  << ", |zeta| = " << zeta);
  }
}

// ---- max Re λ ------------------------------------------------------------------------------

TEST_CASE("bar::max_growth_rate: zero with mirror particles, positive with the paper's ends for h/dx > 1") {
  // Mirrors: summation by parts makes every eigenvalue imaginary (tests/test_dynamics.cpp), so the
  // estimate is its noise floor. The paper's ends: h = Δx has the 2-point end row (imaginary again);
  // above, numpy's eigenvalues of the same operator (bar.hpp, N = 51) give max Re λ = 0.0168 c/Δx at
  // h/Δx = 1.2 and 0.164 c/Δx at 2, which the estimate meets from above over 40 transits (by at most
  // 3%, rounding of the quoted values aside; over 10 it is still 7% low at h/Δx = 1.2).
  bar::Config b;
  b.n = 51;
  const double per_transit = transit(b), per_dx = bar::spacing(b) / bar::wave_speed(b);
  for (double h_ratio : {1.2, 1.5, 2.0}) {
    b.h_ratio = h_ratio;
    const double g = bar::max_growth_rate(b) * per_transit;
    CHECK_MESSAGE(std::abs(g) < 0.01, "ghost, h/dx = " << h_ratio << ": max Re lambda = " << g << " c/L");
  }
  b.boundary = bar::Boundary::paper, b.h_ratio = 1;
  const double g1 = bar::max_growth_rate(b) * per_transit;
  CHECK_MESSAGE(std::abs(g1) < 0.01, "paper, h = dx: max Re lambda = " << g1 << " c/L");
  const double numpy[][2] = {{1.2, 0.0168}, {2.0, 0.164}};
  for (const auto& row : numpy) {
    const double h_ratio = row[0], expected = row[1];
    b.h_ratio = h_ratio;
    const double g = bar::max_growth_rate(b, 40) * per_dx;
    INFO("paper, h/dx = " << h_ratio << ": max Re lambda = " << g << " c/dx, numpy " << expected);
    CHECK(g > 0.995 * expected);
    CHECK(g < 1.04 * expected);
  }
}

// ---- the predictions themselves ------------------------------------------------------------

TEST_CASE("the predicted limits against the exact ones at h = dx: power iteration errs low on rho, high on dt") {
  // h = Δx, mirrors: the bar's limit 2/cos(π/2(N − 1)), the rod's (both hot) 1/(2 cos²(π/2(N − 1)))
  // (the spectra above). The gap between the two largest |λ| is O(1/N²), so sph::spectral_radius's
  // 500 iterations leave ρ a little low: measured 2.4e-4 (bar, N = 101), 3.4e-4 (N = 501) and
  // 3.4e-3 (rod, N = 41); the programs' limits are that much too large.
  for (std::size_t n : {101, 501}) {
    bar::Config b;
    b.n = n, b.h_ratio = 1;
    const double limit = bar::stable_cfl(b), exact = 2 / std::cos(pi / (2 * double(n - 1)));
    INFO("bar, N = " << n << ": predicted " << limit << ", exact " << exact << ", relative " << limit / exact - 1);
    CHECK(std::abs(limit / exact - 1) < 1e-3);
  }
  for (std::size_t n : {21, 41}) {
    rod::Config r;
    r.n = n, r.h_ratio = 1;
    const double D = rod::dt_stable(r) * r.kappa / std::pow(rod::spacing(r), 2);
    const double exact = 0.5 / std::pow(std::cos(pi / (2 * double(n - 1))), 2);
    INFO("rod, N = " << n << ": predicted " << D << ", exact " << exact << ", relative " << D / exact - 1);
    CHECK(std::abs(D / exact - 1) < 5e-3);
  }
}
