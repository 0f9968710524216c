// sbp.hpp — two derivative operators beyond the paper that satisfy summation by parts on any
// layout: sbp (exact for linears) and sbp2 (exact for quadratics), and either applied twice for a
// second derivative. The construction (steps 1–6 below) is in sbp.cpp, compiled once.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

#include "examples/support/band_width.hpp"
#include "sph.hpp"

namespace methods {

using sph::Vec;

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
//        R_I3 = Σ_J S_IJ d³/Δx_I³                            the cubic term (μ_3): zero would
//                                         make a uniform interior fourth order, (−1, 8, 0, −8, 1)/12Δx;
//                                         weighed, it comes out 0.16, 0.046, 0.011 (× Δx² in
//                                         Σ_J D_IJ d³) at h/Δx = 1.2, 1.5, 2 against the central
//                                         difference's 1: second order, with a small constant.
//      Why these three (docs/findings-record.md, finding 6): with the row sums alone (μ = 0), H is
//      whatever the correction leaves, as low as 0.23 Δx_I (h/Δx = 1.2, jitter 0.49; 0.19 at
//      h/Δx = 1: sbp(P, Weights{0, 0, 0, 0}) over 24 seeds at n = 501), and such a "light"
//      particle rattles as the pulse passes, so a probe next to it reads a larger error (0.37–0.40
//      against 0.30–0.33 at jitter 0.45); the cubic term removes most of the dispersion of the
//      wide SPH stencil (the ringing behind a front); the quadratic term aims at the first-order
//      error a jittered layout leaves (it lowers it; it cannot remove it). The three cannot all be
//      met on a small graph (h/Δx = 1.2 has about 2N edges for up to 4N conditions), so they
//      are weighed, not imposed: SBP and exactness for linears do not depend on them.
//      The row sums are met exactly by the unknowns chosen (the code's step 2: the pairs that
//      skip a particle are free, each nearest pair carries the rest of its gap's flux ½); what
//      is left is an unconstrained least-squares problem with a banded, well-conditioned
//      normal matrix (band_factor in sbp.cpp, O(N b⁴) for b neighbours on one side), so the
//      coefficients keep their digits at any N;
//   2b. (sbp2 only) the rare rows with a large third moment reweighed and the problem solved again
//      (Weights2::cap, below);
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
// in docs/findings-record.md, finding 6).
// Cost: O(N b⁴) time, b the neighbours on one side (2 at h/Δx = 1.2, 4 at 2); memory O(N b) for
// the operator and, a long layout being solved in blocks (sbp_build), O(b²) per block particle.
// Throws std::invalid_argument naming the particles when two consecutive ones are not
// neighbours (the graph is cut: h too small for the largest gap) and when some H_I ≤ 0.
// Accuracy: exact for constants and linears at every particle, ends included; on a uniform
// layout second order inside with a small constant (the cubic term above; observed 1.98–1.99),
// about second at the ends.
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
// μ_0 of sbp2's Σ S_IJ², and sbp2's cap on the third moments (below; sbp has neither).
struct Weights {
  double cell = 1e4, quadratic = 10, cubic = 10, size = 0, cap = 0;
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
// smallest h the stable c·Δt/Δx drops (docs/findings-record.md, finding 8, has the sweep).
//   c. The tail of the third moments cut (cap, step 2b in sbp.cpp). A row's error on a smooth u is
//      u‴(x_I) m3_I / 6 + O(Δx³), m3_I = Σ_J D_IJ (x_J − x_I)³; the weighed cubic term keeps the
//      typical |m3_I| small (median 0.3 Δx² at jitter 0.45) but not the rare one (4 to 7 Δx² in a
//      few rows of 10⁴), and the largest error of a layout is that rare row's: an extreme value,
//      whose order from one N to the next jumped between 1.1 and 3.1. So every row at least a
//      support from both ends whose |m3_I| exceeds cap·Δx² (Δx the mean spacing) has its cubic
//      weight multiplied by (|m3_I| / (cap·Δx²))², at most 100 in all, and the problem is solved
//      again, three more times at most, after which the interior rows stay within 5 % of the cap
//      on most layouts (tested), within 13 % on all seen (1.69 Δx² at jitter 0.49), and the largest
//      error falls at order 2 level by level (docs/findings-record.md, finding 8). cap = 1.5
//      reweighs 0.07 % of the interior rows at jitter 0.3, 3.6 % at 0.45, 5.7 % at 0.49 (n = 321,
//      24 seeds) and none on the uniform or graded layout (their largest |m3_I|: 0.28 and 0.06 Δx²);
//      the smallest H and the stable step hardly move (the rows near the ends, where H is
//      smallest, are not reweighed). It costs about 1.5 times the build (the factors made again;
//      the normal matrix kept unfactored for that, a few MB a thread). cap = 0 leaves it out.
//      (cap = 1, the three-point central difference's own third moment, also steadies the quintic
//      at jitter 0.3, whose tail stays below 1.5, but raises the bar's smooth-pulse error on some
//      layouts: docs/findings-record.md, finding 8.)
struct Weights2 : Weights {
  Weights2() {
    cell = 1e4;
    quadratic = 0;
    cubic = 10;
    size = 10;
    cap = 1.5;
  }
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

// The common construction of sbp (degree 1) and sbp2 (degree 2, exact for quadratics), steps 1–6
// above; core: the block length of step 2 (a layout up to about twice that is solved in one
// piece). In sbp.cpp, compiled once: every program and the tests link it.
constexpr std::size_t sbp_core = 4096;
SBP sbp_build(const sph::Particles& P, const Weights& mu, int degree, std::size_t core = sbp_core);

// What sbp_build costs, said before it runs (the programs' work estimates): the bytes it holds at
// its peak and its wall time on methods::worker_threads() threads. Its size is the least-squares
// problem of step 2: Z unknowns (the pairs that skip a particle, about b − 1 a particle for b
// neighbours on a side) and a normal matrix banded to half width w (about b(b − 1): a row's
// moments reach every pair across its two gaps), Z (w + 1) doubles, held per block (or for the
// whole layout, when short) on every thread at once, and twice by sbp2 (its unfactored copy, step
// 2b). Its time: the assembly, about 0.8 µs × b + 3 ns × w² a particle (the outer products of
// the moments' rows), and the factorization, about 0.5 ns × Z w²/2; sbp2 about twice (its
// constraints' passes and step 2b's factorizations). Z and w are counted on P, whose particles are
// laid out as the n to be built (all of them, or the first of a longer layout: the graph is local,
// so its counts per particle carry over). Measured against the construction (CPU time and peak
// memory over h, n, layout and degree): tests/test_estimates.cpp.
using ex::BuildCost;
BuildCost sbp_build_cost(const sph::Particles& P, std::size_t n, int degree);
// The same before any particle is placed: n particles by layout, h = h_ratio × the mean spacing,
// kernel K, counted on a sample of the layout (ex::sample_of).
inline BuildCost sbp_build_cost(const Layout& layout, std::size_t n, double h_ratio, const sph::Kernel& K, int degree) {
  return sbp_build_cost(ex::sample_of(layout, n, h_ratio, K), n, degree);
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
//
// sbp2 (degree 2) adds a damping of the modes D·D cannot see:
//   D2 = D·Z·D − ε H⁻¹ Σ_g t_g t_gᵀ / Δx,   t_g·u = Δx³ · 6 u[x_g, x_{g+1}, x_{g+2}, x_{g+3}],
// t_g the third divided difference over four consecutive particles in units of the mean
// spacing Δx (on a uniform layout the undivided difference (−1, 3, −3, 1)). Why: D is central,
// so a mode that alternates from particle to particle is nearly in its null space and D·D
// damps it hardly at all. On a uniform layout no error feeds such a mode; on a jittered one the
// truncation error does, and it stays: Fig. 5 on jitter 0.3 showed an error alternating in sign
// next to two close particles near the hot end, 7.8e-6 at n = 161 (seed 1, both ends hot),
// and an order of 1.4 from n = 41 to 161 with the end insulated (docs/findings-record.md, finding 8).
// The term costs nothing in exactness or stability: t_g vanishes on 1, x, x² on any layout
// (D2 stays exact for quadratics), Σ t_g t_gᵀ is symmetric positive semi-definite (½ TᵀHT still
// only decreases, by ε Σ (t_g·T)²/Δx more), and its size on a smooth T is ε Δx³ u''' a row.
// ε = sbp2_damping: 10⁻³ cut that error to 9.4e-7 and changed the stable step by 0.4 %; 10⁻²
// cuts it no further and costs up to 85 % of the step at jitter 0.45 (close particles make t_g
// large). A three-point operator (fd) needs none: its odd-even mode has the largest eigenvalue.
constexpr double sbp2_damping = 1e-3;
// (damping: ε, sbp2's only; 0 gives D·Z·D alone, the control in tests/test_sbp2.cpp)
inline sph::Operator sbp_dxx(const sph::Particles& P, bool insulated_right, int degree = 1,
                             double damping = sbp2_damping) {
  const SBP S = degree == 2 ? sbp2(P) : sbp(P);
  const sph::Operator& D = S.D;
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
  const double dx = sph::mean_spacing(P.x);
  for (std::size_t g = 0; degree == 2 && damping > 0 && g + 3 < N; ++g) {  // − ε H⁻¹ t_g t_gᵀ / Δx
    double t[4];
    for (std::size_t k = 0; k < 4; ++k) {  // 6 Δx³ / Π_{j ≠ k} (x_k − x_j)
      double p = 1;
      for (std::size_t j = 0; j < 4; ++j)
        if (j != k) p *= (P.x[g + k] - P.x[g + j]) / dx;
      t[k] = 6 / p;
    }
    for (std::size_t k = 0; k < 4; ++k)
      for (std::size_t j = 0; j < 4; ++j) D2.at(g + k, g + j) -= damping / dx * t[k] * t[j] / S.H[g + k];
  }
  return D2;
}

}  // namespace methods
