// test_dynamics.cpp — the two scenes of Sec. 5 (examples/bar.hpp, examples/rod.hpp): their
// exact solutions on their own, the stability of each integrator and boundary treatment, and
// the accuracy under refinement. Expected values come from exact solutions, hand computations
// or properties, never from a previous run. Small N keeps the whole file to a few seconds.
#include <cmath>
#include <doctest/doctest.h>
#include <string>
#include <vector>

#include "examples/bar.hpp"
#include "examples/rod.hpp"
#include "sph.hpp"

namespace {

// Row I of an operator as a dense vector of n entries.
std::vector<double> dense_row(const sph::Operator& D, std::size_t I, std::size_t n) {
  std::vector<double> r(n, 0);
  for (std::size_t k = D.start[I]; k < D.start[I + 1]; ++k) r[D.col[k]] += D.c[k];
  return r;
}
double entry(const sph::Operator& D, std::size_t I, std::size_t J) {
  double c = 0;
  for (std::size_t k = D.start[I]; k < D.start[I + 1]; ++k)
    if (D.col[k] == J) c += D.c[k];
  return c;
}
double order(double e_coarse, double e_fine) { return std::log2(e_coarse / e_fine); }

double max_error(const rod::Result& R) {
  double e = 0;
  for (const rod::Profile& P : R.profiles) e = std::max(e, P.max_error);
  return e;
}

// The largest heat error (over the default output times) at N = 11, 21, 41, 81 (N − 1 doubles),
// and a table of it with the observed order of each refinement, log2(e_coarse / e_fine).
struct Refinement {
  std::vector<double> e;
  std::string table;
};
Refinement heat_errors(rod::Case ends, rod::Boundary boundary) {
  Refinement R;
  for (std::size_t n : {11, 21, 41, 81}) {
    rod::Config cfg;
    cfg.n = n, cfg.ends = ends, cfg.boundary = boundary;
    const rod::Result run = rod::run(cfg);
    REQUIRE_FALSE(run.blew_up);
    R.e.push_back(max_error(run));
    R.table += "\n  N = " + std::to_string(n) + ": max error " + std::to_string(R.e.back());
    if (R.e.size() > 1) R.table += ", order " + std::to_string(order(R.e[R.e.size() - 2], R.e.back()));
  }
  return R;
}

}  // namespace

// ---- The bar's exact solutions ----------------------------------------------------------

TEST_CASE("bar: the method of images doubles the stress at the fixed end and flips it at the free end") {
  const bar::Config cfg;  // p0 = −1 GPa for 0.3 L/c
  const double L = cfg.L, T = cfg.L / bar::wave_speed(cfg), p0 = cfg.p0;
  struct Case { double x, t, expected; const char* why; };
  // By hand: σ = p(t − x/c) + p(t − (2L − x)/c) − p(t − (2L + x)/c) − p(t − (4L − x)/c) + …, p = p0 on [0, 0.3 L/c).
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
    INFO(c.why << ": x = " << c.x << " m, t = " << c.t / T << " L/c: sigma = " << sigma << " Pa, expected " << c.expected);
    CHECK(sigma == doctest::Approx(c.expected).epsilon(1e-12));
  }
  // v: zero at the fixed end at all times; doubled at the free end while the pulse reflects there.
  // (the returning compression moves left, v = σ/(ρc); the reflected tension too: v = −σ/(ρc), σ = −p0)
  const double v_free = bar::v_images(cfg, 0, 2.1 * T), v_incident = bar::v_images(cfg, 0.5 * L, 0.65 * T);
  const double v_returning = bar::v_images(cfg, 0.5 * L, 1.65 * T);
  CHECK_MESSAGE(bar::v_images(cfg, L, 1.1 * T) == doctest::Approx(0).scale(1), "v(L) = " << bar::v_images(cfg, L, 1.1 * T));
  CHECK_MESSAGE(v_incident == doctest::Approx(-p0 / (cfg.rho * bar::wave_speed(cfg))),
                "right-going wave: v = -sigma/(rho c) = " << -p0 / (cfg.rho * bar::wave_speed(cfg)) << ", got " << v_incident);
  CHECK_MESSAGE(v_returning == doctest::Approx(-v_incident), "left-going compression: v = " << v_returning);
  CHECK_MESSAGE(v_free == doctest::Approx(2 * v_returning), "free end: v doubles, " << v_free << " vs 2 x " << v_returning);
}

TEST_CASE("bar: the modal sum approaches the method of images as the number of modes grows") {
  const bar::Config cfg;
  const double L = cfg.L, T = cfg.L / bar::wave_speed(cfg);
  // Points at least 0.15 L from every front: inside the pulse, behind it, after a free-end reflection.
  const double points[][2] = {{0.5 * L, 0.65 * T}, {0.5 * L, 1.0 * T}, {0.2 * L, 2.7 * T}, {0.8 * L, 2.65 * T}};
  for (const auto& pt : points) {
    const double exact = bar::sigma_images(cfg, pt[0], pt[1]);
    double previous = 1e300;
    for (int modes : {100, 1000, 10000}) {
      const double e = std::abs(bar::sigma_modal(cfg, pt[0], pt[1], modes) - exact);
      INFO("x = " << pt[0] << " m, t = " << pt[1] / T << " L/c, " << modes << " modes: |modal - images| = " << e << " Pa");
      CHECK(e < previous / 5);  // the terms fall like 1/n: the error by about 10 per decade
      previous = e;
    }
    CHECK_MESSAGE(previous < 2e-4 * std::abs(cfg.p0), "10000 modes: within 2e-4 |p0|, got " << previous << " Pa");
  }
}

// ---- The rod's exact solution -------------------------------------------------------------

TEST_CASE("rod: the Fourier series meets its initial state, its boundary values and its steady state") {
  rod::Config cfg;
  const double L = cfg.L;
  for (rod::Case ends : {rod::Case::both_hot, rod::Case::insulated}) {
    cfg.ends = ends;
    const bool hot = ends == rod::Case::both_hot;
    INFO(std::string(hot ? "both ends hot" : "insulated at x = L"));
    // Initial state: at t = 1e-7 s the front has gone 2√(κt) ≈ 6e-4 m; at 1 cm from a hot end T ≈ 0.
    for (double x : {0.01, 0.05, 0.09}) {
      const double T0 = rod::T_exact(cfg, x, 1e-7);
      CHECK_MESSAGE(std::abs(T0) < 1e-12, "T(" << x << ", 1e-7) = " << T0);
    }
    // Boundary values at several times.
    for (double t : {1e-5, 1e-3, 1e-2}) {
      CHECK_MESSAGE(rod::T_exact(cfg, 0, t) == doctest::Approx(1).epsilon(1e-12), "T(0, " << t << ") = " << rod::T_exact(cfg, 0, t));
      if (hot) {
        CHECK_MESSAGE(rod::T_exact(cfg, L, t) == doctest::Approx(1).epsilon(1e-12), "T(L, " << t << ") = " << rod::T_exact(cfg, L, t));
      } else {  // T_x(L) = 0: a centred difference across the symmetry plane of the 2L rod
        const double d = 1e-4 * L;
        const double slope = (rod::hot_ends(L + d, t, 2 * L, cfg.kappa) - rod::hot_ends(L - d, t, 2 * L, cfg.kappa)) / (2 * d);
        CHECK_MESSAGE(std::abs(slope) < 1e-8, "T_x(L, " << t << ") = " << slope);
      }
    }
    // Steady state: T → 1 (time scale ℓ²/(π²κ): 1 ms both hot, 4 ms insulated).
    for (double x : {0.02, 0.05, 0.1}) {
      const double T_inf = rod::T_exact(cfg, x, 1.0);
      CHECK_MESSAGE(T_inf == doctest::Approx(1).epsilon(1e-12), "T(" << x << ", 1 s) = " << T_inf);
    }
  }
  // The two series the exact solution switches between agree where both converge.
  for (double t : {1e-6, 1e-5, 1e-4}) {
    double diff = 0;
    for (int i = 0; i <= 20; ++i) {
      const double x = L * i / 20;
      diff = std::max(diff, std::abs(rod::hot_ends_fourier(x, t, L, 1) - rod::hot_ends_images(x, t, L, 1)));
    }
    CHECK_MESSAGE(diff < 1e-12, "t = " << t << ": |Fourier - erfc images| = " << diff);
  }
}

// ---- The bar: integrators and boundaries ---------------------------------------------------

TEST_CASE("bar: forward Euler grows on the undamped wave; symplectic Euler and leapfrog stay bounded for 20 transits") {
  bar::Config cfg;
  cfg.n = 51, cfg.modes = 0;  // c·Δt/Δx = 0.3, default (ghost) boundary
  const double transit = cfg.L / bar::wave_speed(cfg);
  cfg.t_end = 20 * transit;
  for (double h_ratio : {1.0, 1.2, 1.5, 2.0}) {
    cfg.h_ratio = h_ratio;
    cfg.integrator = sph::Integrator::euler;
    const bar::Result E = bar::run(cfg);
    CHECK_MESSAGE(E.blew_up, "forward Euler, h/dx = " << h_ratio << ": expected growth, largest |sigma| " << E.max_bar);
    for (sph::Integrator integrator : {sph::Integrator::symplectic, sph::Integrator::leapfrog}) {
      cfg.integrator = integrator;
      const bar::Result R = bar::run(cfg);
      INFO(std::string(integrator == sph::Integrator::leapfrog ? "leapfrog" : "symplectic Euler") << ", h/dx = " << h_ratio
           << ": stopped = " << R.blew_up << " at t = " << R.blowup_time / transit << " L/c, largest |sigma| "
           << R.max_bar / std::abs(cfg.p0) << " |p0| over " << R.steps << " steps");
      CHECK_FALSE(R.blew_up);
      CHECK(R.max_bar < 3 * std::abs(cfg.p0));  // exact: 2|p0|; dispersion adds ringing, not growth
    }
  }
}

TEST_CASE("bar: the stability limit of leapfrog is dt * omega_max = 2, from the assembled operator") {
  bar::Config cfg;
  cfg.n = 51, cfg.modes = 0, cfg.h_ratio = 1.2;
  cfg.t_end = 20 * cfg.L / bar::wave_speed(cfg);
  const double limit = bar::stable_cfl(cfg);
  // h = Δx is the plain central difference: ω_max = (c/Δx) max|sin kΔx| ≤ c/Δx, so the limit is just above 2.
  bar::Config central = cfg;
  central.h_ratio = 1;
  const double limit_1 = bar::stable_cfl(central);
  CHECK_MESSAGE(limit_1 == doctest::Approx(2).epsilon(0.01), "h = dx: c dt/dx limit " << limit_1);
  cfg.cfl = 0.98 * limit;
  const bar::Result below = bar::run(cfg);
  cfg.cfl = 1.05 * limit;
  const bar::Result above = bar::run(cfg);
  CHECK_MESSAGE(!below.blew_up, "c dt/dx = 0.98 x " << limit << ": grew at step " << below.blowup_step);
  CHECK_MESSAGE(above.blew_up, "c dt/dx = 1.05 x " << limit << ": expected growth");
}

TEST_CASE("bar: mirror particles conserve the discrete energy; the paper's one-sided rows do not") {
  // Energy ½ Σ H (ρ v² + σ²/E) with the half-cell weights H (½ at the end that carries an
  // unknown) is conserved by Eq. 13 exactly when H_v D_σ = −(H_σ D_v)ᵀ on the unknowns
  // (v_1..v_{N−1}, σ_2..σ_N): summation by parts. Then every eigenvalue of [[0, D_σ/ρ], [E D_v, 0]]
  // is imaginary. The paper's rows break it, and for h/Δx > 1 some eigenvalues get a positive
  // real part (found with numpy: N = 51, h/Δx = 1.2, max Re λ = 0.0168 c/Δx; h/Δx = 2: 0.164).
  for (double h_ratio : {1.0, 1.2, 1.5, 2.0}) {
    for (bar::Boundary boundary : {bar::Boundary::ghost, bar::Boundary::paper}) {
      bar::Config cfg;
      cfg.n = 21, cfg.h_ratio = h_ratio, cfg.boundary = boundary;
      const bar::System S(cfg);
      const std::size_t N = cfg.n;
      double worst = 0;
      for (std::size_t I = 0; I + 1 < N; ++I)       // v unknowns
        for (std::size_t J = 1; J < N; ++J) {       // σ unknowns
          const double Hv = I == 0 ? 0.5 : 1, Hs = J == N - 1 ? 0.5 : 1;
          worst = std::max(worst, std::abs(Hv * entry(S.D_sigma, I, J) + Hs * entry(S.D_v, J, I)) * S.dx);
        }
      INFO(std::string(boundary == bar::Boundary::ghost ? "ghost" : "paper") << ", h/dx = " << h_ratio
           << ": max |H_v D_sigma + (H_sigma D_v)^T| dx = " << worst);
      if (boundary == bar::Boundary::ghost) CHECK(worst < 1e-12);
      else CHECK(worst > 0.1);
    }
  }
  // And the consequence in time: the paper's ends grow at h/Δx = 1.2, not at h/Δx = 1.
  bar::Config cfg;
  cfg.n = 51, cfg.modes = 0, cfg.boundary = bar::Boundary::paper, cfg.integrator = sph::Integrator::symplectic;
  cfg.t_end = 20 * cfg.L / bar::wave_speed(cfg);
  cfg.h_ratio = 1.2;
  CHECK_MESSAGE(bar::run(cfg).blew_up, "paper ends, h/dx = 1.2: expected growth within 20 transits");
  cfg.h_ratio = 1.0;
  CHECK_MESSAGE(!bar::run(cfg).blew_up, "paper ends, h/dx = 1: expected bounded (the 2-point end row)");
}

TEST_CASE("bar: the literal O(N^2) sums give the numbers of the operator built once; fd runs the same scene") {
  bar::Config cfg;
  cfg.n = 21, cfg.modes = 0;
  cfg.t_end = 3 * cfg.L / bar::wave_speed(cfg);
  for (bar::Boundary boundary : {bar::Boundary::ghost, bar::Boundary::paper}) {
    cfg.boundary = boundary, cfg.h_ratio = boundary == bar::Boundary::ghost ? 1.5 : 1.0;
    cfg.method = bar::Method::cspm;
    const bar::Result A = bar::run(cfg);
    cfg.method = bar::Method::literal;
    const bar::Result B = bar::run(cfg);
    REQUIRE(A.sigma.size() == B.sigma.size());
    double diff = 0;
    for (std::size_t k = 0; k < A.sigma.size(); ++k) diff = std::max(diff, std::abs(A.sigma[k] - B.sigma[k]));
    CHECK_MESSAGE(diff < 1e-12 * std::abs(cfg.p0), "max |cspm - literal| = " << diff << " Pa");
  }
  // h = Δx with mirror particles is the central difference: CSPM and fd are one scheme.
  cfg.boundary = bar::Boundary::ghost, cfg.h_ratio = 1.0, cfg.method = bar::Method::cspm;
  const bar::Result A = bar::run(cfg);
  cfg.method = bar::Method::fd;
  const bar::Result F = bar::run(cfg);
  double diff = 0;
  for (std::size_t k = 0; k < A.sigma.size(); ++k) diff = std::max(diff, std::abs(A.sigma[k] - F.sigma[k]));
  CHECK_MESSAGE(diff < 1e-9 * std::abs(cfg.p0), "h = dx: max |cspm - fd| = " << diff << " Pa");
}

TEST_CASE("bar: the L1 error at the probe falls as N grows") {
  double previous = 1e300;
  for (std::size_t n : {51, 101, 201}) {
    bar::Config cfg;  // the defaults: 150 µs, mid-bar, leapfrog, ghost, h = 1.2 Δx
    cfg.n = n, cfg.modes = 0;
    const bar::Result R = bar::run(cfg);
    INFO("N = " << n << ": relative L1 error " << R.l1 << " (previous " << previous << ")");
    CHECK_FALSE(R.blew_up);
    CHECK(R.l1 < 0.9 * previous);
    previous = R.l1;
  }
}

// ---- The rod: stability and accuracy --------------------------------------------------------

TEST_CASE("rod: with mirror particles the operator is symmetric in the cell weights, with Gershgorin discs in Re <= 0") {
  // H K symmetric (H = the cells, ½ at the insulated end) makes K similar to a symmetric matrix:
  // real eigenvalues; every Gershgorin disc in the left half-plane: none positive. So forward
  // Euler's limit is exactly Δt = 2/ρ(κK).
  for (rod::Case ends : {rod::Case::both_hot, rod::Case::insulated})
    for (double h_ratio : {1.0, 1.5, 2.0})
      for (sph::Weight weight : {sph::Weight::absgrad, sph::Weight::kernel}) {
        rod::Config cfg;
        cfg.n = 21, cfg.ends = ends, cfg.h_ratio = h_ratio, cfg.weight = weight;
        const rod::System S(cfg);
        const std::size_t N = cfg.n, last = ends == rod::Case::insulated ? N - 1 : N - 2;  // unknowns 1..last
        auto H = [&](std::size_t I) { return I == N - 1 ? 0.5 : 1.0; };
        double asym = 0, disc = -1e300, scale = 0;
        for (std::size_t I = 1; I <= last; ++I) {
          const std::vector<double> row = dense_row(S.D2, I, N);
          double off = 0;
          for (std::size_t J = 1; J <= last; ++J) {
            if (J != I) off += std::abs(row[J]);
            asym = std::max(asym, std::abs(H(I) * row[J] - H(J) * entry(S.D2, J, I)));
          }
          disc = std::max(disc, row[I] + off);
          scale = std::max(scale, std::abs(row[I]));
        }
        INFO(std::string(ends == rod::Case::insulated ? "insulated" : "both hot") << ", h/dx = " << h_ratio
             << (weight == sph::Weight::kernel ? ", kernel" : ", absgrad") << ": max |HK - (HK)^T| = " << asym
             << ", rightmost Gershgorin edge " << disc << " (diagonal scale " << scale << ")");
        CHECK(asym < 1e-12 * scale);
        CHECK(disc < 1e-12 * scale);
      }
}

TEST_CASE("rod: explicit Euler is bounded just below 2/rho(kappa D2) and grows just above it; leapfrog always grows") {
  rod::Config cfg;
  cfg.n = 51, cfg.times = {0.02};
  cfg.dt_factor = 0.98;
  const rod::Result below = rod::run(cfg);
  CHECK_MESSAGE(!below.blew_up, "dt = 0.98 x " << below.dt_stable << " s grew at step " << below.blowup_step);
  if (!below.blew_up) CHECK_MESSAGE(max_error(below) < 1e-9, "near steady state at t = 0.02 s, error " << max_error(below));
  cfg.dt_factor = 1.02;
  const rod::Result above = rod::run(cfg);
  CHECK_MESSAGE(above.blew_up, "dt = 1.02 x " << above.dt_stable << " s: expected growth");
  cfg.dt_factor = 0.1, cfg.integrator = sph::Integrator::leapfrog;
  const rod::Result richardson = rod::run(cfg);
  CHECK_MESSAGE(richardson.blew_up, "Richardson's leapfrog at 0.1 x the Euler limit: expected growth");
}

TEST_CASE("rod: output times are hit exactly") {
  rod::Config cfg;
  cfg.n = 11, cfg.times = {3.3e-4, 1e-4, 1.234567e-3};
  const rod::Result R = rod::run(cfg);
  REQUIRE(R.profiles.size() == 3);
  CHECK(R.profiles[0].t == 1e-4);
  CHECK(R.profiles[1].t == 3.3e-4);
  CHECK(R.profiles[2].t == 1.234567e-3);
}

TEST_CASE("rod: the largest error converges at order 2 with both ends hot and with mirror particles when insulated") {
  // Over N = 11 … 81 as a whole (log8 of the error ratio) and on the two finer refinements;
  // N = 11 -> 21 alone is pre-asymptotic (order 1.5): at the first output time, t = 1e-4 s,
  // the front 2√(κt) = 0.02 m is only two spacings wide at N = 11.
  for (rod::Case ends : {rod::Case::both_hot, rod::Case::insulated}) {
    const Refinement R = heat_errors(ends, rod::Boundary::ghost);
    INFO(std::string(ends == rod::Case::both_hot ? "both ends hot" : "insulated") << ", ghost (default):" << R.table);
    CHECK(order(R.e[0], R.e[3]) / 3 >= 1.8);
    CHECK(order(R.e[1], R.e[2]) >= 1.8);
    CHECK(order(R.e[2], R.e[3]) >= 1.8);
  }
  // The paper's one-sided ends with both ends hot: the same (measured 1.6, 2.2, 2.0; 1.94 overall).
  const Refinement R = heat_errors(rod::Case::both_hot, rod::Boundary::paper);
  INFO("both ends hot, paper:" << R.table);
  CHECK(order(R.e[0], R.e[3]) / 3 >= 1.8);
  CHECK(order(R.e[1], R.e[2]) >= 1.8);
  CHECK(order(R.e[2], R.e[3]) >= 1.8);
}

TEST_CASE("rod: the paper's one-sided insulated end converges at order 1 only") {
  // Taylor: one particle in from the insulated end the support 2h reaches past x = L, so Eq. 10's
  // T_x there keeps the term ½ T_xx Σ r² W Δx / Σ r W Δx = O(h); Eq. 12 multiplies it by
  // Σ r S Δx / (½ Σ r² S Δx) = O(1/h): an O(1) error in T_xx on a fixed number of rows next to
  // the end (relative error 0.19 at h = 1.2 Δx, 0.35 at 1.5 Δx, the same at every N). The end
  // row itself (the slope datum in Eq. 12) is fine. Near a hot (Dirichlet) end such an O(1)
  // error on O(1) rows costs only O(Δx²) — the solution is pinned there, the discrete Green's
  // function is O(Δx) on those rows — which is why the both-hot paper case still converges at 2.
  // Near an insulated end nothing pins the solution: the Green's function is O(1) there, and
  // O(1) × (layer width 2h = O(Δx)) leaves an O(Δx) error everywhere: order 1.
  // Measured: largest error 2.09e-2, 1.06e-2, 5.37e-3 at N = 21, 41, 81: orders 0.97 and 0.99
  // (N = 11 -> 21 is dominated by the steep front at t = 1e-4 s: 1.5).
  const Refinement R = heat_errors(rod::Case::insulated, rod::Boundary::paper);
  INFO("insulated, paper:" << R.table);
  for (std::size_t k : {1, 2}) {
    CHECK(order(R.e[k], R.e[k + 1]) >= 0.85);
    CHECK(order(R.e[k], R.e[k + 1]) <= 1.15);
  }
}

TEST_CASE("rod: the literal O(N^2) sums give the numbers of the operator built once") {
  for (rod::Case ends : {rod::Case::both_hot, rod::Case::insulated})
    for (rod::Boundary boundary : {rod::Boundary::ghost, rod::Boundary::paper}) {
      rod::Config cfg;
      cfg.n = 21, cfg.ends = ends, cfg.boundary = boundary, cfg.times = {1e-3};
      const rod::Result A = rod::run(cfg);
      cfg.method = rod::Method::literal;
      const rod::Result B = rod::run(cfg);
      double diff = 0;
      for (std::size_t I = 0; I < cfg.n; ++I) diff = std::max(diff, std::abs(A.profiles[0].T[I] - B.profiles[0].T[I]));
      CHECK_MESSAGE(diff < 1e-12, "max |cspm - literal| = " << diff);
    }
}
