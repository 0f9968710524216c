// test_sbp.cpp — methods::sbp, the first derivative that satisfies summation by parts on any
// layout (examples/operators/sbp.hpp), and the bar closed with it.
//
// What is checked, and where the expected values come from:
//   1. the SBP identities of the construction, to round-off, on uniform, graded and jittered
//      layouts, every kernel, h/Δx from 1 to 2: D·1 = 0 and D x = 1 at every particle (ends
//      included), Q = diag(H)·D has Q + Qᵀ = B = diag(−1, 0, …, 0, 1), H > 0, Σ H = x_N − x_1
//      (1ᵀH1 = 1ᵀQx = (B1)ᵀx, since Qᵀ1 = (B − Q)1 = B1);
//   2. a hand case: with only nearest neighbours in the support the construction must give the
//      textbook SBP operator, (u_{I+1} − u_{I−1})/(x_{I+1} − x_{I−1}) inside, one-sided
//      differences at the ends, H = the cells Δx_I, on any layout (each flux across a gap is ½);
//   3. the bar v̇ = σ_,x/ρ, σ̇ = E v_,x on the real particles, σ_1 and v_N prescribed (strong, the
//      rows of the prescribed values removed): in the energy norm M = diag(ρH, H/E) its matrix
//      A is skew-adjoint, so max Re λ(A) ≤ ‖sym(M^½ A M^−½)‖ is at round-off (jitter 0.45);
//      a leapfrog run of 20 transits from a random state keeps ½Σ H(ρv² + σ²/E) within the
//      integrator's O((cΔt/Δx)²) wobble, where Eq. 10 with mirrors grows without bound;
//   4. accuracy on u = 100 sin x, [0, π]: second order inside and at the ends on a uniform
//      layout, no worse than Eq. 10 there; converging on a jittered one;
//   5. bad input (a neighbour graph cut by a gap wider than the support) gives the documented error;
//   7. sbp applied twice (methods::sbp_dxx, the rod's --method sbp): exact zero on constants and
//      linears, and H·(D Z D) symmetric and non-positive on the unknowns, so the rod only cools.
//
//   6. the acceptance check, on the hardest layouts of a sweep: the bar of Fig. 4 at
//      n = 501 stays bounded and its relative L1 at mid-bar over 150 µs is ≤ 0.35; H is within
//      10 % of the cells there, where the row sums alone (Weights{0, 0, 0}) leave light particles.
//
// Measured with this construction (examples/operators/sbp.hpp, sbp, default Weights), for the report:
//   the bar of Fig. 4 at n = 501 over 3 kernels, h/Δx = 1 … 3, jitter 0 … 0.49, 24 seeds (2427
//   layouts): relative L1 at mid-bar ≤ 0.323, smallest H_I/Δx_I 0.93, stable c·Δt/Δx ≥ 0.495.
//   The row sums alone gave H_I/Δx_I down to 0.28 (jitter 0.49), and L1 0.39 (cubic, h/Δx = 1.2,
//   jitter 0.45, seed 7): particles 227, 232, 238, 250, 258, 266 there have H/Δx 0.74–0.80 and a history
//   error of 0.37–0.40 against 0.30–0.33 for their neighbours (a light particle rattles).
//   max Re λ of the bar with the strong closure is at round-off by construction (test 3).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "examples/scenes/bar.hpp"
#include "examples/operators/layout.hpp"
#include "examples/operators/spectral.hpp"
#include "examples/operators/by_name.hpp"
#include "sph.hpp"

namespace {

using sph::Vec;
const double pi = 3.14159265358979323846;
const double eps = std::numeric_limits<double>::epsilon();

// The operator as a dense N × N matrix, row-major (boundary weights are not part of it: sbp has none).
Vec dense(const sph::Operator& D) {
  const std::size_t N = D.rows();
  Vec A(N * N, 0);
  for (std::size_t I = 0; I < N; ++I)
    for (std::size_t k = 0; k < D.width; ++k) A[I * N + D.first[I] + k] += D.c[I * D.width + k];
  return A;
}

// max_I Σ_J |D_IJ u_J|: the size of the terms that cancel in a row (the round-off scale).
double terms(const sph::Operator& D, const Vec& u) {
  double m = 0;
  for (std::size_t I = 0; I < D.rows(); ++I) {
    double s = 0;
    for (std::size_t k = 0; k < D.width; ++k) s += std::abs(D.c[I * D.width + k] * u[D.first[I] + k]);
    m = std::max(m, s);
  }
  return m;
}

struct Layout {
  std::string name;
  Vec x;
};
std::vector<Layout> layouts(double a, double b, std::size_t n) {
  std::vector<Layout> L = {{"uniform", sph::uniform_layout(a, b, n)}, {"graded 0.5", sph::graded_layout(a, b, n, 0.5)}};
  for (double jitter : {0.2, 0.45})
    for (unsigned seed : {1u, 2u, 3u})
      L.push_back({"jittered " + std::to_string(jitter) + " seed " + std::to_string(seed),
                   sph::jittered_layout(a, b, n, jitter, seed)});
  return L;
}

// The bar's semi-discrete system with the strong closure: unknowns v_1 … v_{N−1} and σ_2 … σ_N
// (v_N and σ_1 prescribed, here 0), z = (v, σ) of length 2N with the two prescribed entries
// kept at 0. A z = (D σ / ρ, E D v) with the prescribed rows zeroed.
struct Bar {
  double E = 227e9, rho = 7800, L = 0.1;  // the paper's bar (bar.hpp)
  double c() const { return std::sqrt(E / rho); }
};

}  // namespace

TEST_CASE("sbp: D·1 = 0 and D x = 1 at every particle, ends included, on uniform, graded and jittered layouts") {
  for (const sph::Kernel* K : sph::kernels())
    for (double hr : {1.0, 1.2, 1.5, 2.0})
      for (const Layout& lay : layouts(1, 2, 31)) {
        CAPTURE(std::string(K->name)); CAPTURE(hr); CAPTURE(lay.name);
        const sph::Particles P(lay.x, hr * sph::mean_spacing(lay.x), *K);
        const sph::Operator D = methods::sbp_dx(P);
        const Vec one(P.size(), 1.0), lin = P.x;  // u = 1 and u = x (x in [1, 2]: no zero offset)
        const Vec d1 = D.apply(one), dl = D.apply(lin);
        const double s1 = terms(D, one), sl = terms(D, lin);
        double e1 = 0, el = 0;
        for (std::size_t I = 0; I < P.size(); ++I) {
          e1 = std::max(e1, std::abs(d1[I]));
          el = std::max(el, std::abs(dl[I] - 1));
        }
        CHECK(e1 <= 64 * eps * s1);
        CHECK(el <= 64 * eps * sl);
      }
}

TEST_CASE("sbp: Q = diag(H)·D satisfies Q + Q^T = B (summation by parts), Q·1 = 0, H > 0 and sum H = x_N - x_1") {
  for (const sph::Kernel* K : sph::kernels())
    for (double hr : {1.0, 1.3, 2.0})
      for (const Layout& lay : layouts(0, 1, 41)) {
        CAPTURE(std::string(K->name)); CAPTURE(hr); CAPTURE(lay.name);
        const sph::Particles P(lay.x, hr * sph::mean_spacing(lay.x), *K);
        const methods::SBP S = methods::sbp(P);
        const std::size_t N = P.size();
        REQUIRE(S.H.size() == N);
        const Vec D = dense(S.D);
        double qmax = 0, sym = 0, rows = 0, Hsum = 0, Hmin = 1e300;
        for (std::size_t I = 0; I < N; ++I) {
          double r = 0;
          for (std::size_t J = 0; J < N; ++J) {
            const double Q = S.H[I] * D[I * N + J], QT = S.H[J] * D[J * N + I];
            const double B = I != J ? 0 : I == 0 ? -1 : I == N - 1 ? 1 : 0;
            qmax = std::max(qmax, std::abs(Q));
            sym = std::max(sym, std::abs(Q + QT - B));
            r += Q;
          }
          rows = std::max(rows, std::abs(r));
          Hsum += S.H[I];
          Hmin = std::min(Hmin, S.H[I] / P.dx[I]);
        }
        CHECK(sym <= 64 * eps * qmax);
        // The discrete integration by parts itself, for two random fields u, w:
        // uᵀH(Dw) + (Du)ᵀHw = u_N w_N − u_1 w_1 (round-off: the size of the terms summed).
        std::mt19937 gen(11);
        std::uniform_real_distribution<double> ran(-1, 1);
        Vec u(N), w(N);
        for (std::size_t I = 0; I < N; ++I) { u[I] = ran(gen); w[I] = ran(gen); }
        const Vec Du = S.D.apply(u), Dw = S.D.apply(w);
        double ibp = 0, size = 0;
        for (std::size_t I = 0; I < N; ++I) {
          ibp += S.H[I] * (u[I] * Dw[I] + Du[I] * w[I]);
          size += S.H[I] * (std::abs(u[I] * Dw[I]) + std::abs(Du[I] * w[I]));
        }
        CHECK(std::abs(ibp - (u[N - 1] * w[N - 1] - u[0] * w[0])) <= 64 * eps * size);
        CHECK(rows <= 64 * eps * qmax);
        CHECK(Hmin > 0.85);  // the weighed cell condition: ≥ 0.93 in the sweep of the header (0.28 without it)
        CHECK(std::abs(Hsum - (P.x.back() - P.x.front())) <= 64 * eps * double(N) * P.x.back());
      }
}

TEST_CASE("sbp with nearest neighbours only: the textbook SBP operator, H = the cells, on a jittered layout") {
  // Jitter 0.2: gaps in [0.6, 1.4] Δx, second neighbours ≥ 1.6 Δx apart; the cubic's support
  // 2h = 1.5 Δx holds exactly the nearest ones. Every flux across a gap must come out ½.
  const Vec x = sph::jittered_layout(0, 1, 25, 0.2, 7);
  const sph::Particles P(x, 0.75 * sph::mean_spacing(x));
  const methods::SBP S = methods::sbp(P);
  const std::size_t N = x.size();
  const Vec D = dense(S.D);
  double err = 0, herr = 0;
  for (std::size_t I = 0; I < N; ++I) {
    Vec want(N, 0);
    if (I == 0) { want[0] = -1 / (x[1] - x[0]); want[1] = -want[0]; }
    else if (I == N - 1) { want[N - 1] = 1 / (x[N - 1] - x[N - 2]); want[N - 2] = -want[N - 1]; }
    else { want[I + 1] = 1 / (x[I + 1] - x[I - 1]); want[I - 1] = -want[I + 1]; }
    for (std::size_t J = 0; J < N; ++J) err = std::max(err, std::abs(D[I * N + J] - want[J]) * P.dx[I]);
    herr = std::max(herr, std::abs(S.H[I] - P.dx[I]) / P.dx[I]);
  }
  CHECK(err <= 64 * eps);
  CHECK(herr <= 64 * eps);
}

TEST_CASE("bar with sbp, strong end values: skew-adjoint in the energy norm, max Re lambda at round-off at jitter 0.45") {
  const Bar bar;
  for (const sph::Kernel* K : sph::kernels())
    for (double hr : {1.0, 1.5, 2.0})
      for (std::size_t n : {21, 51})
        for (unsigned seed : {1u, 2u, 3u}) {
          CAPTURE(std::string(K->name)); CAPTURE(hr); CAPTURE(n); CAPTURE(seed);
          const Vec x = sph::jittered_layout(0, bar.L, n, 0.45, seed);
          const double dx = sph::mean_spacing(x);
          const methods::SBP S = methods::sbp(sph::Particles(x, hr * dx, *K));
          const Vec D = dense(S.D);
          // K = M^½ A M^−½ on z = (v, σ), M = diag(ρH, H/E); rows v_N (index n − 1) and σ_1
          // (index n) and their columns removed, i.e. left zero.
          const std::size_t m = 2 * n;
          Vec A(m * m, 0);
          for (std::size_t I = 0; I < n; ++I)
            for (std::size_t J = 0; J < n; ++J) {
              const double sv = std::sqrt(bar.rho * S.H[I]), ss = std::sqrt(S.H[I] / bar.E);
              if (I != n - 1 && J != 0) A[I * m + n + J] = sv * D[I * n + J] / bar.rho / std::sqrt(S.H[J] / bar.E);
              if (I != 0 && J != n - 1) A[(n + I) * m + J] = ss * bar.E * D[I * n + J] / std::sqrt(bar.rho * S.H[J]);
            }
          // max Re λ ≤ λ_max((K + Kᵀ)/2) ≤ ‖(K + Kᵀ)/2‖_∞; the scale is ‖K‖_∞ (≈ c/Δx).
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
          CHECK(scale > 0.5 * bar.c() / dx);
          CHECK(growth <= 64 * eps * scale);
        }
}

TEST_CASE("bar with sbp, strong end values: energy bounded over 20 transits at jitter 0.45, where Eq. 10 with mirrors grows") {
  const Bar bar;
  const std::size_t n = 51;
  const Vec x = sph::jittered_layout(0, bar.L, n, 0.45, 1);
  const double dx = sph::mean_spacing(x), h = 1.5 * dx, dt = 0.3 * dx / bar.c();
  const long steps = long(20 * bar.L / bar.c() / dt);
  const sph::Particles P(x, h);
  const methods::SBP S = methods::sbp(P);
  // A run: v̇ = D_σ σ/ρ, σ̇ = E D_v v, v_N = 0 and σ_1 = 0 imposed; returns max and min of the
  // energy ½ Σ H (ρ v² + σ²/E) over the run divided by its start (stops once it passes 10⁶).
  const auto run = [&](const sph::Operator& Ds, const sph::Operator& Dv, const Vec& H, double& lo) {
    std::mt19937 gen(5);
    std::uniform_real_distribution<double> u(-1, 1);
    Vec v(n), sigma(n);
    for (std::size_t I = 0; I < n; ++I) { sigma[I] = 1e8 * u(gen); v[I] = sigma[I] / (bar.rho * bar.c()) * u(gen); }
    v[n - 1] = 0;
    sigma[0] = 0;
    const auto energy = [&] {
      double e = 0;
      for (std::size_t I = 0; I < n; ++I) e += 0.5 * H[I] * (bar.rho * v[I] * v[I] + sigma[I] * sigma[I] / bar.E);
      return e;
    };
    // Leapfrog (kick–drift–kick, as sph::step's), the prescribed values imposed after each update.
    Vec a, b;
    const auto kick = [&] {
      Ds.apply(sigma, a);
      for (std::size_t I = 0; I < n; ++I) v[I] += dt / 2 * a[I] / bar.rho;
      v[n - 1] = 0;
    };
    const double e0 = energy();
    double hi = 1;
    lo = 1;
    for (long k = 0; k < steps; ++k) {
      kick();
      Dv.apply(v, b);
      for (std::size_t I = 0; I < n; ++I) sigma[I] += dt * bar.E * b[I];
      sigma[0] = 0;
      kick();
      const double r = energy() / e0;
      if (!(r < 1e6)) return 1e6;
      hi = std::max(hi, r);
      lo = std::min(lo, r);
    }
    return hi;
  };
  double lo = 0;
  const double hi = run(S.D, S.D, S.H, lo);
  INFO("sbp, strong ends: energy within [" << lo << ", " << hi << "] of its start over " << steps << " steps");
  // Leapfrog keeps a modified energy exactly: per mode of frequency ω the energy lies within
  // [1 − x, 1/(1 − x)] of that invariant, x = (ωΔt/2)², and ω ≤ c·‖D‖∞ (Gershgorin). So the
  // energy may wobble within those bounds and no further (measured: [0.986, 1.000], x_max = 0.22).
  const double x_max = std::pow(bar.c() * dt * methods::gershgorin_bound(S.D) / 2, 2);
  INFO("the bound that allows: energy within [" << 1 - x_max << ", " << 1 / (1 - x_max) << "] (x_max = (c dt |D|/2)^2 = "
          << x_max << ")");
  REQUIRE(x_max < 0.5);
  CHECK(hi < 1 / (1 - x_max));
  CHECK(lo > 1 - x_max);
  // The control: Eq. 10 through mirror particles on the same layout, same run.
  const sph::Operator Cs = sph::assemble(sph::cspm_dx, x, h, sph::cubic, sph::Reflect::odd, sph::Reflect::even);
  const sph::Operator Cv = sph::assemble(sph::cspm_dx, x, h, sph::cubic, sph::Reflect::even, sph::Reflect::odd);
  double lo_c = 0;
  CHECK(run(Cs, Cv, P.dx, lo_c) >= 1e6);
}

TEST_CASE("sbp in the bar of Fig. 4, n = 501: bounded, relative L1 at mid-bar <= 0.35 on the hardest layouts, H near the cells") {
  struct Case { const sph::Kernel* K; double h_ratio; double jitter; unsigned seed; };
  // The first construction's worst (cubic, 1.2, seed 7), a layout whose stable step fell to the
  // default under another weighting (cubic 1.75, seed 12), and the worst of the other kernels.
  const Case cases[] = {{&sph::cubic, 1.2, 0.45, 7}, {&sph::cubic, 1.75, 0.45, 12}, {&sph::cubic, 2.0, 0.4, 3},
                        {&sph::quintic, 1.2, 0.45, 7}, {&sph::wendland_c2, 1.5, 0.45, 7}};
  for (const Case& c : cases) {
    bar::Config cfg;
    cfg.method = "sbp";
    cfg.kernel = *c.K;
    cfg.h_ratio = c.h_ratio;
    cfg.layout.jitter = c.jitter;
    cfg.layout.seed = c.seed;
    cfg.modes = 0;
    CAPTURE(std::string(c.K->name));
    CAPTURE(c.h_ratio);
    CAPTURE(c.seed);
    const bar::Result R = bar::run(cfg);
    REQUIRE_FALSE(R.blew_up);
    CHECK(R.l1 <= 0.35);  // the acceptance bound of the meshless issue (uniform cspm: 0.32)
    const sph::Particles P(R.x, c.h_ratio * bar::spacing(cfg), *c.K);
    const methods::SBP S = methods::sbp(P);
    for (std::size_t I = 0; I < P.size(); ++I) {
      CHECK(S.H[I] > 0.9 * P.dx[I]);
      CHECK(S.H[I] < 1.1 * P.dx[I]);
    }
  }
  // Twenty transits, the longest run the issue asks for: bounded (|σ| ≤ 10 GPa all along).
  bar::Config cfg;
  cfg.method = "sbp";
  cfg.layout.jitter = 0.45;
  cfg.layout.seed = 7;
  cfg.modes = 0;
  cfg.t_end = 20 * cfg.L / bar::wave_speed(cfg);
  const bar::Result R = bar::run(cfg);
  CHECK_FALSE(R.blew_up);
  CHECK(R.max_bar < 3 * std::abs(cfg.p0));  // exact: 2|p0| at the fixed end
  // The control: the row sums alone leave particles light on the first case's layout.
  const Vec x = cfg.layout.on(0, cfg.L, cfg.n);
  const sph::Particles P(x, 1.2 * bar::spacing(cfg));
  const methods::SBP plain = methods::sbp(P, methods::Weights{0, 0, 0});
  double lightest = 1;
  for (std::size_t I = 0; I < P.size(); ++I) lightest = std::min(lightest, plain.H[I] / P.dx[I]);
  CHECK(lightest < 0.8);  // measured 0.74
}

TEST_CASE("sbp: the numbers the documents quote: a uniform interior's third moments, and how light the first construction left H") {
  // docs/findings-record.md §6 and sbp.hpp: the weighed cubic condition leaves the third moment
  // m3 = Σ_J D_IJ (x_J − x_I)³ of a uniform interior row at 0.16, 0.046 and 0.011 Δx² (h/Δx = 1.2,
  // 1.5, 2): small (the central difference's is 1) but not 0, so that interior is second order,
  // not fourth. Each quoted number must round to what the construction gives.
  const std::size_t n = 201;
  const Vec x = sph::uniform_layout(0, 1, n);
  const double dx = 1.0 / double(n - 1);
  for (const auto& [h_ratio, quoted, half_digit] :
       {std::tuple{1.2, 0.16, 0.005}, std::tuple{1.5, 0.046, 0.0005}, std::tuple{2.0, 0.011, 0.0005}}) {
    const sph::Operator D = methods::sbp(sph::Particles(x, h_ratio * dx)).D;
    const std::size_t I = n / 2;
    double m3 = 0;
    for (std::size_t k = 0; k < D.width; ++k) m3 += D.c[I * D.width + k] * std::pow(x[D.first[I] + k] - x[I], 3);
    m3 /= dx * dx;
    CAPTURE(h_ratio);
    CHECK(std::abs(m3 - quoted) <= half_digit);
  }
  // The first construction, the row sums alone (Weights{0, 0, 0, 0}): H as low as 0.23 Δx_I at
  // h/Δx = 1.2 and 0.19 at 1, over jitter 0.49, seeds 1–24, n = 501.
  for (const auto& [h_ratio, quoted] : {std::pair{1.2, 0.23}, std::pair{1.0, 0.19}}) {
    double lightest = 1;
    for (unsigned seed = 1; seed <= 24; ++seed) {
      const sph::Particles P(sph::jittered_layout(0, 1, 501, 0.49, seed), h_ratio / 500);
      const methods::SBP S = methods::sbp(P, methods::Weights{0, 0, 0, 0});
      for (std::size_t I = 0; I < P.size(); ++I) lightest = std::min(lightest, S.H[I] / P.dx[I]);
    }
    CAPTURE(h_ratio);
    CHECK(std::abs(lightest - quoted) <= 0.005);
  }
}

TEST_CASE("sbp: derivative of 100 sin x on [0, pi], h = 1.5 dx: second order on a uniform layout, converging on a jittered one") {
  // max |error| at the two ends and inside, N = 21 … 161 (the numbers are in the report).
  const auto errors = [](const Vec& x, const sph::Builder& build, double& ends, double& inside) {
    const sph::Particles P(x, 1.5 * sph::mean_spacing(x));
    Vec u(x.size());
    for (std::size_t I = 0; I < x.size(); ++I) u[I] = 100 * std::sin(x[I]);
    const Vec d = build(P).apply(u);
    ends = inside = 0;
    for (std::size_t I = 0; I < x.size(); ++I) {
      const double e = std::abs(d[I] - 100 * std::cos(x[I]));
      (I == 0 || I + 1 == x.size() ? ends : inside) = std::max(I == 0 || I + 1 == x.size() ? ends : inside, e);
    }
  };
  double se[4], si[4], ce[4], ci[4], je[4], ji[4];
  const std::size_t ns[4] = {21, 41, 81, 161};
  for (int k = 0; k < 4; ++k) {
    errors(sph::uniform_layout(0, pi, ns[k]), methods::sbp_dx, se[k], si[k]);
    errors(sph::uniform_layout(0, pi, ns[k]), sph::cspm_dx, ce[k], ci[k]);
    errors(sph::jittered_layout(0, pi, ns[k], 0.2, 1), methods::sbp_dx, je[k], ji[k]);
  }
  for (int k = 1; k < 4; ++k) {
    CAPTURE(ns[k]);
    CHECK(std::log2(si[k - 1] / si[k]) > 1.9);
    CHECK(std::log2(se[k - 1] / se[k]) > 1.9);
    CHECK(si[k] <= ci[k]);  // measured ≈ 0.3 × Eq. 10's inside, ≤ 3e-4 × at the ends
    CHECK(se[k] <= ce[k]);
  }
  CHECK(si[0] <= ci[0]);
  CHECK(se[0] <= ce[0]);
  CHECK(ji[3] < ji[0] / 4);  // 8 × finer, on a different random layout each: at least order 2/3
  CHECK(je[3] < je[0] / 16);
}

TEST_CASE("sbp: a gap wider than the support cuts the neighbour graph: the documented error names the particles") {
  const sph::Particles P({0, 0.1, 1.0, 1.1}, 0.1);  // cubic: support 0.2; 0.1 → 1.0 is a gap
  CHECK_THROWS_AS(methods::sbp(P), std::invalid_argument);
  try {
    methods::sbp(P);
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    CHECK(m.find("particle 1") != std::string::npos);
    CHECK(m.find("particle 2") != std::string::npos);
    CHECK(m.find("larger h") != std::string::npos);
  }
  // Offered by name like the other first derivatives.
  const auto& names = methods::dx_names();
  CHECK(std::find(names.begin(), names.end(), "sbp") != names.end());
  const sph::Particles Q(sph::uniform_layout(0, 1, 11), 0.15);
  const Vec a = methods::dx_builder("sbp")(Q).apply(Q.x), b = methods::sbp_dx(Q).apply(Q.x);
  CHECK(a == b);
}

TEST_CASE("sbp applied twice (rod, Fig. 5): D·D·1 = 0 and D·D·x = 0, H·(D Z D) symmetric and non-positive on the unknowns") {
  // The identity behind sbp_dxx: H D = Q and Q = B − Qᵀ give H·(D Z D) = B Z D − Dᵀ H Z D. Rows
  // 1 and N of B Z D are the end rows, whose values are prescribed (or, insulated, (Z D)_N = 0),
  // so on the unknown rows H·K = −Dᵀ H Z D: symmetric, non-positive, real eigenvalues ≤ 0.
  for (const Layout& L : layouts(0, 1, 41))
    for (bool insulated : {false, true}) {
      CAPTURE(L.name);
      CAPTURE(insulated);
      const std::size_t n = L.x.size();
      const sph::Particles P(L.x, 1.5 * sph::mean_spacing(L.x));
      const methods::SBP S = methods::sbp(P);
      const Vec K = dense(methods::sbp_dxx(P, insulated));
      const std::size_t last = insulated ? n : n - 1;  // unknown rows 1 … last − 1 (0-based)
      double big = 0, asym = 0;
      for (std::size_t I = 1; I < last; ++I)
        for (std::size_t J = 1; J < last; ++J) {
          big = std::max(big, std::abs(S.H[I] * K[I * n + J]));
          asym = std::max(asym, std::abs(S.H[I] * K[I * n + J] - S.H[J] * K[J * n + I]));
        }
      CHECK(asym <= 1e-11 * big);
      std::mt19937 gen(3);
      std::uniform_real_distribution<double> u(-1, 1);
      for (int trial = 0; trial < 5; ++trial) {  // Tᵀ H K T ≤ 0 with the end values zero
        Vec T(n);
        for (std::size_t I = 1; I < last; ++I) T[I] = u(gen);
        double q = 0, scale = 0;
        for (std::size_t I = 1; I < last; ++I)
          for (std::size_t J = 0; J < n; ++J) {
            q += T[I] * S.H[I] * K[I * n + J] * T[J];
            scale += std::abs(T[I] * S.H[I] * K[I * n + J] * T[J]);
          }
        CHECK(q <= 1e-12 * scale);
      }
      if (!insulated)  // constants and linears have zero second derivative, at every row
        for (std::size_t I = 0; I < n; ++I) {
          double one = 0, lin = 0, terms = 0;
          for (std::size_t J = 0; J < n; ++J) {
            one += K[I * n + J];
            lin += K[I * n + J] * L.x[J];
            terms += std::abs(K[I * n + J]);
          }
          CHECK(std::abs(one) <= 1e-11 * terms);
          CHECK(std::abs(lin) <= 1e-11 * terms);
        }
    }
}
