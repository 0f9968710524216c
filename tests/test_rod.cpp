// test_rod.cpp — heat conduction in the rod (Sec. 5.2, examples/scenes/rod.hpp): the exact solution on
// its own, T_,xx as the scene assembles it (rod::second_derivative, rod::System::K), its
// symmetrisability and real negative spectrum with mirrors, forward Euler's limit by hand and
// around the predicted one, convergence orders, and the extremes (h/Δx just above ½, 2h = L,
// n = 3, n = 10⁵). Expected values: exact solutions, hand computations, properties.
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "examples/scenes/rod.hpp"
#include "sph.hpp"
#include "helpers.hpp"

using namespace helpers;

namespace {
double max_error(const rod::Result& R) {
  double e = 0;
  for (const rod::Profile& P : R.profiles) keep_max(e, P.max_error);
  return e;
}
double log2ratio(double coarse, double fine) { return std::log2(coarse / fine); }
// The largest error (default output times) at N = 11, 21, 41, 81, with the observed orders.
struct Refinement {
  std::vector<double> e;
  std::string table;
};
Refinement heat_errors(rod::Case ends, rod::Boundary boundary) {
  Refinement R;
  for (std::size_t n : {11, 21, 41, 81}) {
    rod::Config cfg;
    cfg.n = n;
    cfg.ends = ends;
    cfg.boundary = boundary;
    const rod::Result run = rod::run(cfg);
    REQUIRE_FALSE(run.blew_up);
    R.e.push_back(max_error(run));
    R.table += "\n  N = " + std::to_string(n) + ": max error " + std::to_string(R.e.back());
    if (R.e.size() > 1) R.table += ", order " + std::to_string(log2ratio(R.e[R.e.size() - 2], R.e.back()));
  }
  return R;
}
}  // namespace

TEST_CASE("rod: the exact solution meets its initial state, its boundary values and its steady state; its two series agree") {
  rod::Config cfg;
  const double L = cfg.L;
  for (rod::Case ends : {rod::Case::both_hot, rod::Case::insulated}) {
    cfg.ends = ends;
    const bool hot = ends == rod::Case::both_hot;
    INFO(std::string(hot ? "both ends hot" : "insulated at x = L"));
    for (double x : {0.01, 0.05, 0.09}) CHECK(std::abs(rod::T_exact(cfg, x, 1e-7)) < 1e-12);  // front 2√(κt) ≈ 6e-4 m
    for (double t : {1e-5, 1e-3, 1e-2}) {
      CHECK(rod::T_exact(cfg, 0, t) == doctest::Approx(1).epsilon(1e-12));
      if (hot) {
        CHECK(rod::T_exact(cfg, L, t) == doctest::Approx(1).epsilon(1e-12));
      } else {  // T_x(L) = 0: a centred difference across the symmetry plane of the 2L rod
        const double d = 1e-4 * L;
        CHECK(std::abs((rod::hot_ends(L + d, t, 2 * L, cfg.kappa) - rod::hot_ends(L - d, t, 2 * L, cfg.kappa)) / (2 * d)) < 1e-8);
      }
    }
    for (double x : {0.02, 0.05, 0.1}) CHECK(rod::T_exact(cfg, x, 1.0) == doctest::Approx(1).epsilon(1e-12));
  }
  for (double t : {1e-6, 1e-5, 1e-4}) {
    double diff = 0;
    for (int i = 0; i <= 20; ++i)
      keep_max(diff, std::abs(rod::hot_ends_fourier(L * i / 20, t, L, 1) - rod::hot_ends_images(L * i / 20, t, L, 1)));
    CHECK_MESSAGE(diff < 1e-12, "t = " << t << ": |Fourier - erfc images| = " << diff);
  }
}

TEST_CASE("rod: with mirrors H K is symmetric (H the cells) with Gershgorin discs in Re <= 0, every kernel and weight") {
  // H K symmetric makes K similar to a symmetric matrix: real eigenvalues; every disc in the left
  // half-plane: none positive. So forward Euler's limit is exactly Δt = 2/ρ(κK).
  for (const sph::Kernel* K : sph::kernels())
    for (rod::Case ends : {rod::Case::both_hot, rod::Case::insulated})
      for (double h_ratio : {1.0, 1.5, 2.0})
        for (sph::Weight weight : {sph::Weight::absgrad, sph::Weight::kernel}) {
          rod::Config cfg;
          cfg.n = 21;
          cfg.ends = ends;
          cfg.h_ratio = h_ratio;
          cfg.weight = weight;
          cfg.kernel = *K;
          const rod::System S(cfg);
          const std::size_t N = cfg.n, last = ends == rod::Case::insulated ? N - 1 : N - 2;  // unknowns 1..last
          const Vec H = sph::Particles(S.x, 1.0).dx;
          double asym = 0, disc = -1e300, scale = 0;
          for (std::size_t I = 1; I <= last; ++I) {
            double off = 0;
            for (std::size_t J = 1; J <= last; ++J) {
              if (J != I) off += std::abs(entry(S.K, I, J));
              keep_max(asym, std::abs(H[I] * entry(S.K, I, J) - H[J] * entry(S.K, J, I)) / H[I]);
            }
            disc = std::max(disc, entry(S.K, I, I) + off);
            keep_max(scale, std::abs(entry(S.K, I, I)));
          }
          INFO(std::string(K->name) << std::string(ends == rod::Case::insulated ? ", insulated" : ", both hot") << ", h/dx = "
               << h_ratio << std::string(weight == sph::Weight::kernel ? ", kernel" : ", absgrad") << ": max |HK - (HK)^T|/H = " << asym
               << ", rightmost Gershgorin edge " << disc << " (diagonal scale " << scale << ") " << helpers::cut_hint);
          CHECK(asym < 1e-12 * scale);
          CHECK(disc < 1e-12 * scale);
        }
}

TEST_CASE("rod: explicit Euler is bounded just below 2/rho(kappa D2) and grows just above it; leapfrog always grows") {
  rod::Config cfg;
  cfg.n = 51;
  cfg.times = {0.02};
  cfg.dt_factor = 0.98;
  const rod::Result below = rod::run(cfg);
  CHECK_MESSAGE(!below.blew_up, "dt = 0.98 x " << below.dt_stable << " s grew at step " << below.blowup_step);
  if (!below.blew_up) CHECK_MESSAGE(max_error(below) < 1e-9, "near steady state at t = 0.02 s, error " << max_error(below));
  cfg.dt_factor = 1.02;
  CHECK(rod::run(cfg).blew_up);
  cfg.dt_factor = 0.1;
  cfg.integrator = sph::Integrator::leapfrog;
  CHECK_MESSAGE(rod::run(cfg).blew_up, "Richardson's leapfrog at 0.1 x the Euler limit: expected growth");
  CHECK(rod::blowup_cause(cfg).find("leapfrog") != std::string::npos);
}

TEST_CASE("rod: output times are hit exactly") {
  rod::Config cfg;
  cfg.n = 11;
  cfg.times = {3.3e-4, 1e-4, 1.234567e-3};
  const rod::Result R = rod::run(cfg);
  REQUIRE(R.profiles.size() == 3);
  CHECK(R.profiles[0].t == 1e-4);
  CHECK(R.profiles[1].t == 3.3e-4);
  CHECK(R.profiles[2].t == 1.234567e-3);
}

TEST_CASE("rod: the largest error converges at order 2 with mirrors, and with the paper's ends when both are hot") {
  // Over N = 11 … 81 as a whole and on the two finer refinements; N = 11 → 21 alone is
  // pre-asymptotic (the front 2√(κt) at t = 1e-4 s is two spacings wide at N = 11).
  for (rod::Case ends : {rod::Case::both_hot, rod::Case::insulated}) {
    const Refinement R = heat_errors(ends, rod::Boundary::ghost);
    INFO(std::string(ends == rod::Case::both_hot ? "both ends hot" : "insulated") << ", ghost:" << R.table);
    CHECK(log2ratio(R.e[0], R.e[3]) / 3 >= 1.8);
    CHECK(log2ratio(R.e[1], R.e[2]) >= 1.8);
    CHECK(log2ratio(R.e[2], R.e[3]) >= 1.8);
  }
  const Refinement R = heat_errors(rod::Case::both_hot, rod::Boundary::paper);
  INFO("both ends hot, paper:" << R.table);
  CHECK(log2ratio(R.e[0], R.e[3]) / 3 >= 1.8);
  CHECK(log2ratio(R.e[1], R.e[2]) >= 1.8);
  CHECK(log2ratio(R.e[2], R.e[3]) >= 1.8);
}

TEST_CASE("rod: the paper's one-sided insulated end converges at order 1 only") {
  // One particle in from the insulated end the support reaches past x = L: Eq. 10's T_x keeps
  // ½ T_xx Σ r² W Δx / Σ r W Δx = O(h), and Eq. 12 multiplies it by B/(C/2) = O(1/h): an O(1)
  // error on a fixed number of rows. Nothing pins the solution there (unlike a hot end), so the
  // O(1) error over a layer 2h = O(Δx) wide leaves O(Δx) everywhere: order 1.
  const Refinement R = heat_errors(rod::Case::insulated, rod::Boundary::paper);
  INFO("insulated, paper:" << R.table);
  for (std::size_t k : {1, 2}) {
    CHECK(log2ratio(R.e[k], R.e[k + 1]) >= 0.85);
    CHECK(log2ratio(R.e[k], R.e[k + 1]) <= 1.15);
  }
}

TEST_CASE("rod, h = dx: the limit kappa dt/dx^2 = 1/(2 cos^2(pi/2(N-1))) by hand; power iteration errs high by < 5e-3") {
  // h = Δx with mirrors, both hot: the Dirichlet 3-point Laplacian, eigenvalues
  // −(4/Δx²) sin²(mπ/2(N − 1)), m = 1..N − 2.
  for (std::size_t n : {21, 41}) {
    rod::Config r;
    r.n = n;
    r.h_ratio = 1;
    const double D = rod::dt_stable(r) * r.kappa / std::pow(rod::spacing(r), 2);
    const double exact = 0.5 / std::pow(std::cos(pi / (2 * double(n - 1))), 2);
    INFO("N = " << n << ": predicted " << D << ", exact " << exact);
    CHECK(D >= exact * (1 - 1e-9));
    CHECK(D / exact - 1 < 5e-3);
  }
}

TEST_CASE("rod, h/dx just above 1/2: the (1, -2, 1)/dx^2 rows of h = dx; at 1/2 the documented error") {
  // With 2h = (1 + 2e-6)Δx each particle sees x_{I±1} only, at s = 2 − 4e-6; Eq. 12 is a ratio of
  // such weights and leaves (u_{I−1} − 2u_I + u_{I+1})/Δx². Not to the last digit: the weights go
  // as (2 − s)³, so the positions' round-off (~3e-15 Δx) enters magnified by 3/(2 − s): 1e-8.
  rod::Config r;
  r.n = 21;
  r.h_ratio = 0.5 + 1e-6;
  r.times = {1e-3};
  const rod::System S(r);
  const double dx = rod::spacing(r);
  double d = 0;
  for (std::size_t I = 1; I + 1 < r.n; ++I)
    for (std::size_t J = 0; J < r.n; ++J) {
      const double expected = J == I ? -2 : (J + 1 == I || J == I + 1) ? 1 : 0;
      keep_max(d, std::abs(entry(S.K, I, J) * dx * dx / r.kappa - expected));
    }
  CHECK_MESSAGE(d < 1e-8, "max |D2 dx^2 - (1, -2, 1)| = " << d);
  const rod::Result T = rod::run(r);
  r.h_ratio = 1;
  const rod::Result T1 = rod::run(r);
  REQUIRE(T.profiles.size() == 1);
  REQUIRE(T1.profiles.size() == 1);
  CHECK(max_abs_diff(T.profiles[0].T, T1.profiles[0].T) < 1e-8);
  for (rod::Boundary boundary : {rod::Boundary::ghost, rod::Boundary::paper}) {
    r.h_ratio = 0.5;
    r.boundary = boundary;
    CHECK_THROWS_WITH_AS(rod::System{r}, doctest::Contains("Eq. 12 needs 1; use a larger h"), std::invalid_argument);
  }
}

TEST_CASE("rod, 2h = L with mirrors and h = L with the paper's ends: bounded and at the steady state T = 1 at t = 10 s") {
  for (rod::Boundary boundary : {rod::Boundary::ghost, rod::Boundary::paper})
    for (rod::Case ends : {rod::Case::both_hot, rod::Case::insulated}) {
      rod::Config r;
      r.n = 11;
      r.h_ratio = boundary == rod::Boundary::ghost ? 5 : 10;
      r.boundary = boundary;
      r.ends = ends;
      r.times = {0.02, 10};
      const rod::Result T = rod::run(r);
      INFO(std::string(boundary == rod::Boundary::ghost ? "ghost" : "paper") << std::string(ends == rod::Case::both_hot ? ", both hot" : ", insulated"));
      REQUIRE_FALSE(T.blew_up);
      REQUIRE(T.profiles.size() == 2);
      CHECK(std::isfinite(T.dt_stable));
      CHECK(all_finite(T.profiles[0].T));
      CHECK_MESSAGE(T.profiles[1].max_error < 1e-9, "t = 10 s: max |T - 1| = " << T.profiles[1].max_error);
    }
  rod::Config r;
  r.n = 11;
  r.h_ratio = 10;  // 2h = 2L with mirrors: one reflection cannot cover it
  CHECK_THROWS_WITH_AS(rod::System{r}, doctest::Contains("its mirrors cannot cover it"), std::invalid_argument);
}

TEST_CASE("rod, n = 3: one unknown, dt = dx^2 by hand; Euler lands on the steady state at half of it and grows past 10 at step 57 above it") {
  // Both hot, h = Δx: Ṫ_2 = (T_1 − 2T_2 + T_3)/Δx², λ = −2/Δx², Δt_stable = Δx². Forward Euler from
  // T_2 = 0: T_2^k = 1 − (1 − 2f)^k at Δt = f·2/|λ|: f = 1/2 lands on 1 in one step; f = 1.02 gives
  // 1 + 1.04^k for odd k, first past 10 at k = 57 (1.04^57 = 9.35); f = 0.98 decays like 0.96^k.
  rod::Config r;
  r.n = 3;
  r.times = {1};
  r.h_ratio = 1;
  const double dx2 = rod::spacing(r) * rod::spacing(r);
  CHECK(rod::dt_stable(r) / dx2 == doctest::Approx(1).epsilon(1e-12));
  r.dt_factor = 0.5;
  const rod::Result half = rod::run(r);
  REQUIRE(half.profiles.size() == 1);
  CHECK(half.profiles[0].T[1] == doctest::Approx(1).epsilon(1e-14));
  r.dt_factor = 1.02;
  const rod::Result above = rod::run(r);
  CHECK(above.blew_up);
  CHECK(above.blowup_step == 57);
  r.dt_factor = 0.98;
  const rod::Result below = rod::run(r);
  REQUIRE_FALSE(below.blew_up);
  CHECK(std::abs(below.profiles[0].T[1] - 1) <= std::pow(0.96, double(below.steps - 1)) * (1 + 1e-9));
  r.h_ratio = 1.5;  // 2h = 3Δx is longer than the rod
  CHECK_THROWS_WITH_AS(rod::dt_stable(r), doctest::Contains("its mirrors cannot cover it"), std::invalid_argument);
}

TEST_CASE("rod with mirrors: where the off-diagonal entries of kappa T_xx turn negative, as docs/stability.md and rod.hpp quote") {
  // Non-negative off-diagonal entries (with row sums ≤ 0) put Gershgorin's discs in the left
  // half-plane. The documents say they hold up to h/Δx = 3.00 (cubic spline), 2.50 (quintic)
  // and 2.85 (Wendland C2), and fail from the next step of 0.05 on (n = 101, both ends hot).
  const auto most_negative = [](const sph::Kernel& K, double h_ratio) {  // relative to max |K_II|
    rod::Config r;
    r.n = 101;
    r.h_ratio = h_ratio;
    r.kernel = K;
    const rod::System S(r);
    double diag = 0, negative = 0;
    for (std::size_t I = 1; I + 1 < r.n; ++I)
      for (std::size_t J = S.K.first[I]; J < S.K.first[I] + S.K.width; ++J)
        if (J == I) keep_max(diag, std::abs(entry(S.K, I, J)));
        else negative = std::min(negative, entry(S.K, I, J));
    return negative / diag;
  };
  for (const auto& [K, first] : {std::pair{&sph::cubic, 3.05}, std::pair{&sph::quintic, 2.55},
                                 std::pair{&sph::wendland_c2, 2.90}}) {
    CAPTURE(std::string(K->name));
    CHECK(most_negative(*K, first - 0.05) >= -1e-12);  // round-off: the cubic's at 3.00 is −2e-17
    CHECK(most_negative(*K, first) < -1e-4);
  }
}

TEST_CASE("rod, n = 10^5: the system builds; five Euler steps keep 0 <= T <= 1 (maximum principle) and the stencil's reach") {
  // h = 1.4Δx, both hot. If every off-diagonal entry and boundary weight of κD2 is ≥ 0, forward
  // Euler at Δt ≤ 1/max|K_II| is a convex combination of the old values and T_hot: 0 ≤ T ≤ 1. Each
  // row reaches 2 particles (2h = 2.8Δx): after 5 steps T_I = 0 for 10 < I < N − 11.
  const std::size_t n = 100000;
  rod::Config r;
  r.n = n;
  r.h_ratio = 1.4;
  const rod::System S(r);
  double diag = 0, negative = 0;
  for (std::size_t I = 1; I + 1 < n; ++I) {
    for (std::size_t J = S.K.first[I]; J < S.K.first[I] + S.K.width; ++J)
      if (J == I) keep_max(diag, std::abs(entry(S.K, I, J)));
      else negative = std::min(negative, entry(S.K, I, J));
    negative = std::min({negative, boundary_left(S.K, I), boundary_right(S.K, I)});
  }
  REQUIRE_MESSAGE(negative >= 0, "most negative off-diagonal entry or boundary weight: " << negative);
  const sph::OneField G = S.field();
  Vec T(n, 0), T_prev;
  S.fix(T);
  for (int k = 0; k < 5; ++k) sph::step(sph::Integrator::euler, G, k / diag, 1 / diag, T, T_prev);
  double lo = 1, hi = 0, beyond = 0;
  for (std::size_t I = 0; I < n; ++I) {
    lo = std::min(lo, T[I]);
    hi = std::max(hi, T[I]);
    if (I > 10 && I + 11 < n) keep_max(beyond, std::abs(T[I]));
  }
  CHECK(all_finite(T));
  CHECK(lo >= 0);
  CHECK(hi <= 1);
  CHECK(T[10] > 0);
  CHECK(beyond == 0);
}
