// sbp.cpp — the construction of the summation-by-parts operators sbp and sbp2 declared and
// explained in sbp.hpp (steps 1–6 there), compiled once rather than in every program.
#include "sbp.hpp"
#include "examples/support/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace methods {

namespace {

// Room for size doubles in v, whose contents are dropped: an array too small is freed before a
// new one is taken, with a quarter more for the blocks to come (reserve alone would copy the old
// one into the new and hold both at once: a block's band matrix twice, hundreds of MB at a large h).
void make_room(Vec& v, std::size_t size) {
  if (v.capacity() >= size) return;
  Vec().swap(v);
  v.reserve(size + size / 4);
}

// Factors a symmetric positive definite band matrix K of size M, half bandwidth w, stored
// K(i, i − k) at K[i·(w + 1) + k], into band (K itself, or a copy made row by row as the factor
// reaches it): K = G·diag(d)·Gᵀ, G unit lower triangular; O(M w²). Throws when a pivot is not
// positive. band_back then solves K y = r in place, O(M w) a time. (The sums run from the far
// end of the band to the near one, so that a row waits for the value just computed only at its
// last term: the rows' additions overlap, 1.6 to 1.8 times as fast as the other order here.)
void band_factor(Vec& band, std::size_t M, std::size_t w, const Vec* K = nullptr) {
  const std::size_t W = w + 1;
  if (K) make_room(band, K->size());
  if (K) band.resize(K->size());  // (each row copied below, before it is read)
  Vec e(W);  // e[m] = G(i, l) d_l, l = i − m
  for (std::size_t i = 0; i < M; ++i) {
    double* Gi = &band[i * W];  // Gi[k] = G(i, i − k)
    if (K) std::copy(K->begin() + long(i * W), K->begin() + long(i * W + W), Gi);
    for (std::size_t k = std::min(w, i); k >= 1; --k) {  // G(i, j), j = i − k, left to right
      const double* Gj = &band[(i - k) * W];
      double s = Gi[k];
      for (std::size_t m = std::min(w, i); m > k; --m) s -= e[m] * Gj[m - k];  // G(i,l) d_l G(j,l)
      Gi[k] = s / Gj[0];
      e[k] = Gi[k] * band[(i - k) * W];
    }
    double d = Gi[0];
    for (std::size_t k = std::min(w, i); k >= 1; --k) d -= Gi[k] * Gi[k] * band[(i - k) * W];
    if (!(d > 0)) throw std::invalid_argument("the correction's least-squares system is singular at unknown " + std::to_string(i));
    Gi[0] = d;
  }
}
void band_back(const Vec& band, std::size_t M, std::size_t w, Vec& r) {
  const std::size_t W = w + 1;
  for (std::size_t i = 0; i < M; ++i)  // G z = r, then y = G⁻ᵀ (z / d)
    for (std::size_t k = std::min(w, i); k >= 1; --k) r[i] -= band[i * W + k] * r[i - k];
  for (std::size_t i = M; i-- > 0;) {
    r[i] /= band[i * W];
    for (std::size_t k = std::min(w, M - 1 - i); k >= 1; --k) r[i] -= band[(i + k) * W + k] * r[i + k];
  }
}

constexpr int cap_passes = 3;  // step 2b's solves after the first, at most (Weights2::cap)

// The kernel's neighbour graph: particle I's neighbours to its right are I + 1 … last[I] − 1,
// b the most neighbours on one side.
struct Graph {
  std::vector<std::size_t> last;
  std::size_t b = 1;
  explicit Graph(const sph::Particles& P) : last(P.size()) {
    for (std::size_t I = 0; I < P.size(); ++I) {
      last[I] = P.near(P.x[I]).second;
      b = std::max(b, last[I] - 1 - I);
    }
  }
};

std::string where(const sph::Particles& P, std::size_t I) { return "particle " + std::to_string(I) + " at x = " + std::to_string(P.x[I]); }

// Consecutive particles must be neighbours, or no flux can cross the gap between them (sbp2:
// every particle must reach its third neighbour on each side, see sbp2); refused otherwise,
// sbp2 with the smallest h/dx that works on the layout.
void refuse_cut_graph(const sph::Particles& P, const Graph& graph, int degree) {
  const std::size_t N = P.size(), reach = degree == 2 ? 3 : 1;
  if (degree == 2 && N < 5)
    throw std::invalid_argument("sbp2 needs at least 5 particles (three neighbours on each side of the middle one), got " +
                                std::to_string(N));
  for (std::size_t I = 0; I + 1 < N; ++I) {
    const std::size_t J = std::min(I + reach, N - 1);
    // (sbp2 decides by the distances, not by the rounding of a particle at the support's edge)
    if (degree == 2 ? P.x[J] - P.x[I] < P.support() * (1 - 1e-12) : graph.last[I] > J) continue;
    double widest = 0;  // the widest span of `reach` consecutive gaps
    for (std::size_t K = 0, span = std::min(reach, N - 1); K + span < N; ++K) widest = std::max(widest, P.x[K + span] - P.x[K]);
    const double dx = sph::mean_spacing(P.x), need = std::floor(widest / (P.K.support * dx) * 100 + 1e-9) / 100 + 0.01;
    if (degree == 2)
      throw std::invalid_argument("sbp2: " + where(P, I) + " and particle " + std::to_string(J) + " at x = " +
                                  std::to_string(P.x[J]) + " are not within the support " +
                                  std::to_string(P.support()) + " (h = " + short_number(P.h / dx) +
                                  " dx): exactness for quadratics needs three neighbours on each side; use a larger "
                                  "h, h/dx >= " + two_decimals(need) + " on this layout" +
                                  (sbp2_h_ratio(P.K) > need ? " (" + short_number(sbp2_h_ratio(P.K)) +
                                                                  ", a support of five or six spacings, is what the studies use)"
                                                            : std::string()));
    throw std::invalid_argument("sbp: " + where(P, I) + " and particle " + std::to_string(J) + " at x = " +
                                std::to_string(P.x[J]) + " are farther apart than the support " +
                                std::to_string(P.support()) + ": the neighbour graph is cut; use a larger h");
  }
}

// Step 2 on the particles P alone (the whole layout or a block of it, see solve_pairs).
// Row sums exact by construction: with t = (½, 0, …, 0, −½) they hold exactly when the flux
// across every gap (x_I, x_{I+1}), F_I = Σ_{K ≤ I < J} S_KJ, is ½. So the unknowns are the values
// z of the pairs that skip a particle (J ≥ I + 2), and each nearest pair carries the rest of its
// gap's flux, S_{I,I+1} = ½ − Σ_{pairs skipping over gap I} z. The weighed conditions and
// Σ (S − S⁰)²/a are then a least-squares problem in z with no constraint left, whose normal
// matrix is banded and well conditioned (no graph Laplacian: the coefficients keep their digits
// at any N, so a uniform layout's interior rows come out identical to round-off). Each term of
// the objective is ω (g·z − c)², g sparse; sbp2 adds its constraints G_I = 0 (below).
struct Correction : Graph {  // (on P's graph: last and b)
  using Row = std::vector<std::pair<std::size_t, double>>;  // a sparse g: (index in z, coefficient)
  const sph::Particles& P;
  const Weights& mu;
  const int degree;
  const std::size_t N = P.size(), reach = degree == 2 ? 3 : 1;
  const double weight[4] = {0, mu.cell, degree == 2 ? 0 : mu.quadratic, mu.cubic};  // μ_k of moment k
  const double a_min = degree == 2 ? 1e-3 * P.h * P.K.w(0, P.h) : 1e-300, dx_mean = sph::mean_spacing(P.x);
  const double omega = degree == 2 ? 10 * std::max(1 / a_min, mu.cell + mu.cubic) : 0;  // (see assemble)
  std::vector<std::size_t> offset = std::vector<std::size_t>(N + 1, 0);  // z index of (K, J ≥ K + 2): offset[K] + J − K − 2
  std::size_t Z = 0, w = 0;  // the unknowns z; the half bandwidth of the normal matrix
  Vec cubic_factor = Vec(N, 1);  // the cubic weight's factor per row, 1 until step 2b
  Row g;                         // the row being built
  Vec &band, &unfactored, rhs, z;
  std::vector<std::size_t> row_start = {0}, col;  // the constraints, kept as rows (index, coefficient)
  Vec coef, target, lambda;
  bool held = false;  // the last solve() went to round-off
  Correction(const sph::Particles& P_, const Weights& mu_, int degree_, Vec& band_, Vec& unfactored_)
      : Graph(P_), P(P_), mu(mu_), degree(degree_), band(band_), unfactored(unfactored_) {
    for (std::size_t K = 0; K < N; ++K) offset[K + 1] = offset[K] + (last[K] > K + 2 ? last[K] - K - 2 : 0);
    Z = offset[N];
  }
  // S_KJ (K < J) as a constant, returned, plus Σ g z, its terms appended to g
  double pair_value(std::size_t K, std::size_t J) {
    if (J >= K + 2) { g.push_back({offset[K] + J - K - 2, 1.0}); return 0.0; }  // S_KJ = z
    for (std::size_t L = K + 1 > b ? K + 1 - b : 0; L <= K; ++L)                  // S_{K,K+1} = ½ − Σ z
      for (std::size_t M = std::max(K + 1, L + 2); M < last[L]; ++M) g.push_back({offset[L] + M - L - 2, -1.0});
    return 0.5;
  }
  // g with each unknown once (a nearest pair lists every pair skipping its gap, and neighbouring
  // pairs share them): the outer products below cost |g|².
  static void compact(Row& gg) {
    std::sort(gg.begin(), gg.end(), [](const auto& e, const auto& f) { return e.first < f.first; });
    std::size_t k = 0;
    for (std::size_t q = 0; q < gg.size(); ++q)
      if (k > 0 && gg[k - 1].first == gg[q].first) gg[k - 1].second += gg[q].second;
      else gg[k++] = gg[q];
    gg.resize(k);
  }
  // μ_k R_Ik² for k = k0 … 3, R_Ik = Σ_J S_IJ (d/Δx_I)^k − target (the cubic one times the row's
  // factor of step 2b, 1 until then)
  template <class Term>
  void row_terms(std::size_t I, int k0, const Term& term) {
    for (int k = k0; k < 4; ++k) {
      if (!(weight[k] > 0)) continue;
      g.clear();
      double c = k == 1 ? 1 : 0;
      const std::size_t lo = I + 1 > b + 1 ? I - b : 0, hi = last[I];
      for (std::size_t J = lo; J < hi; ++J) {
        if (J == I || (J < I && last[J] <= I)) continue;  // not a neighbour
        const double r = (P.x[J] - P.x[I]) / P.dx[I], m = k == 1 ? r : k == 2 ? r * r : r * r * r;
        const double sign = J > I ? 1 : -1;  // S_IJ = ±(pair)
        const std::size_t from = g.size();
        const double p = J > I ? pair_value(I, J) : pair_value(J, I);
        for (std::size_t q = from; q < g.size(); ++q) g[q].second *= sign * m;
        c -= sign * m * p;
      }
      compact(g);
      term(g, c, k == 3 ? weight[k] * cubic_factor[I] : weight[k]);
    }
  }
  // Calls term(g, c, ω) for every term ω (g·z − c)² of the objective: step 1's S⁰ and the
  // smallest correction, then the moments.
  template <class Term>
  void objective(const Term& term) {
    for (std::size_t K = 0; K + 1 < N; ++K)  // Σ (S_KJ − S⁰_KJ)² / a_KJ, over every pair
      for (std::size_t J = K + 1; J < last[K]; ++J) {
        g.clear();
        const double p = pair_value(K, J), s0 = -P.dx[K] * P.dx[J] * P.dw_dx(K, J);
        // (a pair at the support's very edge, w → 0, is held at S⁰ ≈ 0; w = 0 would divide by
        // zero; sbp2 needs its pairs up to the third neighbour, so it holds those at most as
        // firmly as a pair with 10⁻³ of the kernel's central value)
        const double a = P.h * P.w(P.x[K], J);
        compact(g);
        term(g, s0 - p, 1 / std::max(a, J <= K + reach ? a_min : 1e-300));
        if (mu.size > 0) term(g, -p, mu.size);
      }
    for (std::size_t I = 0; I < N; ++I) row_terms(I, 1, term);
  }
  // sbp2's constraints, one per gap (x_I, x_{I+1}): G_I = Σ_{K ≤ I < J} S_KJ (x_J − x_K)² = 0,
  // with S_{I,I+1} = ½ − Σ z: Σ_{z crossing I} z ((x_J − x_K)² − d²) = −½ d², d = x_{I+1} − x_I.
  template <class Constraint>
  void constraints(const Constraint& row) {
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
  }
  void widen(const Row& gg) {  // w: at least the spread of g's unknowns
    std::size_t lo = Z, hi = 0;
    for (const auto& e : gg) lo = std::min(lo, e.first), hi = std::max(hi, e.first);
    if (hi > lo) w = std::max(w, hi - lo);
  }
  void add_to(Vec& normal, const Row& gg, double c, double om) {
    for (const auto& e : gg) {
      rhs[e.first] += om * c * e.second;
      for (const auto& f : gg)
        if (f.first <= e.first) normal[e.first * (w + 1) + (e.first - f.first)] += om * e.second * f.second;
    }
  }
  // The normal equations in band: each term ω (g·z − c)² adds ω g gᵀ and ω c g. The constraints
  // by the method of multipliers (augmented Lagrangian): the objective plus ω Σ (G_I − target)²,
  // whose minimum misses the constraints by O(1/ω), is solved again with the targets moved by the
  // multipliers λ_I += ω (G_I − target) until the constraints hold to round-off; the banded factors
  // are made once a solve and each pass is one back-substitution (solve).
  void assemble() {
    objective([&](const Row& gg, double, double) { widen(gg); });
    constraints([&](std::size_t, const Row& gg, double) { widen(gg); });
    const std::size_t size = Z * (w + 1);
    make_room(band, size);
    band.assign(size, 0);
    unfactored.clear();
    rhs.assign(Z, 0);
    z.assign(Z, 0);
    objective([&](const Row& gg, double c, double om) { add_to(band, gg, c, om); });
    constraints([&](std::size_t, const Row& gg, double c) {
      add_to(band, gg, c, omega);
      for (const auto& e : gg) col.push_back(e.first), coef.push_back(e.second);
      row_start.push_back(col.size());
      target.push_back(c);
    });
    lambda.assign(target.size(), 0);
  }
  // the normal matrix factored in band (from unfactored when kept, for step 2b)
  void factor() { if (Z > 0) band_factor(band, Z, w, unfactored.empty() ? nullptr : &unfactored); }
  // z from the factors and rhs, the multipliers kept; a pass of step 2b stops short of
  // round-off (it only needs the third moments)
  void solve(bool last_solve) {
    held = last_solve;
    if (Z == 0) return;
    int passes = 0;
    Vec best;  // the pass that missed the constraints least (the last may be a little worse)
    double best_miss = INFINITY;
    for (double before = INFINITY;;) {
      z = rhs;
      for (std::size_t I = 0; I < target.size(); ++I)
        for (std::size_t q = row_start[I]; q < row_start[I + 1]; ++q) z[col[q]] -= lambda[I] * coef[q];
      band_back(band, Z, w, z);
      double miss = 0;
      for (std::size_t I = 0; I < target.size(); ++I) {
        double G = -target[I];
        for (std::size_t q = row_start[I]; q < row_start[I + 1]; ++q) G += coef[q] * z[col[q]];
        lambda[I] += omega * G;
        miss = std::max(miss, std::abs(G));
      }
      if (miss < best_miss) {
        best_miss = miss;
        best = z;
      }
      // held, at the rounding floor (~10⁻¹⁴), or no longer falling; at most 500 passes
      if (!(miss > (last_solve ? 1e-15 : 1e-9) && miss < 0.9 * before) || ++passes == 500) break;
      before = miss;
    }
    if (!best.empty()) z = best;
  }
  double pair(std::size_t K, std::size_t J) {  // S_KJ from z
    g.clear();
    double s = pair_value(K, J);
    for (const auto& e : g) s += e.second * z[e.first];
    return s;
  }
  // 2b. (sbp2) The tail of the cubic moments cut (Weights2::cap): a row I at least a support from
  //     both ends (by index, as convergence's interior) whose |m3_I| exceeds cap·Δx² has its cubic
  //     weight multiplied by (|m3_I| / (cap·Δx²))² (at most 100 in all), into the normal matrix kept
  //     unfactored; true if some row was. Δx is the whole layout's mean spacing, in every block:
  //     blocks that capped differently, by even 10⁻⁴, would leave a seam the repair cannot make exact.
  bool reweigh_cubic(double dx_layout) {
    const std::size_t from = std::size_t(std::ceil(P.support() / dx_layout - 1e-9));
    Vec H(N, 0), C3(N, 0);  // Σ_J S_IJ d and Σ_J S_IJ d³ from the pairs
    for (std::size_t K = 0; K + 1 < N; ++K)
      for (std::size_t J = K + 1; J < last[K]; ++J) {
        const double p = pair(K, J), d = P.x[J] - P.x[K];
        H[K] += p * d;
        H[J] += p * d;
        C3[K] += p * d * d * d;
        C3[J] += p * d * d * d;
      }
    bool changed = false;
    for (std::size_t I = from; I + from < N; ++I) {
      const double over = std::abs(C3[I] / H[I]) / (mu.cap * dx_layout * dx_layout);  // |m3_I| / (cap·Δx²)
      if (!(over > 1) || cubic_factor[I] >= 100) continue;
      const double before = cubic_factor[I];
      cubic_factor[I] = std::min(100.0, before * over * over);
      changed = true;
      row_terms(I, 3, [&](const Row& gg, double c, double om) { add_to(unfactored, gg, c, om * (1 - before / cubic_factor[I])); });
    }
    return changed;
  }
};

// Step 2 on the particles P alone: the pair values S_KJ (K < J < last[K], the neighbours to the
// right), put(K, J, S_KJ) called for each. solve_pairs calls it on the whole layout or on blocks.
template <class Put>
void sbp_pairs(const sph::Particles& P, const Weights& mu, int degree, double dx_layout, const Put& put) {
  // (the two band arrays are reused from block to block by each thread: a block's are a few MB,
  // and fresh ones cost about as much in page faults, on this machine, as factoring them)
  thread_local Vec band, unfactored;
  Correction problem(P, mu, degree, band, unfactored);
  problem.assemble();
  const bool capped = degree == 2 && mu.cap > 0 && problem.weight[3] > 0;
  if (capped) unfactored.swap(band);  // (factored into band, row by row)
  problem.factor();
  problem.solve(!capped);
  for (int pass = 0; capped && pass < cap_passes; ++pass) {  // 2b., up to cap_passes more solves
    if (!problem.reweigh_cubic(dx_layout)) break;
    problem.factor();
    problem.solve(pass + 1 == cap_passes);
  }
  if (!problem.held) problem.solve(true);  // the same factors: the constraints to round-off
  for (std::size_t K = 0; K + 1 < P.size(); ++K)
    for (std::size_t J = K + 1; J < problem.last[K]; ++J) put(K, J, problem.pair(K, J));
}

// 3. Row I's sum is F_I − F_{I−1}, F_I = Σ_{K ≤ I < J} S_KJ the flux across the gap (I, I + 1),
// whose target is Σ_{K ≤ I} t_K = ½: each flux is summed locally and its rounding put on the
// pair (I, I + 1), the one pair that crosses only that gap, so nothing accumulates along N.
// The gaps from … to − 1 (every gap by default; a seam's own first, see meet_constraints_at_seam).
void clear_flux_rounding(const Graph& graph, sph::Operator& D, std::size_t from = 0, std::size_t to = SIZE_MAX) {
  const auto& [last, b] = graph;
  for (std::size_t I = from; I + 1 < last.size() && I < to; ++I) {
    double F = 0;
    for (std::size_t K = I + 1 > b ? I + 1 - b : 0; K <= I; ++K)
      for (std::size_t J = I + 1; J < last[K]; ++J) F += D.at(K, J);
    D.at(I, I + 1) += 0.5 - F;
    D.at(I + 1, I) -= 0.5 - F;
  }
}

// sbp2 at the seam c0 of two blocks: the gaps [c0 − 2b, c0 + 2b) get the smallest change δ of
// the pairs that skip a particle and lie inside them (each nearest pair changed by minus the δ
// of the pairs skipping its gap, so the fluxes F stay ½) that makes their G zero again:
// δ = −Cᵀ(CCᵀ)⁻¹ G, C the constraints' rows there (a few dozen: a dense solve). The fluxes are
// made ½ first: just past the seam a nearest pair is the right block's ½ minus the skipping pairs
// it solved itself, while those starting left of c0 are the left block's, which differ from them
// by the solves' reproducibility (10⁻⁸ at h = 6 Δx), so F misses ½ there by as much. Step 3 would
// put that miss on the nearest pair after G had been met, moving G_I by the miss times d², and
// the seam would be refused as not exact for quadratics; with F at ½ before, δ keeps it there
// and step 3 only moves rounding.
void meet_constraints_at_seam(const sph::Particles& P, const Graph& graph, std::size_t c0, double dx, sph::Operator& D) {
  const auto& [last, b] = graph;
  const std::size_t N = P.size();
  const std::size_t g0 = c0 > 2 * b ? c0 - 2 * b : 0, g1 = std::min(N - 1, c0 + 2 * b);
  clear_flux_rounding(graph, D, g0, g1);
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
    D.at(K, J) += delta;
    D.at(J, K) -= delta;
    for (std::size_t g = K; g < J; ++g) {
      D.at(g, g + 1) -= delta;
      D.at(g + 1, g) += delta;
    }
  }
}

// The particles a block of step 2 (solve_pairs) takes beyond its core on each side, for b
// neighbours on a side.
std::size_t block_margin(std::size_t b) { return std::max<std::size_t>(256, 64 * b); }

// 2. The pairs (sbp_pairs), S_KJ into D. The correction's influence decays fast along the layout
//    (about 10⁻² every ten particles at h/Δx = 2.5, measured; slower at a larger h), so a long
//    layout is solved in overlapping blocks, each as if it were the whole layout, keeping the
//    pairs that start in the block's core: the result equals the one-piece solve to that solve's
//    own reproducibility (10⁻¹¹ to 10⁻⁹ of the coefficients: the least-squares problem is
//    ill-conditioned), and the band matrix is a block's, not the layout's (memory O(block)).
//    sbp2's constraints G = 0 at a seam mix two solves, so they are met again there.
void solve_pairs(const sph::Particles& P, const Weights& mu, int degree, std::size_t core, const Graph& graph,
                 sph::Operator& D) {
  const std::size_t N = P.size(), margin = block_margin(graph.b);
  const double dx_layout = sph::mean_spacing(P.x);  // (a block's own would cap differently)
  const auto put = [&](std::size_t K, std::size_t J, double s) {
    D.at(K, J) = s;
    D.at(J, K) = -s;
  };
  if (N / 2 <= core + margin) return sbp_pairs(P, mu, degree, dx_layout, put);
  parallel_for((N + core - 1) / core, [&](std::size_t k) {  // each block writes the pairs of its own core
    const std::size_t c0 = k * core, c1 = std::min(N, c0 + core);
    const std::size_t e0 = c0 > margin ? c0 - margin : 0, e1 = std::min(N, c1 + margin);
    const sph::Particles block(Vec(P.x.begin() + long(e0), P.x.begin() + long(e1)), P.h, P.K);
    sbp_pairs(block, mu, degree, dx_layout, [&](std::size_t K, std::size_t J, double s) {
      if (K + e0 >= c0 && K + e0 < c1) put(K + e0, J + e0, s);
    });
  });
  for (std::size_t c0 = core; degree == 2 && c0 < N; c0 += core) meet_constraints_at_seam(P, graph, c0, dx_layout, D);
}

// 4. Q = S + B/2, 5. H = Q x (as Σ_J Q_IJ (x_J − x_I)), 6. D = H⁻¹ Q: the norm and the operator,
// in place; refused when some H_I ≤ 0.
void norm_and_operator(const sph::Particles& P, const char* name, SBP& out) {
  sph::Operator& D = out.D;
  const std::size_t N = P.size();
  D.at(0, 0) -= 0.5;
  D.at(N - 1, N - 1) += 0.5;
  for (std::size_t I = 0; I < N; ++I) {
    double H = 0;
    for (std::size_t k = 0; k < D.width; ++k) H += D.c[I * D.width + k] * (P.x[D.first[I] + k] - P.x[I]);
    if (!(H > 0))
      throw std::invalid_argument(std::string(name) + ": the norm H_I = " + std::to_string(H / P.dx[I]) + " dx_I of " +
                                  where(P, I) + " is not positive: the layout is too irregular for h = " +
                                  std::to_string(P.h / sph::mean_spacing(P.x)) + " dx");
    out.H[I] = H;
    for (std::size_t k = 0; k < D.width; ++k) D.c[I * D.width + k] /= H;
  }
}

// sbp2: what the constraints promise, checked row by row (a layout with too few particles for
// the stencil can leave them unmet): Σ_J D_IJ (x_J − x_I)² = 0 to round-off of its terms.
void check_exact_for_quadratics(const sph::Particles& P, const sph::Operator& D) {
  for (std::size_t I = 0; I < P.size(); ++I) {
    double m2 = 0, scale = 0;
    for (std::size_t k = 0; k < D.width; ++k) {
      const double d = P.x[D.first[I] + k] - P.x[I], t = D.c[I * D.width + k] * d * d;
      m2 += t;
      scale += std::abs(t);
    }
    if (!(std::abs(m2) <= 1e-10 * scale))
      throw std::invalid_argument("sbp2: cannot be exact for quadratics at " + where(P, I) + " (second moment " +
                                  short_number(m2 / scale) + " of its terms: the multipliers stalled); the layout is "
                                  "too irregular there for this construction (sbp, exact for linears, builds on it)");
  }
}

// The size of step 2's problem on a graph, as Correction makes it (its Z and w), without
// assembling it. The unknowns across gap g (the pairs K ≤ g < J with J ≥ K + 2) have consecutive
// indices, from first(g) to final(g): the nearest pair of a gap carries all of them, and row I's
// moments take both of its gaps', so its terms spread from first(I − 1) to final(I).
struct ProblemSize {
  double Z = 0;       // the unknowns
  std::size_t w = 0;  // the half bandwidth of the normal matrix
};
ProblemSize problem_size(const Graph& graph) {
  const std::vector<std::size_t>& last = graph.last;  // (non-decreasing: the layout is sorted)
  const std::size_t N = last.size();
  std::vector<std::size_t> offset(N + 1, 0);  // as Correction's: z index of (K, J) is offset[K] + J − K − 2
  for (std::size_t K = 0; K < N; ++K) offset[K + 1] = offset[K] + (last[K] > K + 2 ? last[K] - K - 2 : 0);
  const std::size_t none = SIZE_MAX;
  std::vector<std::size_t> first(N, none), final(N, none);
  for (std::size_t g = 0, L = 0; g + 1 < N; ++g) {
    while (L < g && last[L] < g + 2) ++L;  // the first pair across g starts at L, or at g itself
    if (L < g) first[g] = offset[L] + g - 1 - L;                        // (L, g + 1)
    else if (last[g] >= g + 3) first[g] = offset[g];                     // (g, g + 2)
    if (last[g] >= g + 3) final[g] = offset[g + 1] - 1;                  // (g, last[g] − 1)
    else if (g > 0 && last[g - 1] >= g + 2) final[g] = offset[g] - 1;    // (g − 1, g + 1)
  }
  ProblemSize size{double(offset[N]), 0};
  for (std::size_t I = 0; I < N; ++I) {
    const std::size_t lo = I > 0 && first[I - 1] != none ? first[I - 1] : first[I];
    const std::size_t hi = final[I] != none ? final[I] : I > 0 ? final[I - 1] : none;
    if (lo != none && hi != none && hi > lo) size.w = std::max(size.w, hi - lo);
  }
  return size;
}

}  // namespace

BuildCost sbp_build_cost(const sph::Particles& P, std::size_t n, int degree) {
  const Graph graph(P);
  const ProblemSize size = problem_size(graph);
  std::size_t width = 1;  // the operator's band: the widest row
  for (std::size_t I = 0; I < P.size(); ++I) width = std::max(width, P.near(P.x[I]).second - P.near(P.x[I]).first);
  const std::size_t margin = block_margin(graph.b);
  const bool blocks = n / 2 > sbp_core + margin;  // as solve_pairs decides
  const double M = blocks ? double(sbp_core + 2 * margin) : double(n);  // the particles of one solve
  const double solves = blocks ? std::ceil(double(n) / double(sbp_core)) : 1;
  const double threads = std::min(double(worker_threads()), solves), w = double(size.w), b = double(graph.b);
  const double Z = n == P.size() && !blocks ? size.Z : size.Z / double(P.size()) * M, twice = degree == 2 ? 2 : 1;
  // a thread's: the band (sbp2: and its unfactored copy), sbp2's constraints (about w/2 entries a
  // gap, an index and a coefficient each), the solve's vectors; the layout's: the operator, H, the graph
  const double per_thread = twice * Z * (w + 1) * 8 + (twice - 1) * M * w * 8 + Z * 32 + M * 16;
  // a solve's: the assembly, and the factorization's Σ_i min(w, i)²/2 multiply-adds, v³/6 + (Z − v) v²/2
  // with v = min(w, Z) (a band as wide as the problem: a dense factorization); sbp2 about twice
  const double v = std::min(w, Z), solve = M * (0.8e-6 * b + 3e-9 * w * w) + 0.5e-9 * (v * v * v / 6 + (Z - v) * v * v / 2);
  return {threads * per_thread + double(n) * (double(width) * 8 + 24), twice * solves * solve / threads, threads};
}

SBP sbp_build(const sph::Particles& P, const Weights& mu, int degree, std::size_t core) {
  const char* name = degree == 2 ? "sbp2" : "sbp";
  SBP out{sph::neighbour_operator(P), Vec(P.size(), 0)};
  const Graph graph(P);
  refuse_cut_graph(P, graph, degree);
  try {  // 1., 2. and 2b. (band_factor's error, said for this operator)
    solve_pairs(P, mu, degree, core, graph, out.D);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(name) + ": " + e.what() + ": the layout is too irregular for this construction" +
                                (degree == 2 ? " (sbp, exact for linears, builds on it)" : ""));
  }
  clear_flux_rounding(graph, out.D);  // 3.
  norm_and_operator(P, name, out);    // 4. to 6.
  if (degree == 2) check_exact_for_quadratics(P, out.D);
  return out;
}

}  // namespace methods
