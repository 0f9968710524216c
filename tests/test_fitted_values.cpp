// test_fitted_values.cpp — the fitted values of Eq. 3 (SPH) and Eq. 5 (CSPM) at any point:
// hand computations on three particles, Eq. 5's exact reproduction of a constant for every
// kernel on every layout, and how Eq. 3 falls short at an end by the truncated kernel's area.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "sph.hpp"
#include "helpers.hpp"

using namespace helpers;

// Layout A: x = {0, 1, 2}, h = 1 (cubic), u = 1 + x² = {1, 2, 5}. Cells Δx = {0.5, 1, 0.5}.
// α_1 = 1/h = 1; f(0) = 2/3, f(1) = 1/6, f(2) = 0; f(0.5) = 2/3 − 1/4 + 1/16 = 23/48, f(1.5) = 1/48.
TEST_CASE("Eq. 3 and Eq. 5 by hand on x = {0, 1, 2}, h = 1, u = {1, 2, 5}") {
  const sph::Particles P({0, 1, 2}, 1.0);
  const Vec u = {1, 2, 5};
  // x0 = 0: Σ u w Δx = 1·(2/3)(0.5) + 2·(1/6)(1) + 5·0 = 2/3; Σ w Δx = 1/3 + 1/6 = 1/2.
  CHECK(sph::sph_value(P, u, 0) == doctest::Approx(2.0 / 3).epsilon(1e-14));
  CHECK(sph::cspm_value(P, u, 0) == doctest::Approx(4.0 / 3).epsilon(1e-14));
  // x0 = 1: 1·(1/6)(0.5) + 2·(2/3)(1) + 5·(1/6)(0.5) = 11/6; Σ w Δx = 5/6.
  CHECK(sph::sph_value(P, u, 1) == doctest::Approx(11.0 / 6).epsilon(1e-14));
  CHECK(sph::cspm_value(P, u, 1) == doctest::Approx(11.0 / 5).epsilon(1e-14));
  // x0 = 0.5: 1·(23/48)(0.5) + 2·(23/48)(1) + 5·(1/48)(0.5) = 5/4; Σ w Δx = 70/96.
  CHECK(sph::sph_value(P, u, 0.5) == doctest::Approx(5.0 / 4).epsilon(1e-14));
  CHECK(sph::cspm_value(P, u, 0.5) == doctest::Approx(12.0 / 7).epsilon(1e-14));
  // The same layout with Wendland's C2 (α_1 = 5/8, f = (1 − s/2)³(1.5s + 1)): f(0) = 1,
  // f(1) = (1/8)(5/2) = 5/16, f(2) = 0. At x0 = 1: Σ u w Δx = (5/8)[1·(5/16)(0.5) + 2·1·1 + 5·(5/16)(0.5)]
  // = (5/8)(2 + 15/16) = 235/128; Σ w Δx = (5/8)(1 + 5/16) = 105/128: Eq. 5 = 235/105 = 47/21.
  const sph::Particles W({0, 1, 2}, 1.0, sph::wendland_c2);
  CHECK(sph::sph_value(W, u, 1) == doctest::Approx(235.0 / 128).epsilon(1e-14));
  CHECK(sph::cspm_value(W, u, 1) == doctest::Approx(47.0 / 21).epsilon(1e-14));
}

TEST_CASE("Eq. 5 reproduces a constant at any x, ends and between particles included, for every kernel on every layout") {
  for (const sph::Kernel* K : sph::kernels()) {
    INFO("kernel " << std::string(K->name));
    check_eq5_constants(*K);
  }
}

// On a uniform layout the sums over J are trapezoid rules (the half cell at an end is the
// trapezoid's half weight) of integrals over the support. For the B-spline kernels (cubic,
// quintic), whose pieces join at integer s, an integer h/Δx puts every joint on a particle; on
// each piece the trapezoid error (Euler–Maclaurin) has terms in the odd derivatives at its ends,
// which telescope where the kernel is smooth enough (the cubic is C², its f''' constant per piece;
// the quintic C⁴, its f⁽⁵⁾ constant per piece): the sums are exact. Otherwise a small quadrature
// error remains (bands below).

TEST_CASE("Eq. 3 gives half of a constant at an end of a uniform layout: the truncated kernel's area is 1/2") {
  // ∫_0^{κh} w dr = 1/2 (w even, unit mass). By hand, cubic, h/Δx = 1: w(0)·Δx/2 + w(Δx)·Δx =
  // (2/3)(1/2) + 1/6 = 1/2. Integer h/Δx: the end of the sum is w'(0) = 0 and the support's edge,
  // where all derivatives up to the joint order vanish: exactly 1/2. Other h/Δx (cubic, measured
  // 0.50019, 0.50206, 0.50018 for 1.1, 1.5, 2.3): within 0.003. Eq. 5 gives c.
  const double c = 3.7;
  const Vec x = sph::uniform_layout(0, 1, 41);
  const Vec u(x.size(), c);
  for (const sph::Kernel* K : {&sph::cubic, &sph::quintic})
    for (double q : {1.0, 2.0, 3.0, 1.1, 1.5, 2.3}) {
      const sph::Particles P(x, q * sph::mean_spacing(x), *K);
      const bool integer = q == std::floor(q);
      for (double end : {x.front(), x.back()}) {
        const double v = sph::sph_value(P, u, end);
        INFO(std::string(K->name) << ", h/Δx = " << q << ", end x = " << end << ": Eq. 3 gives " << v / c << "·c");
        if (integer)
          CHECK(std::abs(v / c - 0.5) <= 16 * eps);
        else if (K == &sph::cubic)
          CHECK(std::abs(v / c - 0.5) <= 0.003);
        CHECK(std::abs(sph::cspm_value(P, u, end) - c) <= 24 * eps * c);
      }
    }
}

TEST_CASE("Eq. 3 reproduces a constant inside a uniform layout: exactly for integer h/dx (B-splines), within 0.5% otherwise") {
  // By hand, cubic, h/Δx = 1: w(0) + 2 w(Δx) = 2/3 + 2/6 = 1 (times Δx·α_1 = 1). Other h/Δx
  // (measured 4e-4, 4.1e-3, 3.5e-4 for 1.1, 1.5, 2.3): within 0.005; the error depends on h/Δx only.
  const Vec x = sph::uniform_layout(0, 1, 41);
  const Vec u(x.size(), 1.0);
  for (const sph::Kernel* K : {&sph::cubic, &sph::quintic})
    for (double q : {1.0, 2.0, 3.0, 1.1, 1.5, 2.3}) {
      const sph::Particles P(x, q * sph::mean_spacing(x), *K);
      double maxdiff = 0;
      int rows = 0;
      for (std::size_t I = 0; I < x.size(); ++I)
        if (inside(P, I)) { keep_max(maxdiff, std::abs(sph::sph_value(P, u, x[I]) - 1)); ++rows; }
      REQUIRE(rows > 0);
      const bool integer = q == std::floor(q);
      if (!integer && K != &sph::cubic) continue;  // the bands are the cubic's
      const double tol = integer ? 16 * eps : 0.005;
      CHECK_MESSAGE(maxdiff <= tol, std::string(K->name) << ", h/Δx = " << q << ": interior maxdiff = " << maxdiff
                                                         << " (allowed " << tol << ")");
    }
}

TEST_CASE("Eq. 3 of a constant with Wendland's C2 kernel is not exact even for integer h/dx: its f''' jumps at s = 0") {
  // The counterpart of the B-spline statement above: w(|r|) has a kink in its third derivative at
  // r = 0 (f'''(0⁺) = 6 in s for Wendland C2 in 1D), so the Euler–Maclaurin term in f''' does not
  // telescope: at h/Δx = 1, Σ = (5/8)[1 + 2·(5/16)] = 65/64 ≠ 1, by hand.
  const Vec x = sph::uniform_layout(0, 1, 41);
  const sph::Particles P(x, sph::mean_spacing(x), sph::wendland_c2);
  CHECK(sph::sph_value(P, Vec(x.size(), 1.0), 0.5) == doctest::Approx(65.0 / 64).epsilon(1e-13));
}
