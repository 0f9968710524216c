// test_add_a_kernel.cpp — the recipe "add a kernel" (docs/recipes.md) followed outside the
// library: Wendland's C4 function and a Gaussian cut at 3h as sph::Kernel values, put through
// the same property checks (tests/helpers.hpp) as every kernel of sph::kernels(), then used by
// the estimates like any other. The Gaussian shows the recipe's one trap: a function cut where
// it is not zero is not a kernel until it is corrected (below, after Wendland's).
//
// The kernel, q = s/2, support 2h (Wendland's ψ_{3,2} in 1D, ψ_{4,2} in 2D and 3D):
//   1D:     g(q) = (1 − q)₊⁵ (8q² + 5q + 1)
//   2D, 3D: g(q) = (1 − q)₊⁶ (35q² + 18q + 3)
// Derivatives in q, by hand (d/ds = ½ d/dq):
//   1D:  g' = −14q(1 − q)⁴(4q + 1),   g'' = −14(1 − q)³(1 + 3q − 24q²)
//   2D+: g' = −56q(1 − q)⁵(5q + 1),   g'' = −56(1 − q)⁴(1 + 4q − 35q²)
// Normalisation, with p = 1 − q:
//   1D: ∫_{−2}^{2} f ds = 4 ∫_0^1 p⁵(14 − 21p + 8p²) dp = 4(14/6 − 3 + 1) = 4/3        → α_1 = 3/(4h)
//   2D: 2π ∫_0^2 f s ds = 8π ∫_0^1 p⁶(56 − 144p + 123p² − 35p³) dp = 8π/6 = 4π/3        → α_2 = 3/(4π h²)
//   3D: 4π ∫_0^2 f s² ds = 32π ∫_0^1 p⁶(56 − 200p + 267p² − 158p³ + 35p⁴) dp = 32π·8/165 → α_3 = 165/(256π h³)
// Hand values for check_moments: w(0) = α_1 = 3/(4h); ∫ s² w ds = (3/4)·16 ∫_0^1 q²(1 − q)⁵(8q² + 5q + 1) dq
//   = 12 ∫_0^1 p⁵(1 − p)²(14 − 21p + 8p²) dp = 12·(1/45) = 4/15.
#include <doctest/doctest.h>
#include <cmath>

#include "sph.hpp"
#include "helpers.hpp"

using namespace helpers;

namespace {
double pos(double a) { return a > 0 ? a : 0; }
double wc4_f(double s, int d) {
  const double q = s / 2, a = pos(1 - q);
  return d == 1 ? std::pow(a, 5) * (8 * q * q + 5 * q + 1) : std::pow(a, 6) * (35 * q * q + 18 * q + 3);
}
double wc4_fs(double s, int d) {
  const double q = s / 2, a = pos(1 - q);
  return d == 1 ? -7 * q * std::pow(a, 4) * (4 * q + 1) : -28 * q * std::pow(a, 5) * (5 * q + 1);
}
double wc4_fss(double s, int d) {
  const double q = s / 2, a = pos(1 - q);
  return d == 1 ? -3.5 * std::pow(a, 3) * (1 + 3 * q - 24 * q * q) : -14 * std::pow(a, 4) * (1 + 4 * q - 35 * q * q);
}
const sph::Kernel wendland_c4 = {"wendland_c4", 2, wc4_f, wc4_fs, wc4_fss, {0.75, 3 / (4 * pi), 165 / (256 * pi)}};
}  // namespace

TEST_CASE("a kernel defined in a test (Wendland C4) passes every kernel property check") {
  SUBCASE("unit mass in 1D, 2D, 3D") { check_unit_mass(wendland_c4); }
  SUBCASE("continuity at the support") { check_continuity(wendland_c4); }
  SUBCASE("derivatives equal differences") { check_derivatives(wendland_c4); }
  SUBCASE("zero from the support on, positive inside") { check_support(wendland_c4); }
  SUBCASE("moments and hand values") { check_moments(wendland_c4, 0.75, 4.0 / 15); }
  SUBCASE("Eq. 7 through Particles") { check_particle_derivatives(wendland_c4); }
}

TEST_CASE("a kernel defined in a test (Wendland C4) gives the consistency of Eq. 5, 10, 12 (17) and MSPH") {
  SUBCASE("Eq. 5: constants") { check_eq5_constants(wendland_c4); }
  SUBCASE("Eq. 10: linears") { check_eq10_linears(wendland_c4); }
  SUBCASE("Eq. 12: quadratics where symmetry makes it exact; Eq. 17 end rows") { check_eq12_quadratics(wendland_c4); }
  SUBCASE("MSPH: quadratics everywhere") { check_msph_quadratics(wendland_c4); }
}

namespace {
// The Gaussian e^{−s²} cut at s = 3 is not zero there, f(3) = e⁻⁹ = 1.2e-4: w jumps to 0 at the
// support, and every integration by parts behind Eq. 6 and Eq. 11 keeps a boundary term. The
// recipe's remedy: subtract its Taylor polynomial in q = s² about the cut, to second order,
//   f(s) = e^{−s²} − e⁻⁹ P(s),  P = 1 − (s² − 9) + (s² − 9)²/2 = 50.5 − 10 s² + s⁴/2,
// so that f, f', f'' vanish at s = 3; f stays even in s (f'(0) = 0) and positive on [0, 3) (the
// Taylor remainder −e^{−ξ}(q − 9)³/6 is > 0 for q < 9). Derivatives by hand:
//   f' = −2s e^{−s²} − e⁻⁹(2s³ − 20s),   f'' = (4s² − 2) e^{−s²} − e⁻⁹(6s² − 20).
// Normalisation (∫₀³ P = 85.8, ∫₀³ sP = 85.5, ∫₀³ s²P = 873/7; ∫₀³ s e^{−s²} = (1 − e⁻⁹)/2,
// ∫₀³ s² e^{−s²} = (√π/4) erf 3 − (3/2) e⁻⁹):
//   1D: 1/α_1 = √π erf 3 − 171.6 e⁻⁹;  2D: 1/α_2 = π (1 − 172 e⁻⁹);
//   3D: 1/α_3 = π^{3/2} erf 3 − 4π e⁻⁹ (3/2 + 873/7).
// Hand values for check_moments: w(0) h = α_1 f(0) = α_1 (1 − 50.5 e⁻⁹), and
// ∫ s² w ds = 2 α_1 (∫₀³ s² e^{−s²} ds − e⁻⁹ ∫₀³ s² P ds).
const double e9 = std::exp(-9.0), erf3 = std::erf(3.0), sqrt_pi = std::sqrt(pi);
double gauss_f(double s, int) { return std::exp(-s * s) - e9 * (50.5 - 10 * s * s + s * s * s * s / 2); }
double gauss_fs(double s, int) { return -2 * s * std::exp(-s * s) - e9 * (2 * s * s * s - 20 * s); }
double gauss_fss(double s, int) { return (4 * s * s - 2) * std::exp(-s * s) - e9 * (6 * s * s - 20); }
const double gauss_a1 = 1 / (sqrt_pi * erf3 - 171.6 * e9);
const sph::Kernel gauss_c2 = {"gauss_c2", 3, gauss_f, gauss_fs, gauss_fss,
                              {gauss_a1, 1 / (pi * (1 - 172 * e9)), 1 / (pi * sqrt_pi * erf3 - 4 * pi * e9 * (1.5 + 873.0 / 7))}};
// The same cut without the correction: what a first try writes.
double cut_f(double s, int) { return std::exp(-s * s); }
double cut_fs(double s, int) { return -2 * s * std::exp(-s * s); }
double cut_fss(double s, int) { return (4 * s * s - 2) * std::exp(-s * s); }
const double cut_a1 = 1 / (sqrt_pi * erf3);
const sph::Kernel gauss_cut = {"gauss_cut", 3, cut_f, cut_fs, cut_fss,
                               {cut_a1, 1 / (pi * (1 - e9)), 1 / (pi * sqrt_pi * erf3 - 6 * pi * e9)}};
}  // namespace

TEST_CASE("a Gaussian cut at 3h and corrected to vanish there with f', f'' passes every kernel property check") {
  SUBCASE("unit mass in 1D, 2D, 3D") { check_unit_mass(gauss_c2); }
  SUBCASE("continuity at the support") { check_continuity(gauss_c2); }
  SUBCASE("derivatives equal differences") { check_derivatives(gauss_c2); }
  SUBCASE("zero from the support on, positive inside") { check_support(gauss_c2); }
  SUBCASE("moments and hand values") {
    const double m2 = 2 * gauss_a1 * (sqrt_pi / 4 * erf3 - 1.5 * e9 - e9 * 873.0 / 7);
    check_moments(gauss_c2, gauss_a1 * (1 - 50.5 * e9), m2);
  }
  SUBCASE("Eq. 7 through Particles") { check_particle_derivatives(gauss_c2); }
  SUBCASE("Eq. 10 and MSPH") {
    check_eq10_linears(gauss_c2);
    check_msph_quadratics(gauss_c2);
  }
}

TEST_CASE("the Gaussian cut at 3h without the correction: unit mass holds, the moments miss by its jump") {
  // Its mass is right (α_d from the cut integrals) and the quadrature resolves it: the failure the
  // recipe warns of is not the mass. What breaks is the integration by parts: over [−3h, 3h],
  //   ∫ r ∂w/∂x dr = [r w] − ∫ w dr = 2·3h·w(3h⁻) − 1 = −1 + 6 α_1 e⁻⁹
  // (the 1D moment check_moments requires to be −1), and check_continuity reports the jump of w
  // at s = 3, α_1 f(3⁻)/h = 6.9e-5/h.
  for (double h : {0.45, 1.0}) {
    CAPTURE(h);
    CHECK(std::abs(mass(gauss_cut, 1, h) - 1) <= mass_tolerance);
    CHECK(std::abs(mass(gauss_cut, 3, h) - 1) <= mass_tolerance);
    const double first = 2 * h * integrate([&](double s) { return s * gauss_cut.dw_ds(s, h); }, 3);
    CHECK(first == doctest::Approx(-1 + 6 * cut_a1 * e9).epsilon(1e-12));
    CHECK(std::abs(first + 1) > 1e3 * mass_tolerance);  // check_moments' test fails by far
  }
  // The jump at the cut, against check_continuity's allowance there (2δ·max|w'| + round-off).
  const double jump = gauss_cut.w(3 - 1e-9, 1) - gauss_cut.w(3 + 1e-9, 1);
  CHECK(jump == doctest::Approx(cut_a1 * e9).epsilon(1e-6));
  // The corrected kernel's jump is 0 to round-off (e⁻⁹ P(s) and e^{−s²}, each about 1.2e-4,
  // cancel to a few ε of that), 10¹⁴ times below the cut one's.
  CHECK(std::abs(gauss_c2.w(3 - 1e-9, 1)) < 1e-18);
}

TEST_CASE("a kernel defined in a test (Wendland C4) with a wrong alpha_1 fails the unit-mass check") {
  // The 1D normalisation of Wendland's C2 function, 5/8, on the C4 shape: mass (5/8)/(3/4) = 5/6.
  sph::Kernel wrong = wendland_c4;
  wrong.alpha_h[0] = 5.0 / 8;
  CHECK(std::abs(mass(wrong, 1, 1.0) - 1) > mass_tolerance);
  CHECK(mass(wrong, 1, 1.0) == doctest::Approx(5.0 / 6).epsilon(1e-12));
}
