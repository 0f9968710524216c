// test_advection.cpp — the advection scene (examples/scenes/advection.hpp): its exact solution on its
// own, u_x as the scene assembles it (exact on linears with either ends), the observed order
// under refinement for the smooth pulse, the stability limit of rk4 around the predicted one,
// the growth of forward Euler and of leapfrog (the damped outflow modes), and why the one-sided
// ends are the default. Expected values: the exact solution, hand computations, properties.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "examples/scenes/advection.hpp"
#include "sph.hpp"
#include "helpers.hpp"
#include "examples/operators/by_name.hpp"

using namespace helpers;

namespace {
const char* name(advection::Boundary b) { return b == advection::Boundary::mirror ? "mirror" : "one-sided"; }
}  // namespace

TEST_CASE("advection: the exact solution meets its initial and inflow data and the PDE") {
  const advection::Config cfg;  // a = 1 m/s, L = 1 m, T = 0.5 s
  for (double x : {0.0, 0.3, 0.9}) CHECK(advection::u_exact(cfg, x, 0) == 0);
  for (double t : {0.05, 0.25, 0.4, 0.7}) CHECK(advection::u_exact(cfg, 0, t) == doctest::Approx(advection::g(cfg, t)).epsilon(1e-15));
  CHECK(advection::g(cfg, cfg.T / 2) == doctest::Approx(cfg.A));
  CHECK(advection::u_exact(cfg, 0.8, 0.7) == 0);  // ahead of the front x = a t
  // u_t + a u_x by centred differences (δ = 1e-5; the residual is O(δ²) times u''' ~ (π/T)³)
  // and g' = dg/dt against a centred difference of g.
  const double d = 1e-5;
  double residual = 0, slope = 0;
  for (double x = 0.05; x < 1; x += 0.1)
    for (double t = 0.1; t < 1.5; t += 0.07) {
      const double u_t = (advection::u_exact(cfg, x, t + d) - advection::u_exact(cfg, x, t - d)) / (2 * d);
      const double u_x = (advection::u_exact(cfg, x + d, t) - advection::u_exact(cfg, x - d, t)) / (2 * d);
      keep_max(residual, std::abs(u_t + cfg.a * u_x));
      if (t < cfg.T) keep_max(slope, std::abs(advection::g_dot(cfg, t) - (advection::g(cfg, t + d) - advection::g(cfg, t - d)) / (2 * d)));
    }
  CHECK_MESSAGE(residual < 1e-6, "max |u_t + a u_x| = " << residual);
  CHECK_MESSAGE(slope < 1e-6, "max |g_dot - dg/dt| = " << slope);
}

TEST_CASE("advection: u_x as assembled is exact on linears, every method, both ends, uniform and jittered") {
  // With mirrors the ghosts are odd about u_1 (the datum g) and u_N: a linear u continues as
  // itself, so every row sees a linear field and every method here is exact for linears.
  for (const std::string& method : methods::dx_names())
    for (advection::Boundary b : {advection::Boundary::one_sided, advection::Boundary::mirror})
      for (double jitter : {0.0, 0.3}) {
        advection::Config cfg;
        cfg.n = 41;
        cfg.method = method;
        cfg.boundary = b;
        cfg.layout.jitter = jitter;
        cfg.layout.seed = 3;
        if (method == "sbp2") cfg.h_ratio = 2.5;  // it needs three neighbours on each side
        const Vec x = cfg.layout.on(0, cfg.L, cfg.n);
        Vec u(x.size());
        for (std::size_t I = 0; I < x.size(); ++I) u[I] = 0.4 - 2.5 * x[I];
        const Vec d = advection::derivative(cfg, x).apply(u, u.front(), u.back());
        double worst = 0;
        for (double v : d) keep_max(worst, std::abs(v + 2.5));
        CHECK_MESSAGE(worst < 1e-11, std::string(method) << ", " << std::string(name(b)) << " ends, jitter " << jitter << ": max |u_x + 2.5| = " << worst);
      }
}

TEST_CASE("advection: every method converges at its order while the pulse is inside (rk4, one-sided ends): 2, sbp2 3-4") {
  // The largest error at t = 0.75 s (the pulse in the middle) at n = 101, 201, 401 (a·Δt/Δx = 0.5:
  // rk4's own error is far below the spatial one). Eq. 10 inside a uniform layout is a centred
  // difference, second order; its one-sided end rows are first order over a few particles only.
  for (const std::string& method : methods::dx_names()) {
    std::vector<double> e;
    std::string table;
    for (std::size_t n : {101, 201, 401}) {
      advection::Config cfg;
      cfg.n = n;
      cfg.method = method;
      cfg.t_end = 0.75;
      cfg.profiles = 1;
      if (method == "sbp2") cfg.h_ratio = 2.5;
      const advection::Result R = advection::run(cfg);
      REQUIRE_FALSE(R.blew_up);
      e.push_back(R.profiles.back().max_error);
      table += "\n  n = " + std::to_string(n) + ": max error " + std::to_string(e.back());
    }
    // sbp2's interior rows on a uniform layout are fourth order (its constraint G = 0 zeroes
    // their third moment too) and its end rows second: by Gustafsson's rule the global order
    // is at least one above the ends', and the interior's 4 while the pulse is far from them.
    const double lo = method == "sbp2" ? 3 : 1.8, hi = method == "sbp2" ? 4.4 : 2.4;
    for (std::size_t k = 1; k < e.size(); ++k) {
      const double order = std::log2(e[k - 1] / e[k]);
      CHECK_MESSAGE((order > lo && order < hi), method << ": observed order " << order << " outside [" << lo << ", " << hi << "]" << table);
    }
    CHECK_MESSAGE(e.back() < 0.01, method << ": n = 401 still off by " << e.back() << table);
  }
}

TEST_CASE("advection: rk4 is bounded just below the predicted limit and grows just above it") {
  // stable_cfl = 2√2 a/(ρ(a D) Δx): sharp when the dominant eigenvalues lie near the imaginary
  // axis, which with the outflow's damping is not given: this checks it, over 10 transits.
  for (const std::string& method : methods::dx_names()) {
    advection::Config cfg;
    cfg.method = method;
    cfg.t_end = 10;
    cfg.profiles = 1;
    if (method == "sbp2") cfg.h_ratio = 2.5;
    const double limit = advection::stable_cfl(cfg);
    cfg.cfl = 0.95 * limit;
    const advection::Result below = advection::run(cfg);
    CHECK_MESSAGE(!below.blew_up, method << ": grew at 0.95 of the limit " << limit << ", t = " << below.blowup_time);
    cfg.cfl = 1.1 * limit;
    const advection::Result above = advection::run(cfg);
    CHECK_MESSAGE(above.blew_up, method << ": bounded at 1.1 times the limit " << limit);
  }
}

TEST_CASE("advection: forward Euler grows at a small step, leapfrog within a few transits (the outflow damps)") {
  // Euler multiplies a mode λ = iω by √(1 + (Δtω)²) a step: a growth rate Δtω²/2, slower at a
  // smaller Δt; the outflow's damping (Re λ < 0) bounds it only below 2|Re λ|/|λ|², far smaller.
  advection::Config cfg;
  cfg.t_end = 10;
  cfg.profiles = 1;
  cfg.integrator = advection::Integrator::euler;
  cfg.cfl = 0.1;  // a fifth of the default step
  const advection::Result euler = advection::run(cfg);
  CHECK_MESSAGE(euler.blew_up, "forward Euler stayed bounded at a*dt/dx = 0.1 for 10 transits");
  cfg.t_end = 5;
  cfg.integrator = advection::Integrator::leapfrog;
  cfg.cfl = 0.5;  // a third of its axis limit
  CHECK_MESSAGE(advection::stable_cfl(cfg) > 1, "leapfrog's axis limit " << advection::stable_cfl(cfg));
  const advection::Result leapfrog = advection::run(cfg);
  CHECK_MESSAGE(leapfrog.blew_up, "leapfrog stayed bounded for 5 transits at a*dt/dx = 0.5");
  cfg.integrator = advection::Integrator::rk4;
  CHECK_FALSE(advection::run(cfg).blew_up);  // the same run with rk4
}

TEST_CASE("advection: after the pulse has left, the one-sided ends leave less behind than the mirrors") {
  // t_end = L/a + T: the exact solution is zero; what is left is the dispersive wake and what
  // the outflow end sent back. The mirrors' linear continuation assumes u_xx = 0 at x = L.
  advection::Config cfg;
  cfg.n = 401;
  cfg.profiles = 1;
  const double one_sided = advection::run(cfg).profiles.back().max_error;
  cfg.boundary = advection::Boundary::mirror;
  const double mirror = advection::run(cfg).profiles.back().max_error;
  CHECK_MESSAGE(one_sided < 0.5 * mirror, "left behind: one-sided " << one_sided << ", mirror " << mirror);
}
