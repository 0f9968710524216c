// test_eigen.cpp — the dense eigenvalue solver of the stability map (examples/support/dense_eigen.hpp) on
// matrices whose spectrum is known by hand, and on the bar's operator where summation by parts
// says the spectrum is imaginary.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "examples/support/dense_eigen.hpp"
#include "examples/studies/growth.hpp"

namespace {
const double pi = 3.14159265358979323846;

// Each expected value matched by a distinct computed one within tol.
bool same_spectrum(std::vector<eigen::Complex> got, std::vector<eigen::Complex> want, double tol) {
  if (got.size() != want.size()) return false;
  for (const eigen::Complex& w : want) {
    auto it = std::min_element(got.begin(), got.end(), [&](const eigen::Complex& a, const eigen::Complex& b) {
      return std::abs(a - w) < std::abs(b - w);
    });
    if (std::abs(*it - w) > tol) return false;
    got.erase(it);
  }
  return true;
}
}  // namespace

TEST_CASE("eigen: 1x1, 2x2 rotation-scaling, a triangular matrix, the companion matrix of a known polynomial") {
  CHECK(same_spectrum(eigen::eigenvalues({-3}, 1), {-3.0}, 0));
  // [[a, −b], [b, a]]: a ± ib
  CHECK(same_spectrum(eigen::eigenvalues({0.5, -2, 2, 0.5}, 2), {{0.5, 2}, {0.5, -2}}, 1e-14));
  // upper triangular: its diagonal
  CHECK(same_spectrum(eigen::eigenvalues({1, 5, -7, 0, 2, 3, 0, 0, -4}, 3), {1.0, 2.0, -4.0}, 1e-13));
  // (x − 1)(x − 2)(x − 3)(x² + 1) = x⁵ − 6x⁴ + 12x³ − 12x² + 11x − 6: companion matrix
  const std::vector<double> c = {-6, 11, -12, 12, -6};  // coefficients of x⁰ … x⁴
  std::vector<double> C(25, 0);
  for (int i = 1; i < 5; ++i) C[i * 5 + (i - 1)] = 1;
  for (int i = 0; i < 5; ++i) C[i * 5 + 4] = -c[i];
  CHECK(same_spectrum(eigen::eigenvalues(C, 5), {1.0, 2.0, 3.0, {0, 1}, {0, -1}}, 1e-10));
}

TEST_CASE("eigen: the three-point Laplacian (2 - 2 cos(k pi/(m+1))), a rotation block in a random basis, trace of a random matrix") {
  const std::size_t m = 60;
  std::vector<double> A(m * m, 0);
  std::vector<eigen::Complex> want;
  for (std::size_t i = 0; i < m; ++i) {
    A[i * m + i] = 2;
    if (i + 1 < m) A[i * m + i + 1] = A[(i + 1) * m + i] = -1;
    want.push_back(2 - 2 * std::cos(double(i + 1) * pi / double(m + 1)));
  }
  CHECK(same_spectrum(eigen::eigenvalues(A, m), want, 1e-12));
  // S diag(blocks) S⁻¹ with S = I + a strictly lower random part (S⁻¹ by forward substitution):
  // eigenvalues ±0.3 i + 0.01, −1, 2.
  const std::size_t k = 4;
  std::vector<double> B = {0.01, -0.3, 0, 0, 0.3, 0.01, 0, 0, 0, 0, -1, 0, 0, 0, 0, 2};
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> S(k * k, 0), Si(k * k, 0);
  for (std::size_t i = 0; i < k; ++i) {
    S[i * k + i] = 1;
    for (std::size_t j = 0; j < i; ++j) S[i * k + j] = u(gen);
  }
  for (std::size_t col = 0; col < k; ++col)  // S Si = I, column by column
    for (std::size_t i = 0; i < k; ++i) {
      double v = i == col ? 1 : 0;
      for (std::size_t j = 0; j < i; ++j) v -= S[i * k + j] * Si[j * k + col];
      Si[i * k + col] = v;
    }
  std::vector<double> SB(k * k, 0), M(k * k, 0);
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = 0; j < k; ++j)
      for (std::size_t l = 0; l < k; ++l) SB[i * k + j] += S[i * k + l] * B[l * k + j];
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = 0; j < k; ++j)
      for (std::size_t l = 0; l < k; ++l) M[i * k + j] += SB[i * k + l] * Si[l * k + j];
  CHECK(same_spectrum(eigen::eigenvalues(M, k), {{0.01, 0.3}, {0.01, -0.3}, -1.0, 2.0}, 1e-12));
  CHECK(eigen::max_real_part(M, k) == doctest::Approx(2).epsilon(1e-12));
  // a random 80 × 80 matrix: the eigenvalues sum to the trace, and come in conjugate pairs
  const std::size_t r = 80;
  std::vector<double> R(r * r);
  double trace = 0;
  for (std::size_t i = 0; i < r * r; ++i) R[i] = u(gen);
  for (std::size_t i = 0; i < r; ++i) trace += R[i * r + i];
  eigen::Complex sum = 0;
  const std::vector<eigen::Complex> L = eigen::eigenvalues(R, r);
  for (const eigen::Complex& z : L) sum += z;
  CHECK(std::abs(sum - trace) <= 1e-11);
  std::vector<eigen::Complex> conj;
  for (const eigen::Complex& z : L) conj.push_back(std::conj(z));
  CHECK(same_spectrum(L, conj, 1e-12));
}

TEST_CASE("the bar's max Re lambda from every eigenvalue: zero where summation by parts holds, and the slow growth power iteration over 40 transits misses") {
  // Per transit L/c. Three layouts where cspm with mirrors grows slowly: the map at 40 transits
  // of power iteration read them as bounded (1e-3 or below); the eigenvalues give the rate, and
  // a 10 times longer power iteration, an independent method, confirms the first within 10 %.
  struct Case {
    std::size_t n;
    double h_ratio, jitter;
    bool graded;
    sph::Kernel K;
    double at_least;
  };
  for (const Case& c : {Case{101, 1.2, 0.1, false, sph::cubic, 0.03}, Case{51, 2, 0, true, sph::cubic, 0.03},
                        Case{81, 2, 0, true, sph::quintic, 0.07}}) {
    bar::Config cfg;
    cfg.n = c.n;
    cfg.h_ratio = c.h_ratio;
    cfg.kernel = c.K;
    cfg.modes = 0;
    cfg.layout.jitter = c.jitter;
    cfg.layout.seed = 1;
    cfg.layout.graded = c.graded;
    const double transit = cfg.L / bar::wave_speed(cfg), exact = bar::max_growth_rate_exact(cfg) * transit;
    CAPTURE(c.n); CAPTURE(c.h_ratio); CAPTURE(exact);
    CHECK(exact >= c.at_least);
    CHECK(bar::max_growth_rate(cfg, 40) * transit < 0.3 * exact);  // what the old map read
    if (c.jitter > 0) CHECK(bar::max_growth_rate(cfg, 400) * transit == doctest::Approx(exact).epsilon(0.1));
  }
  // Summation by parts: cspm with mirrors on the uniform layout, sbp and sbp2 on jitter 0.45.
  for (const char* method : {"cspm", "sbp", "sbp2"}) {
    bar::Config cfg;
    cfg.n = 101;
    cfg.method = method;
    cfg.modes = 0;
    cfg.h_ratio = std::string(method) == "sbp2" ? 2.5 : 1.2;
    if (std::string(method) != "cspm") { cfg.layout.jitter = 0.45; cfg.layout.seed = 2; }
    const double transit = cfg.L / bar::wave_speed(cfg);
    CAPTURE(std::string(method));
    CHECK(std::abs(bar::max_growth_rate_exact(cfg) * transit) <= 1e-10);
  }
}
