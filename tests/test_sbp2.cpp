// test_sbp2.cpp — methods::sbp2, the summation-by-parts first derivative exact for quadratics on
// any layout (examples/operators/sbp.hpp), and the scenes closed with it.
//
// What is checked, and where the expected values come from:
//   1. exactness: D·1 = 0, D x = 1, D x² = 2x at every particle, ends included, on uniform, graded
//      and jittered layouts (jitter up to 0.49), several n, every kernel, to the round-off of each
//      row's terms (the property sbp2 is built for; sbp misses the last one by O(1));
//   2. the SBP identities Q + Qᵀ = B, Q·1 = 0, H > 0, and their consequence that H is a quadrature
//      exact for cubics, Σ H_I x_I^k = (b^{k+1} − a^{k+1})/(k + 1), k ≤ 3 (from vᵀ(Q + Qᵀ)w = vᵀBw
//      with v, w ∈ {1, x, x²}: Hicken, Del Rey Fernández and Zingg 2016) — a check by integration,
//      not by the construction's own equations;
//   3. the blocked solve of a long layout equals the one-piece solve (to the solve's rounding);
//   4. an h too small for three neighbours a side is refused with the smallest h/dx that works,
//      computed here from the layout (max_I (x_{I+3} − x_I)/κ) and shown to work;
//   5. no light particle: H_I ≥ 0.6 Δx_I over jitter 0 … 0.49, 24 seeds, every kernel (the issue
//      asks ≥ 0.5; measured 0.72 at n = 501 by sbp_sweep);
//   6. the bar with sbp2 and the strong end values is skew-adjoint in its energy norm (every
//      eigenvalue imaginary), and runs of 20 transits stay bounded on the roughest layouts;
//   7. accuracy against exact solutions: Fig. 2's 100 sin x at order 2.0 ± 0.25 in the worst case
//      over seeds (one layout alone is erratic, docs/findings.md says why); Fig. 4 with the smooth
//      pulse against the method of images: L1 ≤ 0.003 at n = 501, jitter 0.45, order ≥ 1.8 from
//      n = 126 to 1001; the rod of Fig. 5 at jitter 0.3 converging at about second order;
//   8. sbp2 twice (the rod): H·(D Z D) symmetric and non-positive on the unknowns, so ½ TᵀHT
//      never grows (checked on a forward-Euler run too).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>
#include <string>
#include <vector>

#include "examples/scenes/bar.hpp"
#include "examples/operators/layout.hpp"
#include "examples/operators/spectral.hpp"
#include "examples/operators/by_name.hpp"
#include "examples/scenes/rod.hpp"
#include "helpers.hpp"
#include "sph.hpp"

namespace {

using helpers::eps;
using helpers::row_scale;
using sph::Vec;
const double pi = 3.14159265358979323846;

std::vector<helpers::Layout> rough_layouts(double a, double b, std::size_t n) {
  std::vector<helpers::Layout> L = helpers::layouts(a, b, n);  // uniform, graded, jitter 0.45 (4 seeds)
  for (unsigned seed : {1u, 9u}) L.push_back({"jitter 0.49 seed " + std::to_string(seed), sph::jittered_layout(a, b, n, 0.49, seed)});
  L.push_back({"jitter 0.2 seed 5", sph::jittered_layout(a, b, n, 0.2, 5)});
  return L;
}
double h_for(const sph::Kernel& K, const Vec& x) { return methods::sbp2_h_ratio(K) * sph::mean_spacing(x); }

}  // namespace

TEST_CASE("sbp2: D 1 = 0, D x = 1 and D x^2 = 2x at every particle, ends included, every kernel and layout") {
  for (const sph::Kernel* K : sph::kernels())
    for (double stretch : {1.0, 1.4})  // the studies' h, and a wider support
      for (std::size_t n : {21, 51, 201})
        for (const helpers::Layout& L : rough_layouts(1, 3, n)) {
          CAPTURE(std::string(K->name)); CAPTURE(stretch); CAPTURE(n); CAPTURE(L.name);
          const sph::Particles P(L.x, stretch * h_for(*K, L.x), *K);
          const sph::Operator D = methods::sbp2_dx(P);
          const Vec one(n, 1.0), x = P.x, x2 = helpers::sample(P.x, [](double s) { return s * s; });
          const Vec d1 = D.apply(one), dx = D.apply(x), dx2 = D.apply(x2);
          double worst = 0;  // in units of ε times the row's terms
          for (std::size_t I = 0; I < n; ++I) {
            worst = std::max(worst, std::abs(d1[I]) / (eps * row_scale(D, I, one)));
            worst = std::max(worst, std::abs(dx[I] - 1) / (eps * row_scale(D, I, x)));
            worst = std::max(worst, std::abs(dx2[I] - 2 * x[I]) / (eps * row_scale(D, I, x2)));
          }
          CHECK(worst <= 5000);  // the multipliers hold the constraint to ~10⁻¹³ of its terms
        }
  // The control: sbp (degree one, its quadratic term only weighed) misses x² by far more.
  const Vec x = sph::jittered_layout(1, 3, 51, 0.45, 1);
  const sph::Particles P(x, 1.5 * sph::mean_spacing(x));
  const Vec d = methods::sbp_dx(P).apply(helpers::sample(x, [](double s) { return s * s; }));
  double miss = 0;
  for (std::size_t I = 0; I < x.size(); ++I) miss = std::max(miss, std::abs(d[I] - 2 * x[I]));
  CHECK(miss > 0.01);  // measured 0.03 at the left end
}

TEST_CASE("sbp2: Q + Q^T = B, Q 1 = 0, H > 0, and H integrates cubics exactly") {
  for (const sph::Kernel* K : sph::kernels())
    for (const helpers::Layout& L : rough_layouts(0.5, 2, 41)) {
      CAPTURE(std::string(K->name)); CAPTURE(L.name);
      const sph::Particles P(L.x, h_for(*K, L.x), *K);
      const methods::SBP S = methods::sbp2(P);
      const std::size_t N = P.size();
      double qmax = 0, sym = 0, rows = 0;
      for (std::size_t I = 0; I < N; ++I) {
        double r = 0;
        for (std::size_t J = 0; J < N; ++J) {
          const double Q = S.H[I] * helpers::entry(S.D, I, J), QT = S.H[J] * helpers::entry(S.D, J, I);
          const double B = I != J ? 0 : I == 0 ? -1 : I == N - 1 ? 1 : 0;
          qmax = std::max(qmax, std::abs(Q));
          sym = std::max(sym, std::abs(Q + QT - B));
          r += Q;
        }
        rows = std::max(rows, std::abs(r));
        CHECK(S.H[I] > 0);
      }
      CHECK(sym <= 64 * eps * qmax);
      CHECK(rows <= 64 * eps * qmax);
      const double a = P.x.front(), b = P.x.back();
      for (int k = 0; k <= 3; ++k) {
        double sum = 0;
        for (std::size_t I = 0; I < N; ++I) sum += S.H[I] * std::pow(P.x[I], k);
        const double exact = (std::pow(b, k + 1) - std::pow(a, k + 1)) / (k + 1);
        CHECK(std::abs(sum - exact) <= 1e-11 * exact);
      }
    }
}

TEST_CASE("sbp2 on a long layout: the blocked solve equals the one-piece solve, exact at the seams") {
  // n = 20001: more than twice a block (4096) and its margins, so solved in blocks. Each block's
  // solve reproduces the one-piece one only to ~10⁻¹⁰ (an ill-conditioned least-squares
  // problem), so the constraints at a seam mix two solves: without the seam repair these
  // layouts were refused (second moment up to 2e-10 of the terms, an independent audit's cases).
  struct Case { const sph::Kernel* K; double h_ratio, jitter; unsigned seed; };
  for (const Case& c : {Case{&sph::cubic, 2.5, 0.45, 4}, Case{&sph::wendland_c2, 2.5, 0.49, 39}, Case{&sph::cubic, 4, 0.49, 39}}) {
    CAPTURE(std::string(c.K->name)); CAPTURE(c.h_ratio); CAPTURE(c.seed);
    const std::size_t n = 20001;
    const Vec x = sph::jittered_layout(0, 1, n, c.jitter, c.seed);
    const double dx = sph::mean_spacing(x);
    const sph::Particles P(x, c.h_ratio * dx, *c.K);
    const methods::SBP blocked = methods::sbp2(P);
    const methods::SBP whole = methods::sbp_build(P, methods::Weights2{}, 2, n);
    REQUIRE(blocked.D.width == whole.D.width);
    double diff = 0;
    for (std::size_t i = 0; i < whole.D.c.size(); ++i) diff = std::max(diff, std::abs(blocked.D.c[i] - whole.D.c[i]) * dx);
    INFO("max |D_blocked - D_whole| dx = " << diff);
    CHECK(diff <= 1e-7);  // measured 3e-10 (h = 2.5) to 3e-9 (h = 4); a wrong seam is O(1)
    const Vec x2 = helpers::sample(x, [](double s) { return s * s; }), d = blocked.D.apply(x2);
    double worst = 0;
    for (std::size_t I = 0; I < n; ++I) worst = std::max(worst, std::abs(d[I] - 2 * x[I]) / (eps * row_scale(blocked.D, I, x2)));
    CHECK(worst <= 5000);
  }
}

namespace {
// The rows within three supports of a seam (every core-th particle) of an operator S on P: the
// worst of the moments about x_I, Σ_J D_IJ (x_J − x_I)^k for k = 0, 1, 2 against 0, 1, 0, in ε
// times the sum of their terms' sizes (about x_I, not 0: D x² − 2x measured against D's terms on
// x² would hide a miss 10⁵ times as large), and of Q + Qᵀ − B (Q = H D) in ε times the largest
// |Q| there.
struct SeamRows { double exact = 0, sbp = 0; };
SeamRows seam_rows(const methods::SBP& S, const sph::Particles& P, std::size_t core) {
  const std::size_t N = P.size(), reach = std::size_t(3 * P.support() / sph::mean_spacing(P.x));
  const sph::Operator& D = S.D;
  SeamRows r;
  double qmax = 0;
  for (std::size_t c0 = core; c0 < N; c0 += core)
    for (std::size_t I = c0 - reach; I < std::min(N, c0 + reach); ++I) {
      double m[3] = {0, -1, 0}, size[3] = {0, 0, 0};
      for (std::size_t J = D.first[I]; J < D.first[I] + D.width; ++J) {
        const double c = helpers::entry(D, I, J), d = P.x[J] - P.x[I], t[3] = {c, c * d, c * d * d};
        for (int k = 0; k < 3; ++k) m[k] += t[k], size[k] += std::abs(t[k]);
        const double Q = S.H[I] * c, QT = S.H[J] * helpers::entry(D, J, I);
        const double B = I != J ? 0 : I == 0 ? -1.0 : I == N - 1 ? 1.0 : 0;
        qmax = std::max(qmax, std::abs(Q));
        r.sbp = std::max(r.sbp, std::abs(Q + QT - B));
      }
      for (int k = 0; k < 3; ++k) r.exact = std::max(r.exact, std::abs(m[k]) / (eps * size[k]));
    }
  r.sbp /= eps * qmax;
  return r;
}
}  // namespace

TEST_CASE("sbp2 across a seam accepts what one block accepts, as exact and SBP there as the one-block build") {
  // A block of 1024 (sbp_build's core) at n = 4001: three seams, where the default (4096) needs
  // n = 20000 for one. Just past a seam a nearest pair is the right block's ½ minus the skipping
  // pairs it solved itself, while the skipping pairs from left of the seam are the left block's:
  // the flux F there missed ½ by the two solves' difference (10⁻⁸ on the uniform layout at
  // h = 6 dx, 10⁻¹¹ at h = 2.5 dx). Step 3 put that miss back on the nearest pairs after the seam's
  // G had been met, which broke G by as much, and the seam was refused as not exact for quadratics
  // (second moment 1.6e-10 of the terms on the uniform layout at h = 6 dx, as fig4 --n 20000 was),
  // or, jittered, accepted 10³ to 10⁵ ε from exact. The seeds were never tuned on.
  struct Case { double h_ratio, jitter; unsigned seed; };
  const std::size_t n = 4001, core = 1024;
  for (const Case& c : {Case{6, 0, 0}, Case{4, 0.3, 1013}, Case{2.5, 0.45, 44711}, Case{2.5, 0.49, 7177}}) {
    CAPTURE(c.h_ratio); CAPTURE(c.jitter); CAPTURE(c.seed);
    const Vec x = c.jitter > 0 ? sph::jittered_layout(0, 1, n, c.jitter, c.seed) : sph::uniform_layout(0, 1, n);
    const double dx = sph::mean_spacing(x);
    const sph::Particles P(x, c.h_ratio * dx);
    const methods::SBP whole = methods::sbp_build(P, methods::Weights2{}, 2, n);
    methods::SBP blocked;
    CHECK_NOTHROW(blocked = methods::sbp_build(P, methods::Weights2{}, 2, core));
    if (blocked.H.empty()) continue;  // refused (said above); the next case
    const SeamRows b = seam_rows(blocked, P, core), w = seam_rows(whole, P, core);
    INFO("seam rows: exactness " << b.exact << " eps (one block " << w.exact << "), Q + Q^T - B " << b.sbp << " eps (" << w.sbp << ")");
    CHECK(b.exact <= 100);  // a few ε of the terms, as the one-block build (measured 4 to 7.4; one block 4.3 to 6.7)
    CHECK(b.sbp <= 64);      // (measured 0.3 to 1.7 in both)
    double diff = 0;
    for (std::size_t i = 0; i < whole.D.c.size(); ++i) diff = std::max(diff, std::abs(blocked.D.c[i] - whole.D.c[i]) * dx);
    INFO("max |D_blocked - D_whole| dx = " << diff);
    CHECK(diff <= 1e-7);  // the one-piece solve's own reproducibility: measured 3.5e-10 (h = 2.5) to 2.0e-8 (h = 6)
  }
}

TEST_CASE("sbp2 says what it cannot build: fewer than 5 particles, a layout too irregular for it") {
  const Vec x = sph::uniform_layout(0, 1, 4);
  CHECK_THROWS_WITH_AS(methods::sbp2(sph::Particles(x, 3 * sph::mean_spacing(x))),
                       doctest::Contains("at least 5 particles"), std::invalid_argument);
  Vec y = sph::uniform_layout(0, 1, 101);
  y[1] = y[0] + 1e-3 * sph::mean_spacing(y);  // a first gap a thousandth of the others
  CHECK_THROWS_WITH_AS(methods::sbp2(sph::Particles(y, 2.5 * sph::mean_spacing(y))),
                       doctest::Contains("sbp2: "), std::invalid_argument);
  CHECK_NOTHROW(methods::sbp(sph::Particles(y, 2.5 * sph::mean_spacing(y))));  // the remedy it names
}

TEST_CASE("sbp2 refuses an h without three neighbours on each side, naming the smallest h/dx that works") {
  for (const sph::Kernel* K : sph::kernels())
    for (double jitter : {0.0, 0.3, 0.49}) {
      CAPTURE(std::string(K->name)); CAPTURE(jitter);
      const Vec x = jitter > 0 ? sph::jittered_layout(0, 1, 101, jitter, 2) : sph::uniform_layout(0, 1, 101);
      const double dx = sph::mean_spacing(x);
      double span = 0;  // the widest three consecutive gaps: the support must be longer
      for (std::size_t I = 0; I + 3 < x.size(); ++I) span = std::max(span, x[I + 3] - x[I]);
      const double need = span / (K->support * dx);
      std::string what;
      try {
        methods::sbp2(sph::Particles(x, 0.999 * need * dx, *K));
      } catch (const std::invalid_argument& e) {
        what = e.what();
      }
      REQUIRE_MESSAGE(!what.empty(), "h/dx = " << 0.999 * need << " was not refused");
      CHECK(what.find("three neighbours") != std::string::npos);
      CHECK(what.find("larger h") != std::string::npos);  // ex::run adds the program's flag
      const std::size_t at = what.find("h/dx >= ");
      REQUIRE(at != std::string::npos);
      const double said = std::stod(what.substr(at + 8));
      CHECK(said > need);
      CHECK(said <= need + 0.02);
      CHECK_NOTHROW(methods::sbp2(sph::Particles(x, said * dx, *K)));
    }
}

TEST_CASE("sbp2: no light particle, H_I >= 0.6 dx_I over jitter 0 to 0.49, 24 seeds, every kernel") {
  double lightest = 1e9;
  for (const sph::Kernel* K : sph::kernels())
    for (double jitter : {0.0, 0.1, 0.2, 0.3, 0.45, 0.49})
      for (unsigned seed = 1; seed <= (jitter > 0 ? 24u : 1u); ++seed) {
        const Vec x = jitter > 0 ? sph::jittered_layout(0, 1, 201, jitter, seed) : sph::uniform_layout(0, 1, 201);
        const sph::Particles P(x, h_for(*K, x), *K);
        const methods::SBP S = methods::sbp2(P);
        for (std::size_t I = 0; I < P.size(); ++I) lightest = std::min(lightest, S.H[I] / P.dx[I]);
      }
  INFO("smallest H_I / dx_I: " << lightest);
  CHECK(lightest >= 0.6);
}

// The third moment m3_I = Σ_J D_IJ (x_J − x_I)³ of row I, in mean spacings squared: row I's error
// on a smooth u is u‴(x_I) m3_I / 6 + O(Δx³).
double third_moment(const sph::Operator& D, const Vec& x, std::size_t I) {
  const double dx = sph::mean_spacing(x);
  double m3 = 0;
  for (std::size_t k = 0; k < D.width; ++k) {
    const double d = (x[D.first[I] + k] - x[I]) / dx;
    m3 += D.c[I * D.width + k] * d * d * d;
  }
  return m3 * dx;  // Σ D_IJ (d Δx)³ / Δx²
}

TEST_CASE("sbp2 cuts the tail of the third moments: |m3_I| <= cap dx^2 inside, where the uncapped operator reaches 3 dx^2 and more") {
  // Weights2::cap = 1.5: the rows a support or more from both ends are reweighed, with up to three
  // more solves (sbp.hpp, step 2b); here the largest is 1.50, 1.54 and 1.57 Δx² at the three
  // jitters (the check allows 6 %). The control, the same
  // construction without the cap (cap = 0), has rows above 3 Δx² at jitter 0.45 and 0.49 (2.0 at
  // 0.3): the long tail that set the largest error (docs/findings-record.md, finding 8). The end rows are
  // not capped. (On other seeds the capped maximum reaches 1.58 at 0.45 and 1.69 at 0.49: three
  // more solves do not always bring the last rows down to the cap.)
  for (double jitter : {0.3, 0.45, 0.49}) {
    double capped = 0, free = 0;
    for (unsigned seed = 1; seed <= 24; ++seed) {
      const Vec x = sph::jittered_layout(0, pi, 321, jitter, seed);
      const sph::Particles P(x, h_for(sph::cubic, x));
      methods::Weights2 uncapped;
      uncapped.cap = 0;
      const sph::Operator D = methods::sbp2_dx(P), D0 = methods::sbp2(P, uncapped).D;
      for (std::size_t I = 5; I + 5 < x.size(); ++I) {
        capped = std::max(capped, std::abs(third_moment(D, x, I)));
        free = std::max(free, std::abs(third_moment(D0, x, I)));
      }
    }
    CAPTURE(jitter);
    INFO("largest interior |m3| / dx^2: " << capped << " with the cap, " << free << " without");
    CHECK(capped <= methods::Weights2{}.cap * 1.06);
    if (jitter >= 0.45) CHECK(free >= 3);
  }
}

TEST_CASE("bar with sbp2, strong end values: skew-adjoint in the energy norm, bounded over 20 transits") {
  const double E = 227e9, rho = 7800, L = 0.1;
  for (const sph::Kernel* K : sph::kernels())
    for (unsigned seed : {1u, 2u}) {
      CAPTURE(std::string(K->name)); CAPTURE(seed);
      const std::size_t n = 41;
      const Vec x = sph::jittered_layout(0, L, n, 0.49, seed);
      const methods::SBP S = methods::sbp2(sph::Particles(x, h_for(*K, x), *K));
      // K = M^½ A M^−½ on z = (v, σ), M = diag(ρH, H/E), the rows and columns of v_N and σ_1 zero;
      // max Re λ ≤ ‖(K + Kᵀ)/2‖∞, zero for summation by parts up to round-off of ‖K‖∞.
      const std::size_t m = 2 * n;
      Vec A(m * m, 0);
      for (std::size_t I = 0; I < n; ++I)
        for (std::size_t J = 0; J < n; ++J) {
          const double d = helpers::entry(S.D, I, J);
          if (I != n - 1 && J != 0) A[I * m + n + J] = std::sqrt(rho * S.H[I]) * d / rho / std::sqrt(S.H[J] / E);
          if (I != 0 && J != n - 1) A[(n + I) * m + J] = std::sqrt(S.H[I] / E) * E * d / std::sqrt(rho * S.H[J]);
        }
      double growth = 0, scale = 0;
      for (std::size_t i = 0; i < m; ++i) {
        double g = 0, s = 0;
        for (std::size_t j = 0; j < m; ++j) {
          g += std::abs(A[i * m + j] + A[j * m + i]) / 2;
          s += std::abs(A[i * m + j]);
        }
        growth = std::max(growth, g);
        scale = std::max(scale, s);
      }
      CHECK(growth <= 64 * eps * scale);
    }
  // Twenty transits of the square pulse (broadband) at the default c·Δt/Δx = 0.3 on the roughest
  // layouts: bounded, and the largest |σ| near the exact 2|p0| (the fixed end).
  for (unsigned seed : {3u, 7u}) {
    bar::Config cfg;
    cfg.method = "sbp2";
    cfg.h_ratio = 2.5;
    cfg.layout.jitter = 0.49;
    cfg.layout.seed = seed;
    cfg.modes = 0;
    cfg.n = 201;
    cfg.t_end = 20 * cfg.L / bar::wave_speed(cfg);
    const bar::Result R = bar::run(cfg);
    CHECK_FALSE(R.blew_up);
    CHECK(R.max_bar < 3 * std::abs(cfg.p0));
  }
}

TEST_CASE("sbp2 on Fig. 2's 100 sin x over 24 seeds: order 2.0 +- 0.25 at every level at the ends, and inside in the largest error, the mean square and the 99th percentile, at jitter 0.3 and 0.45") {
  // One jittered layout per N, its offsets drawn in particle order from the seed's stream (so the
  // layout at 2N repeats those of N near the left end, in units of its own Δx): its worst-placed
  // particle sets the max error, and the order between two single draws jumps (docs/findings-record.md,
  // finding 8). Over 24 draws at each N the ends fall like Δx² level by level, and so do the
  // root mean square and the 99th percentile inside. The largest interior error does too because
  // of sbp2's cap on the third moments (Weights2::cap; without it, 1.65, 1.11, 3.06 per level
  // on seeds 31–54 at jitter 0.45: convergence's sbp2_uncapped rows). The p99 from N = 81 to
  // 161 gets a wider band: 24 draws hold few rows for a percentile. Three seed sets, the last not
  // used to choose anything. Interior: particles k … n − 1 − k, k = ⌈κh/Δx⌉ = 5 (convergence's split).
  for (unsigned first : {1u, 31u, 201u})
    for (double jitter : {0.3, 0.45}) {
      std::vector<double> ends, inner, rms, p99;
      for (std::size_t n : {81, 161, 321, 641}) {
        double e = 0, i = 0, squares = 0, count = 0;
        std::vector<double> all;
        for (unsigned seed = first; seed < first + 24; ++seed) {
          const Vec x = sph::jittered_layout(0, pi, n, jitter, seed);
          const sph::Particles P(x, h_for(sph::cubic, x));
          const Vec d = methods::sbp2_dx(P).apply(helpers::sample(x, [](double s) { return 100 * std::sin(s); }));
          for (std::size_t I = 0; I < n; ++I) {
            const double err = std::abs(d[I] - 100 * std::cos(x[I]));
            if (I == 0 || I == n - 1) e = std::max(e, err);
            else if (I >= 5 && I + 5 < n) { i = std::max(i, err); squares += err * err; ++count; all.push_back(err); }
          }
        }
        ends.push_back(e);
        inner.push_back(i);
        rms.push_back(std::sqrt(squares / count));
        std::sort(all.begin(), all.end());
        p99.push_back(all[std::size_t(0.99 * double(all.size() - 1))]);
      }
      CAPTURE(first); CAPTURE(jitter);
      for (std::size_t k = 1; k < ends.size(); ++k) {
        CAPTURE(k);
        CHECK(std::abs(helpers::order(ends, k) - 2) <= 0.25);
        CHECK(std::abs(helpers::order(rms, k) - 2) <= 0.25);
        // (from N = 81 to 161, 24 draws hold too few rows for the percentile: 2.37 on seeds 201–224)
        CHECK(std::abs(helpers::order(p99, k) - 2) <= (k == 1 ? 0.4 : 0.25));
        CHECK(std::abs(helpers::order(inner, k) - 2) <= 0.25);
      }
    }
}

TEST_CASE("bar of Fig. 4 with sbp2 and the smooth pulse, jitter 0.45: L1 <= 0.003 at n = 501, order >= 1.8 to n = 1001") {
  std::vector<double> l1;
  for (std::size_t n : {126, 251, 501, 1001}) {
    bar::Config cfg;
    cfg.method = "sbp2";
    cfg.h_ratio = 2.5;
    cfg.pulse = bar::Pulse::smooth;
    cfg.modes = 0;
    cfg.n = n;
    cfg.layout.jitter = 0.45;
    cfg.layout.seed = 3;
    const bar::Result R = bar::run(cfg);
    REQUIRE_FALSE(R.blew_up);
    l1.push_back(R.l1);
    if (n == 501) CHECK(R.l1 <= 0.003);
  }
  for (std::size_t k = 1; k < l1.size(); ++k) {
    CAPTURE(k);
    CHECK(helpers::order(l1, k) >= 1.8);
  }
  // The control: the degree-one sbp on the same layout, 20 times the error at n = 501.
  bar::Config cfg;
  cfg.method = "sbp";
  cfg.pulse = bar::Pulse::smooth;
  cfg.modes = 0;
  cfg.layout.jitter = 0.45;
  cfg.layout.seed = 3;
  CHECK(bar::run(cfg).l1 > 10 * l1[2]);
}

TEST_CASE("rod of Fig. 5 with sbp2 twice: H (D Z D) symmetric and non-positive, the energy never grows, second order") {
  for (const helpers::Layout& L : rough_layouts(0, 1, 41))
    for (bool insulated : {false, true}) {
      CAPTURE(L.name); CAPTURE(insulated);
      const std::size_t n = L.x.size();
      const sph::Particles P(L.x, h_for(sph::cubic, L.x));
      const methods::SBP S = methods::sbp2(P);
      const sph::Operator D2 = methods::sbp_dxx(P, insulated, 2);
      const std::size_t last = insulated ? n : n - 1;  // unknown rows 1 … last − 1 (0-based)
      double big = 0, asym = 0;
      for (std::size_t I = 1; I < last; ++I)
        for (std::size_t J = 1; J < last; ++J) {
          const double a = S.H[I] * helpers::entry(D2, I, J), b = S.H[J] * helpers::entry(D2, J, I);
          big = std::max(big, std::abs(a));
          asym = std::max(asym, std::abs(a - b));
        }
      CHECK(asym <= 1e-11 * big);
      // Exact for quadratics, damping included (its third differences vanish on them): T = x²
      // gives T_,xx = 2 in every row with both ends hot (the insulated end's zeroed flux is a
      // datum x² does not meet).
      if (!insulated) {
        Vec x2(n), r2;
        for (std::size_t I = 0; I < n; ++I) x2[I] = L.x[I] * L.x[I];
        D2.apply(x2, r2);
        double miss = 0;
        for (double v : r2) miss = std::max(miss, std::abs(v - 2));
        CHECK(miss <= 1e-9);
      }
      // Forward Euler from a random state, the end values held at 0, at half the Gershgorin step:
      // ½ TᵀHT must fall at every step (a symmetric non-positive operator, a step inside its limit).
      std::mt19937 gen(11);
      std::uniform_real_distribution<double> u(-1, 1);
      Vec T(n, 0), r;
      for (std::size_t I = 1; I < last; ++I) T[I] = u(gen);
      const double dt = 1 / methods::gershgorin_bound(D2);
      double before = INFINITY;
      bool fell = true;
      for (int step = 0; step < 200; ++step) {
        double e = 0;
        for (std::size_t I = 0; I < n; ++I) e += 0.5 * S.H[I] * T[I] * T[I];
        fell = fell && e <= before * (1 + 1e-13);
        before = e;
        D2.apply(T, r);
        for (std::size_t I = 1; I < last; ++I) T[I] += dt * r[I];
      }
      CHECK(fell);
    }
  // Accuracy, Fig. 5 on jitter 0.3 at t = 2 ms, marched with heun (forward Euler's own error at
  // the scene's Δt is about 1e-5 at n = 161): the largest error ≤ 1e-5 at n = 161 and falling at
  // order ≥ 1.8 from n = 41, both cases, seeds 1 and 2 (measured: orders 2.9–3.3, 6e-7 to 9e-7).
  // The control, D·Z·D without its damping: seed 1 with the end insulated, order 1.40.
  for (unsigned seed : {1u, 2u})
    for (rod::Case ends : {rod::Case::both_hot, rod::Case::insulated})
      for (double damping : {methods::sbp2_damping, 0.0}) {
        if (damping == 0 && (seed != 1 || ends != rod::Case::insulated)) continue;
        std::vector<double> e;
        for (std::size_t n : {41, 161}) {
          rod::Config cfg;
          cfg.n = n;
          cfg.ends = ends;
          cfg.times = {2e-3};
          cfg.integrator = sph::Integrator::heun;
          cfg.method = "sbp2";
          cfg.h_ratio = 2.5;
          cfg.layout.jitter = 0.3;
          cfg.layout.seed = seed;
          rod::System S(cfg);  // its κ T_,xx is sbp_dxx(P, insulated, 2), κ = 1
          const sph::Particles P(S.x, cfg.h_ratio * rod::spacing(cfg));
          REQUIRE(helpers::max_abs_diff(S.K.c, methods::sbp_dxx(P, ends == rod::Case::insulated, 2).c) == 0);
          if (damping == 0) S.K = methods::sbp_dxx(P, ends == rod::Case::insulated, 2, 0);
          const rod::Result R = rod::run(S, rod::dt_stable(S));
          REQUIRE_FALSE(R.blew_up);
          e.push_back(R.profiles.back().max_error);
        }
        const double order = std::log2(e[0] / e[1]) / 2;  // N − 1 grew 4 times
        CAPTURE(seed); CAPTURE(int(ends)); CAPTURE(damping); CAPTURE(e[0]); CAPTURE(e[1]);
        if (damping > 0) {
          CHECK(order >= 1.8);
          CHECK(e[1] <= 1e-5);
        } else {
          CHECK(order < 1.6);  // the odd-even error the damping removes
        }
      }
}
