// test_kernel.cpp — properties of the cubic spline of Eq. 4 and of its x-derivatives (Eq. 7).
//
// Every expected value here is a hand computation (shown in the comment) or a property the
// kernel must have (PAPER.md §2: positive inside its support, zero outside, unit integral),
// never a number copied from the program. Notation: f(s) is the bracket of Eq. 4, so that
// w(s, h, d) = α_d f(s); in 1D α_1 = 1/h.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <string>

#include "sph.hpp"

namespace {

const double pi = 3.14159265358979323846;
const double eps = std::numeric_limits<double>::epsilon();

// ∫_a^b g by composite 3-point Gauss–Legendre on n equal sub-intervals. The rule is exact for
// polynomials of degree ≤ 5 on each sub-interval. Every integrand below is a polynomial of
// degree ≤ 5 between the kernel's breakpoints (s = 0, 1, 2), so integrating breakpoint to
// breakpoint gives the exact integral up to round-off, and a wrong constant anywhere shows.
double gauss3(const std::function<double(double)>& g, double a, double b, int n = 8) {
  const double node = std::sqrt(3.0 / 5.0);
  const double len = (b - a) / n;
  double sum = 0;
  for (int k = 0; k < n; ++k) {
    const double mid = a + (k + 0.5) * len, half = len / 2;
    sum += half * (5.0 / 9.0 * g(mid - half * node) + 8.0 / 9.0 * g(mid) + 5.0 / 9.0 * g(mid + half * node));
  }
  return sum;
}

}  // namespace

TEST_CASE("Eq. 4: w(0) = 2/(3h) in 1D, and alpha_d times 2/3 in 2D and 3D") {
  // f(0) = 2/3, so w(0) = α_d · 2/3:
  //   1D: (1/h)·2/3 = 2/(3h);  2D: 15/(7π h²)·2/3 = 10/(7π h²);  3D: 3/(2π h³)·2/3 = 1/(π h³).
  for (double h : {0.25, 1.0, 3.7}) {
    INFO("h = " << h);
    CHECK(sph::w(0, h) == doctest::Approx(2 / (3 * h)).epsilon(4 * eps));
    CHECK(sph::w(0, h, 2) == doctest::Approx(10 / (7 * pi * h * h)).epsilon(4 * eps));
    CHECK(sph::w(0, h, 3) == doctest::Approx(1 / (pi * h * h * h)).epsilon(4 * eps));
  }
}

TEST_CASE("Eq. 4: w integrates to 1 on the line, over the disc and over the ball (checks each alpha_d)") {
  // 1D: ∫_{-2h}^{2h} w dr;  2D: ∫_0^{2h} w 2πr dr;  3D: ∫_0^{2h} w 4πr² dr.
  // By hand for h = 1: ∫_0^1 f = 2/3 − 1/3 + 1/8 = 11/24, ∫_1^2 f = 1/24, so ∫_{-2}^{2} f = 1;
  // ∫_0^2 f·s ds = 11/60 + 1/20 = 7/30 and 2π·7/30·15/(7π) = 1; ∫_0^2 f·s² ds = 19/180 + 11/180
  // = 1/6 and 4π·1/6·3/(2π) = 1. The quadrature repeats this for several h (the h-power of α_d).
  for (double h : {0.37, 1.0, 2.5}) {
    const auto on_pieces = [h](const std::function<double(double)>& g) {
      return gauss3(g, 0, h) + gauss3(g, h, 2 * h);  // breakpoint to breakpoint: exact
    };
    const double line = 2 * on_pieces([h](double r) { return sph::w(r / h, h, 1); });
    const double disc = on_pieces([h](double r) { return sph::w(r / h, h, 2) * 2 * pi * r; });
    const double ball = on_pieces([h](double r) { return sph::w(r / h, h, 3) * 4 * pi * r * r; });
    INFO("h = " << h << ": line " << line << ", disc " << disc << ", ball " << ball);
    // Exact quadrature: only round-off of ~50 positive terms remains (≲ 50 ε).
    CHECK(std::abs(line - 1) <= 64 * eps);
    CHECK(std::abs(disc - 1) <= 64 * eps);
    CHECK(std::abs(ball - 1) <= 64 * eps);
  }
}

TEST_CASE("Eq. 4: w, dw/ds and d2w/ds2 are continuous at s = 1 and at s = 2") {
  // Hand values at s = 1 from the inner formula: f = 2/3 − 1 + 1/2 = 1/6, f' = −2 + 3/2 = −1/2,
  // f'' = −2 + 3 = 1; from the outer one: (2−1)³/6 = 1/6, −(2−1)²/2 = −1/2, 2 − 1 = 1. At s = 2
  // all three are 0. Evaluated at s = 1 ∓ δ, a continuous function differs from its value at the
  // joint by at most δ·max|next derivative|; |f'| ≤ 2/3, |f''| ≤ 2, |f'''| ≤ 3 on [0, 2], so a
  // tolerance of 3δ (plus round-off) separates continuity from any jump of a visible size.
  const double h = 1, delta = 1e-9, tol = 3 * delta + 8 * eps;
  struct Joint {
    double s, f, f_s, f_ss;
  };
  for (const Joint& j : {Joint{1, 1.0 / 6, -0.5, 1}, Joint{2, 0, 0, 0}}) {
    const double l = j.s - delta, r = j.s + delta;
    INFO("s = " << j.s << " ∓ " << delta);
    INFO("w: " << sph::w(l, h) << " | " << sph::w(r, h) << ", dw/ds: " << sph::dw_ds(l, h) << " | "
               << sph::dw_ds(r, h) << ", d2w/ds2: " << sph::d2w_ds2(l, h) << " | " << sph::d2w_ds2(r, h));
    CHECK(std::abs(sph::w(l, h) - j.f) <= tol);
    CHECK(std::abs(sph::w(r, h) - j.f) <= tol);
    CHECK(std::abs(sph::dw_ds(l, h) - j.f_s) <= tol);
    CHECK(std::abs(sph::dw_ds(r, h) - j.f_s) <= tol);
    CHECK(std::abs(sph::d2w_ds2(l, h) - j.f_ss) <= tol);
    CHECK(std::abs(sph::d2w_ds2(r, h) - j.f_ss) <= tol);
  }
}

TEST_CASE("Eq. 4: w and all its derivatives are exactly zero at and beyond the support 2h") {
  const double h = 0.7, x_I = 0.3;
  for (double s : {2.0, 2.0 + 1e-12, 2.5, 3.0, 1e6}) {
    INFO("s = " << s);
    for (int d : {1, 2, 3}) {
      CHECK(sph::w(s, h, d) == 0);
      CHECK(sph::dw_ds(s, h, d) == 0);
      CHECK(sph::d2w_ds2(s, h, d) == 0);
    }
    if (s > 2) {  // x_J on either side of x_I, |x_J − x_I| = s h > 2h
      CHECK(sph::dw_dx(x_I, x_I + s * h, h) == 0);
      CHECK(sph::dw_dx(x_I, x_I - s * h, h) == 0);
      CHECK(sph::d2w_dx2(x_I, x_I + s * h, h) == 0);
      CHECK(sph::d2w_dx2(x_I, x_I - s * h, h) == 0);
    }
  }
}

TEST_CASE("Eq. 4: w is positive inside the support and zero outside, never negative (PAPER.md §2)") {
  for (int d : {1, 2, 3})
    for (int k = 0; k <= 3000; ++k) {
      const double s = k * 0.001;  // 0 ≤ s ≤ 3 in steps of 0.001, joints included
      INFO("d = " << d << ", s = " << s);
      if (s < 2)
        CHECK(sph::w(s, 0.8, d) > 0);
      else
        CHECK(sph::w(s, 0.8, d) == 0);
    }
}

TEST_CASE("Eq. 7: dw_dx is antisymmetric and negative when x_J > x_I (PAPER.md sign convention)") {
  // Hand value: x_J − x_I = h/2, so s = 1/2 and f'(1/2) = −1 + 3/8 = −5/8; the convention
  // ∂w_IJ/∂x = sign(x_J − x_I)·α_1/h·f'(s) gives −5/(8h²).
  const double h = 0.6;
  CHECK(sph::dw_dx(1.0, 1.0 + h / 2, h) == doctest::Approx(-5 / (8 * h * h)).epsilon(8 * eps));
  CHECK(sph::dw_dx(1.0, 1.0, h) == 0);  // ∂w_II/∂x = 0: w is flat at its centre (f'(0) = 0)
  for (double s = 0.01; s < 2; s += 0.0137) {
    const double x_I = 0.35, x_J = x_I + s * h;
    INFO("s = " << s);
    CHECK(sph::dw_dx(x_I, x_J, h) < 0);
    CHECK(sph::dw_dx(x_I, x_J, h) == -sph::dw_dx(x_J, x_I, h));  // exactly: |x_J − x_I| is the same
  }
}

TEST_CASE("Eq. 7: dw_dx is the x-derivative of w(|x_I - x|/h) at x = x_J (central differences)") {
  // Central difference with step δ = 1e-6 h: truncation δ²·max|w'''|/6 = δ²·3/(6h⁴) ≈ 5e-13/h²,
  // round-off ≈ ε·max|w|/δ ≈ 1.5e-10/h². The tolerance 1e-9/h² is a few times that; a wrong
  // sign or factor in dw_dx would be off by ~1/h². The joints s = 0, 1, 2 (where w''' jumps)
  // are avoided so that the truncation estimate holds.
  double maxdiff = 0;  // max over the samples of |difference|·h², and where it occurred
  std::string worst;
  for (double h : {0.3, 1.0, 2.7})
    for (double s = -2.5; s <= 2.5; s += 0.0173) {
      if (std::abs(std::abs(s) - 1) < 1e-3 || std::abs(std::abs(s) - 2) < 1e-3 || std::abs(s) < 1e-3) continue;
      const double x_I = 0.4, x_J = x_I + s * h, delta = 1e-6 * h;
      const auto w_of_x = [&](double x) { return sph::w(std::abs(x_I - x) / h, h); };
      const double fd = (w_of_x(x_J + delta) - w_of_x(x_J - delta)) / (2 * delta);
      const double diff = std::abs(fd - sph::dw_dx(x_I, x_J, h)) * h * h;
      if (std::isnan(diff) || diff > maxdiff) {  // a NaN must win, not be skipped
        maxdiff = diff;
        std::ostringstream os;
        os << "h = " << h << ", s = " << s << ": finite difference " << fd << " vs dw_dx " << sph::dw_dx(x_I, x_J, h);
        worst = os.str();
      }
    }
  CHECK_MESSAGE(maxdiff <= 1e-9, "maxdiff·h² = " << maxdiff << " at " << worst);
}

TEST_CASE("d2w_dx2 is the x-derivative of dw_dx (central differences), and -2/h^3 at x_J = x_I") {
  // At the centre, by hand: α_1/h²·f''(0) = (1/h³)(−2). Elsewhere as in the test above, one
  // derivative higher: round-off ≈ ε·max|dw_dx|/δ ≈ 1.5e-10/h³, truncation ≈ 1e-12·max|w''''|.
  for (double h : {0.5, 1.0, 1.9}) CHECK(sph::d2w_dx2(0.2, 0.2, h) == doctest::Approx(-2 / (h * h * h)).epsilon(4 * eps));
  double maxdiff = 0;  // max over the samples of |difference|·h³, and where it occurred
  std::string worst;
  for (double h : {0.3, 1.0, 2.7})
    for (double s = -2.5; s <= 2.5; s += 0.0173) {
      if (std::abs(std::abs(s) - 1) < 1e-3 || std::abs(std::abs(s) - 2) < 1e-3 || std::abs(s) < 1e-3) continue;
      const double x_I = 0.4, x_J = x_I + s * h, delta = 1e-6 * h;
      const double fd = (sph::dw_dx(x_I, x_J + delta, h) - sph::dw_dx(x_I, x_J - delta, h)) / (2 * delta);
      const double diff = std::abs(fd - sph::d2w_dx2(x_I, x_J, h)) * h * h * h;
      if (std::isnan(diff) || diff > maxdiff) {  // a NaN must win, not be skipped
        maxdiff = diff;
        std::ostringstream os;
        os << "h = " << h << ", s = " << s << ": finite difference " << fd << " vs d2w_dx2 " << sph::d2w_dx2(x_I, x_J, h);
        worst = os.str();
      }
    }
  CHECK_MESSAGE(maxdiff <= 1e-9, "maxdiff·h³ = " << maxdiff << " at " << worst);
}

TEST_CASE("the kernel's moments: int (x - x_I) dw/dx dx = -1 and int (x - x_I)^2/2 d2w/dx2 dx = 1") {
  // These are the continuous statements behind Eq. 6 and Eq. 11: integrating by parts,
  // ∫ r ∂w/∂x dr = −∫ w dr = −1 and ∫ ½r² ∂²w/∂x² dr = ∫ w dr = 1 (r = x − x_I).
  // Integrands are polynomials of degree ≤ 3 between x_I ± h, x_I, x_I ± 2h: exact quadrature.
  for (double h : {0.45, 1.0, 3.1}) {
    const double x_I = 0.3;
    double first = 0, second = 0;
    for (int k = -2; k < 2; ++k) {
      const double a = x_I + k * h, b = x_I + (k + 1) * h;
      first += gauss3([&](double x) { return (x - x_I) * sph::dw_dx(x_I, x, h); }, a, b);
      second += gauss3([&](double x) { return 0.5 * (x - x_I) * (x - x_I) * sph::d2w_dx2(x_I, x, h); }, a, b);
    }
    INFO("h = " << h << ": first moment " << first << ", second moment " << second);
    CHECK(std::abs(first + 1) <= 64 * eps);
    CHECK(std::abs(second - 1) <= 64 * eps);
  }
}

TEST_CASE("alpha_d throws for a dimension other than 1, 2 or 3") {
  CHECK_THROWS_WITH_AS(sph::alpha_d(4, 1.0), doctest::Contains("d = 4 is not 1, 2 or 3"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(sph::alpha_d(0, 1.0), doctest::Contains("d = 0"), std::invalid_argument);
  CHECK_THROWS_AS(sph::w(0.5, 1.0, 4), std::invalid_argument);
}
