// test_riemann.cpp — the upwind (Riemann) flux of the bar (examples/riemann.hpp) and the
// artificial viscosity (bar::System::viscous_kick): identities by hand, then Fig. 4's targets
// against the method of images.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "examples/bar.hpp"
#include "examples/riemann.hpp"

using sph::Vec;

TEST_CASE("riemann: at rest nothing moves; the first-order energy identity holds to round-off; a linear field is reconstructed exactly") {
  const Vec x = sph::jittered_layout(0, 0.1, 41, 0.4, 5);
  const double rho = 7800, E = 227e9;
  const riemann::Acoustic rest(x, rho, E, riemann::Limiter::mc, [](double) { return 0.0; });
  Vec v(41, 0), s(41, 0), dv, ds;
  rest.rates(0, v, s, dv, ds);
  for (std::size_t I = 0; I < 41; ++I) CHECK((dv[I] == 0 && ds[I] == 0));
  // First order: d/dt ½ Σ H (ρv² + σ²/E) = −σ*_0 v*_0 − Σ_faces (Δa² + Δb²)/(4Z) − (σ_1 − p)²/Z
  // − Z v_N², by hand.
  const riemann::Acoustic first(x, rho, E, riemann::Limiter::none, [](double) { return -3e8; });
  std::mt19937 gen(2);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t I = 0; I < 41; ++I) v[I] = 10 * u(gen), s[I] = 1e8 * u(gen);
  double power = 0;
  first.rates(0, v, s, dv, ds, &power);
  double dE = 0, lost = 0;
  for (std::size_t I = 0; I < 41; ++I) dE += first.H[I] * (rho * v[I] * dv[I] + s[I] * ds[I] / E);
  const double Z = first.Z;
  for (std::size_t I = 0; I + 1 < 41; ++I) {
    const double da = (s[I + 1] - Z * v[I + 1]) - (s[I] - Z * v[I]), db = (s[I + 1] + Z * v[I + 1]) - (s[I] + Z * v[I]);
    lost += (da * da + db * db) / (4 * Z);
  }
  CHECK(power == doctest::Approx(3e8 * (s[0] + Z * v[0] + 3e8) / Z));  // −σ* v*, σ* = p, v* = (b_1 − p)/Z
  lost += (s[0] + 3e8) * (s[0] + 3e8) / Z + Z * v[40] * v[40];  // the ends' jumps to their data (p = −3e8)
  CHECK(dE == doctest::Approx(power - lost).epsilon(1e-12));
  CHECK(lost > 0);
  // A linear σ, v: every limiter keeps its slope (the one-sided slopes agree), so the faces see
  // the exact values and the rates are the exact σ_,x/ρ and E v_,x, away from the end cells
  // (not reconstructed) and the boundary faces (their data are not this field's).
  for (const char* L : {"minmod", "vanleer", "mc", "superbee"}) {
    const riemann::Acoustic lin(x, rho, E, riemann::limiter_named(L), [](double) { return 0.0; });
    for (std::size_t I = 0; I < 41; ++I) s[I] = 2e9 * x[I], v[I] = 30 * x[I];
    lin.rates(0, v, s, dv, ds);
    for (std::size_t I = 2; I + 2 < 41; ++I) {
      CAPTURE(std::string(L)); CAPTURE(I);
      CHECK(dv[I] == doctest::Approx(2e9 / rho).epsilon(1e-9));
      CHECK(ds[I] == doctest::Approx(E * 30).epsilon(1e-9));
    }
  }
}

TEST_CASE("riemann on Fig. 4 (mc, n = 501): square pulse L1 <= 0.08 and peak <= 1.01 GPa on uniform, graded and jittered layouts; smooth pulse L1 <= 0.015, order >= 1.6") {
  struct Layout { double jitter; unsigned seed; bool graded; };
  for (const Layout& L : {Layout{0, 1, false}, Layout{0, 1, true}, Layout{0.2, 7, false}, Layout{0.45, 11, false}}) {
    bar::Config cfg;
    cfg.method = "riemann", cfg.modes = 0, cfg.layout.jitter = L.jitter, cfg.layout.seed = L.seed, cfg.layout.graded = L.graded;
    const bar::Result R = bar::run(cfg);
    CAPTURE(L.jitter); CAPTURE(L.graded);
    REQUIRE_FALSE(R.blew_up);
    CHECK(R.l1 <= 0.08);
    CHECK(R.max_probe <= 1.01e9);
    CHECK(R.max_bar <= 2.02e9);
  }
  std::vector<double> l1;
  for (std::size_t n : {126, 251, 501, 1001}) {
    bar::Config cfg;
    cfg.method = "riemann", cfg.modes = 0, cfg.pulse = bar::Pulse::smooth, cfg.n = n, cfg.layout.jitter = 0.45, cfg.layout.seed = 11;
    l1.push_back(bar::run(cfg).l1);
  }
  CHECK(l1[2] <= 0.015);
  for (std::size_t k = 1; k < l1.size(); ++k) {
    CAPTURE(k);
    CHECK(std::log2(l1[k - 1] / l1[k]) >= 1.6);
  }
  // The controls: first order (no reconstruction) smears the step (L1 above 0.3), and superbee,
  // the most compressive limiter, squares off the smooth pulse (L1 above 0.03 at n = 501).
  bar::Config none;
  none.method = "riemann", none.limiter = "none", none.modes = 0;
  CHECK(bar::run(none).l1 > 0.3);
  bar::Config sb;
  sb.method = "riemann", sb.limiter = "superbee", sb.modes = 0, sb.pulse = bar::Pulse::smooth, sb.layout.jitter = 0.45, sb.layout.seed = 11;
  CHECK(bar::run(sb).l1 > 0.03);
}

TEST_CASE("artificial viscosity: only removes energy, none at alpha = 0, and the overshoot falls as alpha grows") {
  bar::Config cfg;
  cfg.n = 101, cfg.viscosity = 1, cfg.modes = 0;
  const bar::System S(cfg);
  REQUIRE_FALSE(S.viscous.empty());
  std::mt19937 gen(4);
  std::uniform_real_distribution<double> u(-1, 1);
  Vec v(101);
  for (double& w : v) w = u(gen);
  double before = 0, after = 0;
  for (std::size_t I = 0; I < 101; ++I) before += S.cells[I] * v[I] * v[I];
  S.viscous_kick(1e-9, v);
  for (std::size_t I = 0; I < 101; ++I) after += S.cells[I] * v[I] * v[I];
  CHECK(after < before);
  bar::Config plain;
  plain.n = 101, plain.modes = 0;
  CHECK(bar::System(plain).viscous.empty());
  // Fig. 4, cspm, uniform, n = 501: the largest stress at the probe (exact 1 GPa) falls with α.
  double last = INFINITY;
  for (double alpha : {0.0, 0.5, 1.0, 2.0}) {
    bar::Config c;
    c.modes = 0, c.viscosity = alpha;
    const bar::Result R = bar::run(c);
    CAPTURE(alpha);
    REQUIRE_FALSE(R.blew_up);
    CHECK(R.max_probe < last);
    last = R.max_probe;
  }
  CHECK(last < 1.005e9);  // α = 2: at most 0.5 % over
}

TEST_CASE("energy ledger: closes to 1e-10 for the schemes skew in their norm over 20 transits, dissipation >= 0 at every step for viscosity and riemann, and the guard stops the paper's ends") {
  struct Case { const char* method; double h, jitter; };
  for (const Case& c : {Case{"sbp", 1.2, 0}, Case{"sbp", 1.2, 0.45}, Case{"sbp2", 2.5, 0.45}, Case{"cspm", 1.2, 0}, Case{"fd", 1.2, 0}}) {
    bar::Config cfg;
    cfg.method = c.method, cfg.h_ratio = c.h, cfg.layout.jitter = c.jitter, cfg.layout.seed = 3, cfg.modes = 0, cfg.n = 201;
    cfg.t_end = 20 * cfg.L / bar::wave_speed(cfg);
    const bar::Result R = bar::run(cfg);
    CAPTURE(std::string(c.method)); CAPTURE(c.jitter);
    REQUIRE_FALSE(R.blew_up);
    REQUIRE(R.ledger);
    CHECK(std::abs(R.dissipated) <= 1e-10 * R.work);
    CHECK(R.energy_end == doctest::Approx(R.energy_start + R.work).epsilon(1e-10));
  }
  // Dissipative: the energy removed by every step is >= 0 (to round-off of the work), and in all
  // a few per cent of the work.
  for (const char* m : {"riemann", "viscosity"}) {
    bar::Config cfg;
    cfg.modes = 0, cfg.n = 201, cfg.layout.jitter = 0.3, cfg.layout.seed = 2;
    if (std::string(m) == "riemann") cfg.method = "riemann";
    else cfg.method = "sbp", cfg.viscosity = 1;
    const bar::Result R = bar::run(cfg);
    CAPTURE(std::string(m));
    REQUIRE_FALSE(R.blew_up);
    CHECK(R.least_step >= -1e-12 * R.work);
    CHECK(R.dissipated > 0.01 * R.work);
  }
  // The paper's one-sided ends: the amplitude stays below the 10 GPa test up to 78 µs (it peaks
  // near 8), but the energy passes twice the work done much earlier.
  bar::Config paper;
  paper.boundary = bar::Boundary::paper, paper.t_end = 78e-6, paper.modes = 0;
  const bar::Result R = bar::run(paper);
  CHECK(R.blew_up);
  CHECK(R.energy_grew);
}
