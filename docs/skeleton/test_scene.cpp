// test_scene.cpp — the starter test of docs/recipes.md "Add a scene" (step 9). Copy it to
// tests/test_NAME.cpp; the Makefile compiles every tests/*.cpp. Each TODO is a property to check,
// with an independent expected value (the exact solution, a hand computation, exactness on
// polynomials), never a number copied from the program's own output.
#include <doctest/doctest.h>

#include <cmath>

#include "examples/scenes/scene.hpp"
#include "sph.hpp"

TEST_CASE("scene: the exact solution meets its initial and boundary conditions") {
  const scene::Config cfg;
  for (double t : {0.0, 0.3, 1.7}) {
    CAPTURE(t);
    CHECK(std::abs(scene::u_exact(cfg, 0, t)) <= 1e-15);      // u = 0 at x = 0
    CHECK(std::abs(scene::u_exact(cfg, cfg.L, t)) <= 1e-15);  // and at x = L
  }
  for (double x : {0.1, 0.5, 0.9}) CHECK(scene::u_exact(cfg, x, 0) == doctest::Approx(scene::u0(cfg, x)));
  // TODO: u_exact(x, t) satisfies u_tt = c² u_xx (central differences in t and x, to their
  // truncation error), and u_t(x, 0) = 0.
}

TEST_CASE("scene: a run stays bounded below the stable step") {
  scene::Config cfg;
  cfg.n = 41;
  const scene::Result R = scene::run(cfg);
  CHECK_FALSE(R.blew_up);
  // TODO: c² D2 is exact for quadratics on the rows whose support does not reach an end (cspm,
  // fd, sbp2; not sbp, which is D twice with D exact for linears only); the error falls at the
  // order Taylor predicts when n doubles, for a smooth solution (a band; a plucked shape has a
  // kink and converges more slowly in the max norm); a --cfl a few per cent above
  // scene::stable_cfl is stopped over many periods (just above it, growth takes long to show).
}
