// methods.hpp — derivative operators beyond the paper, built like the core's (sph.hpp) so
// that a scene picks one by name and assembles it with the same mirror particles:
//   fd   — the textbook baseline: three-point differences, the non-uniform formulas (exact
//          for quadratics), one-sided at an end without mirrors;
//   sbp  — a first derivative that satisfies summation by parts on any layout (below).
// Each is an sph::Builder: a function of sph::Particles returning an sph::Operator.
#pragma once
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <stdexcept>
#include <exception>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "sph.hpp"

namespace methods {

using sph::Vec;

// Row I of a three-point operator reads u_{I−1}, u_I, u_{I+1} (the end rows the three
// nearest points): a window of width 3 whose first column is clamped into [0, N − 3].
inline sph::Operator three_point(std::size_t N) {
  if (N < 3) throw std::invalid_argument("three-point differences need n >= 3 particles, got " + std::to_string(N));
  std::vector<std::size_t> first(N);
  for (std::size_t I = 0; I < N; ++I) first[I] = I == 0 ? 0 : std::min(I - 1, N - 3);
  return sph::Operator(first, 3);
}

// The derivatives at x0 of the quadratic through (x0, u0), (x0 + a, u1), (x0 + b, u2):
//   u_x  = −(1/a + 1/b) u0 + b/(a(b − a)) u1 − a/(b(b − a)) u2,
//   u_xx = 2 [u0/(ab) + u1/(a(a − b)) + u2/(b(b − a))].
// Inside, a = −(x_I − x_{I−1}) and b = x_{I+1} − x_I give the central formulas
// (uniform: (u_{I+1} − u_{I−1})/2Δx and (u_{I−1} − 2u_I + u_{I+1})/Δx²); at an end, the two
// nearest points on its one side.
inline sph::Operator fd(const sph::Particles& P, bool second) {
  const std::size_t N = P.size();
  sph::Operator D = three_point(N);
  for (std::size_t I = 0; I < N; ++I) {
    const std::size_t i0 = I, i1 = I == 0 ? 1 : I == N - 1 ? N - 2 : I - 1, i2 = I == 0 ? 2 : I == N - 1 ? N - 3 : I + 1;
    const double a = P.x[i1] - P.x[i0], b = P.x[i2] - P.x[i0];
    if (second) {
      D.at(I, i0) = 2 / (a * b), D.at(I, i1) = 2 / (a * (a - b)), D.at(I, i2) = 2 / (b * (b - a));
    } else {
      D.at(I, i0) = -(1 / a + 1 / b), D.at(I, i1) = b / (a * (b - a)), D.at(I, i2) = -a / (b * (b - a));
    }
  }
  return D;
}
inline sph::Operator fd_dx(const sph::Particles& P) { return fd(P, false); }
inline sph::Operator fd_dxx(const sph::Particles& P) { return fd(P, true); }

// A builder with mirror particles at both ends (sph::assemble: as many as the kernel's support
// reaches), except fd, which reads its nearest neighbours only: one mirror a side whatever h is
// (the same rows: the other mirrors carry no coefficient), so no h is refused for fd.
inline sph::Operator with_mirrors(const std::string& method, const sph::Builder& D, const Vec& x, double h,
                                  const sph::Kernel& K, sph::Reflect left, sph::Reflect right) {
  if (method != "fd") return sph::assemble(D, x, h, K, left, right);
  return sph::fold_ghosts(D(sph::Particles(sph::mirrored(x, 1, 1), h, K)), 1, 1, left, right);
}

// Where the particles sit (--graded, --jitter J --seed S): uniform unless told otherwise.
// The two are not combined: the library jitters a uniform layout only.
struct Layout {
  bool graded = false;    // the paper's finer spacing near both ends (sph::graded_layout, β = 0.5)
  double jitter = 0;      // each interior particle moved by up to ±jitter·Δx, in [0, 0.5)
  unsigned seed = 1;      // the jitter's seed: the same seed gives the same layout
  bool uniform() const { return !graded && jitter == 0; }
  Vec on(double a, double b, std::size_t n) const {
    if (graded && jitter > 0) throw std::invalid_argument("a layout is graded or jittered, not both");
    return graded ? sph::graded_layout(a, b, n) : jitter > 0 ? sph::jittered_layout(a, b, n, jitter, seed)
                                                            : sph::uniform_layout(a, b, n);
  }
  std::string describe() const {
    if (graded) return "graded";
    char buf[64];
    std::snprintf(buf, sizeof buf, "jitter %g (seed %u)", jitter, seed);
    if (jitter > 0) return buf;
    return "uniform";
  }
};

// Runs job(i) for i in [0, count) on every core (independent jobs: sbp's blocks below, the rows of a sweep); rethrows the
// first error (in the order of the threads) after all threads have stopped. done(k), when
// given, is called on the calling thread only (a progress display need not be thread-safe),
// after each of its jobs, with k the jobs finished by all threads so far.
inline std::size_t worker_threads() { return std::max(1u, std::min(std::thread::hardware_concurrency(), 16u)); }
inline void parallel_for(std::size_t count, const std::function<void(std::size_t)>& job,
                         const std::function<void(std::size_t)>& done = {}) {
  const std::size_t threads = worker_threads();
  std::atomic<std::size_t> next{0}, finished{0};
  std::atomic<bool> failed{false};
  std::vector<std::exception_ptr> errors(threads);
  auto work = [&](std::size_t t) {
    for (std::size_t i; !failed && (i = next++) < count;) {
      try {
        job(i);
      } catch (...) {
        errors[t] = std::current_exception();
        failed = true;
      }
      const std::size_t k = ++finished;
      if (t == 0 && done) done(k);
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (std::thread& th : pool) th.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

// ---------------------------------------------------------------------------------------
// sbp — a first derivative that satisfies summation by parts (SBP) on ANY strictly increasing
// layout, so that the bar's energy ½ Σ_I H_I (ρ v_I² + σ_I²/E) is conserved exactly by the
// semi-discrete scheme whatever the spacing (CSPM's Eq. 10 has this property only on a uniform
// layout with mirror particles: on a jittered one its spectrum leaves the imaginary axis).
//
//   D = H⁻¹ Q,  H = diag(H_I) > 0,  Q + Qᵀ = B = diag(−1, 0, …, 0, +1),  Q·1 = 0,  D x = 1,
// i.e. uᵀH(Dv) + (Du)ᵀHv = u_N v_N − u_1 v_1, the discrete ∫ u v_x + u_x v = [u v].
//
// Construction (a weighted least-squares correction of an antisymmetric part, after S. Kwan and
// J. Chan, "A robust first order meshfree method for time-dependent nonlinear conservation
// laws", 2024, and N. Trask, P. Bochev and M. Perego, "A conservative, consistent, and scalable
// meshfree mimetic method", 2020; SBP and the moment conditions in the sense of J. Glaubitz,
// J. Nordström and P. Öffner, "Summation-by-parts operators for general function spaces", 2023),
// on the kernel's neighbour graph (J ~ I when |x_J − x_I| < support), no mirror particles:
//   1. the antisymmetric SPH pair terms  S⁰_IJ = −Δx_I Δx_J ∂w_IJ/∂x  (> 0 for J > I);
//   2. S = S⁰ + Δ, Δ antisymmetric on the same edges, the smallest correction in the norm
//      Σ_{I<J} Δ_IJ²/a_IJ (a_IJ = h·w_IJ > 0: near pairs are corrected more than far ones) plus
//      Σ_I Σ_k μ_k R_Ik², subject to R_I0 = 0, where row I's moments d = x_J − x_I are asked for
//        R_I0 = Σ_J S_IJ − t_I,  t = (+½, 0, …, 0, −½)       exact: Q·1 = 0 below (hard);
//        R_I1 = Σ_J S_IJ d/Δx_I − 1                          H_I = Δx_I, the cell (μ_1);
//        R_I2 = Σ_J S_IJ d²/Δx_I²                            exact for quadratics (μ_2);
//        R_I3 = Σ_J S_IJ d³/Δx_I³                            the cubic term (μ_3): zero makes
//                                         a uniform interior fourth order, (−1, 8, 0, −8, 1)/12Δx.
//      Why these three (docs/findings.md, finding 6): with the row sums alone (μ = 0), H is
//      whatever the correction leaves, as low as 0.28 Δx_I at jitter 0.49, and such a "light"
//      particle rattles as the pulse passes, so a probe next to it reads a larger error (0.37–0.40
//      against 0.30–0.33 at jitter 0.45); the cubic term removes most of the dispersion of the
//      wide SPH stencil (the ringing behind a front); the quadratic term aims at the first-order
//      error a jittered layout leaves (it lowers it; it cannot remove it). The three cannot all be
//      met on a small graph (h/Δx = 1.2 has about 2N edges for up to 4N conditions), so they
//      are weighed, not imposed: SBP and exactness for linears do not depend on them.
//      The row sums are met exactly by the unknowns chosen (the code's step 2: the pairs that
//      skip a particle are free, each nearest pair carries the rest of its gap's flux ½); what
//      is left is an unconstrained least-squares problem with a banded, well-conditioned
//      normal matrix (band_factor below, O(N b⁴) for b neighbours on one side), so the
//      coefficients keep their digits at any N;
//   3. what rounding leaves in the row sums is cleared gap by gap: row I sums to F_I − F_{I−1},
//      where F_I = Σ_{K ≤ I < J} S_KJ is the flux across the gap (x_I, x_{I+1}) and must be ½;
//      each F_I is summed locally and ½ − F_I added to S_{I,I+1} (subtracted from S_{I+1,I}),
//      so the row sums hold to a few ε however large N;
//   4. Q = S + B/2 (Q + Qᵀ = B because S is antisymmetric; Q·1 = S·1 + B·1/2 = 0);
//   5. exactness for linears, D x = 1, means Q x = H·1: H_I = (Qx)_I = Σ_J Q_IJ (x_J − x_I)
//      (Q·1 = 0), close to the cell Δx_I (half cells at the ends), and Σ_I H_I = x_N − x_1;
//   6. D_IJ = Q_IJ / H_I, stored in the rows of sph::neighbour_operator(P).
// With only nearest neighbours in the support (h/Δx small) the row sums fix S alone and this is
// exactly the textbook SBP operator: (u_{I+1} − u_{I−1})/(x_{I+1} − x_{I−1}) inside, one-sided
// at the ends, H = Δx_I. The weights μ (Weights below) were chosen by a sweep of the bar of
// Fig. 4 at n = 501: 3 kernels, h/Δx 1 … 3, jitter 0 … 0.45, 24 seeds (the numbers are
// in docs/findings.md, finding 6).
// Cost: O(N b⁴) time, b the neighbours on one side (2 at h/Δx = 1.2, 4 at 2); memory O(N b) for
// the operator and, a long layout being solved in blocks (sbp_build), O(b²) per block particle.
// Throws std::invalid_argument naming the particles when two consecutive ones are not
// neighbours (the graph is cut: h too small for the largest gap) and when some H_I ≤ 0.
// Accuracy: exact for constants and linears at every particle, ends included; on a uniform
// layout fourth order inside where the graph allows (h/Δx ≥ 1), about second at the ends.
//
// How a scene uses it (tests/test_sbp.cpp checks this): on the REAL particles only, no mirrors,
// D_σ = D_v = D, the end values imposed strongly (σ_1 = p(t), v_N = 0 set after each update,
// the computed rates of those two entries discarded). With zero data,
// d/dt ½(ρ vᵀHv + σᵀHσ/E) = vᵀQσ + σᵀQv = vᵀ(Q + Qᵀ)σ = v_N σ_N − v_1 σ_1 = 0 exactly: the rows
// kept form a matrix skew-adjoint in that energy norm, every eigenvalue imaginary.
struct SBP {
  sph::Operator D;  // D = H⁻¹Q on the neighbour windows
  Vec H;            // the diagonal norm, H_I > 0 (≈ Δx_I)
};
// The weights μ_1, μ_2, μ_3 of step 2 (all zero: the row sums alone, the first construction),
// and μ_0 of sbp2's Σ S_IJ² (below; sbp has none).
struct Weights {
  double cell = 1e4, quadratic = 10, cubic = 10, size = 0;
};

// ---------------------------------------------------------------------------------------
// sbp2 — the same summation-by-parts operator, and EXACT FOR QUADRATICS in every row, ends
// included, on any strictly increasing layout: second order where sbp is first order on a
// jittered layout. Built by the same code (sbp_build below, degree 2) with two changes.
//   a. Exactness for x², D x² = 2x, is a constraint, not a weight. With Q·1 = 0 and H = Qx it
//      reads Σ_J S_IJ (x_J − x_I)² = 0 in every row, and like the row sums it has a flux form:
//      row I's second moment is G_I − G_{I−1}, G_I = Σ_{K ≤ I < J} S_KJ (x_J − x_K)² the
//      moment carried across the gap (x_I, x_{I+1}) (the pairs inside cancel: d² is symmetric,
//      S antisymmetric), and G_{−1} = 0 at the left end. So: G_I = 0 for every gap, one
//      constraint per gap on the pairs crossing it, well conditioned (no differences of rows).
//      They are imposed by the method of multipliers (an augmented Lagrangian): the objective
//      plus ω Σ (G_I)², the same banded factors reused, the targets moved by the multipliers
//      until G holds to round-off (about ten back-substitutions).
//   b. The pairs that cross a gap must include pairs that skip two particles: the nearest
//      pair carries the flux ½ (row sums), and G_I = 0 needs a negative coefficient somewhere
//      (½ (x_{I+1} − x_I)² > 0 on its own). A ±2 stencil has N − 2 free pairs for N − 1 gaps:
//      over-determined. So every particle must reach its third neighbour on each side (the
//      support κh longer than any three consecutive gaps: h/Δx > 1.5 on a uniform layout, up
//      to 2 for jitter 0.49, with the cubic spline or Wendland C2; a third less with the quintic),
//      or sbp2 refuses, naming the particles and the smallest h/Δx that works on the layout.
// A consequence (Hicken, Del Rey Fernández and Zingg, 2016): H is then a positive quadrature
// exact for cubics (vᵀ(Q + Qᵀ)w = vᵀBw for v, w ∈ {1, x, x²}), so it cannot be the cells; the
// weight μ_1 keeps it as close to them as the constraints allow. On a uniform interior G = 0
// also zeroes the third moment: those rows are fourth order.
// Its weights (Weights2): μ_1 = 10⁴ (H near the cells), μ_3 = 10 (a small cubic moment: less
// dispersion), and μ_0 = 10 on Σ_{I<J} S_IJ², which keeps the coefficients, and with them the
// spectral radius and the stable Δt, moderate where a layout is rough: without it the
// smallest stable c·Δt/Δx of the bar fell to 0.16 at jitter 0.45, h/Δx = 2.5. A support of
// about five spacings (h/Δx = 2.5 with the cubic spline) leaves the freedom this needs; at the
// smallest h the stable c·Δt/Δx drops (docs/findings.md, finding 8, has the sweep).
struct Weights2 : Weights {
  Weights2() { cell = 1e4, quadratic = 0, cubic = 10, size = 10; }
};
// The smoothing length the programs use for sbp2 where a study compares methods: a support of
// five mean spacings for a kernel of support 2h (h/Δx = 2.5: the cubic spline, Wendland C2), six
// for the quintic's 3h (h/Δx = 2): at five, one quintic layout in 181 (n = 101, jitter 0.49,
// seed 45) had its stable c·Δt/Δx at 0.294, below the scenes' 0.3; at six the least is 0.61.
inline double sbp2_h_ratio(const sph::Kernel& K) { return K.support > 2 ? 6 / K.support : 5 / K.support; }
// A number as "%.3g" prints it, for messages; a threshold (already rounded up) as "%.2f".
inline std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}
inline std::string two_decimals(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

// Factors a symmetric positive definite band matrix K of size M, half bandwidth w, stored
// K(i, i − k) at band[i·(w + 1) + k], in place: K = G·diag(d)·Gᵀ, G unit lower triangular; O(M w²).
// Throws when a pivot is not positive. band_back then solves K y = r in place, O(M w) a time.
inline void band_factor(Vec& band, std::size_t M, std::size_t w) {
  const std::size_t W = w + 1;
  for (std::size_t i = 0; i < M; ++i) {
    double* Gi = &band[i * W];  // Gi[k] = G(i, i − k)
    for (std::size_t k = std::min(w, i); k >= 1; --k) {  // G(i, j), j = i − k, left to right
      const double* Gj = &band[(i - k) * W];
      double s = Gi[k];
      for (std::size_t m = k + 1; m <= std::min(w, i); ++m) s -= Gi[m] * band[(i - m) * W] * Gj[m - k];  // l = i − m: G(i,l) d_l G(j,l)
      Gi[k] = s / Gj[0];
    }
    double d = Gi[0];
    for (std::size_t k = 1; k <= std::min(w, i); ++k) d -= Gi[k] * Gi[k] * band[(i - k) * W];
    if (!(d > 0)) throw std::invalid_argument("the correction's least-squares system is singular at unknown " + std::to_string(i));
    Gi[0] = d;
  }
}
inline void band_back(const Vec& band, std::size_t M, std::size_t w, Vec& r) {
  const std::size_t W = w + 1;
  for (std::size_t i = 0; i < M; ++i)  // G z = r, then y = G⁻ᵀ (z / d)
    for (std::size_t k = 1; k <= std::min(w, i); ++k) r[i] -= band[i * W + k] * r[i - k];
  for (std::size_t i = M; i-- > 0;) {
    r[i] /= band[i * W];
    for (std::size_t k = 1; k <= w && i + k < M; ++k) r[i] -= band[(i + k) * W + k] * r[i + k];
  }
}

// Step 2 on the particles P alone: the pair values S_KJ (K < J < last[K], the neighbours to the
// right), put(K, J, S_KJ) called for each. sbp_build calls it on the whole layout or on blocks.
template <class Put>
void sbp_pairs(const sph::Particles& P, const Weights& mu, int degree, const Put& put) {
  const std::size_t N = P.size(), reach = degree == 2 ? 3 : 1;
  std::vector<std::size_t> last(N);
  std::size_t b = 1;  // neighbours on one side
  for (std::size_t I = 0; I < N; ++I) last[I] = P.near(P.x[I]).second, b = std::max(b, last[I] - 1 - I);
  // 2. Row sums exact by construction: with t = (½, 0, …, 0, −½) they hold exactly when the
  //    flux across every gap (x_I, x_{I+1}), F_I = Σ_{K ≤ I < J} S_KJ, is ½. So the unknowns are
  //    the values z of the pairs that skip a particle (J ≥ I + 2), and each nearest pair carries
  //    the rest of its gap's flux, S_{I,I+1} = ½ − Σ_{pairs skipping over gap I} z. The weighed
  //    conditions and Σ (S − S⁰)²/a are then a least-squares problem in z with no constraint
  //    left, whose normal matrix is banded and well conditioned (no graph Laplacian: the
  //    coefficients keep their digits at any N, so a uniform layout's interior rows come out
  //    identical to round-off). Each term of the objective is ω (g·z − c)², g sparse.
  const double weight[4] = {0, mu.cell, degree == 2 ? 0 : mu.quadratic, mu.cubic};
  std::vector<std::size_t> offset(N + 1, 0);  // z index of pair (K, J), J ≥ K + 2: offset[K] + J − K − 2
  for (std::size_t K = 0; K < N; ++K) offset[K + 1] = offset[K] + (last[K] > K + 2 ? last[K] - K - 2 : 0);
  const std::size_t Z = offset[N];
  const auto pair_value = [&](std::size_t K, std::size_t J, std::vector<std::pair<std::size_t, double>>& g) {
    if (J >= K + 2) { g.push_back({offset[K] + J - K - 2, 1.0}); return 0.0; }  // S_KJ = z
    for (std::size_t L = K + 1 > b ? K + 1 - b : 0; L <= K; ++L)                  // S_{K,K+1} = ½ − Σ z
      for (std::size_t M = std::max(K + 1, L + 2); M < last[L]; ++M) g.push_back({offset[L] + M - L - 2, -1.0});
    return 0.5;
  };
  std::vector<std::pair<std::size_t, double>> g;
  // g with each unknown once (a nearest pair lists every pair skipping its gap, and neighbouring
  // pairs share them): the outer products below cost |g|².
  const auto compact = [](std::vector<std::pair<std::size_t, double>>& gg) {
    std::sort(gg.begin(), gg.end(), [](const auto& e, const auto& f) { return e.first < f.first; });
    std::size_t k = 0;
    for (std::size_t q = 0; q < gg.size(); ++q)
      if (k > 0 && gg[k - 1].first == gg[q].first) gg[k - 1].second += gg[q].second;
      else gg[k++] = gg[q];
    gg.resize(k);
  };
  const double a_min = degree == 2 ? 1e-3 * P.h * P.K.w(0, P.h) : 1e-300;
  // Calls term(g, c, ω) for every term ω (g·z − c)² of the objective.
  const auto terms = [&](const auto& term) {
    for (std::size_t K = 0; K + 1 < N; ++K)  // Σ (S_KJ − S⁰_KJ)² / a_KJ, over every pair
      for (std::size_t J = K + 1; J < last[K]; ++J) {
        g.clear();
        const double p = pair_value(K, J, g), s0 = -P.dx[K] * P.dx[J] * P.dw_dx(K, J);
        // (a pair at the support's very edge, w → 0, is held at S⁰ ≈ 0; w = 0 would divide by
        // zero; sbp2 needs its pairs up to the third neighbour, so it holds those at most as
        // firmly as a pair with 10⁻³ of the kernel's central value)
        const double a = P.h * P.w(P.x[K], J);
        compact(g);
        term(g, s0 - p, 1 / std::max(a, J <= K + reach ? a_min : 1e-300));
        if (mu.size > 0) term(g, -p, mu.size);
      }
    for (std::size_t I = 0; I < N; ++I)  // μ_k R_Ik², R_Ik = Σ_J S_IJ (d/Δx_I)^k − target
      for (int k = 1; k < 4; ++k) {
        if (!(weight[k] > 0)) continue;
        g.clear();
        double c = k == 1 ? 1 : 0;
        const std::size_t lo = I + 1 > b + 1 ? I - b : 0, hi = last[I];
        for (std::size_t J = lo; J < hi; ++J) {
          if (J == I || (J < I && last[J] <= I)) continue;  // not a neighbour
          const double r = (P.x[J] - P.x[I]) / P.dx[I], m = k == 1 ? r : k == 2 ? r * r : r * r * r;
          const double sign = J > I ? 1 : -1;  // S_IJ = ±(pair)
          const std::size_t from = g.size();
          const double p = J > I ? pair_value(I, J, g) : pair_value(J, I, g);
          for (std::size_t q = from; q < g.size(); ++q) g[q].second *= sign * m;
          c -= sign * m * p;
        }
        compact(g);
        term(g, c, weight[k]);
      }
  };
  // sbp2's constraints, one per gap (x_I, x_{I+1}): G_I = Σ_{K ≤ I < J} S_KJ (x_J − x_K)² = 0,
  // with S_{I,I+1} = ½ − Σ z: Σ_{z crossing I} z ((x_J − x_K)² − d²) = −½ d², d = x_{I+1} − x_I.
  const double dx_mean = sph::mean_spacing(P.x);
  const auto constraints = [&](const auto& row) {
    if (degree != 2) return;
    for (std::size_t I = 0; I + 1 < N; ++I) {
      g.clear();
      const double d = (P.x[I + 1] - P.x[I]) / dx_mean;  // in mean spacings: every row of the same scale
      for (std::size_t K = I + 1 > b ? I + 1 - b : 0; K <= I; ++K)
        for (std::size_t J = std::max(I + 1, K + 2); J < last[K]; ++J) {
          const double r = (P.x[J] - P.x[K]) / dx_mean;
          g.push_back({offset[K] + J - K - 2, r * r - d * d});
        }
      row(I, g, -0.5 * d * d);
    }
  };
  std::size_t w = 0;  // half bandwidth of the normal matrix
  const auto widen = [&](const auto& gg) {
    std::size_t lo = Z, hi = 0;
    for (const auto& e : gg) lo = std::min(lo, e.first), hi = std::max(hi, e.first);
    if (hi > lo) w = std::max(w, hi - lo);
  };
  terms([&](const auto& gg, double, double) { widen(gg); });
  constraints([&](std::size_t, const auto& gg, double) { widen(gg); });
  Vec band(Z * (w + 1), 0), rhs(Z, 0), z(Z, 0);
  const auto add = [&](const auto& gg, double c, double omega) {
    for (const auto& e : gg) {
      rhs[e.first] += omega * c * e.second;
      for (const auto& f : gg)
        if (f.first <= e.first) band[e.first * (w + 1) + (e.first - f.first)] += omega * e.second * f.second;
    }
  };
  terms(add);
  // The constraints by the method of multipliers (augmented Lagrangian): the objective plus
  // ω Σ (G_I − target)², whose minimum misses the constraints by O(1/ω), is solved again with the
  // targets moved by the multipliers λ_I += ω (G_I − target) until the constraints hold to
  // round-off; the banded factors are made once and each pass is one back-substitution.
  const double omega = degree == 2 ? 10 * std::max(1 / a_min, mu.cell + mu.cubic) : 0;
  constraints([&](std::size_t, const auto& gg, double c) { add(gg, c, omega); });
  if (Z > 0) band_factor(band, Z, w);
  std::vector<std::size_t> row_start = {0}, col;  // the constraints, kept as rows (index, coefficient)
  Vec coef, target;
  constraints([&](std::size_t, const auto& gg, double c) {
    for (const auto& e : gg) col.push_back(e.first), coef.push_back(e.second);
    row_start.push_back(col.size()), target.push_back(c);
  });
  Vec lambda(target.size(), 0);
  int passes = 0;
  Vec best;  // the pass that missed the constraints least (the last may be a little worse)
  double best_miss = INFINITY;
  for (double before = INFINITY; Z > 0;) {
    z = rhs;
    for (std::size_t I = 0; I < target.size(); ++I)
      for (std::size_t q = row_start[I]; q < row_start[I + 1]; ++q) z[col[q]] -= lambda[I] * coef[q];
    band_back(band, Z, w, z);
    double miss = 0;
    for (std::size_t I = 0; I < target.size(); ++I) {
      double G = -target[I];
      for (std::size_t q = row_start[I]; q < row_start[I + 1]; ++q) G += coef[q] * z[col[q]];
      lambda[I] += omega * G, miss = std::max(miss, std::abs(G));
    }
    if (miss < best_miss) best_miss = miss, best = z;
    // held, at the rounding floor (~10⁻¹⁴), or no longer falling; at most 500 passes
    if (!(miss > 1e-15 && miss < 0.9 * before) || ++passes == 500) break;
    before = miss;
  }
  if (!best.empty()) z = best;
  for (std::size_t K = 0; K + 1 < N; ++K)
    for (std::size_t J = K + 1; J < last[K]; ++J) {
      g.clear();
      double s = pair_value(K, J, g);
      for (const auto& e : g) s += e.second * z[e.first];
      put(K, J, s);
    }
}

// The common construction of sbp (degree 1) and sbp2 (degree 2, exact for quadratics: below);
// core: the block length of step 2 (a layout up to about twice that is solved in one piece).
inline SBP sbp_build(const sph::Particles& P, const Weights& mu, int degree, std::size_t core = 4096) {
  const std::size_t N = P.size();
  const auto where = [&](std::size_t I) { return "particle " + std::to_string(I) + " at x = " + std::to_string(P.x[I]); };
  const char* name = degree == 2 ? "sbp2" : "sbp";
  SBP out{sph::neighbour_operator(P), Vec(N, 0)};
  sph::Operator& D = out.D;
  // The graph: particle I's neighbours to its right are I + 1 … last[I] − 1; consecutive
  // particles must be neighbours, or no flux can cross the gap between them (sbp2: every
  // particle must reach its third neighbour on each side, see sbp2).
  std::vector<std::size_t> last(N);
  std::size_t b = 1;  // neighbours on one side
  const std::size_t reach = degree == 2 ? 3 : 1;
  if (degree == 2 && N < 5)
    throw std::invalid_argument("sbp2 needs at least 5 particles (three neighbours on each side of the middle one), got " +
                                std::to_string(N));
  double widest = 0;  // the widest span of `reach` consecutive gaps
  for (std::size_t I = 0; I < N; ++I) {
    last[I] = P.near(P.x[I]).second;
    b = std::max(b, last[I] - 1 - I);
    if (I + std::min(reach, N - 1) < N) widest = std::max(widest, P.x[I + std::min(reach, N - 1)] - P.x[I]);
  }
  for (std::size_t I = 0; I + 1 < N; ++I) {
    const std::size_t J = std::min(I + reach, N - 1);
    // (sbp2 decides by the distances, not by the rounding of a particle at the support's edge)
    if (degree == 2 ? P.x[J] - P.x[I] < P.support() * (1 - 1e-12) : last[I] > J) continue;
    const double dx = sph::mean_spacing(P.x), need = std::floor(widest / (P.K.support * dx) * 100 + 1e-9) / 100 + 0.01;
    if (degree == 2)
      throw std::invalid_argument("sbp2: " + where(I) + " and particle " + std::to_string(J) + " at x = " +
                                  std::to_string(P.x[J]) + " are not within the support " +
                                  std::to_string(P.support()) + " (h = " + short_number(P.h / dx) +
                                  " dx): exactness for quadratics needs three neighbours on each side; use a larger "
                                  "h, h/dx >= " + two_decimals(need) + " on this layout" +
                                  (sbp2_h_ratio(P.K) > need ? " (" + short_number(sbp2_h_ratio(P.K)) +
                                                                  ", a support of five or six spacings, is what the studies use)"
                                                            : std::string()));
    throw std::invalid_argument("sbp: " + where(I) + " and particle " + std::to_string(J) + " at x = " +
                                std::to_string(P.x[J]) + " are farther apart than the support " +
                                std::to_string(P.support()) + ": the neighbour graph is cut; use a larger h");
  }
  // 2. The pairs (sbp_pairs). The correction's influence decays fast along the layout (about
  //    10⁻² every ten particles at h/Δx = 2.5, measured; slower at a larger h), so a long layout
  //    is solved in overlapping blocks, each as if it were the whole layout, keeping the pairs
  //    that start in the block's core: the result equals the one-piece solve to that solve's own
  //    reproducibility (10⁻¹¹ to 10⁻⁹ of the coefficients: the least-squares problem is
  //    ill-conditioned), and the band matrix is a block's, not the layout's (memory O(block)).
  //    sbp2's constraints G = 0 at a seam mix two solves, so they are met again there (below).
  const std::size_t margin = std::max<std::size_t>(256, 64 * b);
  const auto put = [&](std::size_t K, std::size_t J, double s) { D.at(K, J) = s, D.at(J, K) = -s; };
  try {  // (band_factor's error, said for this operator)
  if (N / 2 <= core + margin) {
    sbp_pairs(P, mu, degree, put);
  } else {  // the blocks on every core: each writes the pairs of its own core, no two the same
    parallel_for((N + core - 1) / core, [&](std::size_t k) {
      const std::size_t c0 = k * core, c1 = std::min(N, c0 + core);
      const std::size_t e0 = c0 > margin ? c0 - margin : 0, e1 = std::min(N, c1 + margin);
      const sph::Particles block(Vec(P.x.begin() + long(e0), P.x.begin() + long(e1)), P.h, P.K);
      sbp_pairs(block, mu, degree, [&](std::size_t K, std::size_t J, double s) {
        if (K + e0 >= c0 && K + e0 < c1) put(K + e0, J + e0, s);
      });
    });
    // sbp2 at each seam c0: the gaps [c0 − 2b, c0 + 2b) get the smallest change δ of the pairs
    // that skip a particle and lie inside them (each nearest pair changed by minus the δ of the
    // pairs skipping its gap, so the fluxes F stay ½) that makes their G zero again:
    // δ = −Cᵀ(CCᵀ)⁻¹ G, C the constraints' rows there (a few dozen: a dense solve).
    for (std::size_t c0 = core; degree == 2 && c0 < N; c0 += core) {
      const double dx = sph::mean_spacing(P.x);
      const std::size_t g0 = c0 > 2 * b ? c0 - 2 * b : 0, g1 = std::min(N - 1, c0 + 2 * b);
      std::vector<std::pair<std::size_t, std::size_t>> z;  // the pairs (K, J) moved
      for (std::size_t K = g0; K < g1; ++K)
        for (std::size_t J = K + 2; J < last[K] && J <= g1; ++J) z.push_back({K, J});
      const std::size_t m = g1 - g0;
      Vec C(m * z.size(), 0), G(m, 0);  // C(g, q) = ∂G_g/∂z_q, G_g in mean spacings²
      for (std::size_t g = g0; g < g1; ++g) {
        const double d = (P.x[g + 1] - P.x[g]) / dx;
        for (std::size_t K = g + 1 > b ? g + 1 - b : 0; K <= g; ++K)
          for (std::size_t J = g + 1; J < last[K]; ++J) {
            const double r = (P.x[J] - P.x[K]) / dx;
            G[g - g0] += D.at(K, J) * r * r;
          }
        for (std::size_t q = 0; q < z.size(); ++q)
          if (z[q].first <= g && g < z[q].second) {
            const double r = (P.x[z[q].second] - P.x[z[q].first]) / dx;
            C[(g - g0) * z.size() + q] = r * r - d * d;
          }
      }
      Vec band(m * m, 0);  // CCᵀ as a band of half width m − 1 (band_factor's storage)
      for (std::size_t i = 0; i < m; ++i)
        for (std::size_t k = 0; k <= i; ++k)
          for (std::size_t q = 0; q < z.size(); ++q) band[i * m + k] += C[i * z.size() + q] * C[(i - k) * z.size() + q];
      band_factor(band, m, m - 1);
      band_back(band, m, m - 1, G);  // y = (CCᵀ)⁻¹ G
      for (std::size_t q = 0; q < z.size(); ++q) {
        double delta = 0;
        for (std::size_t i = 0; i < m; ++i) delta -= C[i * z.size() + q] * G[i];
        const auto [K, J] = z[q];
        D.at(K, J) += delta, D.at(J, K) -= delta;
        for (std::size_t g = K; g < J; ++g) D.at(g, g + 1) -= delta, D.at(g + 1, g) += delta;
      }
    }
  }
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(name) + ": " + e.what() + ": the layout is too irregular for this construction" +
                                (degree == 2 ? " (sbp, exact for linears, builds on it)" : ""));
  }
  // 3. Row I's sum is F_I − F_{I−1}, F_I = Σ_{K ≤ I < J} S_KJ the flux across the gap (I, I + 1),
  // whose target is Σ_{K ≤ I} t_K = ½: each flux is summed locally and its rounding put on the
  // pair (I, I + 1), the one pair that crosses only that gap, so nothing accumulates along N.
  for (std::size_t I = 0; I + 1 < N; ++I) {
    double F = 0;
    for (std::size_t K = I + 1 > b ? I + 1 - b : 0; K <= I; ++K)
      for (std::size_t J = I + 1; J < last[K]; ++J) F += D.at(K, J);
    D.at(I, I + 1) += 0.5 - F, D.at(I + 1, I) -= 0.5 - F;
  }
  // 4. Q = S + B/2, 5. H = Q x (as Σ_J Q_IJ (x_J − x_I)), 6. D = H⁻¹ Q.
  D.at(0, 0) -= 0.5, D.at(N - 1, N - 1) += 0.5;
  for (std::size_t I = 0; I < N; ++I) {
    double H = 0;
    for (std::size_t k = 0; k < D.width; ++k) H += D.c[I * D.width + k] * (P.x[D.first[I] + k] - P.x[I]);
    if (!(H > 0))
      throw std::invalid_argument(std::string(name) + ": the norm H_I = " + std::to_string(H / P.dx[I]) + " dx_I of " + where(I) +
                                  " is not positive: the layout is too irregular for h = " +
                                  std::to_string(P.h / sph::mean_spacing(P.x)) + " dx");
    out.H[I] = H;
    for (std::size_t k = 0; k < D.width; ++k) D.c[I * D.width + k] /= H;
  }
  // sbp2: what the constraints promise, checked row by row (a layout with too few particles for
  // the stencil can leave them unmet): Σ_J D_IJ (x_J − x_I)² = 0 to round-off of its terms.
  for (std::size_t I = 0; degree == 2 && I < N; ++I) {
    double m2 = 0, scale = 0;
    for (std::size_t k = 0; k < D.width; ++k) {
      const double d = P.x[D.first[I] + k] - P.x[I], t = D.c[I * D.width + k] * d * d;
      m2 += t, scale += std::abs(t);
    }
    if (!(std::abs(m2) <= 1e-10 * scale))
      throw std::invalid_argument("sbp2: cannot be exact for quadratics at " + where(I) + " (second moment " +
                                  short_number(m2 / scale) + " of its terms: the multipliers stalled); the layout is "
                                  "too irregular there for this construction (sbp, exact for linears, builds on it)");
  }
  return out;
}
inline SBP sbp(const sph::Particles& P, const Weights& mu = {}) { return sbp_build(P, mu, 1); }
inline sph::Operator sbp_dx(const sph::Particles& P) { return sbp(P).D; }
inline SBP sbp2(const sph::Particles& P, const Weights& mu = Weights2{}) { return sbp_build(P, mu, 2); }
inline sph::Operator sbp2_dx(const sph::Particles& P) { return sbp2(P).D; }

// sbp applied twice, for a second derivative: D·Z·D, Z the identity but for the last entry,
// zeroed when the right end is insulated (its slope is the datum 0: the flux (D T)_N = 0 enters
// the outer D). With the end values imposed strongly, ½ TᵀHT then only decreases:
// d/dt ½ TᵀHT = Tᵀ Q (Z D T) = [T (Z D T)] at the ends − (D T)ᵀ H Z (D T) ≤ 0, and the boundary
// term vanishes (T_1 and a hot T_N held, or the insulated flux zero). Width about 2w − 1.
inline sph::Operator sbp_dxx(const sph::Particles& P, bool insulated_right, int degree = 1) {
  const sph::Operator D = degree == 2 ? sbp2_dx(P) : sbp_dx(P);
  const std::size_t N = D.rows(), w = D.width;
  std::vector<std::size_t> first(N);
  std::size_t W = 1;  // the widest span of columns a row of D·D reaches
  for (std::size_t I = 0; I < N; ++I) {
    first[I] = D.first[D.first[I]];
    W = std::max(W, D.first[D.first[I] + w - 1] + w - first[I]);
  }
  for (std::size_t I = 0; I < N; ++I) first[I] = std::min(first[I], N - W);
  sph::Operator D2(first, W);
  for (std::size_t I = 0; I < N; ++I)
    for (std::size_t k = 0; k < w; ++k) {
      const std::size_t K = D.first[I] + k;
      if (insulated_right && K == N - 1) continue;  // (D T)_N = 0
      for (std::size_t j = 0; j < w; ++j) D2.at(I, D.first[K] + j) += D.c[I * w + k] * D.c[K * w + j];
    }
  return D2;
}

// The first-derivative methods a scene offers by name (--method).
inline const std::vector<std::string>& dx_names() {
  static const std::vector<std::string> names = {"cspm", "fd", "sbp", "sbp2"};
  return names;
}
// The methods that close their own ends (summation by parts on the real particles, the end
// values imposed strongly): a scene builds them without mirrors and ignores --boundary.
inline bool own_ends(const std::string& name) { return name == "sbp" || name == "sbp2"; }
inline sph::Builder dx_builder(const std::string& name) {
  if (name == "cspm") return sph::cspm_dx;  // Eq. 10
  if (name == "fd") return fd_dx;
  if (name == "sbp") return sbp_dx;  // summation by parts on any layout, no mirrors (see sbp)
  if (name == "sbp2") return sbp2_dx;  // the same, exact for quadratics (see sbp2)
  throw std::invalid_argument("unknown derivative method '" + name + "'");
}

}  // namespace methods
