// test_particles.cpp — sph::Particles and the layouts: cells Δx_J by hand and their tiling,
// near(x0) against brute force for every kernel's support, and the layouts' promises
// (uniform ends exact, jitter bounded and reproducible, graded spacing as documented).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "sph.hpp"
#include "helpers.hpp"

using namespace helpers;

TEST_CASE("cells are the mean distance to both neighbours with half cells at the ends: x = {0, 1, 3}") {
  // Δx_1 = (1 − 0)/2 = 0.5, Δx_2 = (3 − 0)/2 = 1.5, Δx_3 = (3 − 1)/2 = 1.
  const sph::Particles P({0, 1, 3}, 1.0);
  REQUIRE(P.dx.size() == 3);
  CHECK(P.dx[0] == 0.5);
  CHECK(P.dx[1] == 1.5);
  CHECK(P.dx[2] == 1.0);
  CHECK(P.size() == 3);
  CHECK(&P.K != &sph::cubic);  // a copy of the kernel value …
  CHECK(std::string(P.K.name) == "cubic");  // … the cubic spline unless chosen otherwise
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

TEST_CASE("near(x0) returns exactly the particles J with |x_J - x0| < support, for every kernel") {
  // On the uniform layout every position and x0 is dyadic and so is the support for h = 0.375
  // (0.75 or 1.125), so the ties |x_J − x0| = support really occur; they must be left out (w = 0
  // there anyway). The jittered layout checks generic positions.
  for (const sph::Kernel* K : sph::kernels()) {
    const sph::Particles U(sph::uniform_layout(0, 4, 17), 0.375, *K);  // spacing 0.25
    const sph::Particles J(sph::jittered_layout(-1, 2, 41, 0.45, 7), 0.11, *K);
    for (const sph::Particles* P : {&U, &J}) {
      int wrong = 0;
      std::string first_wrong;
      for (int k = -12; k <= 48; ++k) {
        const double x0 = P == &U ? 0.125 * k - 1 : -1.3 + 0.0731 * k;  // beyond both ends too
        const auto range = P->near(x0);
        std::size_t expected_first = P->size(), expected_last = 0;
        for (std::size_t j = 0; j < P->size(); ++j)
          if (std::abs(P->x[j] - x0) < P->support()) {
            expected_first = std::min(expected_first, j);
            expected_last = j + 1;
          }
        const bool ok = expected_last == 0 ? range.first == range.second
                                           : range.first == expected_first && range.second == expected_last;
        if (!ok && wrong++ == 0)
          first_wrong = "x0 = " + std::to_string(x0) + ": near = [" + std::to_string(range.first) + ", " +
                        std::to_string(range.second) + "), expected [" + std::to_string(expected_first) + ", " +
                        std::to_string(expected_last) + ")";
      }
      CHECK_MESSAGE(wrong == 0, std::string(K->name) << ": " << wrong << " wrong ranges, the first " << first_wrong);
    }
  }
  // By hand: x = {0, 0.25, …, 4}, cubic, 2h = 0.75, x0 = 1: |x_J − 1| < 0.75 for x_J = 0.5, 0.75,
  // 1, 1.25, 1.5 (indices 2..6); x_J = 0.25 and 1.75 are exactly 0.75 away and are out. With the
  // quintic, 3h = 1.125: x_J from 0 to 2, exactly 1 away (indices 0..8); ±1.25 are out.
  CHECK((sph::Particles(sph::uniform_layout(0, 4, 17), 0.375).near(1.0) == std::pair<std::size_t, std::size_t>{2, 7}));
  CHECK((sph::Particles(sph::uniform_layout(0, 4, 17), 0.375, sph::quintic).near(1.0) ==
         std::pair<std::size_t, std::size_t>{0, 9}));
}

TEST_CASE("layouts: uniform ends exact, jitter within its bound and reproducible, graded spacing as documented") {
  const sph::Vec u = sph::uniform_layout(-1, 2, 31);
  CHECK(u.front() == -1);
  CHECK(u.back() == 2);
  CHECK(sph::mean_spacing(u) == doctest::Approx(0.1).epsilon(4 * eps));
  const sph::Vec j = sph::jittered_layout(-1, 2, 31, 0.3, 3);
  CHECK(j == sph::jittered_layout(-1, 2, 31, 0.3, 3));
  CHECK(j != sph::jittered_layout(-1, 2, 31, 0.3, 4));
  CHECK(j.front() == -1);
  CHECK(j.back() == 2);
  double moved = 0;
  for (std::size_t i = 0; i < j.size(); ++i) keep_max(moved, std::abs(j[i] - u[i]));
  CHECK(moved <= 0.3 * 0.1 * (1 + 1e-12));
  CHECK(moved > 0.1 * 0.1);  // 29 draws: at least one beyond a third of the bound (all below: 3^-29)
  // x = a + (b − a)[(1 − β)ξ + β(1 − cos πξ)/2]: as n grows the end spacing tends to (1 − β) times
  // the mean and the middle one to (1 − β + βπ/2) times it (β = 0.5: 0.5 and 1.285). At n = 2001
  // (δξ = 1/2000) the end spacing carries β(1 − cos πδξ)/(2δξ) ≈ βπ²δξ/4 = 6e-4 more (relative
  // 1.2e-3: allowed 2e-3); the middle one, where the spacing is largest, only O(δξ²).
  const std::size_t n = 2001;
  const sph::Vec g = sph::graded_layout(0, 1, n, 0.5);
  const double mean = 1.0 / double(n - 1);
  CHECK((g[1] - g[0]) / mean == doctest::Approx(0.5).epsilon(2e-3));
  CHECK((g[n - 1] - g[n - 2]) / mean == doctest::Approx(0.5).epsilon(2e-3));
  CHECK((g[1] - g[0]) / mean > 0.5);
  CHECK((g[n / 2 + 1] - g[n / 2]) / mean == doctest::Approx(0.5 + 0.25 * pi).epsilon(1e-5));
  CHECK(g.back() == 1);
}
