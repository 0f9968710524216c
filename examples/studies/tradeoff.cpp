// tradeoff — a work–precision study of the two dynamic scenes of Sec. 5: the stress wave in a
// bar (Fig. 4, examples/scenes/bar.hpp) and heat conduction in a rod (Fig. 5a, examples/scenes/rod.hpp).
// It sweeps the layout of the particles, the number n, h/Δx and the method, and for every run
// records the error against the exact solution, the wall time, the steps and the time per
// particle-step; then it says, per layout, which method reaches each target error for the
// least wall time, which cannot (their runs grow), and at what n.
//
// Layouts (--layouts): uniform, graded (the paper's finer spacing near the ends, β = 0.5),
// jitterJ (each interior particle moved by up to ±J·Δx, seeded by --seed): a method that is
// cheapest on the uniform layout need not survive the others.
// Methods, in the same sweep, so that the trade is seen against what a user would otherwise do:
//   every method of methods::dx_names() for the bar (cspm = Eq. 10, fd = three-point differences,
//             and any other method the scene offers), cspm (Eq. 12) and fd for the rod: each
//             built once as an sph::Operator, one apply() per rate evaluation;
//   literal — the paper's sums over ALL J with the kernel re-evaluated at every call, O(N²) per
//             evaluation (below, in this file: it exists to be timed). The same numbers as cspm
//             to round-off (the summary checks it), so it runs only where it is affordable,
//             n ≤ 201 (bar) and n ≤ 101 (rod) by default (--literal-max-bar, --literal-max-rod).
// fd has no smoothing length: its rows carry h_ratio = nan. sbp2 needs three neighbours on each
// side: it runs at its own h (methods::sbp2_h_ratio: 2.5 Δx, quintic 2) and at those of
// --h-ratios above it. The rod runs cspm, fd, and sbp and sbp2 applied twice.
// --pulse smooth (p0 sin²(πt/T)) replaces the paper's square pulse, on which every method
// converges at order ½ or below, by one on which each shows its order; its targets default to
// 1e-2 and 1e-3.
//
// The error of a run:
//   bar — relative L1 error of σ at mid-bar against the method of images over every step of
//         [0, t_end], bar::Result::l1, with mirror ends (bar::Boundary::ghost) and leapfrog. The
//         sweep's t_end is 40 µs (2.16 transits L/c: the pulse crosses the probe twice, at 9.3 µs
//         and back from the fixed end at 27.8 µs), not the figure's 150 µs: at n = 3201 that
//         window alone would be 86k steps per run, and the sweep has 4 layouts.
//   rod — max_I |T_I − T_exact| at t = 0.5 ms (= 0.05 L²/κ, both ends hot), rod::Profile::max_error,
//         forward Euler at Δt = 0.5 × the largest stable step (the rod's defaults). One time can
//         flatter a scheme whose error changes sign near it; at 0.5 ms every setting shows its
//         steady order.
// A run that grows stops at the first sign of growth (bar::Result::blew_up, rod::Result::blew_up):
// it is written with error = inf and blew_up = 1, steps = the steps taken, and is never the
// cheapest. A run that grows but stays below the scene's blow-up threshold over the window keeps
// its finite, large error.
// The wall time is that of the whole bar::run / rod::run call, i.e. everything a user pays for
// one run: building the operators, for the rod the power iteration that fixes Δt, marching, the
// error bookkeeping; the modal reference is off (cfg.modes = 0). It is the median of --repeats
// runs; a run longer than --long seconds is timed once (the CSV's repeats column says how often).
// ns_per_particle_step = wall / (n·steps).
//
// What to look at (docs/results.md, "Work–precision and speed", reads the full sweep): per layout,
// the cheapest method at each target, and the "grew" column: a method whose operator loses
// summation by parts on a graded or jittered layout grows once n (or the window) is large enough.
// On the uniform layout at h/Δx = 1 Eq. 10 and Eq. 12 are the central differences (cspm = fd:
// the summary checks it). The literal line at the end shows what the operator saves.
// The machine is shared: compare times within one sweep, as ratios, not across sweeps.
// The whole grid, and its work, is planned and checked before the first run (check_work).
//
// Build and run:   make && ./examples/tradeoff          (the full sweep; it prints its duration)
// Sample runs:     ./examples/tradeoff --quick -o -     (a few seconds: the smoke test)
//                  ./examples/tradeoff --scene bar --layouts uniform,jitter0.3 --bar-n 101,201,401 -o out/bar.csv
//                  ./examples/tradeoff --scene rod --rod-case insulated --kernel quintic
// Writes CSV:      scene,layout,method,boundary,integrator,n,h_ratio,dt,steps,wall_s,ns_per_particle_step,
//                  error,blew_up,repeats,t_end   (one row per run; dt, wall_s in s; t_end in s: the
//                  bar's window, the rod's time of the error; scene rod-insulated for --rod-case insulated)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "examples/scenes/bar.hpp"
#include "examples/studies/layout_list.hpp"
#include "examples/support/cli.hpp"
#include "examples/support/output.hpp"
#include "examples/support/band_width.hpp"
#include "examples/support/estimate.hpp"
#include "examples/operators/layout.hpp"
#include "examples/operators/by_name.hpp"
#include "examples/scenes/rod.hpp"
#include "sph.hpp"

namespace {

using sph::Reflect;
using sph::Vec;
using Clock = std::chrono::steady_clock;
const double inf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------
// The paper's sums read literally: J over ALL particles (the real ones and, with mirror ends,
// their mirrors), every kernel value computed afresh at every call: O(N²) per evaluation.
// The numbers are those of sph::cspm_dx / sph::cspm_dxx assembled with the same mirrors (to
// round-off); only the cost differs, which is what this study measures.
class LiteralSums {
 public:
  LiteralSums(const Vec& x, double h, const sph::Kernel& K, bool mirrors)
      : kL(mirrors ? sph::ghosts_needed(x, K.support * h, true) : 0),
        kR(mirrors ? sph::ghosts_needed(x, K.support * h, false) : 0),
        P(sph::mirrored(x, kL, kR), h, K), u_all(P.size()) {}

  // Eq. 10: (∂u/∂x)_I = Σ_J (u_J − u_I) W_IJ Δx_J / Σ_J (x_J − x_I) W_IJ Δx_J, W_IJ = ∂w_IJ/∂x.
  // The mirrors read their real particle's value: odd about gL / gR, or even.
  void dx(const Vec& u, Vec& out, Reflect left, Reflect right, double gL, double gR) const {
    fill(u, left, right, gL, gR);
    out.resize(u.size());
    for (std::size_t I = 0; I < u.size(); ++I) {
      const std::size_t i = kL + I;
      double num = 0, den = 0;
      for (std::size_t J = 0; J < P.size(); ++J) {
        const double W_dx = P.dw_dx(i, J) * P.dx[J];
        num += (u_all[J] - u_all[i]) * W_dx;
        den += (P.x[J] - P.x[i]) * W_dx;
      }
      out[I] = num / den;
    }
  }

  // Eq. 12: (∂²u/∂x²)_I = [Σ_J (u_J − u_I) S_IJ Δx_J − (∂u/∂x)_I Σ_J (x_J − x_I) S_IJ Δx_J]
  //                       / [½ Σ_J (x_J − x_I)² S_IJ Δx_J],
  // S = |∂w_IJ/∂x| or w_IJ, (∂u/∂x)_I from Eq. 10 or, at an end whose slope is prescribed
  // (slope_right: the paper's insulated end, Eq. 17), the datum gR.
  void dxx(const Vec& u, Vec& out, Reflect left, Reflect right, double gL, double gR, sph::Weight weight,
           bool slope_right) const {
    fill(u, left, right, gL, gR);
    const std::size_t N = u.size();
    out.resize(N);
    for (std::size_t I = 0; I < N; ++I) {
      const std::size_t i = kL + I;
      double num = 0, den = 0, A = 0, B = 0, C = 0;
      for (std::size_t J = 0; J < P.size(); ++J) {
        const double r = P.x[J] - P.x[i], du = u_all[J] - u_all[i];
        const double W = P.dw_dx(i, J);
        const double S = weight == sph::Weight::absgrad ? std::abs(W) : P.w(P.x[i], J);
        num += du * W * P.dx[J];  // Eq. 10
        den += r * W * P.dx[J];
        A += du * S * P.dx[J];  // Eq. 12
        B += r * S * P.dx[J];
        C += r * r * S * P.dx[J];
      }
      const double u_x = slope_right && I == N - 1 ? gR : num / den;
      out[I] = (A - u_x * B) / (C / 2);
    }
  }

 private:
  std::size_t kL, kR;  // mirrors beyond x_1 and x_N (none with the paper's ends)
  sph::Particles P;    // every particle the sums run over
  mutable Vec u_all;   // their values, mirrors filled in (scratch: no allocation per call)

  void fill(const Vec& u, Reflect left, Reflect right, double gL, double gR) const {
    const std::size_t N = u.size();
    for (std::size_t m = 1; m <= kL; ++m) u_all[kL - m] = left == Reflect::odd ? 2 * gL - u[m] : u[m];
    std::copy(u.begin(), u.end(), u_all.begin() + long(kL));
    for (std::size_t m = 1; m <= kR; ++m)
      u_all[kL + N - 1 + m] = right == Reflect::odd ? 2 * gR - u[N - 1 - m] : u[N - 1 - m];
  }
};

// The bar of Eq. 13 marched with the literal sums: bar::run's march (sph::march) and what the
// sweep reads of its bookkeeping (the blow-up tests, the L1 error at the probe), its right-hand
// side the sums above instead of bar::System's operators. Kept in step with bar::run: the summary
// checks that both give the same error. `steps` steps (counted by the caller from t_end and Δt).
bar::Result literal_bar(const bar::Config& cfg, std::size_t steps) {
  const Vec x = cfg.layout.on(0, cfg.L, cfg.n);
  const double h = cfg.h_ratio * bar::spacing(cfg), dt = bar::time_step(cfg);
  const LiteralSums sums(x, h, cfg.kernel, cfg.boundary == bar::Boundary::ghost);
  // Eq. 13: the kick v += a·σ_,x/ρ (σ odd about p(t) at x = 0, even at x = L), the drift
  // σ += a·E v_,x (v even at x = 0, odd about 0 at x = L).
  Vec rate;
  sph::TwoFields F;
  F.kick = [&](double t, const Vec& sigma, double a, Vec& v) {
    sums.dx(sigma, rate, Reflect::odd, Reflect::even, bar::p(cfg, t), 0);
    for (std::size_t I = 0; I < v.size(); ++I) v[I] += a * rate[I] / cfg.rho;
  };
  F.drift = [&](double, const Vec& v, double a, Vec& sigma) {
    sums.dx(v, rate, Reflect::even, Reflect::odd, 0, 0);
    for (std::size_t I = 0; I < sigma.size(); ++I) sigma[I] += a * cfg.E * rate[I];
  };
  F.fix_p = [](double, Vec& v) { v.back() = 0; };                     // Eq. 15
  F.fix_q = [&](double t, Vec& sigma) { sigma[0] = bar::p(cfg, t); };  // Eq. 14

  const std::size_t N = cfg.n;
  Vec v(N, 0), sigma(N, 0);
  sigma[0] = bar::p(cfg, 0);
  bar::Result R;
  R.dt = dt;
  const std::size_t i = std::min(std::size_t(std::upper_bound(x.begin(), x.end(), cfg.probe) - x.begin()), N - 1) - 1;
  const double theta = (cfg.probe - x[i]) / (x[i + 1] - x[i]);
  double err = 0, norm = 0, energy_after_pulse = 0;
  const double limit = cfg.blowup * std::abs(cfg.p0);
  const auto level = [&](std::size_t n, double t, const Vec& v_, const Vec& sigma_) {  // as bar::run's
    double largest = 0, sum = 0;
    for (double s : sigma_) {
      largest = std::max(largest, std::abs(s));
      sum += s;
    }
    bool grown = !(largest <= limit && std::isfinite(sum));
    if (!grown && cfg.integrator == sph::Integrator::euler && t >= cfg.t_pulse) {
      double energy = 0;
      for (std::size_t I = 0; I < N; ++I)
        energy += (x[std::min(I + 1, N - 1)] - x[I == 0 ? 0 : I - 1]) * (cfg.rho * v_[I] * v_[I] + sigma_[I] * sigma_[I] / cfg.E);
      if (energy_after_pulse == 0) energy_after_pulse = energy;
      grown = energy > 1.5 * energy_after_pulse;
    }
    if (grown) {
      R.blew_up = true;
      return false;
    }
    const double s = (1 - theta) * sigma_[i] + theta * sigma_[i + 1], s_exact = bar::sigma_images(cfg, cfg.probe, t);
    err += std::abs(s - s_exact);
    norm += std::abs(s_exact);
    R.steps = n;
    return true;
  };
  sph::march(cfg.integrator, F, 0, dt, steps, v, sigma, level);
  R.l1 = norm > 0 ? err / norm : 0;
  return R;
}

// The rod of Eq. 16 marched with the literal sums to the sweep's one output time as rod::run
// marches (the same Δt: 0.5 × the stable step of the cspm operator, which has the same numbers;
// the last step lands on the time), its right-hand side Eq. 12 above.
rod::Result literal_rod(const rod::Config& cfg) {
  rod::Config c = cfg;
  c.method = "cspm";  // the operator whose spectral radius fixes Δt: the same numbers as the sums
  const bool insulated = cfg.ends == rod::Case::insulated, mirrors = cfg.boundary == rod::Boundary::ghost;
  const Vec x = cfg.layout.on(0, cfg.L, cfg.n);
  const LiteralSums sums(x, cfg.h_ratio * rod::spacing(cfg), cfg.kernel, mirrors);
  // Ṫ = κ T_,xx: T odd about T_hot at a hot end, even at the insulated one; the paper's insulated
  // end (no mirrors) takes its prescribed slope 0 into Eq. 12.
  sph::OneField F;
  F.F = [&](double, const Vec& T, Vec& T_dot) {
    sums.dxx(T, T_dot, Reflect::odd, insulated ? Reflect::even : Reflect::odd, cfg.T_hot, insulated ? 0 : cfg.T_hot,
             cfg.weight, insulated && !mirrors);
    for (double& r : T_dot) r *= cfg.kappa;
    T_dot[0] = 0;
    if (!insulated) T_dot.back() = 0;
  };
  F.fix = [&](double, Vec& T) {
    T[0] = cfg.T_hot;
    if (!insulated) T.back() = cfg.T_hot;
  };
  rod::Result R;
  R.dt = cfg.dt_factor * rod::dt_stable(c);
  Vec T(cfg.n, 0), T_prev;
  F.fix(0, T);
  const double t_out = cfg.times.back(), limit = cfg.blowup * std::abs(cfg.T_hot);
  double t = 0;
  while (t < t_out) {
    double dt = R.dt;
    const bool last = t_out - t <= dt * (1 + 1e-9);
    if (last) {
      dt = t_out - t;
      if (dt != R.dt) T_prev.clear();
    }
    sph::step(cfg.integrator, F, t, dt, T, T_prev);
    t = last ? t_out : t + dt;
    ++R.steps;
    for (double u : T) R.blew_up |= !(std::abs(u) <= limit);
    if (R.blew_up) return R;
  }
  double max_error = 0;
  for (std::size_t I = 0; I < cfg.n; ++I) max_error = std::max(max_error, std::abs(T[I] - rod::T_exact(cfg, x[I], t)));
  R.profiles.push_back({t, T, {}, max_error});
  return R;
}

// ---------------------------------------------------------------------------------------
struct Row {  // one run, one line of the CSV
  std::string scene, layout, method, boundary, integrator;
  std::size_t n = 0;
  double h_ratio = NAN, dt = 0;
  std::size_t steps = 0;
  double wall_s = 0, error = inf;
  bool blew_up = false;
  int repeats = 0;
  double t_end = 0;
  double ns_per_particle_step() const { return steps ? wall_s / (double(n) * double(steps)) * 1e9 : NAN; }
};

// Calls run() up to `repeats` times and returns the last result; wall = the median time.
// A run that blew up or took longer than long_s is not repeated.
template <class Result, class Run>
Result timed(const Run& run, int repeats, double long_s, double& wall, int& done) {
  std::vector<double> t;
  Result R;
  for (int k = 0; k < repeats; ++k) {
    const auto t0 = Clock::now();
    R = run();
    t.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    if (R.blew_up || t[0] > long_s) break;
  }
  std::sort(t.begin(), t.end());
  const std::size_t m = t.size();
  wall = m % 2 ? t[m / 2] : (t[m / 2 - 1] + t[m / 2]) / 2;
  done = int(m);
  return R;
}

const char* name(sph::Integrator i) {
  static const char* const names[] = {"euler", "symplectic", "leapfrog", "heun"};  // sph::Integrator's order
  return names[int(i)];
}

// A word list of a flag, by the programs' one rule (ex::Cli::list_items: no empty item, each once).
std::vector<std::string> split(const ex::Cli& cli, const std::string& flag, const std::string& s) {
  std::vector<std::string> items;
  if (!ex::Cli::list_items(s, items))
    cli.error(flag + " expects a comma-separated list without empty items, got '" + s + "'");
  return items;
}

std::vector<std::size_t> sizes(const ex::Cli& cli, const std::string& flag, const std::vector<double>& v) {
  std::vector<std::size_t> n;
  for (double x : v) {
    if (x != std::floor(x)) cli.error(flag + " expects whole numbers of particles, got " + ex::fmt(x));
    n.push_back(std::size_t(x));
  }
  return n;
}

// heun only for one field (the rod).
std::vector<sph::Integrator> integrators(const ex::Cli& cli, const std::string& flag, const std::string& list,
                                         bool one_field) {
  std::vector<sph::Integrator> out;
  for (const std::string& s : split(cli, flag, list)) {
    if (s == "euler") out.push_back(sph::Integrator::euler);
    else if (s == "symplectic") out.push_back(sph::Integrator::symplectic);
    else if (s == "leapfrog") out.push_back(sph::Integrator::leapfrog);
    else if (s == "heun" && one_field) out.push_back(sph::Integrator::heun);
    else cli.error(flag + " expects a comma-separated list of euler, symplectic, leapfrog" +
                   (one_field ? ", heun" : "") + ", got '" + s + "'");
  }
  if (out.empty()) cli.error(flag + " needs at least one integrator");
  return out;
}

// ---------------------------------------------------------------------------------------
// 1. Parameters (the scenes' own data — E, ρ, L, κ, the pulse — are in bar::Config and rod::Config).
struct Options {
  std::string scene = "both";                                        // bar | rod | both
  std::string layout_list = "uniform,graded,jitter0.2,jitter0.45";   // where the particles sit
  long seed = 1;                                                     // seed of the jittered layouts
  std::vector<double> bar_n = {51, 101, 201, 401, 801, 1601, 3201};  // particles [-]
  std::vector<double> rod_n = {11, 21, 51, 101, 201, 401};           // particles [-]
  std::vector<double> hs = {1, 1.2, 1.5};                            // smoothing lengths h/Δx [-]
  double bar_t_end = 40e-6;                                          // bar: end of the window [s]
  double rod_t = 5e-4;                                               // rod: time of the error [s]
  std::string rod_case = "both-hot";                                 // rod: Fig. 5a or 5b
  std::string boundary_list = "ghost";                               // ghost and/or paper
  std::string bar_integrator_list = "leapfrog", rod_integrator_list = "euler,heun";
  long literal_max_bar = 201, literal_max_rod = 101;                 // literal only up to these n
  long repeats = 3;                                                  // timings per run (median)
  double long_s = 0.3;                                               // runs longer than this [s]: timed once
  std::vector<double> bar_targets;                                   // relative L1 errors [-]; default by pulse
  std::vector<double> rod_targets = {1e-4, 1e-5};                    // max |T − T_exact| [K]
  std::string pulse = "square";                                      // bar: p(t), the paper's or smooth
  bool quick = false, show_progress = false;
  std::string output = "out/tradeoff.csv";
  ex::EstimateFlags est;  // --kernel
  // What the lists name (lists() below), and the methods of each scene.
  std::vector<std::size_t> bar_sizes, rod_sizes;
  std::vector<ex::NamedLayout> layouts;
  std::vector<sph::Integrator> bar_ints, rod_ints;
  std::vector<std::string> boundaries, bar_methods, rod_methods;
  sph::Kernel kernel{};
  std::string rod_scene;  // the CSV's scene of the rod: rod, or rod-insulated
};

// The flags into opt; the Cli returned refuses, in lists() below, what a list names wrongly.
ex::Cli parse(Options& opt, int argc, char** argv) {
  ex::Cli cli("tradeoff",
              "Work-precision study of the bar (Fig. 4) and the rod (Fig. 5): error against wall time for\n"
              "each layout and method (cspm, the other methods of the scene, literal O(N^2) sums), over n and h/dx.\n"
              "Usage: tradeoff [options]");
  cli.choice("--scene", opt.scene, {"bar", "rod", "both"}, "which scene(s) to sweep");
  cli.text("--layouts", opt.layout_list, "LIST", "layouts: comma-separated uniform, graded, jitterJ (0 < J < 0.5)");
  cli.integer("--seed", opt.seed, 0, 2147483647, "seed of the jittered layouts (the same seed gives the same layout)");
  opt.est.add(cli, false);  // --kernel only: the layouts are a list here
  cli.reals("--bar-n", opt.bar_n, 3, 1e7, "bar: particle counts");
  cli.reals("--rod-n", opt.rod_n, 3, 1e7, "rod: particle counts");
  cli.reals("--h-ratios", opt.hs, 0.5, 10, "smoothing lengths h / dx (every method but fd)");
  cli.real("--bar-t-end", opt.bar_t_end, 0, 1, "bar: end of the run and of the L1 window [s]", true);
  cli.real("--rod-t", opt.rod_t, 0, 1e3, "rod: the time at which the largest error is taken [s]", true);
  cli.choice("--pulse", opt.pulse, {"square", "smooth"},
             "bar: p(t) = p0 (the paper's) or p0 sin^2(pi t/T) on 0 <= t < T (the targets default to 0.15,0.08 or 1e-2,1e-3)");
  cli.choice("--rod-case", opt.rod_case, {"both-hot", "insulated"}, "rod: Fig. 5a (both ends hot) or 5b (x = L insulated)");
  cli.text("--boundaries", opt.boundary_list, "LIST", "ends: comma-separated ghost (mirror particles), paper (one-sided)");
  cli.text("--bar-integrators", opt.bar_integrator_list, "LIST", "bar: comma-separated euler, symplectic, leapfrog");
  cli.text("--rod-integrators", opt.rod_integrator_list, "LIST",
           "rod: comma-separated euler, symplectic (forward Euler too, for one field), leapfrog, heun "
           "(second order in time, two rates a step)");
  cli.integer("--literal-max-bar", opt.literal_max_bar, 0, 10000000, "bar: run literal only for n up to this");
  cli.integer("--literal-max-rod", opt.literal_max_rod, 0, 10000000, "rod: run literal only for n up to this");
  cli.integer("--repeats", opt.repeats, 1, 1000, "timings per run; the median is kept");
  cli.real("--long", opt.long_s, 0, 1e6, "a run longer than this [s] is timed once");
  cli.reals("--bar-targets", opt.bar_targets, 0, 1e6, "bar: target errors of the summary (default 0.15,0.08, with --quick 0.3,0.15; smooth pulse: 0.01,0.001, with --quick 0.1,0.03)", true);
  cli.reals("--rod-targets", opt.rod_targets, 0, 1e6, "rod: target errors of the summary", true);
  cli.flag("--quick", opt.quick, "a small sweep of a few seconds (n <= 101 bar, <= 41 rod; one timing each); "
           "other flags still apply on top of it");
  cli.flag("--progress", opt.show_progress, "show progress on standard error (shown anyway on a terminal for long runs)");
  cli.text("--output", opt.output, "FILE", "CSV file to write, - for standard output", "-o");
  // --quick changes the defaults, so it is read first and the other flags apply on top of it.
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--quick") {
      opt.bar_n = {51, 101};
      opt.rod_n = {11, 21, 41};
      opt.hs = {1, 1.5};
      opt.literal_max_bar = 51;
      opt.literal_max_rod = 21;
      opt.repeats = 1;
    }
  cli.parse(argc, argv);
  // (--quick's n ≤ 101 reach neither pulse's targets: its own pairs show a ranking)
  if (opt.bar_targets.empty())
    opt.bar_targets = opt.pulse == "smooth" ? (opt.quick ? std::vector<double>{0.1, 0.03} : std::vector<double>{1e-2, 1e-3})
                                            : (opt.quick ? std::vector<double>{0.3, 0.15} : std::vector<double>{0.15, 0.08});
  return cli;
}

// The lists of the flags, each checked (refused by cli), and the methods of each scene.
void lists(const ex::Cli& cli, Options& opt) {
  opt.bar_sizes = sizes(cli, "--bar-n", opt.bar_n);
  opt.rod_sizes = sizes(cli, "--rod-n", opt.rod_n);
  opt.layouts = ex::layouts(cli, opt.layout_list, unsigned(opt.seed));
  opt.bar_ints = integrators(cli, "--bar-integrators", opt.bar_integrator_list, false);
  opt.rod_ints = integrators(cli, "--rod-integrators", opt.rod_integrator_list, true);
  opt.boundaries = split(cli, "--boundaries", opt.boundary_list);
  for (const std::string& b : opt.boundaries)
    if (b != "ghost" && b != "paper") cli.error("--boundaries expects a comma-separated list of ghost, paper, got '" + b + "'");
  if (opt.boundaries.empty()) cli.error("--boundaries needs at least one boundary");
  opt.kernel = opt.est.K();
  opt.rod_scene = opt.rod_case == "both-hot" ? "rod" : "rod-insulated";
  // The methods of each scene: the scene's own, then literal (the paper's sums, timed).
  // The bar also runs the sharp-front remedies (docs/findings.md, finding 9): riemann (its own
  // one-pass steps and ends: once, whatever --bar-integrators and --boundaries say), and
  // cspm and sbp with the artificial viscosity at their best α for L1 on the square pulse
  // (0.5 and 0.25 on the uniform layout: ./examples/fronts).
  opt.bar_methods = methods::dx_names();
  opt.bar_methods.insert(opt.bar_methods.end(), {"riemann", "cspm+v0.5", "sbp+v0.25", "literal"});
  opt.rod_methods = {"cspm", "fd", "sbp", "sbp2", "literal"};
}

// The h/Δx of a method's runs (the banner): none for fd and riemann; sbp2 its own and those above.
std::vector<double> h_ratios(const std::string& method, const std::vector<double>& hs, const sph::Kernel& kernel) {
  if (method == "fd" || method == "riemann") return std::vector<double>{NAN};
  if (method != "sbp2") return hs;
  std::vector<double> own = {methods::sbp2_h_ratio(kernel)};
  for (double h : hs)
    if (h > own[0]) own.push_back(h);
  return own;
}

// 2. The grid: every scene × layout × n × boundary × integrator × method × h/Δx (fd: no h),
//    planned before any run so that its work can be estimated and checked first.
struct Job {
  Row row;
  bar::Config bar_cfg;  // scene bar
  rod::Config rod_cfg;  // scene rod
  std::size_t steps = 0;  // the bar's: floor(t_end/Δt) (ex::step_count), what the run takes
  double units = 0;       // its cost in particle-steps (literal: n per particle-step, its sums over all J)
};

void plan_bar(const Options& opt, std::vector<Job>& jobs) {
  for (std::size_t n : opt.bar_sizes)
    for (const ex::NamedLayout& L : opt.layouts)
      for (const std::string& boundary : opt.boundaries)
        for (sph::Integrator integrator : opt.bar_ints)
          for (const std::string& method : opt.bar_methods) {
            if (method == "literal" && long(n) > opt.literal_max_bar) continue;
            if (method == "riemann" && (integrator != opt.bar_ints[0] || boundary != opt.boundaries[0])) continue;
            for (double h : h_ratios(method, opt.hs, opt.kernel)) {
              Job j;
              bar::Config& cfg = j.bar_cfg;
              cfg.n = n;
              cfg.t_end = opt.bar_t_end;
              cfg.modes = 0;
              cfg.integrator = integrator;
              cfg.pulse = opt.pulse == "smooth" ? bar::Pulse::smooth : bar::Pulse::square;
              cfg.layout = L.layout;
              cfg.kernel = opt.kernel;
              if (method != "fd" && method != "riemann") cfg.h_ratio = h;
              cfg.boundary = boundary == "paper" ? bar::Boundary::paper : bar::Boundary::ghost;
              cfg.method = method == "literal" ? "cspm" : method.substr(0, method.find('+'));
              if (method.find("+v") != std::string::npos) cfg.viscosity = std::stod(method.substr(method.find("+v") + 2));
              const bool riemann = method == "riemann";
              j.row = Row{"bar", L.name, method, riemann ? "riemann" : boundary, riemann ? "muscl-hancock" : name(integrator), n, h};
              j.row.t_end = cfg.t_end;
              j.steps = ex::step_count(cfg.t_end, bar::time_step(cfg), "--bar-t-end / --bar-n");
              j.units = double(n) * double(j.steps) * (method == "literal" ? double(n) : riemann ? 3 : 1);
              jobs.push_back(j);
            }
          }
}

void plan_rod(const Options& opt, std::vector<Job>& jobs) {
  for (std::size_t n : opt.rod_sizes)
    for (const ex::NamedLayout& L : opt.layouts)
      for (const std::string& boundary : opt.boundaries)
        for (sph::Integrator integrator : opt.rod_ints)
          for (const std::string& method : opt.rod_methods) {
            if (method == "literal" && long(n) > opt.literal_max_rod) continue;
            for (double h : h_ratios(method, opt.hs, opt.kernel)) {
              Job j;
              rod::Config& cfg = j.rod_cfg;
              cfg.n = n;
              cfg.times = {opt.rod_t};
              cfg.integrator = integrator;
              cfg.layout = L.layout;
              cfg.kernel = opt.kernel;
              cfg.ends = opt.rod_case == "both-hot" ? rod::Case::both_hot : rod::Case::insulated;
              if (method != "fd") cfg.h_ratio = h;
              cfg.boundary = boundary == "paper" ? rod::Boundary::paper : rod::Boundary::ghost;
              cfg.method = method == "literal" ? "cspm" : method;
              j.row = Row{opt.rod_scene, L.name, method, boundary, name(integrator), n, h};
              j.row.t_end = opt.rod_t;
              jobs.push_back(j);
            }
          }
}

// 3. The work, before any run. Memory first (the largest n of each scene: the operators being
//    built and folded, the state, the history at the probe), so that the rod's step counts
//    below, which build its operators, are only counted when they fit. Fills in the rod's units.
void check_work(std::vector<Job>& jobs, const Options& opt) {
  double memory = 0;
  std::size_t bar_max = 0, rod_max = 0;
  for (const Job& j : jobs) (j.row.scene == "bar" ? bar_max : rod_max) = std::max(j.row.scene == "bar" ? bar_max : rod_max, j.row.n);
  for (const Job& j : jobs) {
    const bool is_bar = j.row.scene == "bar";
    const std::size_t n = j.row.n;
    if (n != (is_bar ? bar_max : rod_max)) continue;
    const double N = double(n), h = std::isnan(j.row.h_ratio) ? 1 : j.row.h_ratio;
    const double W = double(ex::band_width(is_bar ? j.bar_cfg.layout : j.rod_cfg.layout, n, h, opt.kernel));
    memory = std::max(memory, 6 * ex::operator_bytes(N, W) + 200 * N + 24 * double(j.steps));
  }
  ex::Work work(0, double(jobs.size()), 15, memory);
  work.check("tradeoff", opt.output);
  // The rod's steps: to rod_t at Δt = dt_factor × 2/(the Gershgorin bound of κ D2), a lower bound
  // of the stable step (an upper bound of the steps), plus the power iteration that fixes Δt
  // (500 products with κ D2). Then every run at ~10 ns a unit, timed --repeats times unless
  // its estimate is above --long.
  for (Job& j : jobs) {
    if (j.row.scene != "bar") {
      const rod::System S(j.rod_cfg);
      const double dt = j.rod_cfg.dt_factor * rod::dt_safe(S);
      const double steps = opt.rod_t >= dt ? double(ex::step_count(opt.rod_t, dt, "--rod-t / --rod-n")) + 1 : 1;
      const double rates = j.rod_cfg.integrator == sph::Integrator::heun ? 2 : 1;  // rate evaluations a step
      j.units = double(j.row.n) * (rates * steps * (j.row.method == "literal" ? double(j.row.n) : 1) + 500);
    }
    work.particle_steps += j.units * (j.units * work.ns * 1e-9 > opt.long_s ? 1 : double(opt.repeats));
  }
  work.noting("the bar's runs that grow stop early").check("tradeoff", opt.output);
}

// 4. One run of the grid, timed: the bar (Eq. 13 marched to t_end, the L1 error of σ at the
//    probe) or the rod (Eq. 16 marched to rod_t, the largest error there).
Row run_job(const Job& j, long repeats, double long_s) {
  Row r = j.row;
  if (r.scene == "bar") {
    const bar::Config& cfg = j.bar_cfg;
    const bar::Result R = timed<bar::Result>(
        [&] {
          if (r.method == "literal") return literal_bar(cfg, j.steps);
          const bar::System S(cfg);  // built inside the timing: a user pays for it
          return bar::run(S, j.steps);
        },
        int(repeats), long_s, r.wall_s, r.repeats);
    r.dt = R.dt;
    r.steps = R.steps;
    r.blew_up = R.blew_up;
    r.error = R.blew_up ? inf : R.l1;
  } else {
    const rod::Config& cfg = j.rod_cfg;
    const rod::Result R = timed<rod::Result>(
        [&] { return r.method == "literal" ? literal_rod(cfg) : rod::run(cfg); }, int(repeats), long_s, r.wall_s,
        r.repeats);
    r.dt = R.dt;
    r.steps = R.steps;
    r.blew_up = R.blew_up || R.profiles.empty();
    r.error = r.blew_up ? inf : R.profiles.back().max_error;
  }
  return r;
}

// Every run of the grid, in order; seconds: the wall time of the sweep.
std::vector<Row> run_sweep(const std::vector<Job>& jobs, const Options& opt, double& seconds) {
  std::vector<Row> rows;
  const auto t_sweep = Clock::now();
  // Progress by the work done (the runs' estimated units), not by the count of runs: the runs
  // differ in cost by orders of magnitude, and counting them said "0.5 s left" for minutes.
  double total_units = 0, done_units = 0;
  for (const Job& j : jobs) total_units += j.units;
  ex::Progress shown(total_units, opt.show_progress);
  for (const Job& j : jobs) {
    rows.push_back(run_job(j, opt.repeats, opt.long_s));
    shown.tick(done_units += j.units);
  }
  seconds = std::chrono::duration<double>(Clock::now() - t_sweep).count();
  return rows;
}

// 5. One row per run; the file moved into place, its path returned ("-": standard output).
std::string write_csv(ex::Output& out, const std::vector<Row>& rows) {
  out.line("scene,layout,method,boundary,integrator,n,h_ratio,dt,steps,wall_s,ns_per_particle_step,error,blew_up,"
           "repeats,t_end");
  for (const Row& r : rows)
    out.row({double(r.n), r.h_ratio, r.dt, double(r.steps), r.wall_s, r.ns_per_particle_step(), r.error,
             double(r.blew_up), double(r.repeats), r.t_end},
            r.scene + "," + r.layout + "," + r.method + "," + r.boundary + "," + r.integrator);
  return out.commit();
}

// 6. Summary. One line of a layout's table: the method's cheapest run reaching each target (best:
//    the cheapest of all methods so far), and the n at which its runs grew.
void print_method(std::FILE* o, const std::vector<Row>& rows, const std::string& sc, const std::string& layout,
                  const std::string& m, const std::vector<double>& targets, std::vector<const Row*>& best) {
  std::vector<const Row*> cheapest(targets.size(), nullptr);  // the least wall time reaching each target
  double smallest = inf;  // its smallest finite error, shown where a target is not reached
  std::vector<std::size_t> grew;
  std::size_t blown = 0, runs = 0;
  for (const Row& r : rows)
    if (r.scene == sc && r.layout == layout && r.method == m) {
      ++runs;
      blown += r.blew_up;
      if (r.blew_up) {
        if (std::find(grew.begin(), grew.end(), r.n) == grew.end()) grew.push_back(r.n);
        continue;
      }
      smallest = std::min(smallest, r.error);
      for (std::size_t k = 0; k < targets.size(); ++k)
        if (r.error <= targets[k] && (!cheapest[k] || r.wall_s < cheapest[k]->wall_s)) cheapest[k] = &r;
    }
  std::fprintf(o, "    %-9s", m.c_str());
  for (std::size_t k = 0; k < targets.size(); ++k) {
    if (const Row* c = cheapest[k]) {
      if (!best[k] || c->wall_s < best[k]->wall_s) best[k] = c;
      std::fprintf(o, " | %18s %5zu %4s %9.3g %8.3g", "", c->n, std::isnan(c->h_ratio) ? "-" : ex::fmt(c->h_ratio, 3).c_str(),
                   c->wall_s, c->error);
    } else {
      std::fprintf(o, " | %18s %5s %4s %9s %8.3g", "", "-", "", "", smallest);
    }
  }
  std::string g;
  for (std::size_t n : grew) g += (g.empty() ? "n = " : ", ") + std::to_string(n);
  std::fprintf(o, " | %s (%zu/%zu)\n", g.empty() ? "none" : g.c_str(), blown, runs);
}

// The table of a scene, per layout: a line per method, then the cheapest method at each target.
void print_table(std::FILE* o, const std::vector<Row>& rows, const std::vector<ex::NamedLayout>& layouts,
                 const std::string& sc, const std::vector<std::string>& ms, const std::vector<double>& targets,
                 const char* what) {
  if (std::none_of(rows.begin(), rows.end(), [&](const Row& r) { return r.scene == sc; })) return;
  std::fprintf(o, "\n%s: %s\n  per target: the cheapest run of each method reaching it (n, h/dx, wall time, error);"
               " '-': not reached (its\n  smallest finite error); grew: the n at which runs of the method blew up "
               "(stopped at the first sign of growth)\n", sc.c_str(), what);
  for (const ex::NamedLayout& L : layouts) {
    std::fprintf(o, "  layout %s\n    %-9s", L.name.c_str(), "method");
    for (double target : targets) std::fprintf(o, " | error <= %-9g %5s %4s %9s %8s", target, "n", "h/dx", "wall [s]", "error");
    std::fprintf(o, " | grew (runs that blew up / runs)\n");
    std::vector<const Row*> best(targets.size(), nullptr);
    for (const std::string& m : ms) print_method(o, rows, sc, L.name, m, targets, best);
    std::fprintf(o, "    cheapest:");
    for (std::size_t k = 0; k < targets.size(); ++k)
      std::fprintf(o, "%s error <= %g: %s", k ? ";" : "", targets[k],
                   best[k] ? (best[k]->method + " at n = " + std::to_string(best[k]->n) +
                              (std::isnan(best[k]->h_ratio) ? "" : ", h/dx = " + ex::fmt(best[k]->h_ratio, 3)))
                                 .c_str()
                           : "none of the methods");
    std::fprintf(o, "\n");
  }
}

// Over the pairs (a, b) of runs that did not grow, of one scene, layout, boundary, integrator
// and n, for which match(a, b) holds: how many, and the largest |a.error − b.error|, that over
// b.error, and a's wall time over b's.
struct Agreement {
  std::size_t pairs = 0;
  double abs = 0, rel = 0, slower = 0;
};
template <class Match>
Agreement agreement(const std::vector<Row>& rows, const Match& match) {
  Agreement g;
  for (const Row& a : rows)
    for (const Row& b : rows)
      if (match(a, b) && a.scene == b.scene && a.layout == b.layout && a.boundary == b.boundary &&
          a.integrator == b.integrator && a.n == b.n && !a.blew_up && !b.blew_up) {
        ++g.pairs;
        g.abs = std::max(g.abs, std::abs(a.error - b.error));
        g.rel = std::max(g.rel, std::abs(a.error - b.error) / b.error);
        g.slower = std::max(g.slower, a.wall_s / b.wall_s);
      }
  return g;
}

// literal and cspm compute the same sums: their errors agree to round-off, and literal's cost
// per particle-step grows with n.
void check_literal(std::FILE* o, const std::vector<Row>& rows) {
  const Agreement g = agreement(rows, [](const Row& l, const Row& c) {
    return l.method == "literal" && c.method == "cspm" && c.h_ratio == l.h_ratio;
  });
  if (g.pairs)
    std::fprintf(o, "\nliteral vs cspm over %zu matching runs: largest relative difference of the error %.2g "
                 "(round-off, grown over the steps); literal up to %.0fx slower\n", g.pairs, g.rel, g.slower);
}

// At h = Δx on the uniform layout the CSPM rows are the central differences: cspm reproduces fd.
// (The error is a difference of nearby numbers: on the rod at n = 401 it is 1e-6 of T, so a
// round-off of 1e-13 in T after 10⁵ steps shows as 1e-7 of it; hence the absolute figure too.)
void check_cspm_is_fd(std::FILE* o, const std::vector<Row>& rows, const sph::Kernel& kernel) {
  const Agreement g = agreement(rows, [](const Row& c, const Row& f) {
    return c.method == "cspm" && c.h_ratio == 1 && f.method == "fd" && f.boundary == "ghost" && f.layout == "uniform";
  });
  if (g.pairs && kernel.support == 2)
    std::fprintf(o, "cspm at h/dx = 1 vs fd, uniform layout, ghost ends, over %zu matching runs: the errors differ by "
                 "at most %.2g (%.2g of the error): the same scheme\n", g.pairs, g.abs, g.rel);
}

// Per scene and layout: each method's cheapest run reaching each target, the n at which its runs
// grew, and the cheapest method; then the checks (literal = cspm; at h = Δx on the uniform layout
// cspm = fd).
void summary(std::FILE* o, const std::vector<Row>& rows, const Options& opt, double sweep_s, const std::string& path) {
  std::fprintf(o, "tradeoff: %zu runs in %.1f s (median of up to %ld timings each; runs over %g s timed once); "
               "%s kernel, %s ends (sbp, sbp2: their own)\n", rows.size(), sweep_s, opt.repeats, opt.long_s,
               opt.kernel.name, opt.boundary_list.c_str());
  char bar_what[200], rod_what[160];
  std::snprintf(bar_what, sizeof bar_what, "relative L1 error of sigma at mid-bar over [0, %g us] (this sweep's window, "
                "not Fig. 4's 150 us), %s pulse, %s", opt.bar_t_end * 1e6, opt.pulse.c_str(), opt.bar_integrator_list.c_str());
  std::snprintf(rod_what, sizeof rod_what, "max |T - T_exact| at t = %g s (%s), %s", opt.rod_t, opt.rod_case.c_str(),
                opt.rod_integrator_list.c_str());
  print_table(o, rows, opt.layouts, "bar", opt.bar_methods, opt.bar_targets, bar_what);
  print_table(o, rows, opt.layouts, opt.rod_scene, opt.rod_methods, opt.rod_targets, rod_what);
  check_literal(o, rows);
  check_cspm_is_fd(o, rows, opt.kernel);
  if (path != "-") std::fprintf(o, "wrote %s\n", path.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  return ex::run("tradeoff", [&] {
    // 1. Parameters: the flags, then (once the output is open: a path that cannot be written
    //    fails before anything else) the lists they name.
    Options opt;
    const ex::Cli cli = parse(opt, argc, argv);
    ex::Output out(opt.output);
    lists(cli, opt);
    // 2. The grid, planned before any run: the bar's runs, then the rod's.
    std::vector<Job> jobs;
    if (opt.scene != "rod") plan_bar(opt, jobs);
    if (opt.scene != "bar") plan_rod(opt, jobs);
    // 3. Its work, estimated and checked before the first run.
    check_work(jobs, opt);
    // 4. Every run, timed.
    double sweep_s = 0;
    const std::vector<Row> rows = run_sweep(jobs, opt, sweep_s);
    // 5. Write: one row per run.
    const std::string path = write_csv(out, rows);
    // 6. Summary: the per-layout tables and the checks.
    summary(out.report(), rows, opt, sweep_s, path);
  }, "--h-ratios");
}
