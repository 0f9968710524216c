// test_operators.cpp — cells, neighbours, and the estimates of Eqs. 3, 5, 6, 10, 11, 12 and MSPH.
//
// What is checked, and where the expected values come from:
//   1. hand computations on three- and four-particle layouts (the arithmetic is in the comments);
//   2. consistency, the core promise of CSPM: Eq. 5 reproduces a constant, Eq. 10 a linear
//      field and MSPH a quadratic, exactly (to round-off) on any layout, ends included;
//   3. how plain SPH fails at the ends, by the amount the truncated kernel's moments predict;
//   4. the paper's artifact: Eq. 12 with |∂w/∂x| is exactly 0 at both ends;
//   5. observed orders of convergence, inside and at the ends, against the Taylor argument;
//   6. bad input gives the documented error.
//
// Round-off. An estimate is a sum Σ_J c_IJ u_J whose terms (of size |u|/Δx or |u|/Δx²) cancel to
// leave a derivative of moderate size. A floating-point sum of n terms is off by at most about
// n ε Σ_J |c_IJ u_J| (n ≤ 4h/Δx + 1 ≤ 11 here), and each coefficient carries a few ε of its own.
// So "exact" below means: within k ε Σ_J |c_IJ u_J| (row_scale), with k stated at each use.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "sph.hpp"

namespace {

using sph::Vec;
const double pi = 3.14159265358979323846;
const double eps = std::numeric_limits<double>::epsilon();
const double nan_ = std::numeric_limits<double>::quiet_NaN();
const double inf_ = std::numeric_limits<double>::infinity();

Vec sample(const Vec& x, const std::function<double(double)>& u) {
  Vec v(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) v[i] = u(x[i]);
  return v;
}

// The larger of m and d, where a NaN wins and stays: a NaN estimate must fail a test, and
// std::max(m, NaN) would quietly return m.
bool worse(double d, double m) { return std::isnan(d) || d > m; }
void keep_max(double& m, double d) {
  if (worse(d, m)) m = d;
}

// Σ_J |c_IJ u_J|: the size of the terms that cancel in row I (see "Round-off" above).
double row_scale(const sph::Operator& D, std::size_t I, const Vec& u) {
  double s = 0;
  for (std::size_t k = D.start[I]; k < D.start[I + 1]; ++k) s += std::abs(D.c[k] * u[D.col[k]]);
  return s;
}

struct Layout {
  std::string name;
  Vec x;
};
// The layouts of the consistency tests: uniform, graded (finer at the ends) and four jittered
// ones (each interior point moved by up to ±0.45 Δx, seeded), n points on [a, b].
std::vector<Layout> layouts(double a, double b, std::size_t n) {
  std::vector<Layout> L = {{"uniform", sph::uniform_layout(a, b, n)}, {"graded", sph::graded_layout(a, b, n)}};
  for (unsigned seed : {1u, 2u, 3u, 42u})
    L.push_back({"jittered(seed " + std::to_string(seed) + ")", sph::jittered_layout(a, b, n, 0.45, seed)});
  return L;
}

// Checks out_I ≈ expected_I for every row I (or the rows where `rows` says so) within
// k ε row_scale, and reports the worst row: what was compared and by how much.
void check_rows(const sph::Operator& D, const Vec& u, const Vec& expected, double k, const std::string& what,
                const std::function<bool(std::size_t)>& rows = [](std::size_t) { return true; }) {
  const Vec out = sph::apply(D, u);
  double worst = 0, maxdiff = 0;
  std::size_t at = 0;
  for (std::size_t I = 0; I < out.size(); ++I) {
    if (!rows(I)) continue;
    const double diff = std::abs(out[I] - expected[I]);
    const double ratio = diff / (eps * row_scale(D, I, u));
    keep_max(maxdiff, diff);
    if (worse(ratio, worst)) worst = ratio, at = I;
  }
  CHECK_MESSAGE(worst <= k, what << ": worst row I = " << at << " got " << out[at] << ", expected " << expected[at]
                                 << "; maxdiff = " << maxdiff << ", that is " << worst << " eps·Σ|c u| (allowed " << k
                                 << ")");
}

// An observed-order study on uniform layouts N = 21, 41, 81, 161, 321 of [0, L] at fixed h/Δx:
// the interior error is the max over x in [L/4, 3L/4], the end error the larger of the two ends.
struct Study {
  std::vector<std::size_t> N;
  Vec interior, end;
  std::string table;  // N, errors, ratios and log2 orders: INFO it so a failure prints it
};
double order(const Vec& e, std::size_t k) { return std::log2(e[k - 1] / e[k]); }

Study convergence(double L, double h_over_dx, const std::function<double(double)>& u,
                  const std::function<double(double)>& exact,
                  const std::function<sph::Operator(const sph::Particles&)>& estimate) {
  Study S;
  std::ostringstream t;
  t.precision(4);
  t << "\n     N   interior err  ratio  order     end err    ratio  order\n";
  for (std::size_t N : {21, 41, 81, 161, 321}) {
    const sph::Particles P(sph::uniform_layout(0, L, N), h_over_dx * L / double(N - 1));
    const Vec out = sph::apply(estimate(P), sample(P.x, u));
    double ei = 0;
    for (std::size_t i = (N - 1) / 4; i <= 3 * (N - 1) / 4; ++i) keep_max(ei, std::abs(out[i] - exact(P.x[i])));
    double ee = std::abs(out[0] - exact(P.x[0]));
    keep_max(ee, std::abs(out[N - 1] - exact(P.x[N - 1])));
    S.N.push_back(N), S.interior.push_back(ei), S.end.push_back(ee);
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

void check_orders(const Study& S, const Vec& e, double lo, double hi, const std::string& where) {
  for (std::size_t k = 1; k < e.size(); ++k) {
    const double p = order(e, k);
    CHECK_MESSAGE((p >= lo && p <= hi), where << " order from N = " << S.N[k - 1] << " to " << S.N[k] << " is " << p
                                              << ", expected in [" << lo << ", " << hi << "]");
  }
}

// For the bug report: what an operator builder does instead of throwing.
std::string outcome(const std::function<sph::Operator()>& build, const Vec& u) {
  try {
    const Vec out = sph::apply(build(), u);
    std::ostringstream os;
    os << "returned";
    for (double v : out) os << " " << v;
    return os.str();
  } catch (const std::exception& e) {
    return std::string("threw: ") + e.what();
  }
}

}  // namespace

// =====================================================================================
// Particles: cells and neighbours
// =====================================================================================

TEST_CASE("cells are the mean distance to both neighbours with half cells at the ends: x = {0, 1, 3}") {
  // Δx_1 = (1 − 0)/2 = 0.5, Δx_2 = (3 − 0)/2 = 1.5, Δx_3 = (3 − 1)/2 = 1 (PAPER.md conventions).
  const sph::Particles P({0, 1, 3}, 1.0);
  REQUIRE(P.dx.size() == 3);
  CHECK(P.dx[0] == 0.5);
  CHECK(P.dx[1] == 1.5);
  CHECK(P.dx[2] == 1.0);
}

TEST_CASE("the cells tile [x_1, x_N]: they sum to x_N - x_1 on uniform, graded and jittered layouts") {
  for (const Layout& L : layouts(-1, 2, 41)) {
    const sph::Particles P(L.x, 0.1);
    double sum = 0;
    for (double d : P.dx) sum += d;
    // 41 positive terms: the sum is exact up to ~41 ε·(x_N − x_1).
    CHECK_MESSAGE(std::abs(sum - (L.x.back() - L.x.front())) <= 41 * eps * 3,
                  L.name << ": Σ Δx_J = " << sum << " vs x_N − x_1 = " << L.x.back() - L.x.front());
    CHECK(P.dx.front() == doctest::Approx((L.x[1] - L.x[0]) / 2).epsilon(4 * eps));  // the half cells
    CHECK(P.dx.back() == doctest::Approx((L.x[40] - L.x[39]) / 2).epsilon(4 * eps));
  }
}

TEST_CASE("near(x0) returns exactly the particles J with |x_J - x0| < 2h") {
  // On the uniform layout every position and x0 is dyadic, so every difference is exact and the
  // ties |x_J − x0| = 2h really occur; they must be left out (w = 0 there anyway). The jittered
  // layout checks generic positions.
  const sph::Particles U(sph::uniform_layout(0, 4, 17), 0.375);  // spacing 0.25, 2h = 0.75
  const sph::Particles J(sph::jittered_layout(-1, 2, 41, 0.45, 7), 0.11);
  for (const sph::Particles* P : {&U, &J}) {
    for (int k = -12; k <= 48; ++k) {
      const double x0 = P == &U ? 0.125 * k - 1 : -1.3 + 0.0731 * k;  // beyond both ends too
      const auto range = P->near(x0);  // (no structured binding: CHECK_MESSAGE captures it)
      const std::size_t first = range.first, last = range.second;
      std::size_t expected_first = P->size(), expected_last = 0;
      for (std::size_t j = 0; j < P->size(); ++j)
        if (std::abs(P->x[j] - x0) < 2 * P->h) expected_first = std::min(expected_first, j), expected_last = j + 1;
      if (expected_last == 0) {
        CHECK_MESSAGE(first == last, "x0 = " << x0 << ": expected no neighbour, got [" << first << ", " << last << ")");
      } else {
        CHECK_MESSAGE((first == expected_first && last == expected_last),
                      "x0 = " << x0 << ": near = [" << first << ", " << last << "), expected [" << expected_first
                              << ", " << expected_last << ")");
      }
    }
  }
  // By hand: x = {0, 0.25, …, 4}, 2h = 0.75, x0 = 1: |x_J − 1| < 0.75 for x_J = 0.5, 0.75, 1,
  // 1.25, 1.5 (indices 2..6); x_J = 0.25 and 1.75 are exactly 0.75 away and are out.
  CHECK((U.near(1.0) == std::pair<std::size_t, std::size_t>{2, 7}));
}

// =====================================================================================
// Hand computations on tiny layouts (checked to 1e-14)
// =====================================================================================
//
// Layout A: x = {0, 1, 2}, h = 1, u = 1 + x² = {1, 2, 5}. Cells Δx = {0.5, 1, 0.5}.
// Distances are 0, 1 or 2, so s ∈ {0, 1, 2} and (α_1 = 1/h = 1):
//   w:       f(0) = 2/3, f(1) = 1/6, f(2) = 0;  and at x0 = 0.5: f(0.5) = 2/3 − 1/4 + 1/16 = 23/48,
//            f(1.5) = 0.5³/6 = 1/48;
//   ∂w/∂x:  sign(x_J − x_I)·f'(1) = ∓1/2 for |x_J − x_I| = 1 (f'(1) = −1/2), 0 for s = 0 or 2;
//   ∂²w/∂x²: f''(0) = −2, f''(1) = 1, f''(2) = 0.

TEST_CASE("Eq. 3 and Eq. 5 by hand on x = {0, 1, 2}, h = 1, u = {1, 2, 5}") {
  const sph::Particles P({0, 1, 2}, 1.0);
  const Vec u = {1, 2, 5};
  // x0 = 0: Σ u w Δx = 1·(2/3)(0.5) + 2·(1/6)(1) + 5·0 = 1/3 + 1/3 = 2/3; Σ w Δx = 1/3 + 1/6 = 1/2.
  CHECK(sph::sph_value(P, u, 0) == doctest::Approx(2.0 / 3).epsilon(1e-14));
  CHECK(sph::cspm_value(P, u, 0) == doctest::Approx(4.0 / 3).epsilon(1e-14));  // (2/3)/(1/2)
  // x0 = 1: 1·(1/6)(0.5) + 2·(2/3)(1) + 5·(1/6)(0.5) = 1/12 + 4/3 + 5/12 = 11/6;
  //         Σ w Δx = 1/12 + 2/3 + 1/12 = 5/6.
  CHECK(sph::sph_value(P, u, 1) == doctest::Approx(11.0 / 6).epsilon(1e-14));
  CHECK(sph::cspm_value(P, u, 1) == doctest::Approx(11.0 / 5).epsilon(1e-14));  // (11/6)/(5/6)
  // x0 = 0.5 (between particles): 1·(23/48)(0.5) + 2·(23/48)(1) + 5·(1/48)(0.5)
  //         = (23 + 92 + 5)/96 = 5/4;  Σ w Δx = (23 + 46 + 1)/96 = 70/96.
  CHECK(sph::sph_value(P, u, 0.5) == doctest::Approx(5.0 / 4).epsilon(1e-14));
  CHECK(sph::cspm_value(P, u, 0.5) == doctest::Approx(12.0 / 7).epsilon(1e-14));  // 120/70
}

TEST_CASE("Eq. 6, Eq. 10, Eq. 11 and Eq. 12 (both weights) by hand on x = {0, 1, 2}, h = 1, u = {1, 2, 5}") {
  const sph::Particles P({0, 1, 2}, 1.0);
  const Vec u = {1, 2, 5};
  // Eq. 6, −Σ u_J ∂w_IJ/∂x Δx_J:
  //   I = 0: −[2·(−1/2)(1)] = 1;  I = 1: −[1·(+1/2)(0.5) + 5·(−1/2)(0.5)] = −(1/4 − 5/4) = 1;
  //   I = 2: −[2·(+1/2)(1)] = −1   (the exact slope 2x is 0, 2, 4).
  const Vec eq6 = sph::apply(sph::sph_dx(P), u);
  CHECK(eq6[0] == doctest::Approx(1).epsilon(1e-14));
  CHECK(eq6[1] == doctest::Approx(1).epsilon(1e-14));
  CHECK(eq6[2] == doctest::Approx(-1).epsilon(1e-14));
  // Eq. 10, Σ (u_J − u_I) W Δx / Σ (x_J − x_I) W Δx with W = ∂w/∂x:
  //   I = 0: (1)(−1/2)(1) / [(1)(−1/2)(1)] = 1 (the one-sided difference);
  //   I = 1: [(−1)(1/2)(0.5) + (3)(−1/2)(0.5)] / [(−1)(1/2)(0.5) + (1)(−1/2)(0.5)] = (−1)/(−1/2) = 2;
  //   I = 2: (−3)(1/2)(1) / [(−1)(1/2)(1)] = 3.
  const Vec eq10 = sph::apply(sph::cspm_dx(P), u);
  CHECK(eq10[0] == doctest::Approx(1).epsilon(1e-14));
  CHECK(eq10[1] == doctest::Approx(2).epsilon(1e-14));
  CHECK(eq10[2] == doctest::Approx(3).epsilon(1e-14));
  // Eq. 11, Σ u_J ∂²w_IJ/∂x² Δx_J:
  //   I = 0: 1·(−2)(0.5) + 2·(1)(1) = 1;  I = 1: 1·(1)(0.5) + 2·(−2)(1) + 5·(1)(0.5) = −1;
  //   I = 2: 2·(1)(1) + 5·(−2)(0.5) = −3   (the exact u_xx is 2 everywhere).
  const Vec eq11 = sph::apply(sph::sph_dxx(P), u);
  CHECK(eq11[0] == doctest::Approx(1).epsilon(1e-14));
  CHECK(eq11[1] == doctest::Approx(-1).epsilon(1e-14));
  CHECK(eq11[2] == doctest::Approx(-3).epsilon(1e-14));
  // Eq. 12 at I = 1 (neighbours at r = ∓1, cells 0.5 each; u_x,1 = 2 from Eq. 10):
  //   absgrad, S = 1/2: A = (−1)(1/2)(0.5) + (3)(1/2)(0.5) = 1/2, B = (−1 + 1)(1/4) = 0,
  //                     C = (1 + 1)(1/4) = 1/2  →  (1/2 − 2·0)/(1/4) = 2;
  //   kernel,  S = 1/6: A = (−1 + 3)(1/12) = 1/6, B = 0, C = 2/12  →  (1/6)/(1/12) = 2.
  // Eq. 12 at I = 0 with its single neighbour (r = 1, cell 1): A = S, B = S, C = S and u_x,0 = 1,
  // so the numerator S − 1·S = 0 for either weight: one neighbour carries no curvature.
  const Vec abs12 = sph::apply(sph::cspm_dxx(P, sph::Weight::absgrad), u);
  const Vec ker12 = sph::apply(sph::cspm_dxx(P, sph::Weight::kernel), u);
  CHECK(abs12[1] == doctest::Approx(2).epsilon(1e-14));
  CHECK(ker12[1] == doctest::Approx(2).epsilon(1e-14));
  for (std::size_t I : {std::size_t(0), std::size_t(2)}) {
    CHECK(std::abs(abs12[I]) <= 1e-14);
    CHECK(std::abs(ker12[I]) <= 1e-14);
  }
}

// Layout B: x = {0, 1, 2, 3}, h = 2, u = x³ = {0, 1, 8, 27}. Cells Δx = {0.5, 1, 1, 0.5}; every
// particle sees every other one (the farthest is at s = 1.5). α_1 = 1/2, and at the left end I = 0
// the neighbours J = 1, 2, 3 sit at r = 1, 2, 3, i.e. s = 0.5, 1, 1.5:
//   f  = 23/48, 8/48, 1/48          →  w Δx      = (1/2)f·{1, 1, 0.5} = {46, 16, 1}/192
//   f' = −5/8, −1/2, −1/8           →  ∂w/∂x Δx = (1/h²)f'·{1, 1, 0.5} = {−10, −8, −1}/64
// and u_J − u_0 = {1, 8, 27}. With W1 = ∂w/∂x Δx and W2 = w Δx:
//   B1 = Σ r W1  = (−10 − 16 − 3)/64  = −29/64     C1 = Σ r² W1 = (−10 − 32 − 9)/64  = −51/64
//   B2 = Σ r W2  = (46 + 32 + 3)/192  = 27/64      C2 = Σ r² W2 = (46 + 64 + 9)/192  = 119/192
//   A1 = Σ Δu W1 = (−10 − 64 − 27)/64 = −101/64    A2 = Σ Δu W2 = (46 + 128 + 27)/192 = 67/64

TEST_CASE("Eq. 10, Eq. 12 (both weights) and MSPH by hand at the left end of x = {0, 1, 2, 3}, h = 2, u = x^3") {
  const sph::Particles P({0, 1, 2, 3}, 2.0);
  const Vec u = {0, 1, 8, 27};
  // Eq. 10: u_x,0 = A1/B1 = 101/29 (the exact slope at 0 is 0).
  CHECK(sph::apply(sph::cspm_dx(P), u)[0] == doctest::Approx(101.0 / 29).epsilon(1e-14));
  // Eq. 12, absgrad: S = |∂w/∂x| = −W1, so A = 101/64, B = 29/64, and
  //   A − u_x B = 101/64 − (101/29)(29/64) = 0: the paper's zero at the boundary.
  CHECK(std::abs(sph::apply(sph::cspm_dxx(P, sph::Weight::absgrad), u)[0]) <= 1e-14);
  // Eq. 12, kernel: S = w, so A = A2 = 201/192, B = B2 = 81/192, C = C2 = 119/192, and
  //   [201/192 − (101/29)(81/192)] / (119/384) = 2·(201·29 − 101·81)/(29·119) = 2·(−2352)/3451
  //   = −672/493 ≈ −1.363 (the exact u_xx at 0 is 0).
  CHECK(sph::apply(sph::cspm_dxx(P, sph::Weight::kernel), u)[0] == doctest::Approx(-672.0 / 493).epsilon(1e-14));
  // MSPH: det = (B1 C2 − B2 C1)/2 = [(−29)(119) + (27)(51)(3)]/(2·12288) = (−3451 + 4131)/24576
  //           = 680/24576;
  //   u_x  = (A1 C2 − A2 C1)/(2 det) = [(−101)(119) + (67)(51)(3)]/12288 / (680/12288)
  //        = (−12019 + 10251)/680 = −1768/680 = −13/5;
  //   u_xx = (B1 A2 − B2 A1)/det = [(−29)(67) + (27)(101)]/4096 / (680/24576)
  //        = 784·6/680 = 588/85 ≈ 6.918.
  const auto [Dx, Dxx] = sph::msph_dx_dxx(P);
  CHECK(sph::apply(Dx, u)[0] == doctest::Approx(-13.0 / 5).epsilon(1e-14));
  CHECK(sph::apply(Dxx, u)[0] == doctest::Approx(588.0 / 85).epsilon(1e-14));
  // Cross-check of the same sums: for u = x² (A_k = C_k) MSPH must return u_x = 0, u_xx = 2.
  const Vec q = {0, 1, 4, 9};
  CHECK(std::abs(sph::apply(Dx, q)[0]) <= 1e-14);
  CHECK(sph::apply(Dxx, q)[0] == doctest::Approx(2).epsilon(1e-14));
}

// =====================================================================================
// Consistency: CSPM and MSPH are exact on constants, linear fields, quadratics
// =====================================================================================

TEST_CASE("Eq. 5 reproduces a constant at any x, ends and between particles included, on every layout") {
  // Σ c w Δx / Σ w Δx = c. Both sums have ≤ 11 positive terms, each within ~11 ε of exact, so the
  // ratio is within ~23 ε of c; 24 ε is allowed.
  const double c = 2.9;
  for (const Layout& L : layouts(-1, 2, 41))
    for (double q : {1.1, 1.5, 2.3}) {
      const sph::Particles P(L.x, q * sph::mean_spacing(L.x));
      const Vec u(L.x.size(), c);
      double maxdiff = 0, at = 0;
      for (int k = 0; k <= 400; ++k) {  // from 1.5h before x_1 to 1.5h after x_N
        const double x0 = L.x.front() - 1.5 * P.h + k * (L.x.back() - L.x.front() + 3 * P.h) / 400;
        const double diff = std::abs(sph::cspm_value(P, u, x0) - c);
        if (worse(diff, maxdiff)) maxdiff = diff, at = x0;
      }
      for (double x0 : L.x) {  // and at every particle
        const double diff = std::abs(sph::cspm_value(P, u, x0) - c);
        if (worse(diff, maxdiff)) maxdiff = diff, at = x0;
      }
      CHECK_MESSAGE(maxdiff <= 24 * eps * c, L.name << ", h/Δx = " << q << ": maxdiff = " << maxdiff << " at x0 = " << at);
    }
}

TEST_CASE("Eq. 10 reproduces a linear field's slope at every particle, both ends included, on every layout") {
  // u = 2.5 − 3.7x: Σ (u_J − u_I) W Δx = −3.7 Σ (x_J − x_I) W Δx, the denominator. Allowed:
  // 16 ε Σ|c u| (11 terms plus the coefficients' own rounding); measured ≤ 2.
  for (const Layout& L : layouts(-1, 2, 41))
    for (double q : {1.1, 1.5, 2.3}) {
      const sph::Particles P(L.x, q * sph::mean_spacing(L.x));
      std::ostringstream what;
      what << "Eq. 10 on " << L.name << ", h/Δx = " << q;
      check_rows(sph::cspm_dx(P), sample(L.x, [](double x) { return 2.5 - 3.7 * x; }), Vec(L.x.size(), -3.7), 16,
                 what.str());
    }
}

TEST_CASE("MSPH reproduces a quadratic's first and second derivatives at every particle, both ends included") {
  // u = 1.3 + 0.7x − 2.1x²: u_x = 0.7 − 4.2x, u_xx = −4.2. The coefficients come out of a 2×2
  // solve, whose conditioning adds to the round-off: allowed 64 ε Σ|c u|; measured ≤ 29.
  // h/Δx = 1.1 is left out on the jittered layouts: moving x_3 by up to 0.45 Δx can put it beyond
  // 2h = 2.2 Δx of x_1, leaving the end particle one neighbour, too few for MSPH (which then
  // throws; see the bad-input tests).
  const auto u = [](double x) { return 1.3 + 0.7 * x - 2.1 * x * x; };
  for (const Layout& L : layouts(-1, 2, 41)) {
    const bool jittered = L.name[0] == 'j';
    for (double q : {1.1, 1.5, 2.3}) {
      if (jittered && q < 1.5) continue;
      const sph::Particles P(L.x, q * sph::mean_spacing(L.x));
      const auto [Dx, Dxx] = sph::msph_dx_dxx(P);
      std::ostringstream what;
      what << L.name << ", h/Δx = " << q;
      check_rows(Dx, sample(L.x, u), sample(L.x, [](double x) { return 0.7 - 4.2 * x; }), 64, "MSPH u_x on " + what.str());
      check_rows(Dxx, sample(L.x, u), Vec(L.x.size(), -4.2), 64, "MSPH u_xx on " + what.str());
    }
  }
}

TEST_CASE("Eq. 12 reproduces a quadratic's u_xx exactly inside a uniform layout, but not inside a jittered one") {
  // Where the neighbourhood is symmetric (uniform spacing, full cells: x_I at least 2h from both
  // ends), B = Σ (x_J − x_I) S Δx = 0 for a symmetric S, so Eq. 10's slope drops out and
  //   Σ (u_J − u_I) S Δx = u_x·B + ½u_xx·C = ½u_xx·C  →  Eq. 12 = u_xx exactly, for either weight.
  // On a jittered layout B ≠ 0 and Eq. 10's O(h) slope error for a quadratic enters: not exact.
  const auto u = [](double x) { return 1.3 + 0.7 * x - 2.1 * x * x; };
  for (sph::Weight weight : {sph::Weight::absgrad, sph::Weight::kernel})
    for (double q : {1.1, 1.5, 2.3}) {
      const std::string wname = weight == sph::Weight::absgrad ? "absgrad" : "kernel";
      const Vec x = sph::uniform_layout(-1, 2, 41);
      const sph::Particles P(x, q * sph::mean_spacing(x));
      const auto inside = [&](std::size_t I) { return x[I] - x.front() >= 2 * P.h && x.back() - x[I] >= 2 * P.h; };
      std::ostringstream what;
      what << "Eq. 12 (" << wname << ") inside a uniform layout, h/Δx = " << q;
      check_rows(sph::cspm_dxx(P, weight), sample(x, u), Vec(x.size(), -4.2), 16, what.str(), inside);

      const Vec xj = sph::jittered_layout(-1, 2, 41, 0.45, 1);
      const sph::Particles Q(xj, q * sph::mean_spacing(xj));
      const Vec out = sph::apply(sph::cspm_dxx(Q, weight), sample(xj, u));
      double maxdiff = 0;
      for (std::size_t I = 0; I < xj.size(); ++I)
        if (xj[I] - xj.front() >= 2 * Q.h && xj.back() - xj[I] >= 2 * Q.h) keep_max(maxdiff, std::abs(out[I] + 4.2));
      CHECK_MESSAGE(maxdiff > 1e-3 * 4.2, "Eq. 12 (" << wname << ") inside a jittered layout, h/Δx = " << q
                                                     << ", maxdiff = " << maxdiff << " (measured 0.012 to 1.5)");
    }
}

// =====================================================================================
// Plain SPH at the ends: what the truncated kernel predicts
// =====================================================================================
//
// On a uniform layout the sums over J are trapezoid rules (the half cell at an end is the
// trapezoid's half weight) of integrals over the kernel's support. When h/Δx is an integer the
// kernel's joints s = 1, 2 fall on particles; the integrands are then piecewise polynomials whose
// Euler–Maclaurin corrections can be written down, and the sums are known exactly. For other
// h/Δx the joints fall between particles and a small quadrature error remains (bands below).

TEST_CASE("Eq. 3 gives half of a constant at an end of a uniform layout: the truncated kernel's area is 1/2") {
  // ∫_0^{2h} w dr = 1/2. By hand, h/Δx = 1: w(0)·Δx/2 + w(Δx)·Δx = (2/3)(1/2) + 1/6 = 1/2.
  // Integer h/Δx: the integrand is piecewise cubic with joints on particles and w' = 0 at r = 0
  // and r = 2h, so the Euler–Maclaurin correction vanishes: exactly 1/2. Other h/Δx (measured:
  // 0.50019, 0.50206, 0.50018 for 1.1, 1.5, 2.3): within 0.003 of 1/2. Eq. 5 gives c.
  const double c = 3.7;
  const Vec x = sph::uniform_layout(0, 1, 41);
  const Vec u(x.size(), c);
  for (double q : {1.0, 2.0, 3.0, 1.1, 1.5, 2.3}) {
    const sph::Particles P(x, q * sph::mean_spacing(x));
    const bool integer = q == std::floor(q);
    for (double end : {x.front(), x.back()}) {
      const double v = sph::sph_value(P, u, end);
      INFO("h/Δx = " << q << ", end x = " << end << ": Eq. 3 gives " << v << " = " << v / c << "·c");
      if (integer)
        CHECK(std::abs(v / c - 0.5) <= 16 * eps);
      else
        CHECK(std::abs(v / c - 0.5) <= 0.003);
      CHECK(std::abs(sph::cspm_value(P, u, end) - c) <= 24 * eps * c);
    }
  }
}

TEST_CASE("Eq. 3 reproduces a constant in the interior of a uniform layout: exactly for integer h/dx, within 0.5% otherwise") {
  // By hand, h/Δx = 1: w(0) + 2 w(Δx) = 2/3 + 2/6 = 1 (times Δx·α_1 = 1). Other h/Δx (measured
  // 4e-4, 4.1e-3, 3.5e-4 for 1.1, 1.5, 2.3): within 0.005. The error depends on h/Δx only.
  const Vec x = sph::uniform_layout(0, 1, 41);
  const Vec u(x.size(), 1.0);
  for (double q : {1.0, 2.0, 3.0, 1.1, 1.5, 2.3}) {
    const sph::Particles P(x, q * sph::mean_spacing(x));
    double maxdiff = 0;
    for (std::size_t I = 0; I < x.size(); ++I)
      if (x[I] >= 2 * P.h && 1 - x[I] >= 2 * P.h) keep_max(maxdiff, std::abs(sph::sph_value(P, u, x[I]) - 1));
    const double tol = q == std::floor(q) ? 16 * eps : 0.005;
    CHECK_MESSAGE(maxdiff <= tol, "h/Δx = " << q << ": interior maxdiff = " << maxdiff << " (allowed " << tol << ")");
  }
}

TEST_CASE("Eq. 6 gives half the slope at an end where u vanishes: the truncated kernel's first moment is -1/2") {
  // For u = b(x − x_end): Eq. 6 = −b Σ r ∂w/∂x Δx ≈ −b ∫_0^{2h} r ∂w/∂x dr = −b ∫_0^2 s f'(s) ds
  //   = −b([s f]_0^2 − ∫_0^2 f ds) = b/2   (the same at the right end, where r < 0).
  // By hand, h/Δx = 1: −b·[Δx·(−1/(2h²))·Δx] = b/2. Integer h/Δx: exact (piecewise cubic with
  // joints on particles, and (r ∂w/∂x)' = 0 at 0 and 2h). Other h/Δx, measured 0.5054, 0.4938,
  // 0.5024 for 1.1, 1.5, 2.3: within [0.49, 0.51]·b. Eq. 10 gives b (any layout, see above).
  const double b = -3.7;
  const Vec x = sph::uniform_layout(0, 1, 41);
  for (double q : {1.0, 2.0, 3.0, 1.1, 1.5, 2.3}) {
    const sph::Particles P(x, q * sph::mean_spacing(x));
    const bool integer = q == std::floor(q);
    for (std::size_t I : {std::size_t(0), x.size() - 1}) {
      const Vec u = sample(x, [&](double xx) { return b * (xx - x[I]); });
      const double v = sph::apply(sph::sph_dx(P), u)[I];
      INFO("h/Δx = " << q << ", end I = " << I << ": Eq. 6 gives " << v << " = " << v / b << "·slope");
      if (integer)
        CHECK(std::abs(v / b - 0.5) <= 64 * eps);
      else
        CHECK((v / b >= 0.49 && v / b <= 0.51));
    }
  }
}

TEST_CASE("Eq. 6 at an end turns a constant c into a slope of c(2/(3h) - dx^2/(6h^3)), not 0") {
  // Eq. 6 is not translation invariant: for u = c it gives −c Σ ∂w/∂x Δx, the trapezoid rule of
  // −c ∫_0^{2h} ∂w/∂x dr = c·w(0) = 2c/(3h) at the left end. With g = ∂w/∂x the trapezoid's
  // Euler–Maclaurin correction is (Δx²/12)(g'(2h) − g'(0)) = (Δx²/12)(0 + 2/h³), which for
  // integer h/Δx (g piecewise quadratic, joints on particles) is the whole error, so
  //   Eq. 6 = c(2/(3h) − Δx²/(6h³)) at the left end and minus that at the right end.
  // By hand, h/Δx = 1: −c·(−1/(2h²))·Δx = c/(2h) = c(2/3 − 1/6)/h. This is why Eq. 6 only gives
  // "half the slope" when u vanishes at the end: a nonzero u(end) adds O(u/h).
  const double c = 1.7;
  const Vec x = sph::uniform_layout(0, 1, 41);
  const double dx = sph::mean_spacing(x);
  for (double q : {1.0, 2.0, 3.0}) {
    const sph::Particles P(x, q * dx);
    const double h = P.h, expected = c * (2 / (3 * h) - dx * dx / (6 * h * h * h));
    const Vec v = sph::apply(sph::sph_dx(P), Vec(x.size(), c));
    INFO("h/Δx = " << q << ": Eq. 6 of a constant gives " << v.front() << " (left), " << v.back() << " (right); expected ±"
                   << expected);
    CHECK(v.front() == doctest::Approx(expected).epsilon(64 * eps));
    CHECK(v.back() == doctest::Approx(-expected).epsilon(64 * eps));
  }
}

TEST_CASE("Eq. 6 inside a uniform layout: exact slope for integer h/dx, within 1.5% otherwise, at every N") {
  // Inside, Eq. 6 of u = x is −Σ r ∂w/∂x Δx over a full symmetric neighbourhood, the trapezoid
  // rule of −∫ r ∂w/∂x dr = 1. By hand, h/Δx = 1: −[Δx·(−1/(2h²))·Δx + (−Δx)(1/(2h²))·Δx] = 1.
  // For other h/Δx the sum depends on h/Δx alone (measured errors 1.09%, 1.23%, 0.49% for
  // 1.1, 1.5, 2.3): refining at a fixed h/Δx does not reduce it. Plain SPH's interior slope is
  // therefore accurate to round-off only for integer h/Δx.
  // Round-off: Eq. 6 has no (u_J − u_I) structure, so the rounding of x_J − x_I (ε|x| absolute,
  // ε|x|/Δx ≈ ε(N − 1) relative on [0, 1]) enters each coefficient and is multiplied by
  // Σ|c u| ≈ (N − 1): the round-off is about ε(N − 1)², 3.6e-13 at N = 41, 5.7e-12 at N = 161
  // (measured 1.2e-13 and 2.1e-12).
  const double roundoff = eps * 160 * 160;  // the larger N below
  for (double q : {1.0, 2.0, 3.0, 1.1, 1.5, 2.3}) {
    Vec errors;
    for (std::size_t N : {41, 161}) {
      const Vec x = sph::uniform_layout(0, 1, N);
      const sph::Particles P(x, q * sph::mean_spacing(x));
      const Vec v = sph::apply(sph::sph_dx(P), x);
      double maxdiff = 0;
      for (std::size_t I = 0; I < N; ++I)
        if (x[I] >= 2 * P.h && 1 - x[I] >= 2 * P.h) keep_max(maxdiff, std::abs(v[I] - 1));
      errors.push_back(maxdiff);
    }
    INFO("h/Δx = " << q << ": interior maxdiff " << errors[0] << " (N = 41), " << errors[1] << " (N = 161)");
    if (q == std::floor(q)) {
      CHECK(errors[0] <= eps * 40 * 40);
      CHECK(errors[1] <= roundoff);
    } else {
      CHECK(errors[0] <= 0.015);
      CHECK(errors[0] > 1e-3);                            // the error is real …
      CHECK(std::abs(errors[1] - errors[0]) <= roundoff);  // … and the same at N = 161
    }
  }
}

// =====================================================================================
// The paper's artifact: Eq. 12 with |∂w/∂x| is zero at the ends
// =====================================================================================

TEST_CASE("Eq. 12 with Weight::absgrad is exactly 0 at both ends for any u; with Weight::kernel it is not") {
  // At an end every neighbour is on one side, so |∂w/∂x| = ∓∂w/∂x: Eq. 12's first sum equals
  // Eq. 10's slope times its second sum, and the numerator cancels coefficient by coefficient.
  // In floating point each coefficient is a difference of two terms of size ~1/h² that agree to
  // round-off, so |value| ≲ 10 ε max|u|/h² (about 1e-12 max|u| here); measured ≤ 4e-14.
  // The kernel weight has no such cancellation once an end particle has two or more neighbours
  // (with a single neighbour both weights give 0, see the hand computation above).
  struct Field {
    const char* name;
    std::function<double(double)> u, u_xx;
  };
  const std::vector<Field> fields = {
      {"x^2", [](double x) { return x * x; }, [](double) { return 2.0; }},
      {"exp(2x)", [](double x) { return std::exp(2 * x); }, [](double x) { return 4 * std::exp(2 * x); }},
      {"(x-0.5)^4", [](double x) { return std::pow(x - 0.5, 4); }, [](double x) { return 12 * std::pow(x - 0.5, 2); }},
      {"1+cos 3x", [](double x) { return 1 + std::cos(3 * x); }, [](double x) { return -9 * std::cos(3 * x); }}};
  for (const Layout& L : layouts(0, 1, 41))
    for (double q : {1.1, 1.5, 2.3}) {
      const sph::Particles P(L.x, q * sph::mean_spacing(L.x));
      const sph::Operator A = sph::cspm_dxx(P, sph::Weight::absgrad), K = sph::cspm_dxx(P, sph::Weight::kernel);
      const std::size_t N = L.x.size();
      for (const Field& F : fields) {
        const Vec u = sample(L.x, F.u);
        const Vec a = sph::apply(A, u), k = sph::apply(K, u);
        double max_u = 0;
        for (double v : u) max_u = std::max(max_u, std::abs(v));
        const double tol = 10 * eps * max_u / (P.h * P.h);
        for (std::size_t I : {std::size_t(0), N - 1}) {
          INFO(L.name << ", h/Δx = " << q << ", u = " << F.name << ", end I = " << I << ": absgrad " << a[I]
                      << " (allowed ±" << tol << "), kernel " << k[I] << ", exact u_xx " << F.u_xx(L.x[I]));
          CHECK(std::abs(a[I]) <= tol);
          const auto [first, last] = P.near(L.x[I]);
          if (last - first >= 3)  // two or more neighbours: measured |kernel| ≥ 0.044·|u_xx|
            CHECK(std::abs(k[I]) > 0.01 * std::abs(F.u_xx(L.x[I])));
        }
      }
    }
}

TEST_CASE("with Weight::kernel, Eq. 12 at an end gives about -23/75 of a quadratic's u_xx: the wrong sign") {
  // Take u = x² at the left end x = 0 (u = u_x = 0, u_xx = 2), so u_J − u_I = r², and write
  // M_k(S) = Σ r^k S Δx. Eq. 10 gives u_x = M2(W)/M1(W) (W = ∂w/∂x) instead of 0, and Eq. 12 with
  // S = w gives [M2(w) − u_x M1(w)] / [½M2(w)] = 2·(1 − M2(W) M1(w) / (M1(W) M2(w))).
  // In the continuum (h/Δx → ∞), with f the bracket of Eq. 4:
  //   M1(W) = ∫_0^2 s f' ds = −1/2,  M2(W) = h ∫_0^2 s² f' ds = −2h ∫_0^2 s f ds = −7h/15,
  //   M1(w) = h ∫_0^2 s f ds = 7h/30, M2(w) = h² ∫_0^2 s² f ds = h²/6,
  // so the ratio is (14h/15)(7/(5h)) = 98/75 and Eq. 12 = u_xx·(1 − 98/75) = −(23/75)·u_xx.
  // (With absgrad, M(|W|) = −M(W) and the ratio is exactly 1: the zero above.) The discrete
  // sums approach the integrals like (Δx/h)²: the gap should shrink ~4× from h/Δx = 4 to 8.
  const Vec x = sph::uniform_layout(0, 1, 161);
  const Vec u = sample(x, [](double xx) { return xx * xx; });
  double gap4 = 0, gap8 = 0;
  for (double q : {4.0, 8.0}) {
    const sph::Particles P(x, q * sph::mean_spacing(x));
    const Vec k = sph::apply(sph::cspm_dxx(P, sph::Weight::kernel), u);
    const double ratio = k[0] / 2;  // Eq. 12's value over the exact u_xx = 2
    (q == 4 ? gap4 : gap8) = std::abs(ratio + 23.0 / 75);
    INFO("h/Δx = " << q << ": Eq. 12 (kernel) at x = 0 gives " << ratio << "·u_xx; continuum −23/75 = " << -23.0 / 75);
    CHECK(ratio < 0);
    // The right end mirrors the left; there u ≈ 1 and terms of size ~|u|/h² cancel, so the two
    // agree to about 10 ε/h² (measured 2e-13 and 6e-14).
    CHECK(std::abs(k.back() / 2 - ratio) <= 10 * eps / (P.h * P.h));
  }
  CHECK_MESSAGE(gap8 <= 0.006, "gap to −23/75 at h/Δx = 8: " << gap8);
  CHECK_MESSAGE((gap4 / gap8 >= 3.5 && gap4 / gap8 <= 4.5), "gaps " << gap4 << " (h/Δx = 4), " << gap8 << " (8)");
}

// =====================================================================================
// Convergence: observed orders inside and at the ends (uniform layouts, h/Δx = 1.5)
// =====================================================================================
//
// Taylor: u_J − u_I = u_x r + ½u_xx r² + (1/6)u_xxx r³ + …, r = x_J − x_I. With M_k = Σ r^k W Δx:
//   Eq. 10 = u_x + ½u_xx M2/M1 + (1/6)u_xxx M3/M1 + …;  inside a uniform layout M2 = 0 (W odd),
//   M3/M1 = O(h²): order 2. At an end M2/M1 = O(h): order 1, unless u_xx(end) = 0.

TEST_CASE("Eq. 10 on u = 100 sin x over [0, pi] converges at order 2 inside and, since u_xx(end) = 0, at the ends too") {
  // One might expect order 1 at the ends (from ½u_xx M2/M1 = O(h)); but u_xx = −100 sin x
  // vanishes at 0 and π, so that term is absent and the next, (1/6)u_xxx M3/M1 = O(h²), leads.
  // The next test takes a field with u_xx(end) ≠ 0.
  // Measured orders: 1.996–2.000 inside and at the ends.
  const Study S = convergence(
      pi, 1.5, [](double x) { return 100 * std::sin(x); }, [](double x) { return 100 * std::cos(x); },
      [](const sph::Particles& P) { return sph::cspm_dx(P); });
  INFO("Eq. 10, u = 100 sin x, h/Δx = 1.5:" << S.table);
  check_orders(S, S.interior, 1.95, 2.05, "interior");
  check_orders(S, S.end, 1.95, 2.05, "ends");
}

TEST_CASE("Eq. 10 on u = 100 cos x over [0, pi] converges at order 2 inside and order 1 at the ends") {
  // Here u_xx(0) = −100 ≠ 0: the end error is ½u_xx M2/M1 = O(h). Measured: 1.996–2.000 inside,
  // 0.994–1.000 at the ends.
  const Study S = convergence(
      pi, 1.5, [](double x) { return 100 * std::cos(x); }, [](double x) { return -100 * std::sin(x); },
      [](const sph::Particles& P) { return sph::cspm_dx(P); });
  INFO("Eq. 10, u = 100 cos x, h/Δx = 1.5:" << S.table);
  check_orders(S, S.interior, 1.95, 2.05, "interior");
  check_orders(S, S.end, 0.95, 1.05, "ends");
}

TEST_CASE("Eq. 12 on u = (x - 0.5)^4: order 2 inside; at the ends absgrad stays at |u_xx| = 3 and kernel at O(1)") {
  // Inside a uniform layout B = 0 and Eq. 12 = u_xx + (1/12)u_xxxx Σ r⁴ S Δx / Σ r² S Δx + … :
  // order 2 (measured 2.000). At an end, u_xx = 12·(0.5)² = 3:
  //   absgrad: Eq. 12 = 0 exactly, so the error is 3 at every N (order 0);
  //   kernel: Eq. 10's O(h) slope error times B/(C/2) = O(1/h) leaves an O(1) error; for a
  //           quadratic it is (1 − κ)·u_xx with κ < 0 (see the −23/75 test), so the error exceeds
  //           |u_xx| = 3: measured 3.38 → 3.46, orders −0.018 … −0.002.
  const auto u = [](double x) { return std::pow(x - 0.5, 4); };
  const auto u_xx = [](double x) { return 12 * std::pow(x - 0.5, 2); };
  const Study A = convergence(1, 1.5, u, u_xx, [](const sph::Particles& P) { return sph::cspm_dxx(P, sph::Weight::absgrad); });
  const Study K = convergence(1, 1.5, u, u_xx, [](const sph::Particles& P) { return sph::cspm_dxx(P, sph::Weight::kernel); });
  {
    INFO("Eq. 12 (absgrad), u = (x − 0.5)^4, h/Δx = 1.5:" << A.table);
    check_orders(A, A.interior, 1.95, 2.05, "absgrad interior");
    // The end value is 0 up to ~10 ε max|u|/h² (see the artifact test): ≤ 7e-13 at N = 321.
    for (double e : A.end) CHECK(std::abs(e - 3) <= 1e-12);
  }
  {
    INFO("Eq. 12 (kernel), u = (x − 0.5)^4, h/Δx = 1.5:" << K.table);
    check_orders(K, K.interior, 1.95, 2.05, "kernel interior");
    check_orders(K, K.end, -0.05, 0.05, "kernel ends");
    for (double e : K.end) CHECK(e > 3);
  }
}

TEST_CASE("MSPH on u = (x - 0.5)^4: order 2 inside; at the ends order 2 for u_x and order 1 for u_xx") {
  // MSPH is exact for quadratics, so its error starts with the cubic term (1/6)u_xxx M3_k on the
  // right of its 2×2 system. Solving it, the u_x error is O(h²) and the u_xx error O(h) where the
  // neighbourhood is one-sided; inside a uniform layout the odd moments vanish and both are O(h²).
  // Measured at the ends: u_x 1.943 → 1.993 (the quartic term, O(h³), is not yet negligible at
  // N = 21), u_xx 0.956 → 0.995; inside 2.000 for both.
  const auto u = [](double x) { return std::pow(x - 0.5, 4); };
  const Study X = convergence(1, 1.5, u, [](double x) { return 4 * std::pow(x - 0.5, 3); },
                              [](const sph::Particles& P) { return sph::msph_dx_dxx(P).first; });
  const Study XX = convergence(1, 1.5, u, [](double x) { return 12 * std::pow(x - 0.5, 2); },
                               [](const sph::Particles& P) { return sph::msph_dx_dxx(P).second; });
  {
    INFO("MSPH u_x, u = (x − 0.5)^4, h/Δx = 1.5:" << X.table);
    check_orders(X, X.interior, 1.95, 2.05, "u_x interior");
    check_orders(X, X.end, 1.9, 2.05, "u_x ends");
  }
  {
    INFO("MSPH u_xx, u = (x − 0.5)^4, h/Δx = 1.5:" << XX.table);
    check_orders(XX, XX.interior, 1.95, 2.05, "u_xx interior");
    check_orders(XX, XX.end, 0.9, 1.05, "u_xx ends");
  }
}

// =====================================================================================
// Bad input gives the documented error
// =====================================================================================

TEST_CASE("Particles rejects fewer than two particles, non-finite positions, unordered positions and a bad h") {
  using doctest::Contains;
  CHECK_THROWS_WITH_AS(sph::Particles({}, 1.0), Contains("need at least two particles, got 0"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(sph::Particles({0.5}, 1.0), Contains("need at least two particles, got 1"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(sph::Particles({0, nan_, 2}, 1.0), Contains("x[1] = nan is not finite"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(sph::Particles({0, 1, inf_}, 1.0), Contains("x[2] = inf is not finite"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(sph::Particles({-inf_, 1, 2}, 1.0), Contains("x[0] = -inf is not finite"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(sph::Particles({0, 1, 1, 2}, 1.0),
                       Contains("strictly increasing, but x[2] = 1 does not exceed x[1] = 1"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(sph::Particles({0, 2, 1}, 1.0), Contains("strictly increasing, but x[2] = 1 does not exceed x[1] = 2"),
                       std::invalid_argument);
  for (double h : {0.0, -1.0, nan_, inf_}) {
    std::ostringstream expected;
    expected << "smoothing length h = " << h << " must be finite and > 0";
    INFO("h = " << h);
    CHECK_THROWS_WITH_AS(sph::Particles({0, 1, 2}, h), Contains(expected.str().c_str()), std::invalid_argument);
  }
}

TEST_CASE("cspm_dx and cspm_dxx name a particle with no neighbour inside 2h, its position, and the remedy") {
  using doctest::Contains;
  // x = {0, 1, 2}, h = 0.4: 2h = 0.8 < the spacing 1, so particle 0 is the first alone.
  const sph::Particles P({0, 1, 2}, 0.4);
  CHECK_THROWS_WITH_AS(sph::cspm_dx(P), Contains("particle 0 at x = 0 has 0 neighbour(s)"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(sph::cspm_dx(P), Contains("Eq. 10 needs 1; use a larger h"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(sph::cspm_dxx(P), Contains("particle 0 at x = 0 has 0 neighbour(s)"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(sph::cspm_dxx(P, sph::Weight::kernel), Contains("Eq. 12 needs 1; use a larger h"),
                       std::invalid_argument);
  // An isolated particle in the middle: x = {0, 0.5, 2, 3.5, 4}, h = 0.4; particle 2 at x = 2 is
  // 1.5 from its nearest neighbour.
  const sph::Particles Q({0, 0.5, 2, 3.5, 4}, 0.4);
  CHECK_THROWS_WITH_AS(sph::cspm_dx(Q), Contains("particle 2 at x = 2 has 0 neighbour(s)"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(sph::cspm_dx(Q), Contains("use a larger h"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(sph::cspm_dx(Q), Contains("2h must exceed 1.5, the distance to its nearest particle"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(sph::cspm_dxx(Q), Contains("particle 2 at x = 2 has 0 neighbour(s)"), std::invalid_argument);
}

TEST_CASE("msph_dx_dxx names a particle with fewer than two neighbours inside 2h") {
  using doctest::Contains;
  // x = {0, 1, 2, 3}, h = 0.6: 2h = 1.2 reaches one neighbour of the end particle 0.
  const sph::Particles P({0, 1, 2, 3}, 0.6);
  CHECK_THROWS_WITH_AS(sph::msph_dx_dxx(P), Contains("particle 0 at x = 0 has 1 neighbour(s)"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(sph::msph_dx_dxx(P), Contains("MSPH needs 2; use a larger h"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(sph::msph_dx_dxx(P), Contains("2h must exceed 2, the distance to its second-nearest particle"),
                       std::invalid_argument);
  // Inside: x = {0, 0.3, 0.6, 2, 3.7, 4}, h = 0.8: particle 3 at x = 2 has 0.6 (1.4 away) but not
  // 3.7 (1.7 away) within 2h = 1.6.
  const sph::Particles Q({0, 0.3, 0.6, 2, 3.7, 4}, 0.8);
  CHECK_THROWS_WITH_AS(sph::msph_dx_dxx(Q), Contains("particle 3 at x = 2 has 1 neighbour(s)"), std::invalid_argument);
}

TEST_CASE("sph_value, cspm_value and apply reject a non-finite value, a wrong count, or a point with no particle near") {
  using doctest::Contains;
  const sph::Particles P({0, 1, 2}, 0.4);
  for (double bad : {nan_, inf_}) {
    const Vec u = {1, bad, 3};
    std::ostringstream key;
    key << "value u[1] = " << bad;
    INFO("bad value " << bad);
    CHECK_THROWS_WITH_AS(sph::sph_value(P, u, 1.0), Contains((key.str() + " at x = 1 is not finite").c_str()),
                         std::invalid_argument);
    CHECK_THROWS_WITH_AS(sph::cspm_value(P, u, 1.0), Contains((key.str() + " at x = 1 is not finite").c_str()),
                         std::invalid_argument);
    const sph::Particles R({0, 1, 2}, 1.0);
    CHECK_THROWS_WITH_AS(sph::apply(sph::cspm_dx(R), u), Contains((key.str() + " is not finite").c_str()),
                         std::invalid_argument);
  }
  CHECK_THROWS_WITH_AS(sph::sph_value(P, {1, 2}, 1.0), Contains("got 2 values for 3 particles"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(sph::apply(sph::cspm_dx(sph::Particles({0, 1, 2}, 1.0)), {1, 2}),
                       Contains("operator reads 3 values, got 2"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(sph::cspm_value(P, {1, 2, 3}, 5.0), Contains("of x = 5 (Eq. 5 divides by zero); use a larger h"),
                       std::invalid_argument);
}

// Regression: near() once counted J as a neighbour when x_J > fl(x_I − 2h), while the weight
// uses s = fl(|x_J − x_I|)/h. For x = {0, 0.1, 0.7}, h = 0.3, particle 2: fl(0.7 − 0.6) =
// 0.09999999999999998 < 0.1, so x = 0.1 was counted, yet fl(0.7 − 0.1) = 0.6 = 2h, s = 2, and its
// weight is 0: the neighbour check passed and row 2 became 0/0 = NaN. near() now settles its
// edges with the kernel's own test s < 2.
TEST_CASE("a particle whose only candidate neighbour is exactly 2h away gets the no-neighbour error, not NaN") {
  using doctest::Contains;
  const sph::Particles P({0, 0.1, 0.7}, 0.3);
  const Vec u = {0, 1, 2};
  INFO("cspm_dx: " << outcome([&] { return sph::cspm_dx(P); }, u));
  INFO("cspm_dxx (absgrad): " << outcome([&] { return sph::cspm_dxx(P); }, u));
  INFO("cspm_dxx (kernel): " << outcome([&] { return sph::cspm_dxx(P, sph::Weight::kernel); }, u));
  CHECK_THROWS_WITH_AS(sph::cspm_dx(P), Contains("particle 2 at x = 0.69999999999999996 has 0 neighbour(s)"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(sph::cspm_dxx(P), Contains("particle 2 at x = 0.69999999999999996 has 0 neighbour(s)"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(sph::cspm_dxx(P, sph::Weight::kernel), Contains("particle 2"), std::invalid_argument);
  // The mirror image, where the rounding goes the other way, behaves as documented:
  CHECK_THROWS_WITH_AS(sph::cspm_dx(sph::Particles({0.1, 0.7, 0.8}, 0.3)),
                       Contains("particle 0 at x = 0.10000000000000001 has 0 neighbour(s)"), std::invalid_argument);
}
