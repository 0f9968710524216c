// test_using_namespace.cpp — `using namespace sph;` at file scope with the standard headers a
// student would include: the library's names (Operator::apply a member, no free apply) must not
// collide with std's or each other, so this file compiles only if they do not.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <tuple>
#include <utility>
#include <vector>

#include "sph.hpp"

using namespace std;
using namespace sph;

TEST_CASE("using namespace sph (and std): D.apply(u) and the free functions compile unqualified and give the hand values") {
  // x = {0, 0.5, 1, 1.5, 2}, h = 0.5: one neighbour per side at s = 1; Eq. 10 of u = 1 + 2x is 2.
  const Vec x = uniform_layout(0, 2, 5);
  const Particles P(x, 0.5, kernel_named("cubic"));
  Vec u;
  for (double y : x) u.push_back(1 + 2 * y);
  const Operator D = cspm_dx(P);
  const Vec u_x = D.apply(u);
  for (double v : u_x) CHECK(v == doctest::Approx(2).epsilon(1e-14));
  // Eq. 5 at 0.75 (f(0.5) = 23/48 for x = 0.5, 1; f(1.5) = 1/48 for x = 0, 1.5; cells ¼, ½, ½, ½):
  // (1·¼ + 2·23/2 + 3·23/2 + 4·½)/(¼ + 23/2 + 23/2 + ½) = 239/95, not u(0.75) = 2.5: the small end
  // cell tilts the weights (Eq. 5 is exact for constants only).
  CHECK(cspm_value(P, u, 0.75) == doctest::Approx(239.0 / 95).epsilon(1e-14));
  CHECK(mean_spacing(x) == 0.5);
  // with mirrors (odd about u at both ends: the line continues), assemble keeps the slope 2
  const Operator G = assemble(cspm_dx, x, 0.5, cubic, Reflect::odd, Reflect::odd);
  const Vec g = G.apply(u, u.front(), u.back());
  for (double v : g) CHECK(v == doctest::Approx(2).epsilon(1e-14));
  CHECK(ghosts_needed(x, P.support(), true) == 2);
  CHECK(mirrored(x, 1, 1).front() == -0.5);
  CHECK(with_virtual(x, 1).back() == 2.5);
  CHECK(graded_layout(0, 1, 5).back() == 1);  // the layouts keep their ends
  const auto M = msph_dx_dxx(Particles(x, 0.8));
  CHECK(std::abs(M.second.apply(u)[2]) <= 1e-12);
  CHECK(kernels().size() >= 3);
  // std::apply of C++17 and the member: both usable side by side
  CHECK(std::apply([](int a, int b) { return a + b; }, std::make_tuple(2, 3)) == 5);
  Vec out;
  sph_dx(P).apply(u, out);
  CHECK(out.size() == x.size());
}
