// test_riemann.cpp — the upwind (Riemann) flux of the bar (examples/operators/riemann.hpp) and the
// artificial viscosity (bar::System::viscous_kick): identities by hand, then Fig. 4's targets
// against the method of images.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "examples/scenes/bar.hpp"
#include "examples/operators/riemann.hpp"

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
  for (std::size_t I = 0; I < 41; ++I) { v[I] = 10 * u(gen); s[I] = 1e8 * u(gen); }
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
  // A linear σ, v (its cells' averages: its values at their centres): every limiter keeps its
  // slope (the one-sided slopes agree), so the faces see the exact values and the rates are the
  // exact σ_,x/ρ and E v_,x, away from the end cells (not reconstructed) and the boundary faces
  // (their data are not this field's).
  for (const char* L : {"minmod", "vanleer", "mc", "superbee"}) {
    const riemann::Acoustic lin(x, rho, E, riemann::limiter_named(L), [](double) { return 0.0; });
    const Vec& xc = lin.centre;
    for (std::size_t I = 0; I < 41; ++I) { s[I] = 2e9 * xc[I]; v[I] = 30 * xc[I]; }
    lin.rates(0, v, s, dv, ds);
    for (std::size_t I = 2; I + 2 < 41; ++I) {
      CAPTURE(std::string(L)); CAPTURE(I);
      CHECK(dv[I] == doctest::Approx(2e9 / rho).epsilon(1e-9));
      CHECK(ds[I] == doctest::Approx(E * 30).epsilon(1e-9));
    }
    // The end cells are not reconstructed: each passes on its own value, while its neighbour
    // passes on the field's exact value at their common face. By hand, with p = 0 (ν = c/H): at
    // x = 0 the face receives a = 2p − b_1 = −b_1, so
    //   σ̇_1 = (c/H_1)(−(a_1 + b_1) + b(x_{3/2}) − b_1)/2,  v̇_1 = (c/H_1)(b(x_{3/2}) − b_1 + a_1 + b_1)/(2Z);
    // at x = L the b entering is a_N, so σ̇_N = (c/H_N)(a(x_{N−1/2}) − a_N + a_N − b_N)/2 and
    // v̇_N = (c/H_N)(a_N − b_N − a(x_{N−1/2}) + a_N)/(2Z). The field is chosen so that a slope in
    // an end cell, if one were taken (from the zero padding beyond the end, say), would agree in
    // sign with the one inside and be kept: a rises from a positive value at x = 0, b falls to a
    // positive value at x = L.
    const double Z = lin.Z, c = lin.c;
    const auto a = [&](double y) { return 1e9 * (1 + 10 * y); };
    const auto b = [&](double y) { return 1e9 * (2 - 10 * y); };
    for (std::size_t I = 0; I < 41; ++I) { s[I] = (a(xc[I]) + b(xc[I])) / 2; v[I] = (b(xc[I]) - a(xc[I])) / (2 * Z); }
    lin.rates(0, v, s, dv, ds);
    const double f0 = (x[0] + x[1]) / 2, fN = (x[39] + x[40]) / 2, a1 = a(xc[0]), b1 = b(xc[0]);
    const double aN = a(xc[40]), bN = b(xc[40]);
    CAPTURE(std::string(L));
    CHECK(ds[0] == doctest::Approx(c / lin.H[0] * (-(a1 + b1) + b(f0) - b1) / 2).epsilon(1e-11));
    CHECK(dv[0] == doctest::Approx(c / lin.H[0] * (b(f0) - b1 + a1 + b1) / (2 * Z)).epsilon(1e-11));
    CHECK(ds[40] == doctest::Approx(c / lin.H[40] * (a(fN) - aN + aN - bN) / 2).epsilon(1e-11));
    CHECK(dv[40] == doctest::Approx(c / lin.H[40] * (aN - bN - a(fN) + aN) / (2 * Z)).epsilon(1e-11));
  }
}

// The one-pass step written plainly from riemann.hpp's banner and step(): whole arrays, no tiles,
// no carry, no lanes, and the limiters in their textbook forms (sign tests, not min/max sums).
// The cells: faces at the midpoints between particles (the end particles are the outer faces),
// each cell's value its average, reconstructed about its centre.
namespace {
double textbook_minmod(double a, double b) { return a * b <= 0 ? 0.0 : (std::abs(a) < std::abs(b) ? a : b); }
double textbook_slope(const std::string& L, double sm, double sp, double central) {
  if (L == "minmod") return textbook_minmod(sm, sp);
  if (L == "vanleer") return sm * sp > 0 ? 2 * sm * sp / (sm + sp) : 0.0;
  if (L == "mc") return textbook_minmod(central, textbook_minmod(2 * sm, 2 * sp));
  if (L == "superbee") {
    const double s1 = textbook_minmod(2 * sm, sp), s2 = textbook_minmod(sm, 2 * sp);
    return std::abs(s1) > std::abs(s2) ? s1 : s2;
  }
  return 0.0;
}
// One step of size dt with p_half = p(t + Δt/2); returns the work −Δt σ*_0 v*_0.
double plain_step(const riemann::Acoustic& S, const std::string& L, bool prim, double p_half, double dt, Vec& v, Vec& s) {
  const std::size_t N = S.x.size();
  Vec face(N + 1), x(N), H(N);  // faces, centres, widths
  face[0] = S.x[0];
  face[N] = S.x[N - 1];
  for (std::size_t I = 1; I < N; ++I) face[I] = (S.x[I - 1] + S.x[I]) / 2;
  for (std::size_t I = 0; I < N; ++I) { x[I] = (face[I] + face[I + 1]) / 2; H[I] = face[I + 1] - face[I]; }
  const double Z = S.Z, shift = S.c * dt / 2;
  Vec P(N), Q(N), a(N), b(N), alpha(N), beta(N), nu(N);  // P, Q: the variables limited
  for (std::size_t I = 0; I < N; ++I) {
    a[I] = s[I] - Z * v[I];
    b[I] = s[I] + Z * v[I];
    nu[I] = S.c * dt / H[I];
    P[I] = prim ? s[I] : a[I];
    Q[I] = prim ? Z * v[I] : b[I];
  }
  for (std::size_t J = 1; J + 1 < N; ++J) {
    const double gl = x[J] - x[J - 1], gr = x[J + 1] - x[J];
    const auto limited = [&](const Vec& q) {
      const double sm = (q[J] - q[J - 1]) / gl, sp = (q[J + 1] - q[J]) / gr;
      return textbook_slope(L, sm, sp, (sm + sp) / 2);
    };
    const double sp = limited(P), sq = limited(Q), wr = H[J] / 2 - shift, wl = H[J] / 2 - shift;
    alpha[J] = prim ? (P[J] + sp * wr) - (Q[J] + sq * wr) : P[J] + sp * wr;  // the a the right face receives
    beta[J] = prim ? (P[J] - sp * wl) + (Q[J] - sq * wl) : Q[J] - sq * wl;   // the b the left face receives
  }
  // the end cells, not reconstructed, their outflow implicit
  const double b0 = (b[0] + nu[0] * beta[1]) / (1 + nu[0]), a_in = 2 * p_half - b0;
  const double a0 = (a[0] + nu[0] * a_in) / (1 + nu[0]);
  const double aN = (a[N - 1] + nu[N - 1] * alpha[N - 2]) / (1 + nu[N - 1]), b_in = aN;
  const double bN = (b[N - 1] + nu[N - 1] * b_in) / (1 + nu[N - 1]);
  alpha[0] = a0;
  beta[0] = b0;
  alpha[N - 1] = aN;
  beta[N - 1] = bN;
  for (std::size_t I = 0; I < N; ++I) {
    const double a1 = a[I] - nu[I] * (alpha[I] - (I == 0 ? a_in : alpha[I - 1]));
    const double b1 = b[I] + nu[I] * ((I + 1 == N ? b_in : beta[I + 1]) - beta[I]);
    s[I] = (a1 + b1) / 2;
    v[I] = (b1 - a1) / (2 * Z);
  }
  return -dt * p_half * (b0 - p_half) / Z;
}
}  // namespace

TEST_CASE("riemann's one-pass step: the tiled, in-place pass equals the scheme written plainly, every limiter and both variables; its tally is the energy change and max |sigma|") {
  // 1300 particles: three tiles of the pass (512, 512, 276), so the carry between tiles is used;
  // 513: a last tile of one particle, the fixed end's cell alone, whose implicit β the tile
  // before reads too.
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const std::size_t N : {std::size_t(1300), std::size_t(513)})
  for (const char* layout : {"jitter", "uniform"}) {
    const double rho = 7800, E = 227e9, dt = 0.3 * (0.1 / (N - 1)) / std::sqrt(E / rho);
    const Vec x = std::string(layout) == "jitter" ? sph::jittered_layout(0, 0.1, N, 0.45, 4) : sph::jittered_layout(0, 0.1, N, 0, 1);
    for (const char* L : {"minmod", "vanleer", "mc", "superbee", "none"})
      for (bool prim : {false, true}) {
        if (prim && std::string(L) == "none") continue;
        riemann::Acoustic S(x, rho, E, riemann::limiter_named(L), [](double t) { return -1e9 * (1 + 1e5 * t); });
        S.primitive = prim;
        Vec v(N), s(N);
        for (std::size_t I = 0; I < N; ++I) {  // a smooth wave, a step and noise (at the particles: any state will do)
          s[I] = 1e8 * (std::sin(60 * x[I]) + (x[I] > 0.05) + 0.1 * u(gen));
          v[I] = 20 * std::cos(40 * x[I]) + u(gen);
        }
        Vec v_ref = v, s_ref = s;
        const double t = 3e-6, E0 = S.energy(v, s);
        double work = 0;
        riemann::Acoustic::Tally T;
        S.step(t, dt, v, s, &work, &T);
        const double work_ref = plain_step(S, L, prim, S.p(t + dt / 2), dt, v_ref, s_ref);
        CAPTURE(N); CAPTURE(std::string(layout)); CAPTURE(std::string(L)); CAPTURE(prim);
        double worst_s = 0, worst_v = 0, largest = 0;
        for (std::size_t I = 0; I < N; ++I) {
          worst_s = std::max(worst_s, std::abs(s[I] - s_ref[I]));
          worst_v = std::max(worst_v, std::abs(v[I] - v_ref[I]));
          largest = std::max(largest, std::abs(s[I]));
        }
        CHECK(worst_s <= 1e-13 * 1e9);  // round-off of sums of terms of 1e9 (the reference orders them differently)
        CHECK(worst_v <= 1e-13 * 60);
        CHECK(work == doctest::Approx(work_ref).epsilon(1e-13));
        CHECK(T.sigma_max == largest);
        // the tally's energy change, summed from the faces, against the energies themselves
        // (of about 1e4 J/m², their difference of about 1e2: a relative 1e-11 is round-off)
        CHECK(T.energy_change == doctest::Approx(S.energy(v, s) - E0).epsilon(1e-9));
      }
  }
}

TEST_CASE("riemann's several steps in one sweep (steps) are single steps: the same bits, each step's work and tally, and sigma between them at the watched particles") {
  // 7: one tile; 512: one full tile; 513 and 1025: a last tile of one particle (the fixed end's
  // cell alone); 1300 and 2100: three and five tiles. Step k runs k tiles behind the first, so
  // any value it read too early or too late would change a bit somewhere.
  std::mt19937 gen(23);
  std::uniform_real_distribution<double> u(-1, 1);
  using riemann::Acoustic;
  for (const std::size_t N : {std::size_t(7), std::size_t(512), std::size_t(513), std::size_t(1025), std::size_t(1300), std::size_t(2100)})
    for (const char* L : {"minmod", "vanleer", "mc", "superbee", "none"})
      for (bool prim : {false, true})
        for (std::size_t K = 1; K <= Acoustic::most_steps; ++K) {
          const double rho = 7800, E = 227e9, dt = 0.4 * (0.1 / (N - 1)) / std::sqrt(E / rho);
          Acoustic S(sph::jittered_layout(0, 0.1, N, 0.4, 9), rho, E, riemann::limiter_named(L),
                     [](double t) { return -1e9 * std::sin(1e6 * t); });
          S.primitive = prim;
          Vec v(N), s(N);
          for (std::size_t I = 0; I < N; ++I) { s[I] = 1e8 * (std::sin(50 * S.x[I]) + u(gen)); v[I] = 20 * u(gen); }
          Vec v2 = v, s2 = s;
          const double t = 2e-6;
          double work[Acoustic::most_steps] = {};
          Acoustic::Tally T[Acoustic::most_steps];
          Acoustic::Watch watch{3, {0, N / 2, N - 1}};
          const double start[] = {t, t + dt, t + 2 * dt, t + 3 * dt};
          S.steps(start, dt, K, v2, s2, work, T, watch);
          CAPTURE(N); CAPTURE(std::string(L)); CAPTURE(prim); CAPTURE(K);
          for (std::size_t k = 0; k < K; ++k) {
            double w = 0;
            Acoustic::Tally one;
            S.step(start[k], dt, v, s, &w, &one);
            CAPTURE(k);
            CHECK(work[k] == w);
            CHECK(w != 0);  // p is not 0 at these half steps: its work must have been taken
            CHECK(T[k].energy_change == one.energy_change);
            CHECK(T[k].sigma_max == one.sigma_max);
            if (k + 1 < K) {
              CHECK(watch.sigma[k][0] == s[0]);
              CHECK(watch.sigma[k][1] == s[N / 2]);
              CHECK(watch.sigma[k][2] == s[N - 1]);
            }
          }
          bool same = true;
          for (std::size_t I = 0; I < N; ++I) same = same && v[I] == v2[I] && s[I] == s2[I];
          CHECK(same);
        }
}

TEST_CASE("bar::run with riemann takes several steps a sweep where it can, with the results of one step at a time") {
  // A snapshot at every level leaves no level between two steps unobserved, so that run takes one
  // step at a time; without snapshots it takes four a sweep, and 333 steps end on a sweep of one.
  for (const double jitter : {0.0, 0.3}) {
    bar::Config cfg;
    cfg.method = "riemann";
    cfg.modes = 0;
    cfg.n = 201;
    cfg.layout.jitter = jitter;
    cfg.layout.seed = 3;
    const bar::System S(cfg);
    const std::size_t steps = 333;
    const bar::Result two = bar::run(S, steps);
    bar::Config every = cfg;
    for (std::size_t n = 1; n <= steps; ++n) every.snapshots.push_back(double(n) * two.dt);
    const bar::Result one = bar::run(bar::System(every), steps);
    CAPTURE(jitter);
    REQUIRE(one.snapshots.size() == steps);
    REQUIRE(two.steps == steps);
    REQUIRE(one.steps == steps);
    CHECK(two.sigma == one.sigma);  // the probe at every level, the levels between two steps among them
    CHECK(two.t == one.t);
    CHECK(two.max_bar == one.max_bar);
    CHECK(two.energy_end == one.energy_end);
    CHECK(two.work == one.work);
    CHECK(two.least_step == one.least_step);
    CHECK(two.snapshots.empty());
    // Snapshots at a few levels (the sweeps must stop short of each): the bar there, as single
    // steps of the scheme itself make it (a reference that no rule of bar::run's can change).
    bar::Config few = cfg;
    for (std::size_t n : {5, 6, 101}) few.snapshots.push_back(double(n) * two.dt);
    const bar::Result some = bar::run(bar::System(few), steps);
    REQUIRE(some.snapshots.size() == 3);
    Vec v(cfg.n, 0), s(cfg.n, 0);
    std::size_t k = 0;
    for (std::size_t n = 1; n <= 101; ++n) {
      S.upwind->step(double(n - 1) * two.dt, two.dt, v, s);
      if (n != 5 && n != 6 && n != 101) continue;
      CAPTURE(n);
      CHECK(some.snapshots[k].sigma == s);
      CHECK(some.snapshots[k].v == v);
      ++k;
    }
    CHECK(some.sigma == one.sigma);
    // With viscosity each step is followed by its kick, so every sweep is of one step: the same
    // run with a snapshot at every level (one step at a time whatever the rule) gives the same bits.
    bar::Config viscous = cfg, viscous_every = every;
    viscous.viscosity = viscous_every.viscosity = 0.5;
    const bar::Result vis = bar::run(bar::System(viscous), steps), vis_one = bar::run(bar::System(viscous_every), steps);
    REQUIRE(vis.steps == steps);
    CHECK(vis.sigma == vis_one.sigma);
    CHECK(vis.energy_end == vis_one.energy_end);
  }
}

TEST_CASE("riemann, first order (no reconstruction), one step from any state with c dt <= H in every cell: the energy gains at most the work done") {
  // Each variable's update is a convex combination of its own and its upwind neighbour's values
  // (weights 1 − ν_I and ν_I), so by Jensen the energy can only fall, but for what enters
  // through the ends; the end cells' implicit outflow keeps that for any ν there.
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (double jitter : {0.0, 0.3, 0.49}) {
    const std::size_t N = 61;
    const Vec x = sph::jittered_layout(0, 0.1, N, jitter, 3);
    const double rho = 7800, E = 227e9;
    const double p_end = -4e8;
    const riemann::Acoustic S(x, rho, E, riemann::Limiter::none, [p_end](double) { return p_end; });
    const double smallest = *std::min_element(S.H.begin() + 1, S.H.end() - 1);
    for (double fraction : {0.5, 1.0}) {  // c·Δt as a fraction of the smallest inner cell (the ends: 2 to 6 times theirs)
      const double dt = fraction * smallest / S.c;
      double least = INFINITY;
      for (int trial = 0; trial < 400; ++trial) {
        // random everywhere, or (every other trial) at rest inside and random at the two end
        // particles only, where the interior's dissipation cannot hide what the ends do
        Vec v(N, 0), s(N, 0);
        for (std::size_t I = 0; I < N; ++I)
          if (trial % 2 == 0 || I == 0 || I + 1 == N) { v[I] = 30 * u(gen); s[I] = 5e8 * u(gen); }
        const double E0 = S.energy(v, s);
        double work = 0;
        S.step(0, dt, v, s, &work);
        least = std::min(least, (work - (S.energy(v, s) - E0)) / E0);
      }
      CAPTURE(jitter); CAPTURE(fraction);
      CHECK(least >= -1e-13);
    }
  }
}

TEST_CASE("riemann on Fig. 4 (mc, n = 501): square pulse L1 <= 0.08 and peak <= 1.01 GPa on uniform, graded and jittered layouts; smooth pulse L1 <= 0.015, order >= 1.6 on the same") {
  struct Layout { double jitter; unsigned seed; bool graded; };
  for (const Layout& L : {Layout{0, 1, false}, Layout{0, 1, true}, Layout{0.2, 7, false}, Layout{0.45, 11, false}}) {
    bar::Config cfg;
    cfg.method = "riemann";
    cfg.modes = 0;
    cfg.layout.jitter = L.jitter;
    cfg.layout.seed = L.seed;
    cfg.layout.graded = L.graded;
    const bar::Result R = bar::run(cfg);
    CAPTURE(L.jitter); CAPTURE(L.graded);
    REQUIRE_FALSE(R.blew_up);
    CHECK(R.l1 <= 0.08);
    CHECK(R.max_probe <= 1.01e9);
    CHECK(R.max_bar <= 2.02e9);
    CHECK(R.max_bar >= 1.99e9);  // the fixed end doubles the 1 GPa pulse: the step's tally of max |σ| reaches the run
  }
  for (const Layout& L : {Layout{0, 1, false}, Layout{0, 1, true}, Layout{0.2, 5, false}, Layout{0.45, 11, false}}) {
    std::vector<double> l1;
    for (std::size_t n : {126, 251, 501, 1001}) {
      bar::Config cfg;
      cfg.method = "riemann";
      cfg.modes = 0;
      cfg.pulse = bar::Pulse::smooth;
      cfg.n = n;
      cfg.layout.jitter = L.jitter;
      cfg.layout.seed = L.seed;
      cfg.layout.graded = L.graded;
      l1.push_back(bar::run(cfg).l1);
    }
    CAPTURE(L.jitter); CAPTURE(L.graded);
    CHECK(l1[2] <= 0.015);
    for (std::size_t k = 1; k < l1.size(); ++k) {
      CAPTURE(k);
      CHECK(std::log2(l1[k - 1] / l1[k]) >= 1.6);
    }
  }
  // The controls: first order (no reconstruction) smears the step (L1 above 0.3), and superbee,
  // the most compressive limiter, squares off the smooth pulse (L1 at n = 501 more than three
  // times mc's on the same layout).
  bar::Config none;
  none.method = "riemann";
  none.limiter = "none";
  none.modes = 0;
  CHECK(bar::run(none).l1 > 0.3);
  bar::Config sb;
  sb.method = "riemann";
  sb.limiter = "superbee";
  sb.modes = 0;
  sb.pulse = bar::Pulse::smooth;
  sb.layout.jitter = 0.45;
  sb.layout.seed = 11;
  const double l1_superbee = bar::run(sb).l1;
  sb.limiter = "mc";
  CHECK(l1_superbee > 3 * bar::run(sb).l1);
}

TEST_CASE("artificial viscosity: only removes energy, none at alpha = 0, and the overshoot falls as alpha grows") {
  bar::Config cfg;
  cfg.n = 101;
  cfg.viscosity = 1;
  cfg.modes = 0;
  const bar::System S(cfg);
  REQUIRE_FALSE(S.viscous.empty());
  std::mt19937 gen(4);
  std::uniform_real_distribution<double> u(-1, 1);
  Vec v(101);
  for (double& w : v) w = u(gen);
  double before = 0, after = 0;
  for (std::size_t I = 0; I < 101; ++I) before += S.norm[I] * v[I] * v[I];
  S.viscous_kick(1e-9, v);
  for (std::size_t I = 0; I < 101; ++I) after += S.norm[I] * v[I] * v[I];
  CHECK(after < before);
  bar::Config plain;
  plain.n = 101;
  plain.modes = 0;
  CHECK(bar::System(plain).viscous.empty());
  // Fig. 4, cspm, uniform, n = 501: the largest stress at the probe (exact 1 GPa) falls with α.
  double last = INFINITY;
  for (double alpha : {0.0, 0.5, 1.0, 2.0}) {
    bar::Config c;
    c.modes = 0;
    c.viscosity = alpha;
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
    cfg.method = c.method;
    cfg.h_ratio = c.h;
    cfg.layout.jitter = c.jitter;
    cfg.layout.seed = 3;
    cfg.modes = 0;
    cfg.n = 201;
    cfg.t_end = 20 * cfg.L / bar::wave_speed(cfg);
    const bar::Result R = bar::run(cfg);
    CAPTURE(std::string(c.method)); CAPTURE(c.jitter);
    REQUIRE_FALSE(R.blew_up);
    REQUIRE(R.ledger);
    CHECK(std::abs(R.dissipated) <= 1e-10 * R.work);
    CHECK(R.energy_end == doctest::Approx(R.energy_start + R.work).epsilon(1e-10));
  }
  // Dissipative: the energy removed by every step is >= 0 (to round-off of the work), and in all
  // a few per cent of the work: viscosity; riemann on the square pulse with each limiter but
  // superbee, on the uniform, graded and jittered layouts, and on the smooth pulse with minmod and
  // with no reconstruction on the graded one. (graded: the end cells are a quarter spacing, c·Δt is
  // 1.19 of them, and they take their outflow implicitly; an explicit end gained 4e-4 of the work
  // in one step there. Jittered: the cells reconstructed about their particles instead of their
  // centres gained up to 3e-5 of it in one step with mc at jitter 0.45; riemann.hpp.)
  struct Dissipative {
    const char* method; const char* limiter; double jitter; bool graded; std::size_t n; unsigned seed;
    bool smooth = false;
  };
  for (const Dissipative& d : {Dissipative{"viscosity", "", 0.3, false, 201, 2}, Dissipative{"riemann", "mc", 0, false, 201, 1},
                               Dissipative{"riemann", "mc", 0, true, 501, 1}, Dissipative{"riemann", "mc", 0.3, false, 501, 4},
                               Dissipative{"riemann", "mc", 0.45, false, 501, 8}, Dissipative{"riemann", "mc", 0.49, false, 201, 9},
                               Dissipative{"riemann", "vanleer", 0, false, 501, 1}, Dissipative{"riemann", "vanleer", 0, true, 501, 1},
                               Dissipative{"riemann", "vanleer", 0.3, false, 501, 5}, Dissipative{"riemann", "vanleer", 0.45, false, 501, 7},
                               Dissipative{"riemann", "minmod", 0, false, 501, 1}, Dissipative{"riemann", "minmod", 0, true, 501, 1},
                               Dissipative{"riemann", "minmod", 0.45, false, 501, 8}, Dissipative{"riemann", "none", 0, true, 201, 1},
                               Dissipative{"riemann", "none", 0.49, false, 201, 9},
                               Dissipative{"riemann", "minmod", 0, true, 1001, 1, true},
                               Dissipative{"riemann", "none", 0, true, 501, 1, true}}) {
    bar::Config cfg;
    cfg.modes = 0;
    cfg.n = d.n;
    cfg.layout.jitter = d.jitter;
    cfg.layout.graded = d.graded;
    cfg.layout.seed = d.seed;
    if (d.smooth) cfg.pulse = bar::Pulse::smooth;
    if (std::string(d.method) == "riemann") { cfg.method = "riemann"; cfg.limiter = d.limiter; }
    else { cfg.method = "sbp"; cfg.viscosity = 1; }
    const bar::Result R = bar::run(cfg);
    CAPTURE(std::string(d.method)); CAPTURE(std::string(d.limiter)); CAPTURE(d.jitter); CAPTURE(d.graded); CAPTURE(d.n);
    CAPTURE(d.smooth);
    REQUIRE_FALSE(R.blew_up);
    CHECK(R.least_step >= -1e-12 * R.work);
    CHECK(R.dissipated > (d.smooth ? 1e-3 : 0.01) * R.work);  // a smooth wave loses less
  }
  // mc on the smooth pulse on the graded layout, whose cells widen smoothly: where the wave is
  // smooth its steps can gain a little, 2e-8 of the work at n = 501 and less on finer layouts
  // (7.7e-10 at 2001), far below what the fronts remove. (A record of a property the docs state.)
  {
    bar::Config cfg;
    cfg.method = "riemann";
    cfg.modes = 0;
    cfg.layout.graded = true;
    cfg.pulse = bar::Pulse::smooth;
    const bar::Result R = bar::run(cfg);
    REQUIRE_FALSE(R.blew_up);
    CHECK(R.least_step < 0);
    CHECK(R.least_step > -1e-7 * R.work);
  }
  // superbee, the compressive limiter, steepens a front beyond what upwinding removes: some of
  // its steps gain energy on every layout (4e-5 to 8e-5 of the work done), while a run as a
  // whole removes a few per cent. (A record of a property the docs state: it fails if that
  // changes and they are stale.)
  for (double jitter : {0.0, 0.45}) {
    bar::Config cfg;
    cfg.method = "riemann";
    cfg.limiter = "superbee";
    cfg.modes = 0;
    cfg.layout.jitter = jitter;
    cfg.layout.seed = 6;
    const bar::Result R = bar::run(cfg);
    CAPTURE(jitter);
    REQUIRE_FALSE(R.blew_up);
    CHECK(R.least_step < -1e-5 * R.work);
    CHECK(R.least_step > -3e-4 * R.work);
    CHECK(R.dissipated > 0.01 * R.work);
  }
  // The paper's one-sided ends: the amplitude stays below the 10 GPa test up to 78 µs (it peaks
  // near 8), but the energy passes twice the work done much earlier.
  bar::Config paper;
  paper.boundary = bar::Boundary::paper;
  paper.t_end = 78e-6;
  paper.modes = 0;
  const bar::Result R = bar::run(paper);
  CHECK(R.blew_up);
  CHECK(R.energy_grew);
}

TEST_CASE("artificial viscosity removes the energy each scheme keeps, in every step, on layouts no one chose") {
  // The ledger's least dissipation in one step (bar::run: work minus the change of the energy
  // leapfrog keeps, in the scheme's norm H) must not be negative beyond round-off, 1e-12 of the
  // work: sbp and sbp2 on jittered and graded layouts (skew in their H), cspm and fd on the
  // uniform layout (skew in the cells with mirrors). Seeds 501-512 at jitter 0.3 and 0.45.
  int runs = 0;
  double least = INFINITY;
  for (const char* method : {"sbp", "sbp2"})
    for (double jitter : {0.0, 0.3, 0.45})
      for (unsigned seed = 501; seed <= (jitter > 0 ? 512u : 502u); ++seed)
        for (bar::Pulse pulse : {bar::Pulse::square, bar::Pulse::smooth}) {
          bar::Config cfg;
          cfg.n = 101;
          cfg.t_end = 40e-6;
          cfg.modes = 0;
          cfg.viscosity = 1;
          cfg.pulse = pulse;
          cfg.method = method;
          cfg.h_ratio = std::string(method) == "sbp2" ? 2.5 : 1.2;
          cfg.layout.jitter = jitter;
          cfg.layout.graded = jitter == 0 && seed == 502;  // (uniform, then graded, where jitter is 0)
          cfg.layout.seed = seed;
          const bar::Result R = bar::run(cfg);
          REQUIRE_FALSE(R.blew_up);
          least = std::min(least, R.least_step / R.work);
          INFO(std::string(method) << ", jitter " << jitter << ", seed " << seed << (cfg.layout.graded ? ", graded" : ""));
          CHECK(R.least_step >= -1e-12 * R.work);
          CHECK(R.dissipated > 0);
          ++runs;
        }
  for (const char* method : {"cspm", "fd"})
    for (double h : {1.0, 1.2, 1.5, 2.0}) {
      bar::Config cfg;
      cfg.n = 101;
      cfg.t_end = 40e-6;
      cfg.modes = 0;
      cfg.viscosity = 1;
      cfg.method = method;
      cfg.h_ratio = h;
      const bar::Result R = bar::run(cfg);
      least = std::min(least, R.least_step / R.work);
      INFO(std::string(method) << ", h/dx " << h);
      CHECK(R.least_step >= -1e-12 * R.work);
      ++runs;
    }
  CHECK(runs == 112);
  CHECK(least > -1e-15);  // measured: -2e-18 of the work, round-off (with the cells as sbp's volumes: -4.8e-7)
}

TEST_CASE("artificial viscosity has an explicit step limit: dt rho(N) <= 2, bounded, warned and named") {
  // ρ(−N) by power iteration on all pairs (the operator with every pair approaching), in the
  // norm H where −N is symmetric: the bound System::viscous_number must lie above Δt ρ, and close.
  for (const char* method : {"cspm", "sbp", "sbp2"}) {
    bar::Config cfg;
    cfg.n = 201;
    cfg.modes = 0;
    cfg.viscosity = 1;
    cfg.method = method;
    cfg.h_ratio = std::string(method) == "sbp2" ? 2.5 : 1.2;
    cfg.layout.jitter = std::string(method) == "cspm" ? 0 : 0.4;
    cfg.layout.seed = 777;
    const bar::System S(cfg);
    const auto minus_N = [&](const Vec& v) {
      Vec out(v.size(), 0);
      for (const bar::ViscousPair& q : S.viscous) {
        out[q.I] += q.k * S.norm[q.J] * (v[q.I] - v[q.J]);
        out[q.J] += q.k * S.norm[q.I] * (v[q.J] - v[q.I]);
      }
      return out;
    };
    std::mt19937 gen(11);
    std::uniform_real_distribution<double> u(-1, 1);
    Vec v(S.x.size());
    for (double& w : v) w = u(gen);
    double rho = 0;
    for (int k = 0; k < 3000; ++k) {  // Rayleigh quotient in H: converges from below
      const Vec w = minus_N(v);
      double vHw = 0, vHv = 0, wHw = 0;
      for (std::size_t I = 0; I < v.size(); ++I) {
        vHw += S.norm[I] * v[I] * w[I];
        vHv += S.norm[I] * v[I] * v[I];
        wHw += S.norm[I] * w[I] * w[I];
      }
      rho = vHw / vHv;
      for (std::size_t I = 0; I < v.size(); ++I) v[I] = w[I] / std::sqrt(wHw);
    }
    INFO(std::string(method));
    CHECK(S.viscous_number() >= S.dt * rho * (1 - 1e-9));
    // measured: 1.05 on the uniform layout, 1.44 (sbp) and 1.65 (sbp2) at jitter 0.4
    CHECK(S.viscous_number() <= (cfg.layout.jitter == 0 ? 1.1 : 2.0) * S.dt * rho);
  }
  // Above the limit a run grows, and the cause says so; below it the same run does not.
  bar::Config cfg;
  cfg.n = 201;
  cfg.modes = 0;
  cfg.viscosity = 20;
  const double number = bar::System(cfg).viscous_number();
  REQUIRE(number > 2);
  CHECK(bar::run(cfg).blew_up);
  CHECK(bar::blowup_cause(cfg).find("the explicit viscous step above its limit") != std::string::npos);
  cfg.viscosity = 20 * 2 / number * 0.99;
  const bar::Result R = bar::run(cfg);
  CHECK_FALSE(R.blew_up);
  CHECK(R.least_step >= -1e-12 * R.work);
}
