// test_remedies.cpp — the remedies of Sec. 4 for the ends: virtual points beyond each end
// (sph::with_virtual, used through ex::at_virtual by Figs. 2–3), and their effect: with enough of
// them an end particle has a full symmetric neighbourhood, and Eq. 12 becomes exact there for a
// quadratic (tests/helpers.hpp, check_eq12_quadratics, says why). Graded spacing is a layout
// (tests/test_particles.cpp); the consistency tests run on it.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "examples/support/cli.hpp"
#include "examples/figures/at_particles.hpp"
#include "sph.hpp"
#include "helpers.hpp"

using namespace helpers;

TEST_CASE("with_virtual by hand: x = {0, 1, 3} continues the end spacings 1 and 2") {
  CHECK(sph::with_virtual({0, 1, 3}, 2) == Vec{-2, -1, 0, 1, 3, 5, 7});
  CHECK(sph::with_virtual({0, 1, 3}, 0) == Vec{0, 1, 3});
  CHECK_THROWS_WITH_AS(sph::with_virtual({0}, 1), doctest::Contains("need n >= 2 points, got 1"), std::invalid_argument);
}

TEST_CASE("enough virtual points make Eq. 12 exact at the ends of a uniform layout for a quadratic, every kernel") {
  // k virtual points with kΔx ≥ support + Δx put the old end particles a support away from the new
  // ends, with full cells: the symmetric neighbourhood of an interior particle. Without them the
  // absgrad end value is 0 (the paper's artifact), not u_xx.
  const auto u = [](double x) { return 1.3 + 0.7 * x - 2.1 * x * x; };
  const Vec x = sph::uniform_layout(-1, 2, 41);
  const double dx = sph::mean_spacing(x);
  for (const sph::Kernel* K : sph::kernels())
    for (double q : {1.1, 1.5, 2.3}) {
      const double h = q * dx;
      const std::size_t k = std::size_t(std::ceil(K->support * q)) + 1;
      const sph::Particles V(sph::with_virtual(x, k), h, *K);
      const sph::Operator D = sph::cspm_dxx(V);
      const std::string what = std::string(K->name) + ", h/Δx = " + std::to_string(q);
      check_rows(D, sample(V.x, u), Vec(V.size(), -4.2), 16, "Eq. 12 at the old ends with virtual points, " + what,
                 [&](std::size_t I) { return I == k || I == k + x.size() - 1; });
      // ex::at_virtual (Figs. 2–3) returns the same numbers at the real particles
      const Vec fig = ex::at_virtual(x, h, *K, k, u, [](const sph::Particles& P) { return sph::cspm_dxx(P); });
      const Vec all = D.apply(sample(V.x, u));
      CHECK(fig == Vec(all.begin() + long(k), all.begin() + long(k + x.size())));
      // the counterpart: no virtual points, the paper's zero (to 10 ε max|u|/h², max|u| < 8)
      CHECK(std::abs(sph::cspm_dxx(sph::Particles(x, h, *K)).apply(sample(x, u))[0]) <= 10 * eps * 8 / (h * h));
    }
}
