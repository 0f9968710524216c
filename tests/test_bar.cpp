// test_bar.cpp — the stress wave in the bar (Sec. 5.1, examples/scenes/bar.hpp): its exact references on
// their own, the derivatives of Eq. 13 as the scene assembles them (bar::derivative), summation by
// parts with mirrors, the spectrum (growth rates) with mirrors, with the paper's one-sided ends
// and on an irregular layout, the integrators' stability limits by hand and around the predicted
// ones, and blow-up detection. Expected values come from exact solutions, hand computations,
// properties, or (marked) an independent eigenvalue computation; small N keeps it fast.
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "examples/scenes/bar.hpp"
#include "examples/studies/growth.hpp"
#include "examples/operators/layout.hpp"
#include "examples/operators/by_name.hpp"
#include "sph.hpp"
#include "helpers.hpp"

using namespace helpers;

namespace {
double transit(const bar::Config& cfg) { return cfg.L / bar::wave_speed(cfg); }
double residual(const bar::Config& cfg) {
  const Vec x = cfg.layout.on(0, cfg.L, cfg.n);
  const auto [D_sigma, D_v] = bar::derivatives(cfg, x);
  return sbp_residual(D_sigma, D_v, x);
}
}  // namespace

// ---- the exact references -------------------------------------------------------------------

TEST_CASE("bar: the method of images doubles the stress at the fixed end and flips it at the free end") {
  const bar::Config cfg;  // p0 = −1 GPa for 0.3 L/c
  const double L = cfg.L, T = transit(cfg), p0 = cfg.p0;
  struct Case { double x, t, expected; const char* why; };
  // σ = p(t − x/c) + p(t − (2L − x)/c) − p(t − (2L + x)/c) − p(t − (4L − x)/c) + …, p = p0 on [0, 0.3 L/c).
  const Case cases[] = {
      {0.5 * L, 0.4 * T, 0, "mid-bar before the front arrives"},
      {0.5 * L, 0.65 * T, p0, "mid-bar inside the incident pulse: p(0.15 L/c)"},
      {0.95 * L, 1.1 * T, 2 * p0, "fixed end: incident p(0.15 L/c) + reflected p(0.05 L/c), same sign"},
      {L, 1.1 * T, 2 * p0, "at the fixed end itself"},
      {0.5 * L, 1.65 * T, p0, "mid-bar, the compression on its way back"},
      {0.05 * L, 2.1 * T, 0, "free end: incident p(0.15 L/c) − reflected p(0.05 L/c) cancel"},
      {0.5 * L, 2.6 * T, -p0, "mid-bar after the free end: tension −p(0.1 L/c)"},
      {0.5 * L, 4.6 * T, p0, "one period 4L/c later: compression again"},
      {0, 0.1 * T, p0, "the free end carries p(t) during the pulse"},
      {0, 2.1 * T, 0, "and zero after it (Eq. 15)"},
  };
  for (const Case& c : cases) {
    const double sigma = bar::sigma_images(cfg, c.x, c.t);
    INFO(std::string(c.why) << ": x = " << c.x << " m, t = " << c.t / T << " L/c: sigma = " << sigma << " Pa, expected " << c.expected);
    CHECK(sigma == doctest::Approx(c.expected).epsilon(1e-12));
  }
  const double Z = cfg.rho * bar::wave_speed(cfg);
  const double v_incident = bar::v_images(cfg, 0.5 * L, 0.65 * T), v_returning = bar::v_images(cfg, 0.5 * L, 1.65 * T);
  CHECK(bar::v_images(cfg, L, 1.1 * T) == doctest::Approx(0).scale(1));       // fixed end
  CHECK(v_incident == doctest::Approx(-p0 / Z));                               // right-going: v = −σ/(ρc)
  CHECK(v_returning == doctest::Approx(-v_incident));                          // left-going compression
  CHECK(bar::v_images(cfg, 0, 2.1 * T) == doctest::Approx(2 * v_returning));  // free end: v doubles
}

TEST_CASE("bar: the modal sum approaches the method of images as the number of modes grows") {
  const bar::Config cfg;
  const double L = cfg.L, T = transit(cfg);
  // points at least 0.15 L from every front: inside the pulse, behind it, after a free-end reflection
  const double points[][2] = {{0.5 * L, 0.65 * T}, {0.5 * L, 1.0 * T}, {0.2 * L, 2.7 * T}, {0.8 * L, 2.65 * T}};
  for (const auto& pt : points) {
    const double exact = bar::sigma_images(cfg, pt[0], pt[1]);
    double previous = 1e300;
    for (int modes : {100, 1000, 10000}) {
      const double e = std::abs(bar::Modal(cfg, pt[0], modes)(pt[1]) - exact);
      INFO("x = " << pt[0] << " m, t = " << pt[1] / T << " L/c, " << modes << " modes: |modal - images| = " << e << " Pa");
      CHECK(e < previous / 5);  // terms fall like 1/n: the error by about 10 per decade
      previous = e;
    }
    CHECK_MESSAGE(previous < 2e-4 * std::abs(cfg.p0), "10000 modes: within 2e-4 |p0|, got " << previous << " Pa");
  }
}

TEST_CASE("bar, smooth pulse: p0 sin^2(pi t/T), and the modal sum meets the images at the rate of its 1/n^3 terms") {
  bar::Config cfg;
  cfg.pulse = bar::Pulse::smooth;
  const double T = cfg.t_pulse;
  CHECK(bar::p(cfg, 0) == 0);
  CHECK(std::abs(bar::p(cfg, T / 2) - cfg.p0) <= 1e-15 * std::abs(cfg.p0));  // the same peak as the square pulse
  CHECK(std::abs(bar::p(cfg, T / 4) - cfg.p0 / 2) <= 1e-15 * std::abs(cfg.p0));
  CHECK(bar::p(cfg, T) == 0);
  CHECK(std::abs(bar::p(cfg, T * (1 - 1e-6))) < 1e-10 * std::abs(cfg.p0));  // continuous at T (and smooth: sin² → 0)
  // The modal sum and the images are two exact solutions (Duhamel's integral in closed form, and
  // d'Alembert): they must agree, and closer with more modes, anywhere, fronts included (the pulse
  // has no jump). Not fast: every mode vanishes at x = 0, where σ = p(t), so the sum converges like
  // the square pulse's away from the fronts, the error by about 10 per decade of modes.
  const double Lc = cfg.L / bar::wave_speed(cfg);
  double previous = 1e300;
  for (int modes : {100, 1000, 10000}) {
    double e = 0;
    for (double x : {0.013, 0.05, 0.087})  // (x = 0: every mode sin(k_n x) vanishes there)
      for (double t = 0; t < 3 * Lc; t += Lc / 37) e = std::max(e, std::abs(bar::Modal(cfg, x, modes)(t) - bar::sigma_images(cfg, x, t)));
    INFO(modes << " modes: max |modal - images| = " << e / std::abs(cfg.p0) << " |p0|");
    CHECK(e < previous / 5);
    previous = e;
  }
  CHECK(previous < 2e-4 * std::abs(cfg.p0));
}

TEST_CASE("bar: the images sum skips the images that passed before the pulse ended, the same numbers at any t") {
  // The d'Alembert sum written out from n = 0 (every image), against bar::sigma_images and
  // bar::v_images, which start at the first image the pulse can still reach (constant cost).
  for (bar::Pulse pulse : {bar::Pulse::square, bar::Pulse::smooth}) {
    bar::Config cfg;
    cfg.pulse = pulse;
    const double c = bar::wave_speed(cfg), L = cfg.L;
    double worst = 0;
    for (double x : {0.0, 0.013, 0.05, 0.0999, 0.1})
      for (double t = 0; t < 200 * L / c; t += 0.37 * L / c + 1e-9) {
        double s = 0, v = 0;
        for (int n = 0; (2 * n * L + x) / c <= t; ++n) {
          const double a = bar::p(cfg, t - (2 * n * L + x) / c), b = bar::p(cfg, t - (2 * (n + 1) * L - x) / c);
          s += (n % 2 ? -1 : 1) * (a + b);
          v += (n % 2 ? -1 : 1) * (-a + b);
        }
        worst = std::max(worst, std::abs(bar::sigma_images(cfg, x, t) - s));
        worst = std::max(worst, std::abs(bar::v_images(cfg, x, t) - v / (cfg.rho * c)) * cfg.rho * c);
      }
    CHECK(worst == 0);  // the skipped terms are exact zeros
  }
}

// ---- the operators of Eq. 13 ------------------------------------------------------------------

TEST_CASE("bar: with mirrors on a uniform layout H_v D_sigma = -(H_sigma D_v)^T for every kernel, cspm and fd; the paper's rows break it") {
  // Summation by parts in the norm of the cells (tests/helpers.hpp, sbp_residual): then every
  // eigenvalue of [[0, D_σ/ρ], [E D_v, 0]] is imaginary and the energy ½ Σ Δx_J (ρv² + σ²/E) is
  // conserved. (methods::sbp_dx has a norm of its own, not the cells: tests/test_sbp.cpp.)
  for (const sph::Kernel* K : sph::kernels())
    for (const std::string method : {"cspm", "fd"})
      for (double h_ratio : {1.0, 1.2, 1.5, 2.0}) {
        bar::Config cfg;
        cfg.n = 21;
        cfg.h_ratio = h_ratio;
        cfg.kernel = *K;
        cfg.method = method;
        const double ghost = residual(cfg);
        cfg.boundary = bar::Boundary::paper;
        const double paper = residual(cfg);
        INFO(std::string(K->name) << ", " << method << ", h/dx = " << h_ratio << ": residual ghost " << ghost << ", paper " << paper
             << " " << helpers::cut_hint);
        CHECK(ghost < 1e-12);
        if (method == "cspm") CHECK(paper > 0.1);  // the one-sided end rows
      }
}

TEST_CASE("bar: h = dx with mirrors is the central difference, by hand: interior (-1, 0, 1)/(2dx), the ends reflected") {
  // σ: odd about p at x = 0 (ghost 2p − σ_2): row 1 = (σ_2 − (2p − σ_2))/(2Δx) = (σ_2 − p)/Δx,
  //    so c_11 = 0, c_12 = 1/Δx, datum weight −1/Δx; even at x = L: row N = 0.
  // v: even at x = 0 (ghost v_2): row 1 = 0; odd about 0 at x = L: row N = (−v_{N−1} − v_{N−1})/(2Δx).
  bar::Config cfg;
  cfg.n = 11;
  cfg.h_ratio = 1;
  const Vec x = cfg.layout.on(0, cfg.L, cfg.n);
  const double dx = bar::spacing(cfg);
  const auto [Ds, Dv] = bar::derivatives(cfg, x);
  const std::size_t N = cfg.n;
  double worst = 0;
  for (std::size_t I = 1; I + 1 < N; ++I)
    for (std::size_t J = 0; J < N; ++J) {
      const double expected = J + 1 == I ? -1 / (2 * dx) : J == I + 1 ? 1 / (2 * dx) : 0;
      keep_max(worst, std::abs(entry(Ds, I, J) - expected) * dx);
      keep_max(worst, std::abs(entry(Dv, I, J) - expected) * dx);
    }
  CHECK_MESSAGE(worst < 1e-12, "interior rows vs central difference: " << worst);
  CHECK(entry(Ds, 0, 1) * dx == doctest::Approx(1).epsilon(1e-12));
  CHECK(std::abs(entry(Ds, 0, 0)) * dx < 1e-12);
  CHECK(boundary_left(Ds, 0) * dx == doctest::Approx(-1).epsilon(1e-12));
  CHECK(dense_row(Ds, N - 1, N) == Vec(N, 0.0));
  CHECK(dense_row(Dv, 0, N) == Vec(N, 0.0));
  CHECK(entry(Dv, N - 1, N - 2) * dx == doctest::Approx(-1).epsilon(1e-12));
}

// ---- growth rates ---------------------------------------------------------------------------

TEST_CASE("bar::max_growth_rate: at its noise floor with mirrors, positive with the paper's ends for h/dx > 1") {
  // The paper's ends: numpy's eigenvalues of the same operator (N = 51, cubic, cspm) give
  // max Re λ = 0.0168 c/Δx at h/Δx = 1.2 and 0.164 c/Δx at 2, met from above over 40 transits
  // by at most 3 % (the estimate's documented bias), rounding of the quoted values aside.
  bar::Config b;
  b.n = 51;
  const double per_transit = transit(b), per_dx = bar::spacing(b) / bar::wave_speed(b);
  for (double h_ratio : {1.2, 1.5, 2.0}) {
    b.h_ratio = h_ratio;
    const double g = bar::max_growth_rate(b) * per_transit;
    CHECK_MESSAGE(std::abs(g) < 0.01, "ghost, h/dx = " << h_ratio << ": max Re lambda = " << g << " c/L");
  }
  b.boundary = bar::Boundary::paper;
  b.h_ratio = 1;
  const double g1 = bar::max_growth_rate(b) * per_transit;
  CHECK_MESSAGE(std::abs(g1) < 0.01, "paper, h = dx (2-point end rows): max Re lambda = " << g1 << " c/L");
  const double numpy[][2] = {{1.2, 0.0168}, {2.0, 0.164}};
  for (const auto& row : numpy) {
    b.h_ratio = row[0];
    const double g = bar::max_growth_rate(b, 40) * per_dx;
    INFO("paper, h/dx = " << row[0] << ": max Re lambda = " << g << " c/dx, numpy " << row[1]);
    CHECK(g > 0.995 * row[1]);
    CHECK(g < 1.04 * row[1]);
  }
}

TEST_CASE("bar: CSPM with mirrors on a jittered layout (0.3, seed 3) grows: summation by parts is lost") {
  // The same estimate of max Re λ on the uniform layout is the noise floor of the method (its
  // eigenvalues are imaginary there, summation by parts): power iteration's average log growth
  // still carries a transient that shrinks like 1/transits. On the jittered layout the identity
  // fails (residual of order one) and the growth rate must stand clearly above that floor: at
  // least 100 times, both over 40 transits (over 10 the jittered estimate has not converged).
  bar::Config b;
  b.n = 51;
  b.h_ratio = 1.2;
  const double transits = 40;
  const double floor = std::abs(bar::max_growth_rate(b, transits)) * transit(b);
  const double uniform_residual = residual(b);
  b.layout.jitter = 0.3;
  b.layout.seed = 3;
  const double g = bar::max_growth_rate(b, transits) * transit(b), jittered_residual = residual(b);
  INFO("uniform: |max Re lambda| = " << floor << " c/L, SBP residual " << uniform_residual << "; jittered: max Re lambda = "
                                     << g << " c/L, SBP residual " << jittered_residual);
  CHECK(uniform_residual < 1e-12);
  CHECK(jittered_residual > 1e-3);
  CHECK(g > 0);
  CHECK(g >= 100 * floor);
  CHECK(bar::blowup_cause(b).find("loses summation by parts") != std::string::npos);
}

// ---- integrators and stability limits -----------------------------------------------------

TEST_CASE("bar: forward Euler grows on the undamped wave; symplectic Euler and leapfrog stay bounded for 20 transits") {
  bar::Config cfg;  // c·Δt/Δx = 0.3, ghost boundary
  cfg.n = 51;
  cfg.modes = 0;
  cfg.t_end = 20 * transit(cfg);
  for (double h_ratio : {1.0, 1.2, 1.5, 2.0}) {
    cfg.h_ratio = h_ratio;
    cfg.integrator = sph::Integrator::euler;
    const bar::Result E = bar::run(cfg);
    CHECK_MESSAGE(E.blew_up, "forward Euler, h/dx = " << h_ratio << ": expected growth, largest |sigma| " << E.max_bar);
    for (sph::Integrator integrator : {sph::Integrator::symplectic, sph::Integrator::leapfrog}) {
      cfg.integrator = integrator;
      const bar::Result R = bar::run(cfg);
      INFO(std::string(integrator == sph::Integrator::leapfrog ? "leapfrog" : "symplectic Euler") << ", h/dx = " << h_ratio
           << ": stopped = " << R.blew_up << ", largest |sigma| " << R.max_bar / std::abs(cfg.p0) << " |p0| over " << R.steps << " steps");
      CHECK_FALSE(R.blew_up);
      CHECK(R.max_bar < 3 * std::abs(cfg.p0));  // exact: 2|p0|; dispersion adds ringing, not growth
    }
  }
}

TEST_CASE("bar: the paper's ends grow at h/dx = 1.2 within 20 transits, not at h/dx = 1") {
  bar::Config cfg;
  cfg.n = 51;
  cfg.modes = 0;
  cfg.boundary = bar::Boundary::paper;
  cfg.integrator = sph::Integrator::symplectic;
  cfg.t_end = 20 * transit(cfg);
  cfg.h_ratio = 1.2;
  CHECK_MESSAGE(bar::run(cfg).blew_up, "paper ends, h/dx = 1.2: expected growth");
  cfg.h_ratio = 1.0;
  CHECK_MESSAGE(!bar::run(cfg).blew_up, "paper ends, h/dx = 1: expected bounded (the 2-point end row)");
}

TEST_CASE("bar, h = dx: the limit c dt/dx = 2/cos(pi/2(N-1)) by hand; power iteration meets it and errs high") {
  // h = Δx with mirrors is the central difference: the fixed–free modes v = cos kx, σ = sin kx,
  // k = (2m − 1)π/2L, are eigenvectors, ω = (c/Δx) sin kΔx; the largest sin(19π/40) = cos(π/40)
  // at N − 1 = 20. The gap between the two largest |λ| is O(1/N²), so the 500 iterations leave ρ a
  // little low and the limit a little high (below 1e-3 relative up to N = 501).
  for (std::size_t n : {21, 101, 501}) {
    bar::Config b;
    b.n = n;
    b.h_ratio = 1;
    const double limit = bar::stable_cfl(b), exact = 2 / std::cos(pi / (2 * double(n - 1)));
    INFO("N = " << n << ": predicted " << limit << ", exact " << exact << ", relative " << limit / exact - 1);
    CHECK(limit >= exact * (1 - 1e-9));
    CHECK(limit / exact - 1 < (n == 21 ? 1e-6 : 1e-3));
  }
}

TEST_CASE("bar, h/dx = 1.3: bounded at 0.98 x the predicted limit, growing at 1.02 x at the rate of the stability polynomial") {
  // Symplectic Euler and leapfrog on a mode ±iω: ζ² − (2 − θ²)ζ + 1 = 0, θ = Δtω. At θ = 2.04 the
  // roots are real, |ζ| = 1.4908: from round-off (1e-16 |p0|) the top mode passes 10|p0| within
  // ln(1e17)/ln 1.4908 = 98 steps; grown to 1e30 |p0| it dominates and |σ| grows by |ζ| a step.
  bar::Config b;
  b.n = 51;
  b.h_ratio = 1.3;
  b.modes = 0;
  b.t_end = 20 * transit(b);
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
         << ": below grew " << below.blew_up << "; above grew at step " << above.blowup_step << " (bound " << within << ")");
    CHECK_FALSE(below.blew_up);
    CHECK(all_finite(below.sigma));
    REQUIRE(above.blew_up);
    CHECK(above.blowup_step <= within);
    b.blowup = 1e30;
    const bar::Result far = bar::run(b);
    b.blowup = 10;
    const std::size_t k = far.sigma.size() - 1;
    REQUIRE(k >= 20);
    const double rate = std::pow(std::abs(far.sigma[k] / far.sigma[k - 20]), 1.0 / 20);
    CHECK_MESSAGE(rate == doctest::Approx(zeta).epsilon(0.01), "growth per step over the last 20: " << rate << ", |zeta| = " << zeta);
  }
}

TEST_CASE("bar, n = 3: the limit 2 sqrt 2 by hand, bounded below it, growing above; h too long for mirrors: the documented error") {
  // h = Δx, mirrors, zero data: v̇_1 = σ_2/(ρΔx), σ̇_2 = −E v_1/(2Δx); v̇_2 = σ_3/(2ρΔx),
  // σ̇_3 = −E v_2/Δx: two oscillators, ω² = c²/(2Δx²): c·Δt/Δx = 2c/(ωΔx) = 2√2. Margins 0.9 and
  // 1.1 over 200 transits (the orbits stretch as Δt nears the limit).
  bar::Config b;
  b.n = 3;
  b.h_ratio = 1;
  b.modes = 0;
  b.t_end = 200 * transit(b);
  for (sph::Integrator integrator : {sph::Integrator::symplectic, sph::Integrator::leapfrog}) {
    b.integrator = integrator;
    const double limit = bar::stable_cfl(b);
    CHECK_MESSAGE(limit == doctest::Approx(2 * std::sqrt(2.0)).epsilon(1e-12), "stable_cfl " << limit << ", by hand 2 sqrt 2");
    b.cfl = 0.9 * limit;
    const bar::Result below = bar::run(b);
    b.cfl = 1.1 * limit;
    const bar::Result above = bar::run(b);
    CHECK_FALSE(below.blew_up);
    CHECK(all_finite(below.sigma));
    CHECK(above.blew_up);
  }
  // h = 1.2Δx: the support 2.4Δx is longer than the bar (2Δx): one reflection cannot cover it.
  b.h_ratio = 1.2;
  CHECK_THROWS_WITH_AS(bar::run(b), doctest::Contains("its mirrors cannot cover it"), std::invalid_argument);
}

TEST_CASE("bar, 2h = L: mirrors still cover the support and the identity holds; the paper's ends grow and stop finite") {
  bar::Config b;
  b.n = 11;
  b.h_ratio = 5;
  b.modes = 0;
  CHECK(residual(b) < 1e-12);
  const bar::Result R = bar::run(b);
  CHECK_FALSE(R.blew_up);
  CHECK(all_finite(R.sigma));
  b.boundary = bar::Boundary::paper;
  const bar::Result P = bar::run(b);
  CHECK(P.blew_up);  // stopped on |σ| > 10|p0| before anything is non-finite
  CHECK(all_finite(P.sigma));
}

TEST_CASE("bar: the L1 error at the probe falls as N grows") {
  double previous = 1e300;
  for (std::size_t n : {51, 101, 201}) {
    bar::Config cfg;  // 150 µs, mid-bar, leapfrog, ghost, h = 1.2 Δx
    cfg.n = n;
    cfg.modes = 0;
    const bar::Result R = bar::run(cfg);
    INFO("N = " << n << ": relative L1 error " << R.l1 << " (previous " << previous << ")");
    CHECK_FALSE(R.blew_up);
    CHECK(R.l1 < 0.9 * previous);
    previous = R.l1;
  }
}

TEST_CASE("bar, h/dx just above 1/2: one neighbour per side gives the operators of h = dx; at 1/2 the documented error") {
  // 2h = (1 + 2e-6)Δx: each particle sees x_{I±1} only, at s = 2 − 4e-6, where ∂w/∂s is tiny but not
  // zero; Eq. 10 is a ratio of such numbers and leaves the central difference. The weights go as
  // (2 − s)², so the positions' round-off (~3e-15 Δx) enters magnified by 2/(2 − s) = 5e5: 1e-8.
  bar::Config b;
  b.n = 21;
  b.modes = 0;
  b.t_end = 3 * transit(b);
  const Vec x = b.layout.on(0, b.L, b.n);
  const double dx = bar::spacing(b);
  b.h_ratio = 1;
  const auto [S1, V1] = bar::derivatives(b, x);
  const bar::Result R1 = bar::run(b);
  b.h_ratio = 0.5 + 1e-6;
  const auto [S2, V2] = bar::derivatives(b, x);
  CHECK(max_diff(S2, S1, b.n) * dx < 1e-8);
  CHECK(max_diff(V2, V1, b.n) * dx < 1e-8);
  b.integrator = sph::Integrator::leapfrog;
  CHECK(bar::stable_cfl(b) == doctest::Approx(2 / std::cos(pi / 40)).epsilon(1e-6));  // as h = dx, N − 1 = 20
  const bar::Result R = bar::run(b);
  REQUIRE(R.sigma.size() == R1.sigma.size());
  CHECK_FALSE(R.blew_up);
  CHECK(max_abs_diff(R.sigma, R1.sigma) < 1e-8 * std::abs(b.p0));
  for (bar::Boundary boundary : {bar::Boundary::ghost, bar::Boundary::paper}) {
    b.h_ratio = 0.5;
    b.boundary = boundary;
    CHECK_THROWS_WITH_AS(bar::System{b}, doctest::Contains("has 0 neighbour(s) within the support"), std::invalid_argument);
  }
}

TEST_CASE("bar, n = 10^5: the system builds, and five leapfrog steps stay finite, bounded and inside the stencil's reach") {
  // h = 1.2Δx: each row reaches 2 particles. A leapfrog step kicks v from σ, drifts σ from the new
  // v, kicks v again: σ's support grows by 4 particles a step, v's lies 2 beyond it. From σ_1 = p0
  // alone, after 5 steps σ_I = 0 for I > 20 and v_I = 0 for I > 22.
  const std::size_t n = 100000;
  bar::Config b;
  b.n = n;
  const bar::System B(b);
  const sph::TwoFields F = B.fields();
  Vec v(n, 0), sigma(n, 0);
  sigma[0] = bar::p(b, 0);
  for (int k = 0; k < 5; ++k) sph::step(b.integrator, F, k * B.dt, B.dt, v, sigma);
  double largest = 0, beyond_sigma = 0, beyond_v = 0;
  for (std::size_t I = 0; I < n; ++I) {
    keep_max(largest, std::abs(sigma[I]));
    if (I > 20) keep_max(beyond_sigma, std::abs(sigma[I]));
    if (I > 22) keep_max(beyond_v, std::abs(v[I]));
  }
  CHECK(all_finite(sigma));
  CHECK(all_finite(v));
  CHECK(largest <= 3 * std::abs(b.p0));
  CHECK(sigma[20] != 0);
  CHECK(beyond_sigma == 0);
  CHECK(beyond_v == 0);
}

TEST_CASE("bar: a snapshot time whose nearest level is the last one is kept, with v at that level") {
  // The --field times T/2 + k L/(2c): the k = 2 one (21.3 µs, the stress doubled at the fixed end)
  // put just past t_end, by less than half a step, so that its nearest level is the run's last.
  for (std::size_t n : {51, 61, 71, 81, 91}) {
    bar::Config cfg;
    cfg.n = n;
    cfg.modes = 0;
    const double dt = bar::time_step(cfg), t2 = cfg.t_pulse / 2 + cfg.L / bar::wave_speed(cfg);
    const double levels = t2 / dt, frac = levels - std::floor(levels);
    if (!(frac > 0.05 && frac < 0.45)) continue;  // (the premise: t2 between two levels, nearer the lower)
    cfg.t_end = std::floor(levels) * dt;
    const std::size_t steps = bar::steps_to(cfg);
    const sph::Vec times = bar::snapshot_times(cfg, steps);
    INFO("n = " << n << ", t2 = " << t2 << ", t_end = " << cfg.t_end << ", steps " << steps);
    REQUIRE(t2 > cfg.t_end);
    REQUIRE(times.size() == 3);
    CHECK(times.back() == t2);
    cfg.snapshots = times;
    const bar::Result R = bar::run(bar::System(cfg), steps);
    REQUIRE(R.snapshots.size() == 3);
    CHECK(R.snapshots.back().t == R.t.back());  // taken at the last level
    // leapfrog's v at the last level is complete (the closing half kick), not half a step behind:
    // the whole-bar energy from it agrees with the ledger's at the end to the step's order
    double e = 0;
    const sph::Particles P(R.x, 1.0);
    for (std::size_t I = 0; I < n; ++I)
      e += P.dx[I] * (0.5 * cfg.rho * R.snapshots.back().v[I] * R.snapshots.back().v[I] +
                      R.snapshots.back().sigma[I] * R.snapshots.back().sigma[I] / (2 * cfg.E));
    CHECK(std::abs(e - R.energy_end) <= 0.01 * R.energy_end);
    return;
  }
  FAIL("no n in 51..91 put the snapshot between two levels");
}
