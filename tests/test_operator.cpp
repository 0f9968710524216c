// test_operator.cpp — the banded sph::Operator itself: its layout (first, width, c), the affine
// part bL/bR, at(), apply (checked and unchecked), apply_add, scale, neighbour_operator's windows,
// and the stability helpers gershgorin_bound and spectral_radius, by hand.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "examples/operators/layout.hpp"
#include "examples/operators/spectral.hpp"
#include "sph.hpp"
#include "helpers.hpp"

using namespace helpers;

namespace {
// 3 rows, width 2: row 0 reads u_0, u_1; row 1 u_1, u_2; row 2 u_1, u_2 (first clamped).
//   [ 1  2  0 ]        bL = {10}       (row 0)
//   [ 0  3 -1 ]        bR = {20, 30}   (row 2, row 1)
//   [ 0  4  5 ]
sph::Operator small() {
  sph::Operator D({0, 1, 1}, 2);
  D.at(0, 0) = 1;
  D.at(0, 1) = 2;
  D.at(1, 1) = 3;
  D.at(1, 2) = -1;
  D.at(2, 1) = 4;
  D.at(2, 2) = 5;
  D.bL = {10};
  D.bR = {20, 30};
  return D;
}
}  // namespace

TEST_CASE("Operator by hand: out_I = sum_k c u + bL gL + bR gR, and at() refuses a column outside the window") {
  sph::Operator D = small();
  CHECK(D.rows() == 3);
  CHECK(D.c == Vec{1, 2, 3, -1, 4, 5});
  // u = {1, 2, 3}, gL = 0.5, gR = 2: row 0 = 1 + 4 + 10·0.5 = 10; row 1 = 6 − 3 + 30·2 = 63;
  // row 2 = 8 + 15 + 20·2 = 63.
  CHECK(D.apply({1, 2, 3}, 0.5, 2) == Vec{10, 63, 63});
  Vec out;
  D.apply({1, 2, 3}, out, 0.5, 2);
  CHECK(out == Vec{10, 63, 63});
  // apply_add: out += a·(D u + b·g), a = −2 from {1, 1, 1}: {1 − 20, 1 − 126, 1 − 126}
  out.assign(3, 1);
  D.apply_add({1, 2, 3}, out, -2, 0.5, 2);
  CHECK(out == Vec{-19, -125, -125});
  CHECK_THROWS_WITH_AS(D.at(0, 2), doctest::Contains("column 2 lies outside row 0's window"), std::invalid_argument);
  CHECK_THROWS_AS(D.at(1, 0), std::invalid_argument);
  // scale multiplies every coefficient and boundary weight
  D.scale(0.5);
  CHECK(D.c == Vec{0.5, 1, 1.5, -0.5, 2, 2.5});
  CHECK(D.bL == Vec{5});
  CHECK(D.bR == Vec{10, 15});
  CHECK(D.apply({1, 2, 3}, 0.5, 2) == Vec{5, 31.5, 31.5});
}

TEST_CASE("Operator::apply checks its input: too few values, a non-finite value") {
  const sph::Operator D = small();
  CHECK_THROWS_WITH_AS(D.apply({1, 2}), doctest::Contains("operator reads 3 values, got 2"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(D.apply({1, NAN, 3}), doctest::Contains("value u[1] = nan is not finite"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(D.apply({1, 2, INFINITY}), doctest::Contains("value u[2] = inf is not finite"), std::invalid_argument);
}

TEST_CASE("neighbour_operator: windows as wide as the largest neighbourhood, clamped inside [0, N)") {
  // x = {0, 1, 2, 3, 4}, cubic h = 0.6 (support 1.2): each particle sees its two neighbours
  // (ends: one), width 3; the end rows' windows are clamped to [0, 3) and [2, 5).
  const sph::Operator D = sph::neighbour_operator(sph::Particles(sph::uniform_layout(0, 4, 5), 0.6));
  CHECK(D.width == 3);
  CHECK(D.first == std::vector<std::size_t>{0, 0, 1, 2, 2});
  CHECK(D.c == Vec(15, 0.0));
  CHECK(D.bL.empty());
  CHECK(D.bR.empty());
  // the quintic at the same h (support 1.8): the same neighbours; at h = 0.7 (2.1): two per side
  CHECK(sph::neighbour_operator(sph::Particles(sph::uniform_layout(0, 4, 5), 0.7, sph::quintic)).width == 5);
}

TEST_CASE("gershgorin_bound is the largest absolute row sum; spectral_radius finds |lambda| of a rotation and a diagonal map") {
  CHECK(methods::gershgorin_bound(small()) == 9);  // rows 3, 4, 9
  // A rotation by θ scaled by r has the complex pair r e^{±iθ}: the two-step growth handles it.
  const double r = 1.7, th = 0.9;
  const auto rot = [&](const Vec& in, Vec& out) {
    out = {r * (std::cos(th) * in[0] - std::sin(th) * in[1]), r * (std::sin(th) * in[0] + std::cos(th) * in[1])};
  };
  CHECK(methods::spectral_radius(rot, 2) == doctest::Approx(r).epsilon(1e-12));
  // diag(1, −3, 2): ρ = 3; the gap 3 : 2 closes the error like (2/3)^k, gone after 500 iterations
  const auto diag = [](const Vec& in, Vec& out) { out = {in[0], -3 * in[1], 2 * in[2]}; };
  CHECK(methods::spectral_radius(diag, 3) == doctest::Approx(3).epsilon(1e-12));
  // the zero map: 0, not NaN
  CHECK(methods::spectral_radius([](const Vec& in, Vec& out) { out.assign(in.size(), 0); }, 4) == 0);
}
