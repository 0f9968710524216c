// test_ghosts.cpp — mirror particles (sph.hpp, "Ghost (mirror) particles"): how many are needed
// for a support, where they sit, how an operator on the extended layout folds back onto the real
// particles (by hand, and against the reflected field itself), and sph::assemble.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "sph.hpp"
#include "helpers.hpp"

using namespace helpers;

TEST_CASE("ghosts_needed by hand: the mirrors closer than the support, plus the outermost one") {
  // x = {0, 0.25, …, 2}: the mirrors of x_2, x_3, … sit 0.25, 0.5, … beyond the end.
  const Vec x = sph::uniform_layout(0, 2, 9);
  CHECK(sph::ghosts_needed(x, 0.5, true) == 2);   // 0.25 < 0.5 (one), plus the outermost
  CHECK(sph::ghosts_needed(x, 0.6, true) == 3);   // 0.25, 0.5 < 0.6
  CHECK(sph::ghosts_needed(x, 0.6, false) == 3);
  CHECK(sph::ghosts_needed(x, 0.1, true) == 1);   // none closer: the outermost only
  CHECK(sph::ghosts_needed(x, 2.0, true) == 8);   // a support as long as the layout: all N − 1
  // graded ends differ from the middle, the two ends alike; a jittered layout's ends differ
  const Vec j = {0, 0.1, 0.5, 0.6, 1.5, 1.8, 2};
  CHECK(sph::ghosts_needed(j, 0.55, true) == 3);  // 0.1, 0.5 < 0.55
  CHECK(sph::ghosts_needed(j, 0.55, false) == 3);  // 0.2, 0.5 < 0.55
  CHECK(sph::ghosts_needed(j, 0.45, false) == 2);  // 0.2 only
  CHECK_THROWS_WITH_AS(sph::ghosts_needed(x, 2.5, true),
                       doctest::Contains("support 2.5 is longer than the layout (2): its mirrors cannot cover it"),
                       std::invalid_argument);
}

TEST_CASE("mirrored by hand: x = {0, 1, 3, 4} with two mirrors on the left and one on the right") {
  // left: 2·0 − x_3 = −3, 2·0 − x_2 = −1; right: 2·4 − x_3 = 5.
  CHECK(sph::mirrored({0, 1, 3, 4}, 2, 1) == Vec{-3, -1, 0, 1, 3, 4, 5});
  CHECK(sph::mirrored({0, 1, 3, 4}, 0, 0) == Vec{0, 1, 3, 4});
  CHECK(sph::mirrored({0, 1, 3, 4}, 3, 3) == Vec{-4, -3, -1, 0, 1, 3, 4, 5, 7, 8});
  CHECK_THROWS_WITH_AS(sph::mirrored({0, 1, 3, 4}, 4, 0), doctest::Contains("cannot mirror more than N - 1 = 3 particles"),
                       std::invalid_argument);
}

TEST_CASE("fold_ghosts by hand: a ghost's coefficient goes to its mirror, with the sign of the reflection and a boundary weight") {
  // Extended layout: ghost, real 0, real 1, real 2, ghost (kL = kR = 1); rows of width 3. The real
  // rows (1..3 of E) read columns {0,1,2}, {1,2,3}, {2,3,4} with coefficients {1,2,3}, {4,5,6},
  // {7,8,9}; the ghost rows (99) are dropped. The left ghost mirrors real 1, the right one real 1.
  //   odd about g:  u_ghost = 2g − u_mirror: the mirror gets −c, the datum 2c;
  //   even:         u_ghost = u_mirror:     the mirror gets +c.
  sph::Operator E({0, 0, 1, 2, 2}, 3);
  const double rows[5][3] = {{99, 99, 99}, {1, 2, 3}, {4, 5, 6}, {7, 8, 9}, {99, 99, 99}};
  for (std::size_t i = 0; i < 5; ++i)
    for (std::size_t k = 0; k < 3; ++k) E.c[i * 3 + k] = rows[i][k];
  // left odd, right even: row 0 = (2, 3 − 1, 0), bL = 2·1; row 2 = (0, 7 + 9, 8).
  const sph::Operator A = sph::fold_ghosts(E, 1, 1, sph::Reflect::odd, sph::Reflect::even);
  REQUIRE(A.rows() == 3);
  CHECK(dense_row(A, 0, 3) == Vec{2, 2, 0});
  CHECK(dense_row(A, 1, 3) == Vec{4, 5, 6});
  CHECK(dense_row(A, 2, 3) == Vec{0, 16, 8});
  CHECK(A.bL == Vec{2});
  CHECK(A.bR.empty());
  // left even, right odd: row 0 = (2, 3 + 1, 0); row 2 = (0, 7 − 9, 8), bR (row 2) = 2·9.
  const sph::Operator B = sph::fold_ghosts(E, 1, 1, sph::Reflect::even, sph::Reflect::odd);
  CHECK(dense_row(B, 0, 3) == Vec{2, 4, 0});
  CHECK(dense_row(B, 2, 3) == Vec{0, -2, 8});
  CHECK(B.bL.empty());
  CHECK(B.bR == Vec{18});
  // applied: u = {1, 1, 1}, gL = 5: row 0 = 2 + 2 + 2·5 = 14
  CHECK(A.apply({1, 1, 1}, 5, 0)[0] == 14);
}

TEST_CASE("assemble = the estimate on the extended layout applied to the reflected field, for every kernel and builder") {
  // Independent of fold_ghosts: extend u by the reflections themselves (u_ghost = 2g − u_mirror or
  // u_mirror), apply the operator built on the mirrored layout, keep the real rows.
  const Vec x = sph::jittered_layout(0, 1, 31, 0.3, 3);
  const Vec u = sample(x, [](double y) { return std::sin(4 * y) + y * y; });
  const double gL = 0.7, gR = -1.3;
  const sph::Builder builders[] = {sph::cspm_dx, sph::sph_dx, [](const sph::Particles& P) { return sph::cspm_dxx(P); },
                                   sph::sph_dxx};
  for (const sph::Kernel* K : sph::kernels())
    for (const sph::Builder& build : builders)
      for (sph::Reflect left : {sph::Reflect::odd, sph::Reflect::even})
        for (sph::Reflect right : {sph::Reflect::odd, sph::Reflect::even}) {
          const double h = 1.4 * sph::mean_spacing(x);
          const std::size_t kL = sph::ghosts_needed(x, K->support * h, true), kR = sph::ghosts_needed(x, K->support * h, false);
          const std::size_t N = x.size();
          Vec ue;
          for (std::size_t m = kL; m >= 1; --m) ue.push_back(left == sph::Reflect::odd ? 2 * gL - u[m] : u[m]);
          ue.insert(ue.end(), u.begin(), u.end());
          for (std::size_t m = 1; m <= kR; ++m) ue.push_back(right == sph::Reflect::odd ? 2 * gR - u[N - 1 - m] : u[N - 1 - m]);
          const sph::Operator E = build(sph::Particles(sph::mirrored(x, kL, kR), h, *K));
          const Vec full = E.apply(ue), folded = sph::assemble(build, x, h, *K, left, right).apply(u, gL, gR);
          double worst = 0, scale = 0;
          for (std::size_t I = 0; I < N; ++I) {
            keep_max(worst, std::abs(full[kL + I] - folded[I]));
            keep_max(scale, row_scale(E, kL + I, ue));
          }
          // the same terms summed in another order: round-off of the row's scale
          CHECK_MESSAGE(worst <= 64 * eps * scale, std::string(K->name) << ": max |E u_ext − assemble(u)| = " << worst
                                                                        << " (row scale " << scale << ")");
        }
}

TEST_CASE("with odd mirrors about the end values, assemble keeps Eq. 10 exact for a linear field, every kernel") {
  // A line is odd about its value at any of its points: the reflected field is the line itself,
  // and Eq. 10 is exact for it on the extended layout, so the folded rows are too.
  for (const sph::Kernel* K : sph::kernels())
    for (const Layout& L : layouts(0, 1, 41)) {
      const Vec u = sample(L.x, [](double y) { return 2 - 3 * y; });
      const sph::Operator D = sph::assemble(sph::cspm_dx, L.x, 1.5 * sph::mean_spacing(L.x), *K, sph::Reflect::odd, sph::Reflect::odd);
      check_rows(D, u, Vec(L.x.size(), -3.0), 16, std::string(K->name) + ", " + L.name, [](std::size_t) { return true; },
                 u.front(), u.back());
    }
}
