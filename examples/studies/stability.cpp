// stability — when the two dynamic scenes of Sec. 5 stay bounded. Two studies, one program;
// docs/stability.md explains both and how to read them.
//
// 1. Limits (the default): the largest stable time step of the bar and the rod, predicted from
//    the assembled operator and measured on the real run, side by side for h/Δx from 1 to 2
//    (fig4_stress_wave and fig5_heat take their limit from the prediction):
//      bar (Eq. 13 with Eq. 10, examples/scenes/bar.hpp): symplectic Euler and leapfrog are bounded
//        while Δt·ω_max ≤ 2, predicted c·Δt/Δx = bar::stable_cfl = 2c/(ω_max Δx); forward Euler
//        never (predicted 0), nor the paper's one-sided ends for h/Δx > 1, whose max Re λ > 0 (the
//        last column, per transit L/c) is a growth no Δt removes (predicted 0);
//      rod (Eq. 16 with Eq. 12, |∂w/∂x| weight, examples/scenes/rod.hpp): forward Euler is stable
//        while Δt·ρ(κ D2) ≤ 2, predicted κ·Δt/Δx² = 2κ/(ρ Δx²) (rod::dt_stable; 1/2 at h = Δx).
//    Measured: the largest Δt whose run from the scene's own initial state stays bounded —
//    |σ| ≤ 10|p0| (bar::run's test) for --transits times L/c, |T| ≤ 10 (rod::run's) to --t-end —
//    by bisection to the relative tolerance --tol. The rod runs Fig. 5b (insulated at x = L) by
//    default: with both ends hot the modes odd about mid-rod start from round-off only. A row
//    predicted 0 is run once at a tenth of the mirror-particle limit, the smallest Δt tried:
//    measured 0 when that run grows (column steps: the step where it grew).
//    What to read (ratio = predicted/measured; column converged repeats the prediction with 50
//    times the iterations): power iteration approaches ρ from below, so ratio comes out slightly
//    above 1; the rod's measured limit lies a little above the true one, the bar's a little below
//    (docs/stability.md, "Measuring the limit", says why).
//
// 2. The map (--map): the bar's largest growth rate max Re λ, in units c/L (growth per transit),
//    against the disorder of the layout (--jitter, --seeds) and h/Δx, for every derivative method
//    of methods::dx_names() and both ends (paper, ghost; sbp and sbp2 once, own: they close their
//    ends themselves), plus the graded layout: with mirrors on
//    a uniform layout every λ is imaginary (summation by parts, bar.hpp), and a positive max Re λ
//    elsewhere is a growth no Δt removes.
//    Measured (docs/stability.md, "The stability map"): from every eigenvalue of the 2n × 2n
//    operator (bar::max_growth_rate_exact, up to n = bar::max_exact_n), or with --rates power by
//    power iteration on leapfrog's step over --transits L/c (bar::max_growth_rate). What cspm with
//    mirrors shows on the uniform layout, zero in theory, is the noise floor; a row above 10 times
//    it is marked '+', growth, or with power iteration '?' when a run 4 × as long did not confirm it.
//    What to look at: cspm with mirrors, at the floor at jitter 0, and the jitter at which it
//    leaves it for each h/Δx; fd (three-point differences: h enters only through the mirror
//    count) against cspm; the paper's ends, positive already at jitter 0 for h/Δx > 1; the graded
//    layout. The jitter-0 layout does not depend on the seed: it is computed once (seed empty in
//    the CSV). The rows run on every core; the numbers do not depend on how many.
//
// Build and run:   make examples/stability && ./examples/stability
// Sample runs:     ./examples/stability --scene bar --h-ratios 1.2,1.5 -o -
//                  ./examples/stability --scene rod --case both-hot      (the odd modes unexcited)
//                  ./examples/stability --h-ratios 1.2,2 --n 21 --tol 1e-3 --transits 10 --t-end 0.01
//                  ./examples/stability --map                            (out/stability_map.csv)
//                  ./examples/stability --map --n 201 --h-ratios 1.2,1.5 --jitter 0,0.1,0.2,0.3,0.45
//                  ./examples/stability --map --rates power --n 41 --transits 10 --h-ratios 1.5 --jitter 0,0.3 --seeds 1
// Writes CSV:      limits (out/stability.csv): scene,integrator,boundary,unit,h_ratio,n,predicted,
//                  converged,measured,ratio,steps,max_re_per_transit,failed (one row per scene,
//                  integrator, boundary and h/dx; the limits in the row's unit: c*dt/dx for the bar,
//                  kappa*dt/dx^2 for the rod; max_re_per_transit = max Re λ · L/c, nan for the rod)
//                  map (out/stability_map.csv): scene,method,boundary,layout,jitter,seed,h_ratio,n,
//                  max_growth_rate,failed (max Re λ · L/c; layout uniform|jittered|graded; one row per
//                  method, boundary (paper|ghost|own), h/dx and layout: uniform once, jittered once per seed, graded
//                  once, those two with seed empty)
//                  failed, in both: empty, or why the row's eigenvalues are nan (the QR iteration
//                  did not converge on its operator: the row is nan, the summary names it, and the
//                  run goes on, exit status 0; in the map, "n/a: ..." where sbp2 refused the layout)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "examples/scenes/bar.hpp"
#include "examples/studies/growth.hpp"
#include "examples/support/cli.hpp"
#include "examples/support/output.hpp"
#include "examples/support/band_width.hpp"
#include "examples/support/estimate.hpp"
#include "examples/support/parallel.hpp"
#include "examples/operators/layout.hpp"
#include "examples/operators/spectral.hpp"
#include "examples/operators/by_name.hpp"
#include "examples/scenes/rod.hpp"
#include "sph.hpp"

namespace {

// ---------------------------------------------------------------------------------------
// The command line.

// The run as the flags ask for it (an empty list or 0: the study's default, set by defaults()).
struct Options {
  bool map_mode = false;               // the growth-rate map instead of the limits
  std::string scene = "both";          // limits: bar | rod | both
  std::vector<double> h_ratios;        // h/Δx [-]; limits: 1, 1.1, ..., 2; map: 1, 1.2, 1.5, 2
  long n = 0;                          // particles on [0, L]; 0: 101 for the bar, 41 for the rod; map: 101
  double transits = 0;                 // how long to watch [L/c]; 0: 20 (limits), 40 (map)
  double t_end = 0.1;                  // limits: how long a rod run must stay bounded [s] (L²/κ = 0.01 s)
  double tol = 1e-4;                   // limits: bisection stops when (hi − lo) ≤ tol·lo [-]
  std::string ends = "insulated";      // limits: the rod's case, insulated (Fig. 5b) | both-hot (Fig. 5a)
  std::string rates = "qr";            // map: every eigenvalue (bar::max_growth_rate_exact) | power iteration
  std::vector<double> jitters;         // map: jitter [mean spacings]; default 0, 0.1, 0.2, 0.3, 0.45
  std::vector<double> seed_flags;      // map: --seeds as given
  std::vector<unsigned> seeds;         // map: seeds of the jittered layouts, each once; default 1, 2, 3
  std::string output;                  // "": out/stability.csv, map: out/stability_map.csv
  bool progress = false;
  ex::EstimateFlags est;               // --kernel: est.K()
  bool exact() const { return rates == "qr"; }
};

ex::Cli command_line(Options& o) {
  ex::Cli cli("stability",
              "When the bar (Eq. 13) and the rod (Eq. 16) stay bounded. By default the largest stable dt,\n"
              "predicted from the spectral radius of the assembled operator and the integrator's stability\n"
              "region, measured by bisection on the run (out/stability.csv). With --map the bar's largest growth\n"
              "rate max Re lambda (per transit L/c) against jitter, h/dx, method and ends (out/stability_map.csv).\n"
              "Usage: stability [--map] [options]");
  cli.flag("--map", o.map_mode, "the growth-rate map of the bar instead of the stable-dt limits");
  cli.reals("--h-ratios", o.h_ratios, 0.5, 10,
            "smoothing lengths h/dx (default 1,1.1,...,2; --map: 1,1.2,1.5,2)", true);
  cli.integer("--n", o.n, 0, 1000000, "particles on [0, L], at least 3; 0: 101 for the bar, 41 for the rod (--map: 101)");
  cli.real("--transits", o.transits, 0, 1000,
           "how long to watch [L/c]; 0: 20 (limits: a bar run must stay bounded this long), 40 (--map --rates power: "
           "the power iteration's length; it resolves rates above about (3 + ln 2n)/transits)");
  cli.choice("--rates", o.rates, {"qr", "power"},
             "--map: max Re lambda from every eigenvalue of the operator (qr: exact to round-off, n <= 600) or by "
             "power iteration on leapfrog's step over --transits (power: any n, misses slow growth)");
  o.est.add(cli, false);
  cli.choice("--scene", o.scene, {"bar", "rod", "both"}, "limits: the stress wave, the heated rod, or both");
  cli.real("--t-end", o.t_end, 0, 10, "limits: a rod run counts as stable if bounded up to this time [s]", true);
  cli.real("--tol", o.tol, 1e-12, 0.1, "limits: relative tolerance of the bisection (from 1e-12: about log2(0.2/tol) runs)");
  cli.choice("--case", o.ends, {"both-hot", "insulated"}, "limits: rod with T = 1 at both ends, or T(0) = 1, T_x(L) = 0");
  cli.reals("--jitter", o.jitters, 0, 0.5,
            "--map: jitters, each interior particle moved by up to +-X mean spacings; 0: the uniform layout, "
            "computed once (default 0,0.1,0.2,0.3,0.45)", false, true);
  cli.reals("--seeds", o.seed_flags, 0, 2147483647, "--map: seeds of each jitter > 0 (default 1,2,3)");
  cli.flag("--progress", o.progress, "show progress on standard error (shown anyway on a terminal for long runs)");
  cli.text("--output", o.output, "FILE",
           "CSV file to write, - for standard output (default out/stability.csv; --map: out/stability_map.csv)", "-o");
  return cli;
}

// Refuses n = 1 or 2, a flag of the other study or of the other scene (it would be ignored), a
// jitter of 0.5 and a seed that is not an integer; the seeds into seeds, each once.
void check_flags(Options& o, const ex::Cli& cli, int argc, char** argv) {
  if (o.n == 1 || o.n == 2) cli.error("--n expects 0 or an integer from 3 to 1000000, got '" + std::to_string(o.n) + "'");
  for (const char* flag : o.map_mode ? std::vector<const char*>{"--scene", "--t-end", "--tol", "--case"}
                                     : std::vector<const char*>{"--jitter", "--seeds", "--rates"})
    if (ex::given(argc, argv, flag))
      cli.error(std::string(flag) + (o.map_mode ? " sets the limits, not the map (drop --map or " + std::string(flag) + ")"
                                                : " sets the map: add --map"));
  if (!o.map_mode && o.scene != "both")
    for (const char* flag : o.scene == "bar" ? std::vector<const char*>{"--case", "--t-end"} : std::vector<const char*>{"--transits"})
      if (ex::given(argc, argv, flag))
        cli.error(std::string(flag) + " is the " + (o.scene == "bar" ? "rod" : "bar") + "'s, not the " + o.scene +
                  "'s (drop it, or --scene " + (o.scene == "bar" ? "rod" : "bar") + " or both)");
  for (double s : o.seed_flags) {
    if (s != std::floor(s)) cli.error("--seeds expects integers from 0 to 2147483647, got '" + ex::fmt(s, 6) + "'");
    if (std::find(o.seeds.begin(), o.seeds.end(), unsigned(s)) == o.seeds.end()) o.seeds.push_back(unsigned(s));
  }
}

// The chosen study's defaults for what was not given; for the map, refuses --transits with
// --rates qr, an n too large for qr, and a run shorter than a transit.
void defaults(Options& o, const ex::Cli& cli, int argc, char** argv) {
  if (!o.map_mode) {
    o.transits = o.transits > 0 ? o.transits : 20;
    if (o.h_ratios.empty()) o.h_ratios = {1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7, 1.8, 1.9, 2.0};
    return;
  }
  if (o.h_ratios.empty()) o.h_ratios = {1, 1.2, 1.5, 2};
  if (o.jitters.empty()) o.jitters = {0, 0.1, 0.2, 0.3, 0.45};
  if (o.seeds.empty()) o.seeds = {1, 2, 3};
  o.n = o.n ? o.n : 101;
  o.transits = o.transits > 0 ? o.transits : 40;
  if (o.exact() && ex::given(argc, argv, "--transits"))
    cli.error("--transits sets the power iteration's run (--rates power); --rates qr takes every eigenvalue and "
              "needs none (drop --transits, or add --rates power)");
  if (o.exact() && o.n > long(bar::max_exact_n))
    cli.error("--n " + std::to_string(o.n) + ": --rates qr holds the dense 2n x 2n operator and takes about 80 n^3 "
              "operations a row, so it is offered up to n = " + std::to_string(bar::max_exact_n) +
              "; use --rates power for a larger n (it misses slow growth)");
  // A growth rate is read from the run's second half: shorter than a transit, no wave has
  // crossed the bar and the rate would be noise, printed as if it were a measurement.
  if (o.transits < 1)
    cli.error("--transits " + ex::fmt(o.transits, 6) + " is shorter than one transit L/c: the map needs the wave "
              "to cross the bar; give at least 1 (default 40)");
}

// The bar both studies start from: --n particles (0: 101), no modal reference, --kernel.
bar::Config bar_config(const Options& o) {
  bar::Config cfg;
  cfg.n = o.n ? std::size_t(o.n) : 101;
  cfg.modes = 0;
  cfg.kernel = o.est.K();
  return cfg;
}

// A message as one CSV field: its commas and line breaks made semicolons and spaces.
std::string csv_text(std::string s) {
  for (char& ch : s) ch = ch == ',' ? ';' : ch == '\n' ? ' ' : ch;
  return s;
}

// ---------------------------------------------------------------------------------------
// Limits.

const int converged_factor = 50;  // converged: this many times methods::spectral_radius's 500 iterations
const double smallest = 0.1;      // a row predicted 0 is run at this fraction of the ghost limit
// max Re λ·L/c (from every eigenvalue up to n = bar::max_exact_n, by power iteration over 10
// transits above) above this: predicted 0. It lies well above the noise of either (--map
// prints the noise floor) and well below the growth of the paper's ends for h/Δx > 1.
const double unstable = 0.05;

// One row of the table; limits in the row's unit (c·Δt/Δx or κ·Δt/Δx²).
struct Row {
  std::string scene, integrator, boundary, unit;
  double h_ratio = 0;
  std::size_t n = 0;
  double predicted = 0, converged = 0, measured = 0;
  std::size_t steps = 0;     // of the bounded run at the measured Δt (measured 0: where it grew)
  double max_re = NAN;       // max Re λ · L/c (bar)
  std::string failed{};      // why max_re, predicted and converged are nan: the QR iteration did not converge
};

// What a run reports: did it grow, and after how many steps (or how many it took, bounded).
struct Run {
  bool grew;
  std::size_t steps;
};

// The largest x at which run(x) stays bounded, to relative tolerance tol, starting from the
// guess g > 0 with the bracket [0.9 g, 1.1 g], widened (lo halved, hi doubled) until run(lo)
// is bounded and run(hi) grows. Sets measured and steps; measured 0 if even x = smallest grows.
void bisect(const std::function<Run(double)>& run, double g, double smallest, double tol, Row& row) {
  double lo = 0.9 * g, hi = 1.1 * g;
  Run at_lo = run(lo);
  while (at_lo.grew) {
    hi = lo;
    lo /= 2;
    if (lo < smallest) {
      const Run r = run(smallest);
      if (r.grew) {
        row.measured = 0;
        row.steps = r.steps;
        return;
      }
      lo = smallest;
      at_lo = r;
      break;
    }
    at_lo = run(lo);
  }
  Run at_hi = run(hi);
  for (int k = 0; k < 20 && !at_hi.grew; ++k) {
    lo = hi;
    at_lo = at_hi;
    hi *= 2;
    at_hi = run(hi);
  }
  // At most 200 halvings, and none once the bracket has no number between its ends (--tol has
  // a floor of 1e-12, far above that, but the search must end whatever it is given).
  for (int k = 0; k < 200 && hi - lo > tol * lo; ++k) {
    const double mid = (lo + hi) / 2;
    if (!(mid > lo && mid < hi)) break;
    const Run r = run(mid);
    if (r.grew) {
      hi = mid;
    } else {
      lo = mid;
      at_lo = r;
    }
  }
  row.measured = lo;
  row.steps = at_lo.steps;
}

const char* name(sph::Integrator i) {
  static const char* const names[] = {"euler", "symplectic", "leapfrog", "heun"};  // sph::Integrator's order
  return names[int(i)];
}
const char* name(bar::Boundary b) { return b == bar::Boundary::ghost ? "ghost" : "paper"; }

// 0. The work, estimated before any run (ex::Work); returns the number of rows. Per row the
//    bisection takes about log2(0.2/tol) + 4 runs near the limit (the bracket [0.9, 1.1]·guess,
//    widened once or twice), a row predicted 0 one run at a tenth of it (ten times the steps);
//    the steps of a run at the limit are counted with the Gershgorin bound (bar::safe_cfl,
//    rod::dt_safe: never above the limit, so the count is an upper bound). Refused: a run of less
//    than one step at the limit (it could not grow, so every Δt would pass) or of more than
//    ex::max_steps at the smallest Δt tried. Added: the operators' spectral radii (25000 and
//    500 power iterations) and bar::max_growth_rate (4·10 transits at a quarter of the limit).
std::size_t check_limits_work(const Options& o) {
  std::size_t total_rows = 0;
  const double runs = std::ceil(std::log2(0.2 / o.tol)) + 4;
  double cost = 0, width = 1, particles = 0;
  if (o.scene != "rod")
    for (double h_ratio : o.h_ratios) {
      bar::Config cfg = bar_config(o);
      cfg.h_ratio = h_ratio;
      cfg.integrator = sph::Integrator::leapfrog;
      const bar::System S(cfg);
      const double N = double(cfg.n), step = bar::safe_cfl(S) / (N - 1);  // one step at the limit, in transits L/c
      double steps = 0;
      try {
        steps = double(ex::step_count(o.transits, step, "--transits"));
        ex::step_count(o.transits, smallest * step, "--transits");
      } catch (const std::runtime_error& e) {
        throw std::runtime_error(std::string(e.what()) + " (in transits L/c; one step at the stability limit, h/dx = " +
                                 ex::fmt(h_ratio, 6) + ", n = " + std::to_string(cfg.n) + ")");
      }
      cost += 2 * N * (steps * (2 * runs + 20) + 2 * 40 / step + 30000);
      width = std::max(width, double(ex::band_width(cfg.layout, cfg.n, h_ratio, cfg.kernel)));
      particles = std::max(particles, N);
      total_rows += 4;
    }
  if (o.scene != "bar")
    for (double h_ratio : o.h_ratios)
      for (rod::Boundary boundary : {rod::Boundary::ghost, rod::Boundary::paper}) {
        rod::Config cfg;
        cfg.n = o.n ? std::size_t(o.n) : 41;
        cfg.kernel = o.est.K();
        cfg.h_ratio = h_ratio;
        cfg.boundary = boundary;
        cfg.ends = o.ends == "insulated" ? rod::Case::insulated : rod::Case::both_hot;
        const rod::System S(cfg);
        const double dt = rod::dt_safe(S), N = double(cfg.n);
        const double steps = double(ex::step_count(o.t_end, dt, "--t-end"));
        ex::step_count(o.t_end, smallest * dt, "--t-end");
        cost += N * (steps * (runs + 10) + 25500);
        width = std::max(width, double(S.K.width));
        particles = std::max(particles, N);
        total_rows += 1;
      }
  ex::Work(cost, double(total_rows), 12, 10 * ex::operator_bytes(particles, width) + 1000 * particles)
      .noting("at most: steps counted with a lower bound of the stable dt")
      .check("stability", o.output);
  return total_rows;
}

// 1. The bar: for each h and each boundary, the operator's prediction once (symplectic Euler
//    and leapfrog share it), then one measured row per integrator; the paper's one-sided ends
//    with leapfrog only.
void bar_rows(const Options& o, std::vector<Row>& rows, ex::Progress& shown) {
  bar::Config base = bar_config(o);
  const double c = bar::wave_speed(base), transit = base.L / c;
  base.t_end = o.transits * transit;
  for (double h_ratio : o.h_ratios) {
    base.h_ratio = h_ratio;
    bar::Config ghost = base;
    ghost.integrator = sph::Integrator::leapfrog;
    const double floor = smallest * bar::stable_cfl(ghost);  // the smallest Δt tried
    for (bar::Boundary boundary : {bar::Boundary::ghost, bar::Boundary::paper}) {
      bar::Config cfg = base;
      cfg.boundary = boundary;
      cfg.integrator = sph::Integrator::leapfrog;
      // Predicted: 2c/(ω_max Δx) if every eigenvalue is imaginary (max Re λ below the noise), else 0;
      // nan when the QR iteration does not converge on the operator (one matrix it cannot reduce:
      // the rows go on, measured as a row predicted 0 is, the reason named in the column failed).
      double max_re = NAN;
      std::string failed;
      try {
        max_re = (cfg.n <= bar::max_exact_n ? bar::max_growth_rate_exact(cfg) : bar::max_growth_rate(cfg)) * transit;
      } catch (const eigen::no_convergence& e) {
        failed = csv_text(e.what());
      }
      const double limit = bar::stable_cfl(cfg);
      double predicted = failed.empty() ? 0 : NAN, converged = predicted;
      if (max_re < unstable) {
        predicted = limit;
        const bar::System S(cfg);
        const double omega = methods::spectral_radius(bar::linear_rhs(S), 2 * cfg.n, 500 * converged_factor);
        converged = 2 * c / (omega * bar::spacing(cfg));
      }
      std::vector<sph::Integrator> integrators = {sph::Integrator::leapfrog};
      if (boundary == bar::Boundary::ghost)
        integrators = {sph::Integrator::symplectic, sph::Integrator::leapfrog, sph::Integrator::euler};
      for (sph::Integrator integrator : integrators) {
        cfg.integrator = integrator;
        Row row{"bar", name(integrator), name(boundary), "c*dt/dx", h_ratio, cfg.n};
        if (integrator != sph::Integrator::euler) {  // forward Euler: no Δt (its region misses iω)
          row.predicted = predicted;
          row.converged = converged;
          row.max_re = max_re;
          row.failed = failed;
        }
        // Measured: bar::run from the pulse, bounded for the whole run or not.
        auto run = [cfg](double cfl) mutable {
          cfg.cfl = cfl;
          const bar::Result R = bar::run(cfg);
          return Run{R.blew_up, R.blew_up ? R.blowup_step : R.steps};
        };
        if (row.predicted > 0) {
          bisect(run, row.predicted, floor, o.tol, row);
        } else {
          const Run r = run(floor);
          if (r.grew) row.steps = r.steps;
          else bisect(run, limit, floor, o.tol, row);  // not seen growing: measure it after all
        }
        rows.push_back(row);
        shown.tick(double(rows.size()));
      }
    }
  }
}

// 2. The rod: forward Euler with mirror particles and with the paper's one-sided ends.
void rod_rows(const Options& o, std::vector<Row>& rows, ex::Progress& shown) {
  rod::Config base;
  base.n = o.n ? std::size_t(o.n) : 41;
  base.times = {o.t_end};
  base.kernel = o.est.K();
  base.ends = o.ends == "insulated" ? rod::Case::insulated : rod::Case::both_hot;
  base.integrator = sph::Integrator::euler;
  base.weight = sph::Weight::absgrad;
  const double dx = rod::spacing(base), unit = base.kappa / (dx * dx);  // κ·Δt/Δx² per second of Δt
  for (double h_ratio : o.h_ratios)
    for (rod::Boundary boundary : {rod::Boundary::ghost, rod::Boundary::paper}) {
      rod::Config cfg = base;
      cfg.h_ratio = h_ratio;
      cfg.boundary = boundary;
      Row row{"rod", "euler", boundary == rod::Boundary::ghost ? "ghost" : "paper", "kappa*dt/dx^2", h_ratio, cfg.n};
      const rod::System S(cfg);
      const double dt_stable = rod::dt_stable(S);  // 2/ρ(κ D2), what rod::run uses
      row.predicted = dt_stable * unit;
      row.converged = 2 / methods::spectral_radius(rod::linear_rhs(S), cfg.n, 500 * converged_factor) * unit;
      // Measured: rod::run with Δt = dt_factor · 2/ρ(κ D2), i.e. κ·Δt/Δx² = D at dt_factor = D / predicted.
      auto run = [cfg, &row](double D) mutable {
        cfg.dt_factor = D / row.predicted;
        const rod::Result R = rod::run(cfg);
        return Run{R.blew_up, R.blew_up ? R.blowup_step : R.steps};
      };
      bisect(run, row.predicted, smallest * row.predicted, o.tol, row);
      rows.push_back(row);
      shown.tick(double(rows.size()));
    }
}

// 3. The table, one row per scene, integrator, boundary and h/Δx; returns where it went.
std::string write_limits(const std::vector<Row>& rows, ex::Output& out) {
  out.line("scene,integrator,boundary,unit,h_ratio,n,predicted,converged,measured,ratio,steps,max_re_per_transit,failed");
  for (const Row& r : rows) {
    std::string line = r.scene + "," + r.integrator + "," + r.boundary + "," + r.unit;
    for (double v : {r.h_ratio, double(r.n), r.predicted, r.converged, r.measured,
                     r.predicted > 0 && r.measured > 0 ? r.predicted / r.measured : NAN, double(r.steps), r.max_re})
      line += "," + ex::fmt(v);
    out.line(line + "," + r.failed);
  }
  return out.commit();
}

// 4. Summary: the table for reading, then how far prediction and measurement lie apart.
void print_limits(const Options& o, const std::vector<Row>& rows, std::FILE* f) {
  std::fprintf(f, "Largest stable dt, predicted (methods::spectral_radius, 500 iterations; converged: %d x) and measured\n",
               converged_factor);
  std::fprintf(f, "(bisection to %g): bar in c*dt/dx, bounded for %g transits L/c; rod (%s) in kappa*dt/dx^2, to t = %g s\n",
               o.tol, o.transits, o.ends.c_str(), o.t_end);
  std::fprintf(f, "  %-5s %-10s %-5s %5s %6s %10s %10s %10s %9s %7s %10s\n", "scene", "integrator", "ends", "h/dx",
               "n", "predicted", "converged", "measured", "ratio", "steps", "growth");
  std::fprintf(f, "  (ratio: predicted / measured; steps: the last bounded run's; growth: the fastest mode's growth per\n"
               "  transit L/c, max Re lambda * L/c, from every eigenvalue up to n = %zu, by power iteration above:\n"
               "  0 when every eigenvalue is imaginary; above %g no dt keeps the bar bounded, and predicted is 0)\n",
               bar::max_exact_n, unstable);
  for (const Row& r : rows) {
    char ratio[32] = "-", re[32] = "";
    if (r.predicted > 0 && r.measured > 0) std::snprintf(ratio, sizeof ratio, "%.5f", r.predicted / r.measured);
    if (std::isfinite(r.max_re)) std::snprintf(re, sizeof re, "%.4f", r.max_re);
    std::fprintf(f, "  %-5s %-10s %-5s %5.2f %6zu %10.6f %10.6f %10.6f %9s %7zu %10s\n", r.scene.c_str(),
                 r.integrator.c_str(), r.boundary.c_str(), r.h_ratio, r.n, r.predicted, r.converged, r.measured,
                 ratio, r.steps, re);
  }
  for (const char* which : {"bar", "rod"}) {
    double pred = -1, conv = 0;  // largest |predicted/measured − 1|, |converged/measured − 1|
    std::size_t zero = 0, zero_grew = 0;
    for (const Row& r : rows) {
      if (r.scene != which) continue;
      if (r.predicted == 0) {
        ++zero;
        zero_grew += r.measured == 0;
      }
      if (r.predicted > 0 && r.measured > 0) {
        pred = std::max(pred, std::abs(r.predicted / r.measured - 1));
        conv = std::max(conv, std::abs(r.converged / r.measured - 1));
      }
    }
    if (pred >= 0)
      std::fprintf(f, "  %s: where a dt is stable, |predicted/measured - 1| <= %.1e and |converged/measured - 1| <= %.1e\n",
                   which, pred, conv);
    if (zero > 0)
      std::fprintf(f, "  %s: %zu of the %zu rows predicted 0 (forward Euler; max Re lambda > %g per transit) grew at "
                   "%g x the ghost limit\n", which, zero_grew, zero, unstable, smallest);
  }
  for (const Row& r : rows)
    if (!r.failed.empty())
      std::fprintf(f, "  failed: %s, %s, boundary %s, h/dx = %s, n = %zu: no prediction (nan), %s; measured as a row "
                   "predicted 0 is\n", r.scene.c_str(), r.integrator.c_str(), r.boundary.c_str(),
                   ex::fmt(r.h_ratio, 6).c_str(), r.n, r.failed.c_str());
}

// The limits: the work (0), the bar's rows (1) and the rod's (2), the table (3), the summary (4).
void limits(const Options& o, ex::Output& out) {
  ex::Progress shown(double(check_limits_work(o)), o.progress);
  std::vector<Row> rows;
  if (o.scene != "rod") bar_rows(o, rows, shown);
  if (o.scene != "bar") rod_rows(o, rows, shown);
  const std::string path = write_limits(rows, out);
  print_limits(o, rows, out.report());
  if (path != "-") std::printf("wrote %s\n", path.c_str());
}

// ---------------------------------------------------------------------------------------
// The map.

const double marked = 10;    // a rate above this many times the noise floor is marked
const double confirm = 4;    // a marked row is measured again over this many times --transits
const double decisive = 3;   // ln of the growth that confirms (e³ ≈ 20): beyond any transient seen here
// qr: the mark is never below resolvable (10⁻⁸ per transit, a growth by e in 10⁸ transits): a
// non-normal operator's eigenvalues carry round-off times their condition number (fd on
// jitter 0.1 shows 1e-11 where cspm's uniform floor is 2e-14).
const double resolvable = 1e-8;

// One row of the map: a method, an end treatment, h/Δx and a layout, and what was measured.
struct MapRow {
  std::string method;
  bar::Boundary boundary;
  double h_ratio;
  methods::Layout layout;
  bool written;          // false: a noise-floor row the chosen --jitter left out of the CSV
  double rate = NAN;     // max Re λ · L/c over --transits
  double rate4 = NAN;    // the same over 4 × --transits (only rows that need confirming)
  std::string failed{};  // why rate is nan when the eigenvalue solver failed on the row ("" otherwise)
  const char* layout_name() const { return layout.graded ? "graded" : layout.jitter > 0 ? "jittered" : "uniform"; }
  bool floor_row() const { return method == "cspm" && boundary == bar::Boundary::ghost && layout.uniform(); }
  const char* ends() const { return end_name(method, boundary); }
  // The end treatments a method is measured with: sbp and sbp2 close their ends themselves (the
  // same operator under either --boundary), so once, named "own".
  static std::vector<bar::Boundary> ends_of(const std::string& method) {
    if (own(method)) return {bar::Boundary::ghost};
    return {bar::Boundary::paper, bar::Boundary::ghost};
  }
  static const char* end_name(const std::string& method, bar::Boundary b) { return own(method) ? "own" : name(b); }
  static bool own(const std::string& method) {
    bar::Config cfg;
    cfg.method = method;
    return bar::own_ends(cfg);
  }
};

// 1. The rows: every method, both ends, every h/Δx; the uniform layout once (jitter 0 does not
//    depend on the seed), each jitter with each seed, and the graded layout. If --jitter has
//    no 0 the uniform cspm rows with mirrors are still measured, for the floor, but not written.
std::vector<MapRow> map_rows(const Options& o, bool uniform_written) {
  std::vector<MapRow> rows;
  for (const std::string& method : methods::dx_names())
    for (bar::Boundary boundary : MapRow::ends_of(method))
      for (double h_ratio : o.h_ratios) {
        MapRow r{method, boundary, h_ratio, methods::Layout{}, uniform_written};
        if (uniform_written || r.floor_row()) rows.push_back(r);
        r.written = true;
        for (double jitter : o.jitters)
          for (unsigned seed : o.seeds)
            if (jitter > 0) {
              r.layout.jitter = jitter;
              r.layout.seed = seed;
              rows.push_back(r);
            }
        r.layout = methods::Layout{};
        r.layout.graded = true;
        rows.push_back(r);
      }
  return rows;
}

// 1. The work, estimated before any row runs (ex::Work). --rates qr: the QR algorithm on the
// 2n × 2n operator, about 80 n³ operations, counted as 4 n³ units of ~10 ns (measured: 0.01 s
// at n = 101), and 32 n² bytes a thread. --rates power: bar::max_growth_rate iterates leapfrog's
// step over --transits L/c at a quarter of the stable step, 4·transits·(n − 1)/(c·Δt/Δx at the
// limit) steps, after 500 power iterations for that limit. The limit is counted with the
// Gershgorin bound (bar::safe_cfl, never above it) of the uniform cspm layout with mirrors at
// each h/Δx: an upper bound there, an estimate for the other rows; rows re-measured over
// 4 × --transits come on top. The rows run on every core.
void check_map_work(const Options& o, const std::vector<MapRow>& rows) {
  const double N = double(o.n);
  double cost = 0, width = 1;
  for (double h_ratio : o.h_ratios) {
    bar::Config cfg = bar_config(o);
    cfg.h_ratio = h_ratio;
    cfg.integrator = sph::Integrator::leapfrog;
    const bar::System S(cfg);
    const double steps = std::max(20.0, 4 * o.transits * (N - 1) / bar::safe_cfl(S)) + 1000;
    if (!(steps <= ex::max_steps))
      throw std::runtime_error("--transits " + ex::fmt(o.transits, 6) + ": about " + ex::human_count(steps) +
                               " steps a row, more than the " + ex::human_count(ex::max_steps) + " a run may take");
    double count = 0;
    for (const MapRow& r : rows) count += r.h_ratio == h_ratio;
    cost += (o.exact() ? 4 * N * N * N : 2 * N * steps) * count;
    width = std::max(width, double(ex::band_width(cfg.layout, cfg.n, h_ratio, cfg.kernel)));
  }
  const double threads = double(methods::worker_threads());
  const double memory = threads * (10 * ex::operator_bytes(N, 2 * width) + 1000 * N + (o.exact() ? 32 * N * N : 0));
  ex::Work(cost, double(rows.size()), 9, memory)  // memory: a row per thread
      .ns_each(10 / threads)
      .noting("on " + std::to_string(methods::worker_threads()) + " threads" +
              (o.exact() ? std::string() : "; rows re-measured over 4 x --transits come on top"))
      .check("stability", o.output);
}

// 2. max Re λ of a row (in 1/s; times L/c: per transit). nan when sbp2 refuses the layout (n/a),
//    or when the QR iteration does not converge on the row's operator: one matrix the solver
//    cannot reduce says nothing of the others, so the row is nan with the reason in r.failed
//    and the map goes on.
double growth(const Options& o, MapRow& r, double transits) {
  bar::Config cfg = bar_config(o);
  const double transit = cfg.L / bar::wave_speed(cfg);
  cfg.method = r.method;
  cfg.boundary = r.boundary;
  cfg.h_ratio = r.h_ratio;
  cfg.layout = r.layout;
  try {
    return (o.exact() ? bar::max_growth_rate_exact(cfg) : bar::max_growth_rate(cfg, transits)) * transit;
  } catch (const eigen::no_convergence& e) {
    r.failed = csv_text(e.what());
    return double(NAN);
  } catch (const std::exception& e) {
    // sbp2 below three neighbours a side: n/a, not a failure
    if (r.method == "sbp2" && dynamic_cast<const std::invalid_argument*>(&e) &&
        std::string(e.what()).find("three neighbours") != std::string::npos)
      return double(NAN);
    // which row: the message keeps its remedy (run() adds the flag)
    throw std::runtime_error(std::string(e.what()) + " [method " + r.method + ", boundary " + r.ends() +
                             ", " + r.layout.describe() + ", h/dx = " + ex::fmt(r.h_ratio, 6) + "]");
  }
}

// Power iteration: rate4 of each marked row whose amplitude did not already grow by e^decisive
// over the second half of its run (rate·T/2), measured over confirm times --transits.
void measure_marked_again(const Options& o, std::vector<MapRow>& rows, double threshold) {
  std::vector<std::size_t> recheck;
  for (std::size_t i = 0; i < rows.size() && !o.exact(); ++i)
    if (rows[i].rate > threshold && rows[i].rate * o.transits / 2 <= decisive) recheck.push_back(i);
  methods::parallel_for(recheck.size(), [&](std::size_t k) {
    MapRow& r = rows[recheck[k]];
    r.rate4 = growth(o, r, confirm * o.transits);
  });
}

// '+': confirmed growth; '?': above the floor, but the longer run did not grow by e^decisive
// more than the shorter (spectral_radius averages over the second half of each run).
char verdict(const Options& o, const MapRow& r, double threshold) {
  if (!(r.rate > threshold)) return ' ';
  if (o.exact() || r.rate * o.transits / 2 > decisive) return '+';
  return (r.rate4 * confirm * o.transits - r.rate * o.transits) / 2 > decisive ? '+' : '?';
}

// 4. The CSV, one row per method, boundary, h/Δx and layout; returns where it went.
std::string write_map(const Options& o, const std::vector<MapRow>& rows, ex::Output& out) {
  out.line("scene,method,boundary,layout,jitter,seed,h_ratio,n,max_growth_rate,failed");
  for (const MapRow& r : rows) {
    if (!r.written) continue;
    out.line(std::string("bar,") + r.method + "," + r.ends() + "," + r.layout_name() + "," +
             ex::fmt(r.layout.jitter) + "," + (r.layout.jitter > 0 ? std::to_string(r.layout.seed) : "") + "," +
             ex::fmt(r.h_ratio) + "," + std::to_string(o.n) + "," + ex::fmt(r.rate) + "," +
             (r.failed.empty() && std::isnan(r.rate) ? "n/a: sbp2 needs three neighbours on each side (a larger h/dx)" : r.failed));
  }
  return out.commit();
}

// 5. Summary: how the rates were measured, the floor and the mark, ...
void print_map_legend(const Options& o, double floor, double threshold, bool uniform_written, std::FILE* f) {
  std::string seeds;
  for (unsigned s : o.seeds) seeds += (seeds.empty() ? "" : ",") + std::to_string(s);
  std::fprintf(f, "Stability map of the bar (Eq. 13), n = %ld, kernel %s: max Re lambda in c/L (growth per transit L/c)\n",
               o.n, o.est.K().name);
  if (o.exact())
    std::fprintf(f, "from every eigenvalue of the 2n x 2n operator (QR algorithm, bar::max_growth_rate_exact); largest over "
                 "seeds %s.\n", seeds.c_str());
  else
    std::fprintf(f, "by power iteration on leapfrog's step over %g transits (bar::max_growth_rate); largest over seeds %s.\n",
                 o.transits, seeds.c_str());
  std::fprintf(f, "noise floor %.2e: the largest |max Re lambda| of cspm with mirror particles on the uniform layout,\n"
               "  zero in theory (energy is conserved)%s%s\n", floor, o.exact() ? ": round-off." : "; it falls as the run grows.",
               uniform_written ? "" : " (measured for it; not in the CSV: --jitter has no 0)");
  if (o.exact()) {
    std::fprintf(f, "marked above %.2e (%g x floor, and at least %g: round-off times the eigenvalues' condition): '+'\n"
                 "  growth (an eigenvalue with that real part: however slow, the run grows)\n",
                 threshold, marked, resolvable);
  } else {
    std::fprintf(f, "marked above %g x floor = %.2e: '+' growth (amplitude up by e^%g over the run's second half, or by\n"
                 "  e^%g more in a run %g x as long), '?' not confirmed (a transient of the irregular layout: it falls\n"
                 "  ~1/transits; a longer --transits decides). Not resolved: rates below about (3 + ln 2n)/transits =\n"
                 "  %.2g per transit, which need longer to outgrow a random start (they read as bounded: use --rates qr)\n",
                 marked, threshold, decisive, decisive, confirm, (3 + std::log(2.0 * double(o.n))) / o.transits);
  }
}

// ... then per method, end and h/Δx the largest rate over the seeds at each jitter and on the
// graded layout, with its mark (n/a: sbp2 refused the layout; failed: the QR iteration did not
// converge on some row of the cell), the count of each mark, and each failed row with its reason.
void print_map_table(const Options& o, const std::vector<MapRow>& rows, double threshold, std::FILE* f) {
  std::fprintf(f, "  (boundary own: sbp and sbp2 close their ends themselves, the same operator under either)\n");
  std::string head = "  method boundary  h/dx";
  std::vector<double> columns;  // the jitters in the order given, each once
  char cell[64];
  for (double j : o.jitters)
    if (std::find(columns.begin(), columns.end(), j) == columns.end()) {
      columns.push_back(j);
      std::snprintf(cell, sizeof cell, " %9s ", (j == 0 ? "uniform" : "j=" + ex::fmt(j, 6)).c_str());
      head += cell;
    }
  head += "    graded";
  std::fprintf(f, "%s\n", head.c_str());
  std::size_t counts[5] = {0, 0, 0, 0, 0};  // written rows: within the floor, '+', '?', n/a, failed
  for (const MapRow& r : rows)
    if (r.written)
      ++counts[!r.failed.empty() ? 4 : std::isnan(r.rate) ? 3 : verdict(o, r, threshold) == '+' ? 1 : verdict(o, r, threshold) == '?' ? 2 : 0];
  for (const std::string& method : methods::dx_names())
    for (bar::Boundary boundary : MapRow::ends_of(method))
      for (double h_ratio : o.h_ratios) {
        std::snprintf(cell, sizeof cell, "  %-6s %-8s %5.2f", method.c_str(), MapRow::end_name(method, boundary), h_ratio);
        std::string line = cell;
        auto largest = [&](double jitter, bool graded) {
          const MapRow* best = nullptr;
          bool refused = false, failed = false;  // sbp2 on a layout where h is too small for it; no eigenvalues
          for (const MapRow& r : rows)
            if (r.written && r.method == method && r.boundary == boundary && r.h_ratio == h_ratio &&
                r.layout.graded == graded && r.layout.jitter == jitter) {
              failed = failed || !r.failed.empty();
              refused = refused || (std::isnan(r.rate) && r.failed.empty());
              if (!best || r.rate > best->rate) best = &r;
            }
          if (failed) std::snprintf(cell, sizeof cell, " %9s ", "failed");
          else if (refused) std::snprintf(cell, sizeof cell, " %9s ", "n/a");
          else if (best) std::snprintf(cell, sizeof cell, " %9.2e%c", best->rate, verdict(o, *best, threshold));
          else std::snprintf(cell, sizeof cell, " %9s ", "-");
          line += cell;
        };
        for (double j : columns) largest(j, false);
        largest(0, true);
        std::fprintf(f, "%s\n", line.c_str());
      }
  std::fprintf(f, "%zu rows: %zu below the mark, %zu growth ('+'), %zu not confirmed ('?')",
               counts[0] + counts[1] + counts[2] + counts[3] + counts[4], counts[0], counts[1], counts[2]);
  if (counts[3] > 0) std::fprintf(f, ", %zu n/a (sbp2 needs three neighbours on each side: a larger h/dx)", counts[3]);
  if (counts[4] > 0) std::fprintf(f, ", %zu failed (nan in the CSV, the reason in its column failed)", counts[4]);
  std::fprintf(f, "\n");
  for (const MapRow& r : rows)
    if (r.written && !r.failed.empty())
      std::fprintf(f, "  failed: %s, boundary %s, %s, h/dx = %s: %s (--rates power measures it by running)\n",
                   r.method.c_str(), r.ends(), r.layout.describe().c_str(), ex::fmt(r.h_ratio, 6).c_str(),
                   r.failed.c_str());
}

// The map: its rows and their work (1), max Re λ of each on every core (2), the floor and the
// mark (3), the CSV (4), the summary (5).
void map(const Options& o, ex::Output& out) {
  const bool uniform_written = std::find(o.jitters.begin(), o.jitters.end(), 0.0) != o.jitters.end();
  std::vector<MapRow> rows = map_rows(o, uniform_written);
  check_map_work(o, rows);
  ex::Progress shown(double(rows.size()), o.progress);
  methods::parallel_for(rows.size(), [&](std::size_t i) { rows[i].rate = growth(o, rows[i], o.transits); },
                        [&](std::size_t k) { shown.tick(double(k)); });
  shown.tick(double(rows.size()));
  // 3. The noise floor: mirrors on a uniform layout conserve energy, so their max Re λ is zero and
  //    what cspm shows there is the error of the measurement (round-off with qr: a marked row
  //    grows). With power iteration, a marked row that may be a transient is measured again.
  double floor = 0;
  for (const MapRow& r : rows)
    if (r.floor_row()) floor = std::max(floor, std::abs(r.rate));
  const double threshold = o.exact() ? std::max(marked * floor, resolvable) : marked * floor;
  measure_marked_again(o, rows, threshold);
  const std::string path = write_map(o, rows, out);
  std::FILE* f = out.report();
  print_map_legend(o, floor, threshold, uniform_written, f);
  print_map_table(o, rows, threshold, f);
  if (path != "-") std::printf("wrote %s\n", path.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  return ex::run("stability", [&] {
    // 1. Parameters: the flags, and the combinations that do not apply refused.
    Options o;
    ex::Cli cli = command_line(o);
    cli.parse(argc, argv);
    check_flags(o, cli, argc, argv);

    // 2. The output, opened now, so that a path that cannot be written fails before the work.
    if (o.output.empty()) o.output = o.map_mode ? "out/stability_map.csv" : "out/stability.csv";
    ex::Output out(o.output);

    // 3. The chosen study with its defaults: estimate, run, write, summary.
    defaults(o, cli, argc, argv);
    if (o.map_mode) map(o, out);
    else limits(o, out);
  }, "--h-ratios");
}
