// helpers.hpp — what several test files share: sampling a field, dense views of a banded
// sph::Operator, a round-off-aware row check, the test layouts, an observed-order study, the
// bar's summation-by-parts residual, and the kernel property checks that every kernel (each of
// sph::kernels(), and one defined in a test: tests/test_add_a_kernel.cpp) goes through.
//
// Round-off. An estimate is a sum Σ_J c_IJ u_J whose terms (of size |u|/Δx or |u|/Δx²) cancel to
// leave a derivative of moderate size. A floating-point sum of n terms is off by at most about
// n ε Σ_J |c_IJ u_J|, and each coefficient carries a few ε of its own. So "exact" below means:
// within k ε Σ_J |c_IJ u_J| (row_scale), with k stated at each use.
#pragma once
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "sph.hpp"

namespace helpers {

using sph::Vec;
const double pi = 3.14159265358979323846;
const double eps = std::numeric_limits<double>::epsilon();
// Said by the tests that compare operators on a uniform layout, where a kernel that does not
// vanish at its support shows first (docs/recipes.md, "Add a kernel", step 9).
const char* const cut_hint =
    "(a new kernel that fails here: is it zero at its support, with dw/ds and d2w/ds2? A neighbour at "
    "exactly the support counts or not as its position's rounding falls, and a kernel not zero there "
    "breaks the operators' symmetry)";

// ---- fields and vectors -------------------------------------------------------------------
inline Vec sample(const Vec& x, const std::function<double(double)>& u) {
  Vec v(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) v[i] = u(x[i]);
  return v;
}
inline bool all_finite(const Vec& v) {
  for (double y : v)
    if (!std::isfinite(y)) return false;
  return true;
}
// The larger of m and d, where a NaN wins and stays: a NaN estimate must fail a test, and
// std::max(m, NaN) would quietly return m.
inline bool worse(double d, double m) { return std::isnan(d) || d > m; }
inline void keep_max(double& m, double d) {
  if (worse(d, m)) m = d;
}
inline double max_abs_diff(const Vec& a, const Vec& b) {
  double m = a.size() == b.size() ? 0 : std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) keep_max(m, std::abs(a[i] - b[i]));
  return m;
}

// ---- the banded Operator, seen densely -----------------------------------------------------
// c_IJ, zero outside row I's window (Operator::at is for writing and throws there).
inline double entry(const sph::Operator& D, std::size_t I, std::size_t J) {
  if (J < D.first[I] || J >= D.first[I] + D.width) return 0;
  return D.c[I * D.width + (J - D.first[I])];
}
// Row I as a dense vector of n entries (n: the number of columns D reads).
inline Vec dense_row(const sph::Operator& D, std::size_t I, std::size_t n) {
  Vec r(n, 0);
  for (std::size_t J = D.first[I]; J < std::min(n, D.first[I] + D.width); ++J) r[J] = entry(D, I, J);
  return r;
}
inline double boundary_left(const sph::Operator& D, std::size_t I) { return I < D.bL.size() ? D.bL[I] : 0; }
inline double boundary_right(const sph::Operator& D, std::size_t I) {
  const std::size_t k = D.rows() - 1 - I;
  return k < D.bR.size() ? D.bR[k] : 0;
}
// max over all entries, boundary weights included, of |A − B| (both with n rows and columns).
inline double max_diff(const sph::Operator& A, const sph::Operator& B, std::size_t n) {
  double m = 0;
  for (std::size_t I = 0; I < n; ++I) {
    for (std::size_t J = 0; J < n; ++J) keep_max(m, std::abs(entry(A, I, J) - entry(B, I, J)));
    keep_max(m, std::abs(boundary_left(A, I) - boundary_left(B, I)));
    keep_max(m, std::abs(boundary_right(A, I) - boundary_right(B, I)));
  }
  return m;
}
// Σ_J |c_IJ u_J|: the size of the terms that cancel in row I (see "Round-off" above).
inline double row_scale(const sph::Operator& D, std::size_t I, const Vec& u) {
  double s = 0;
  for (std::size_t k = 0; k < D.width; ++k) s += std::abs(D.c[I * D.width + k] * u[D.first[I] + k]);
  return s;
}

// Checks (D u)_I ≈ expected_I for every row I (or those `rows` selects) within k ε row_scale,
// and reports the worst row: what was compared and by how much. gL, gR: the boundary data.
inline void check_rows(const sph::Operator& D, const Vec& u, const Vec& expected, double k, const std::string& what,
                       const std::function<bool(std::size_t)>& rows = [](std::size_t) { return true; },
                       double gL = 0, double gR = 0) {
  const Vec out = D.apply(u, gL, gR);
  double worst = 0, maxdiff = 0;
  std::size_t at = 0, checked = 0;
  for (std::size_t I = 0; I < out.size(); ++I) {
    if (!rows(I)) continue;
    ++checked;
    const double scale = row_scale(D, I, u) + std::abs(boundary_left(D, I) * gL) + std::abs(boundary_right(D, I) * gR);
    const double diff = std::abs(out[I] - expected[I]);
    const double ratio = diff / (eps * scale);
    keep_max(maxdiff, diff);
    if (worse(ratio, worst)) { worst = ratio; at = I; }
  }
  REQUIRE_MESSAGE(checked > 0, what << ": no row selected");
  CHECK_MESSAGE(worst <= k, what << ": worst row I = " << at << " got " << out[at] << ", expected " << expected[at]
                                 << "; maxdiff = " << maxdiff << ", that is " << worst << " eps·Σ|c u| (allowed " << k
                                 << ")");
}

// ---- layouts -------------------------------------------------------------------------------
struct Layout {
  std::string name;
  Vec x;
};
// The layouts of the consistency tests: uniform, graded (finer at the ends) and four jittered
// ones (each interior point moved by up to ±0.45 Δx, seeded), n points on [a, b].
inline std::vector<Layout> layouts(double a, double b, std::size_t n) {
  std::vector<Layout> L = {{"uniform", sph::uniform_layout(a, b, n)}, {"graded", sph::graded_layout(a, b, n)}};
  for (unsigned seed : {1u, 2u, 3u, 42u})
    L.push_back({"jittered(seed " + std::to_string(seed) + ")", sph::jittered_layout(a, b, n, 0.45, seed)});
  return L;
}
// Whether every particle has at least m neighbours inside the support (MSPH needs 2).
inline bool every_particle_has(const sph::Particles& P, std::size_t m) {
  for (std::size_t I = 0; I < P.size(); ++I) {
    const auto range = P.near(P.x[I]);
    if (range.second - range.first < m + 1) return false;
  }
  return true;
}
// x_I at least a support away from both ends: a full, symmetric neighbourhood on a uniform layout.
inline bool inside(const sph::Particles& P, std::size_t I) {
  return P.x[I] - P.x.front() >= P.support() && P.x.back() - P.x[I] >= P.support();
}

// ---- observed orders -----------------------------------------------------------------------
// An observed-order study on uniform layouts N = 21, 41, 81, 161, 321 of [0, L] at fixed h/Δx:
// the interior error is the max over x in [L/4, 3L/4], the end error the larger of the two ends.
struct Study {
  std::vector<std::size_t> N;
  Vec interior, end;
  std::string table;  // N, errors, ratios and log2 orders: INFO it so a failure prints it
};
inline double order(const Vec& e, std::size_t k) { return std::log2(e[k - 1] / e[k]); }

inline Study convergence(double L, double h_over_dx, const sph::Kernel& K, const std::function<double(double)>& u,
                         const std::function<double(double)>& exact, const sph::Builder& estimate) {
  Study S;
  std::ostringstream t;
  t.precision(4);
  t << "\n     N   interior err  ratio  order     end err    ratio  order\n";
  for (std::size_t N : {21, 41, 81, 161, 321}) {
    const sph::Particles P(sph::uniform_layout(0, L, N), h_over_dx * L / double(N - 1), K);
    const Vec out = estimate(P).apply(sample(P.x, u));
    double ei = 0;
    for (std::size_t i = (N - 1) / 4; i <= 3 * (N - 1) / 4; ++i) keep_max(ei, std::abs(out[i] - exact(P.x[i])));
    double ee = std::abs(out[0] - exact(P.x[0]));
    keep_max(ee, std::abs(out[N - 1] - exact(P.x[N - 1])));
    S.N.push_back(N);
    S.interior.push_back(ei);
    S.end.push_back(ee);
    const std::size_t k = S.N.size() - 1;
    t << std::setw(6) << N << "   " << std::scientific << std::setw(11) << ei << std::fixed;
    if (k > 0)
      t << std::setw(8) << S.interior[k - 1] / ei << std::setw(7) << order(S.interior, k);
    else
      t << std::setw(15) << "";
    t << "   " << std::scientific << std::setw(11) << ee << std::fixed;
    if (k > 0) t << std::setw(8) << S.end[k - 1] / ee << std::setw(7) << order(S.end, k);
    t << "\n";
  }
  S.table = t.str();
  return S;
}
inline void check_orders(const Study& S, const Vec& e, double lo, double hi, const std::string& where) {
  for (std::size_t k = 1; k < e.size(); ++k) {
    const double p = order(e, k);
    CHECK_MESSAGE((p >= lo && p <= hi), where << " order from N = " << S.N[k - 1] << " to " << S.N[k] << " is " << p
                                              << ", expected in [" << lo << ", " << hi << "]");
  }
}

// ---- summation by parts (the bar, Eq. 13) ----------------------------------------------------
// The energy ½ Σ H (ρ v² + σ²/E), H the cells Δx_J (half cells at the ends), is conserved by
// v̇ = D_σ σ/ρ, σ̇ = E D_v v exactly when H_v D_σ = −(H_σ D_v)ᵀ on the unknowns v_1..v_{N−1},
// σ_2..σ_N (v_N and σ_1 are prescribed). The residual max |H_I D_σ,IJ + H_J D_v,JI| (each term
// dimensionless: a cell times a first derivative's coefficient) is zero for summation by parts.
inline double sbp_residual(const sph::Operator& D_sigma, const sph::Operator& D_v, const Vec& x) {
  const Vec H = sph::Particles(x, 1.0).dx;  // the cells do not depend on h
  const std::size_t N = x.size();
  double worst = 0;
  for (std::size_t I = 0; I + 1 < N; ++I)  // v unknowns
    for (std::size_t J = 1; J < N; ++J)    // σ unknowns
      keep_max(worst, std::abs(H[I] * entry(D_sigma, I, J) + H[J] * entry(D_v, J, I)));
  return worst;
}

// =============================================================================================
// Kernel properties. Each takes a const sph::Kernel& so that a kernel defined anywhere (a test
// file, a student's copy) runs through the same checks as sph::kernels().
// What a kernel must satisfy, one check each (docs/recipes.md lists them with the reasons):
// unit mass in 1, 2, 3 dimensions; w, dw/ds, d²w/ds² continuous, and so zero at the support;
// dw/ds and d²w/ds² the derivatives of w; zero from the support on and positive inside; the
// moments behind Eq. 6 and Eq. 11. Joints (where a piece of f ends) may lie at any multiple of
// ¼ in s: the kernels here have theirs at integers (cubic: s = 1, 2; quintic: 1, 2, 3;
// Wendland: its support 2), the quartic spline at 0.5, 1.5, 2.5.
// =============================================================================================

// ∫_0^b g(s) ds, b = ⌈support⌉, by 6-point Gauss–Legendre on quarters of each unit interval:
// exact (to round-off) for a polynomial of degree ≤ 11 on each, so for every integrand below,
// a kernel piece (degree ≤ 8 here) times s^k with k ≤ 2; for a smooth f that is not a
// polynomial (a Gaussian) its error is ~1e-15, far below the tolerances (the rule's twelfth
// derivative term on intervals of ¼).
inline double integrate(const std::function<double(double)>& g, double support) {
  static const double node[3] = {0.2386191860831969086, 0.6612093864662645136, 0.9324695142031520278};
  static const double weight[3] = {0.4679139345726910473, 0.3607615730481386076, 0.1713244923791703450};
  const int pieces = 4 * int(std::ceil(support));
  double sum = 0;
  for (int k = 0; k < pieces; ++k) {
    const double mid = (k + 0.5) / 4, half = 0.125;
    for (int i = 0; i < 3; ++i) sum += half * weight[i] * (g(mid - half * node[i]) + g(mid + half * node[i]));
  }
  return sum;
}
// The mass ∫ w dV of the kernel in d dimensions at smoothing length h, by the rule above in s:
//   1D: 2h ∫ w ds;  2D: 2π h² ∫ w s ds;  3D: 4π h³ ∫ w s² ds.
inline double mass(const sph::Kernel& K, int d, double h) {
  const double c = d == 1 ? 2 * h : d == 2 ? 2 * pi * h * h : 4 * pi * h * h * h;
  return c * integrate([&](double s) { return K.w(s, h, d) * std::pow(s, d - 1); }, K.support);
}
// The quadrature is exact and sums ~100 positive terms: 1e-12 leaves a margin of ~50 over its
// round-off, and catches an error of 0.28 % in α_d (the textbook 3/(359π h³) for the quintic) by
// more than six orders of magnitude.
const double mass_tolerance = 1e-12;

inline void check_unit_mass(const sph::Kernel& K) {
  for (double h : {0.37, 1.0, 2.5})
    for (int d : {1, 2, 3}) {
      const double m = mass(K, d, h);
      CHECK_MESSAGE(std::abs(m - 1) <= mass_tolerance, std::string(K.name) << ": mass in " << d << "D at h = " << h << " is "
                                                             << std::setprecision(17) << m << ", off by " << m - 1);
    }
}

// The kernel and its s-derivatives through the Kernel members (zero from the support on), h = 1.
inline double kernel_derivative(const sph::Kernel& K, int order, double s, int d) {
  return order == 0 ? K.w(s, 1, d) : order == 1 ? K.dw_ds(s, 1, d) : K.d2w_ds2(s, 1, d);
}
// max |g| over a grid of [0, support + 1] (steps of 1e-3).
inline double grid_max(const std::function<double(double)>& g, double support) {
  double m = 0;
  for (int k = 0; k * 1e-3 <= support + 1; ++k) keep_max(m, std::abs(g(k * 1e-3)));
  return m;
}

// w, dw/ds and d²w/ds² are continuous at every joint: the one-sided values at s0 ∓ δ may differ
// by at most 2δ·max|next derivative| (allowed: twice that) plus round-off (the third derivative's maximum taken from
// differences of d²w/ds² on the grid, which exist since d²w/ds² is piecewise smooth). δ = 1e-9:
// a jump of a millionth of the function's size fails. At the support this says f, f', f'' → 0,
// which Eq. 6 and Eq. 11 need: their continuum forms come from integrating by parts over the
// support, and a kernel that does not vanish at its edge keeps the boundary terms [r w] and
// [r² w'/2] (a Gaussian cut at 3h fails here, by f(3) = e⁻⁹; the recipe's remedy corrects it).
// Tried at every multiple of ¼ (a point that is not a joint passes trivially).
inline void check_continuity(const sph::Kernel& K) {
  const double delta = 1e-9;
  for (int d : {1, 2, 3}) {
    double next[3];
    for (int o = 0; o < 2; ++o)
      next[o] = grid_max([&](double s) { return kernel_derivative(K, o + 1, s, d); }, K.support);
    next[2] = grid_max([&](double s) { return (K.d2w_ds2(s + 1e-4, 1, d) - K.d2w_ds2(s, 1, d)) / 1e-4; }, K.support);
    double size[3];
    for (int o = 0; o < 3; ++o) size[o] = grid_max([&](double s) { return kernel_derivative(K, o, s, d); }, K.support);
    for (int q = 1; q <= 4 * int(std::ceil(K.support)); ++q)
      for (int o = 0; o < 3; ++o) {
        const double s0 = q / 4.0;
        const double l = kernel_derivative(K, o, s0 - delta, d), r = kernel_derivative(K, o, s0 + delta, d);
        // twice the bound 2δ·max|next|: the grid's max of the next derivative can miss its peak,
        // which for a spline lies at a joint (the quartic M5's third derivative at s = 0.5)
        const double tol = 4 * delta * next[o] + 16 * eps * size[o];
        const bool edge = s0 == K.support;
        CHECK_MESSAGE(std::abs(l - r) <= tol,
                      std::string(K.name) << ", " << d << "D, derivative " << o << " at s = " << s0 << ": left " << l << ", right "
                                          << r << " (allowed " << tol << ")"
                                          << (edge ? std::string(": a kernel must vanish at its support with dw/ds and d2w/ds2 "
                                                                 "(Eq. 6 and Eq. 11 integrate by parts; docs/recipes.md)")
                                                   : std::string(": a joint where a piece ends must match its neighbour")));
      }
  }
}

// dw/ds is the central difference of w, d²w/ds² that of dw/ds (step δ = 1e-5): truncation
// δ²/6·max|next derivative| ≈ 2e-11·max, round-off ε·max|g|/δ ≈ 2e-11·max|g|; a tolerance of
// 1e-8 times the larger scale is ~300 times that, and a wrong factor or sign fails by O(1).
// Points within 1e-3 of a multiple of ¼ are skipped (a joint: the next derivative jumps there).
inline void check_derivatives(const sph::Kernel& K) {
  const double delta = 1e-5;
  for (int d : {1, 2, 3})
    for (int o = 1; o <= 2; ++o) {
      const double scale = std::max(grid_max([&](double s) { return kernel_derivative(K, o - 1, s, d); }, K.support),
                                    grid_max([&](double s) { return kernel_derivative(K, o, s, d); }, K.support));
      double worst = 0, at = 0;
      for (double s = 0.0037; s < K.support + 0.5; s += 0.0173) {
        if (std::abs(4 * s - std::round(4 * s)) < 4e-3) continue;  // within 1e-3 of a multiple of ¼
        const double fd = (kernel_derivative(K, o - 1, s + delta, d) - kernel_derivative(K, o - 1, s - delta, d)) / (2 * delta);
        const double diff = std::abs(fd - kernel_derivative(K, o, s, d));
        if (worse(diff, worst)) { worst = diff; at = s; }
      }
      CHECK_MESSAGE(worst <= 1e-8 * scale, std::string(K.name) << ", " << d << "D: derivative " << o << " vs central difference of "
                                                  << o - 1 << ": maxdiff " << worst << " at s = " << at << " (scale "
                                                  << scale << ")");
    }
  // w is flat at its centre: ∂w_II/∂x = 0 (Eq. 7) and w(|x|) is smooth through x = 0.
  for (int d : {1, 2, 3}) CHECK_MESSAGE(K.dw_ds(0, 1, d) == 0, std::string(K.name) << ", " << d << "D: dw/ds(0) = " << K.dw_ds(0, 1, d));
}

// Zero at and beyond the support (every derivative, every dimension), positive inside it.
inline void check_support(const sph::Kernel& K) {
  for (double s : {K.support, K.support + 1e-12, K.support + 0.5, K.support + 1, 1e6})
    for (int d : {1, 2, 3}) {
      INFO(std::string(K.name) << ", " << d << "D, s = " << s);
      CHECK(K.w(s, 0.7, d) == 0);
      CHECK(K.dw_ds(s, 0.7, d) == 0);
      CHECK(K.d2w_ds2(s, 0.7, d) == 0);
    }
  int bad = 0;
  double first_bad = -1;
  for (int d : {1, 2, 3})
    for (int k = 0; k * 1e-3 <= K.support + 1; ++k) {
      const double s = k * 1e-3, w = K.w(s, 0.8, d);
      if (!(s < K.support ? w > 0 : w == 0)) { ++bad; first_bad = first_bad < 0 ? s : first_bad; }
    }
  CHECK_MESSAGE(bad == 0, std::string(K.name) << ": w not positive inside / zero outside the support at " << bad
                                 << " grid points, the first at s = " << first_bad);
}

// The moments behind Eq. 6 and Eq. 11, integrating by parts (r = x_J − x_I, 1D):
//   ∫ r ∂w/∂x dr = −∫ w dr = −1,   ∫ ½r² ∂²w/∂x² dr = ∫ w dr = 1,
// through Particles::dw_dx and d2w_dx2 (Eq. 7's chain rule): in s, 2h ∫ s·(dw/ds) ds and
// h ∫ s² (d²w/ds²) ds. And the kernel's hand values: w(0) = α_1 f(0) and ∫ s² w ds (h = 1).
inline void check_moments(const sph::Kernel& K, double f0_times_alpha1, double second_moment) {
  for (double h : {0.45, 1.0, 3.1}) {
    const double first = 2 * h * integrate([&](double s) { return s * K.dw_ds(s, h); }, K.support);
    const double second = h * integrate([&](double s) { return s * s * K.d2w_ds2(s, h); }, K.support);
    INFO(std::string(K.name) << ", h = " << h << ": first moment " << first << " (needs -1), second moment " << second
                             << " (needs 1); both are unit mass integrated by parts, so a miss with the mass right means"
                                " that dw/ds (first) or d2w/ds2 (second) is not the derivative of the one before it, or"
                                " that w or dw/ds is not 0 at the support (the continuity check tells which)");
    CHECK(std::abs(first + 1) <= mass_tolerance);
    CHECK(std::abs(second - 1) <= mass_tolerance);
    CHECK(K.w(0, h) == doctest::Approx(f0_times_alpha1 / h).epsilon(8 * eps));
  }
  const double m2 = 2 * integrate([&](double s) { return s * s * K.w(s, 1); }, K.support);
  CHECK_MESSAGE(std::abs(m2 - second_moment) <= mass_tolerance,
                std::string(K.name) << ": ∫ s² w ds = " << std::setprecision(17) << m2 << ", by hand " << second_moment);
}

// Eq. 7 on particles: dw_dx(I, J) is the x-derivative of w(|x_I − x|/h) at x = x_J (central
// differences, δ = 1e-6 h; tolerance as in check_derivatives), antisymmetric exactly, negative
// for x_J > x_I inside the support; d2w_dx2 symmetric, equal to d²w/ds²/h².
inline void check_particle_derivatives(const sph::Kernel& K) {
  const sph::Vec x = sph::jittered_layout(0, 3, 41, 0.4, 5);
  for (double h : {0.2, 0.55}) {
    const sph::Particles P(x, h, K);
    const double delta = 1e-6 * h;
    const double scale = grid_max([&](double s) { return K.dw_ds(s, h); }, K.support) / h;
    double worst = 0;
    int wrong_sign = 0, asymmetric = 0;
    for (std::size_t I = 0; I < x.size(); ++I)
      for (std::size_t J = 0; J < x.size(); ++J) {
        const double s = std::abs(x[J] - x[I]) / h;
        if (std::abs(4 * s - std::round(4 * s)) < 4e-3) continue;  // within 1e-3 of a multiple of ¼
        const double fd = (P.w(x[J] + delta, I) - P.w(x[J] - delta, I)) / (2 * delta);
        keep_max(worst, std::abs(fd - P.dw_dx(I, J)));
        if (P.dw_dx(I, J) != -P.dw_dx(J, I) || P.d2w_dx2(I, J) != P.d2w_dx2(J, I)) ++asymmetric;
        if (J > I && s < K.support && !(P.dw_dx(I, J) < 0)) ++wrong_sign;
        if (P.d2w_dx2(I, J) != K.d2w_ds2(s, h) / (h * h)) ++asymmetric;
      }
    CHECK_MESSAGE(worst <= 1e-8 * scale, std::string(K.name) << ", h = " << h << ": dw_dx vs central difference " << worst
                                             << " (allowed " << 1e-8 * scale << "; Particles::dw_dx is Eq. 7's chain rule"
                                             << " on the kernel's dw/ds: a miss there, with dw/ds right, is in Eq. 7)");
    CHECK_MESSAGE(asymmetric == 0, std::string(K.name) << ": " << asymmetric << " pairs break the symmetries of Eq. 7");
    CHECK_MESSAGE(wrong_sign == 0, std::string(K.name) << ": " << wrong_sign << " pairs with x_J > x_I and dw_dx >= 0");
  }
}

// =============================================================================================
// Consistency of the estimates with a kernel (the core promise of CSPM), any kernel.
// =============================================================================================

// Eq. 5: Σ c w Δx / Σ w Δx = c at any x0 (ends, between particles, beyond the ends within the
// support), every layout. Each sum has n ≤ width positive terms, each within n ε of exact, so the
// ratio is within (2n + 1) ε of c.
inline void check_eq5_constants(const sph::Kernel& K) {
  const double c = 2.9;
  for (const Layout& L : layouts(-1, 2, 41))
    for (double q : {1.1, 1.5, 2.3}) {
      const sph::Particles P(L.x, q * sph::mean_spacing(L.x), K);
      const double tol = (2 * double(sph::neighbour_operator(P).width) + 1) * eps * c;
      const Vec u(L.x.size(), c);
      double maxdiff = 0, at = 0;
      const double reach = 0.75 * P.support();
      for (int k = 0; k <= 400; ++k) {
        const double x0 = L.x.front() - reach + k * (L.x.back() - L.x.front() + 2 * reach) / 400;
        const double diff = std::abs(sph::cspm_value(P, u, x0) - c);
        if (worse(diff, maxdiff)) { maxdiff = diff; at = x0; }
      }
      for (double x0 : L.x) {
        const double diff = std::abs(sph::cspm_value(P, u, x0) - c);
        if (worse(diff, maxdiff)) { maxdiff = diff; at = x0; }
      }
      CHECK_MESSAGE(maxdiff <= tol, std::string(K.name) << ", " << L.name << ", h/Δx = " << q << ": maxdiff = " << maxdiff
                                           << " at x0 = " << at << " (allowed " << tol << ")");
    }
}

// Eq. 10: Σ (u_J − u_I) W Δx = b Σ (x_J − x_I) W Δx for u = a + b x, so the slope is b at every
// particle, ends included, every layout. Allowed 16 ε Σ|c u|.
inline void check_eq10_linears(const sph::Kernel& K) {
  for (const Layout& L : layouts(-1, 2, 41))
    for (double q : {1.1, 1.5, 2.3}) {
      const sph::Particles P(L.x, q * sph::mean_spacing(L.x), K);
      std::ostringstream what;
      what << "Eq. 10, " << K.name << " on " << L.name << ", h/Δx = " << q;
      check_rows(sph::cspm_dx(P), sample(L.x, [](double x) { return 2.5 - 3.7 * x; }), Vec(L.x.size(), -3.7), 16,
                 what.str());
    }
}

// Eq. 12 for a quadratic u = a + b r + ½ c r² about x_I (r = x − x_I): its numerator is
// b B + ½ c C − u_x,I B (B = Σ r S Δx, C = Σ r² S Δx), so Eq. 12 = c + 2(b − u_x,I) B/C: exact
// exactly where B = 0 or Eq. 10's slope u_x,I is exact. Eq. 10 for a quadratic is
// b + ½ c Σ r² W Δx / Σ r W Δx, exact where Σ r² W Δx = 0. Both vanish at the particles of a
// uniform layout a support or more from both ends (S symmetric, W antisymmetric, full cells), so
// there, and only by that symmetry, Eq. 12 reproduces u_xx for either weight; on a jittered layout
// neither vanishes and the error is of order one. At an end with the slope given (Eq. 17, End::slope,
// the datum the exact u_x) u_x,I = b and the end row is exact on every layout.
inline void check_eq12_quadratics(const sph::Kernel& K) {
  const auto u = [](double x) { return 1.3 + 0.7 * x - 2.1 * x * x; };
  const auto u_x = [](double x) { return 0.7 - 4.2 * x; };
  for (sph::Weight weight : {sph::Weight::absgrad, sph::Weight::kernel})
    for (double q : {1.1, 1.5, 2.3}) {
      const std::string wname = std::string(K.name) + (weight == sph::Weight::absgrad ? ", absgrad" : ", kernel");
      const Vec x = sph::uniform_layout(-1, 2, 41);
      const sph::Particles P(x, q * sph::mean_spacing(x), K);
      std::ostringstream what;
      what << "Eq. 12 (" << wname << ") inside a uniform layout, h/Δx = " << q;
      check_rows(sph::cspm_dxx(P, weight), sample(x, u), Vec(x.size(), -4.2), 16, what.str(),
                 [&](std::size_t I) { return inside(P, I); });

      for (const Layout& L : layouts(-1, 2, 41)) {
        const sph::Particles Q(L.x, q * sph::mean_spacing(L.x), K);
        const sph::Operator D = sph::cspm_dxx(Q, weight, sph::End::slope, sph::End::slope);
        const std::size_t N = L.x.size();
        check_rows(D, sample(L.x, u), Vec(N, -4.2), 16, "Eq. 17 (" + wname + ") end rows on " + L.name,
                   [N](std::size_t I) { return I == 0 || I == N - 1; }, u_x(L.x.front()), u_x(L.x.back()));
      }

      // Not exact on a jittered layout: far beyond the round-off allowed above (a million times).
      const Vec xj = sph::jittered_layout(-1, 2, 41, 0.45, 1);
      const sph::Particles Q(xj, q * sph::mean_spacing(xj), K);
      const sph::Operator DQ = sph::cspm_dxx(Q, weight);
      const Vec uj = sample(xj, u), out = DQ.apply(uj);
      double maxdiff = 0, ratio = 0;
      for (std::size_t I = 0; I < xj.size(); ++I)
        if (inside(Q, I)) {
          keep_max(maxdiff, std::abs(out[I] + 4.2));
          keep_max(ratio, std::abs(out[I] + 4.2) / (eps * row_scale(DQ, I, uj)));
        }
      CHECK_MESSAGE(ratio > 1e6 * 16, "Eq. 12 (" << wname << ") inside a jittered layout, h/Δx = " << q
                                                 << ": maxdiff = " << maxdiff << " = " << ratio
                                                 << " eps·Σ|c u|, expected not exact");
    }
}

// MSPH solves Eq. 8 to the quadratic term: any quadratic satisfies its 2×2 system, so u_x and
// u_xx are exact at every particle, ends included, on every layout where each particle has two
// neighbours. The 2×2 solve multiplies the round-off of its sums by its condition number
// (|B1 C2| + |B2 C1|)/|B1 C2 − B2 C1| (sph.cpp's names; 1 inside a uniform layout, large where
// the second neighbour sits near the edge of the support): allowed 64 ε Σ|c u| times it.
inline double msph_condition(const sph::Particles& P, std::size_t I) {
  const auto range = P.near(P.x[I]);
  double B1 = 0, B2 = 0, C1 = 0, C2 = 0;
  for (std::size_t J = range.first; J < range.second; ++J) {
    const double r = P.x[J] - P.x[I], W1 = P.dw_dx(I, J) * P.dx[J], W2 = P.w(P.x[I], J) * P.dx[J];
    B1 += r * W1;
    B2 += r * W2;
    C1 += r * r * W1;
    C2 += r * r * W2;
  }
  return (std::abs(B1 * C2) + std::abs(B2 * C1)) / std::abs(B1 * C2 - B2 * C1);
}
inline void check_msph_quadratics(const sph::Kernel& K) {
  const auto u = [](double x) { return 1.3 + 0.7 * x - 2.1 * x * x; };
  int checked = 0;
  for (const Layout& L : layouts(-1, 2, 41))
    for (double q : {1.1, 1.5, 2.3}) {
      const sph::Particles P(L.x, q * sph::mean_spacing(L.x), K);
      if (!every_particle_has(P, 2)) continue;  // MSPH throws then (tests/test_bad_input.cpp)
      ++checked;
      const auto M = sph::msph_dx_dxx(P);
      const Vec v = sample(L.x, u), u_x = M.first.apply(v), u_xx = M.second.apply(v);
      double worst = 0;
      std::size_t at = 0;
      for (std::size_t I = 0; I < L.x.size(); ++I) {
        const double cond = msph_condition(P, I);
        const double rx = std::abs(u_x[I] - (0.7 - 4.2 * L.x[I])) / (eps * row_scale(M.first, I, v) * cond);
        const double rxx = std::abs(u_xx[I] + 4.2) / (eps * row_scale(M.second, I, v) * cond);
        if (worse(std::max(rx, rxx), worst)) { worst = std::max(rx, rxx); at = I; }
      }
      CHECK_MESSAGE(worst <= 64, "MSPH, " << std::string(K.name) << ", " << L.name << ", h/Δx = " << q << ": worst row " << at
                                          << " off by " << worst << " eps·Σ|c u|·condition (allowed 64); u_x "
                                          << u_x[at] << ", u_xx " << u_xx[at] << ", condition " << msph_condition(P, at));
    }
  CHECK_MESSAGE(checked >= 12, std::string(K.name) << ": only " << checked << " of 18 layouts gave every particle two neighbours");
}

}  // namespace helpers
