// test_kernels.cpp — the kernels as values (Eq. 4 and its peers in sph.hpp): every property test
// runs over every kernel in sph::kernels(), so a kernel added to that list is tested here
// (tests/test_add_a_kernel.cpp runs the same checks on a kernel defined outside the library).
// The checks themselves are in tests/helpers.hpp; every expected value is a hand computation
// (below) or a property: unit mass in 1D, 2D and 3D (each α_d), continuity at the joints, the
// derivatives equal to differences of the function, zero from the support on and positive inside,
// and the moments behind Eq. 6 and Eq. 11.
#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <string>

#include "sph.hpp"
#include "helpers.hpp"

using namespace helpers;

namespace {
// Hand values per kernel: α_1 f(0) (so w(0) = that / h) and the second moment ∫ s² w ds at h = 1.
//   cubic:   f(0) = 2/3, α_1 h = 1. It is the cubic B-spline on unit knots (4 uniform pieces):
//            variance 4/12 = 1/3 (by hand: 2[∫_0^1 s²f + ∫_1^2 s²f] = 2[19/180 + 11/180] = 1/3).
//   quintic: f(0) = 3⁵ − 6·2⁵ + 15 = 66, α_1 h = 1/120: 11/20; the quintic B-spline, variance 6/12.
//   wendland_c2: f(0) = 1, α_1 h = 5/8; with q = s/2, ∫ s² w = (5/8)·16 ∫_0^1 q²(1 − q)³(3q + 1) dq
//            = 10·(4/105) = 8/21.
struct Hand {
  double w0, second_moment;
};
const std::map<std::string, Hand> hand = {
    {"cubic", {2.0 / 3, 1.0 / 3}}, {"quintic", {11.0 / 20, 0.5}}, {"wendland_c2", {5.0 / 8, 8.0 / 21}}};
}  // namespace

TEST_CASE("every kernel has unit mass on the line, over the disc and over the ball (each alpha_d)") {
  for (const sph::Kernel* K : sph::kernels()) {
    INFO("kernel " << std::string(K->name));
    check_unit_mass(*K);
  }
}

TEST_CASE("the quintic with the textbook alpha_3 = 3/(359 pi h^3) fails the unit-mass check by 1/359") {
  // 3/359 against 1/120 = 3/360: the mass over the ball comes out 360/359, 0.28 % heavy. The same
  // mass() and tolerance as check_unit_mass: that check would fail on this kernel.
  sph::Kernel wrong = sph::quintic;
  wrong.alpha_h[2] = 3 / (359 * pi);
  for (double h : {0.37, 1.0, 2.5}) {
    const double m = mass(wrong, 3, h);
    CAPTURE(h);
    CHECK(std::abs(m - 1) > mass_tolerance);
    CHECK(m == doctest::Approx(360.0 / 359).epsilon(1e-12));
    CHECK(std::abs(mass(wrong, 1, h) - 1) <= mass_tolerance);  // only α_3 is wrong
  }
}

TEST_CASE("every kernel: w, dw/ds and d2w/ds2 are continuous at every joint (f, f', f'' -> 0 at the support)") {
  for (const sph::Kernel* K : sph::kernels()) {
    INFO("kernel " << std::string(K->name));
    check_continuity(*K);
  }
}

TEST_CASE("every kernel: dw/ds is the derivative of w and d2w/ds2 that of dw/ds (central differences)") {
  for (const sph::Kernel* K : sph::kernels()) {
    INFO("kernel " << std::string(K->name));
    check_derivatives(*K);
  }
}

TEST_CASE("every kernel is zero at and beyond its support and positive inside it") {
  for (const sph::Kernel* K : sph::kernels()) {
    INFO("kernel " << std::string(K->name));
    check_support(*K);
  }
}

TEST_CASE("every kernel: int r dw/dx dr = -1, int r^2/2 d2w/dx2 dr = 1, and its hand values w(0), int s^2 w") {
  for (const sph::Kernel* K : sph::kernels()) {
    INFO("kernel " << std::string(K->name));
    const auto it = hand.find(K->name);
    REQUIRE_MESSAGE(it != hand.end(), std::string(K->name) << " has no hand values in the table `hand` at the top of "
                                                             "tests/test_kernels.cpp: derive α_1 f(0) and ∫ s² w ds (h = 1) and add them "
                                                             "(docs/recipes.md, add a kernel, step 5)");
    check_moments(*K, it->second.w0, it->second.second_moment);
  }
}

TEST_CASE("every kernel through Particles: dw_dx (Eq. 7) is the x-derivative of w, antisymmetric, negative for x_J > x_I") {
  for (const sph::Kernel* K : sph::kernels()) {
    INFO("kernel " << std::string(K->name));
    check_particle_derivatives(*K);
  }
}

TEST_CASE("Eq. 4 by hand: the cubic at s = 1/2 and the 2D, 3D centre values") {
  // f(1/2) = 2/3 − 1/4 + 1/16 = 23/48, f'(1/2) = −1 + 3/8 = −5/8, f''(1/2) = −2 + 3/2 = −1/2;
  // w(0) = α_d·2/3: 10/(7π h²) in 2D, 1/(π h³) in 3D.
  for (double h : {0.25, 1.0, 3.7}) {
    CAPTURE(h);
    CHECK(sph::cubic.w(0.5, h) == doctest::Approx(23.0 / (48 * h)).epsilon(4 * eps));
    CHECK(sph::cubic.dw_ds(0.5, h) == doctest::Approx(-5.0 / (8 * h)).epsilon(4 * eps));
    CHECK(sph::cubic.d2w_ds2(0.5, h) == doctest::Approx(-0.5 / h).epsilon(4 * eps));
    CHECK(sph::cubic.w(0, h, 2) == doctest::Approx(10 / (7 * pi * h * h)).epsilon(4 * eps));
    CHECK(sph::cubic.w(0, h, 3) == doctest::Approx(1 / (pi * h * h * h)).epsilon(4 * eps));
  }
  // ∂w_IJ/∂x for x_J − x_I = h/2: sign(+)·(1/h)·α_1 f'(1/2) = −5/(8h²).
  const sph::Particles P({1.0, 1.3}, 0.6);
  CHECK(P.dw_dx(0, 1) == doctest::Approx(-5 / (8 * 0.36)).epsilon(8 * eps));
  CHECK(P.dw_dx(0, 0) == 0);
  CHECK(P.support() == doctest::Approx(1.2).epsilon(4 * eps));
}

TEST_CASE("kernel_named finds every kernel by its name and names the known ones when it does not") {
  std::string known;
  for (const sph::Kernel* K : sph::kernels()) {
    CHECK(&sph::kernel_named(K->name) == K);
    known += (known.empty() ? "" : "|") + std::string(K->name);
  }
  CHECK(&sph::kernel_named("cubic") == &sph::cubic);
  CHECK_THROWS_WITH_AS(sph::kernel_named("nosuch"), doctest::Contains(("unknown kernel 'nosuch' (known: " + known + ")").c_str()),
                       std::invalid_argument);
  for (const sph::Kernel* K : sph::kernels())  // each name appears in the message
    CHECK_THROWS_WITH_AS(sph::kernel_named("Cubic"), doctest::Contains(K->name), std::invalid_argument);
}

TEST_CASE("alpha throws for a dimension other than 1, 2 or 3") {
  for (const sph::Kernel* K : sph::kernels()) {
    INFO("kernel " << std::string(K->name));
    CHECK_THROWS_WITH_AS(K->alpha(4, 1.0), doctest::Contains("d = 4 is not 1, 2 or 3"), std::invalid_argument);
    CHECK_THROWS_WITH_AS(K->alpha(0, 1.0), doctest::Contains("d = 0"), std::invalid_argument);
    CHECK_THROWS_AS(K->w(0.5, 1.0, 4), std::invalid_argument);
  }
}
