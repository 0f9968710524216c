// stability — the largest stable time step of the two dynamic scenes of Sec. 5, predicted from
// the assembled operator and measured on the real run, side by side for h/Δx from 1 to 2.
//
// Why: an explicit update is stable while Δt·λ lies in the integrator's stability region for
// every eigenvalue λ of the semi-discrete operator. fig4_stress_wave and fig5_heat take their
// limit from sph::spectral_radius of that operator (power iteration); this program checks the
// prediction against bisection on the run itself.
//   bar (Eq. 13 with Eq. 10, examples/bar.hpp): with mirror particles the eigenvalues are ±iω;
//     symplectic Euler and leapfrog are bounded while Δt·ω_max ≤ 2, so the predicted limit is
//     c·Δt/Δx = bar::stable_cfl = 2c/(ω_max Δx). Forward Euler's region misses the imaginary
//     axis: no Δt is stable (predicted 0). The paper's one-sided ends give eigenvalues with
//     Re λ > 0 for h/Δx > 1 (bar::max_growth_rate, in the last column per transit L/c): a growth
//     no Δt removes (predicted 0).
//   rod (Eq. 16 with Eq. 12, |∂w/∂x| weight, examples/rod.hpp): eigenvalues real and ≤ 0 with
//     mirror particles; forward Euler is stable while Δt·ρ(κ D2) ≤ 2, predicted κ·Δt/Δx² =
//     2κ/(ρ Δx²) from rod::dt_stable (1/2 at h = Δx: the textbook 3-point Laplacian).
// Measured: the largest Δt whose run from the scene's own initial state stays bounded —
// |σ| ≤ 10|p0| (bar::run's test) for --transits times L/c, |T| ≤ 10 (rod::run's) to --t-end —
// by bisection to the relative tolerance --tol. A marginally unstable mode must be excited
// for the run to see it: the bar's discontinuous pulse is broadband; the rod runs Fig. 5b
// (insulated at x = L) by default, because with both ends hot the initial state is symmetric
// about mid-rod and the modes odd about it start from round-off only — the top mode is one of
// them at h/Δx = 1.6, 1.7, 2 (mirror particles), and a finite run then measures the largest
// even mode instead, up to 0.2% higher (see --case both-hot). A row predicted 0 is run once at
// a tenth of the mirror-particle limit, the smallest Δt tried: measured 0 when that run grows
// (then column steps is the step where it grew; otherwise the steps of the bounded run).
//
// What to read in the table (ratio = predicted/measured: above 1, the prediction is too large):
//   * sph::spectral_radius comes out low, so the predicted Δt comes out high. Power iteration
//     gains on the second-largest |λ| by the ratio of the two per step, and near the top of
//     these spectra the gap is O(1/N²): with its 500 iterations ρ is 0.004–0.08% low for the bar
//     (N = 101) and up to 0.2% for the rod (N = 41; 0.35% both ends hot). Column converged
//     repeats the prediction with 50 times the iterations (within 2e-6 (bar) and 6e-5 (rod)
//     of 400 times): converged/measured is the agreement of the theory itself.
//   * The rod's measured limit lies a little ABOVE the true one: at (1 + δ) times the limit the
//     top mode grows by 1 + 2δ per step, so passing 10 from its initial size a0 takes
//     ln(10/a0)/(2δ) steps, and a run of that many steps still counts as bounded: the excess is
//     ln(10/a0)/(2·steps), 1e-4 to 8e-4 here (largest when a0 is tiny). Longer --t-end shrinks it.
//   * The bar's measured limit lies a little BELOW the true one, by up to the tolerance plus
//     ~2e-5: the two eigenvalues of a mode leave the unit circle as a square root,
//     |ζ| ≈ 1 + √(8δ), so 1e-5 above the limit already grows 10⁴-fold in 1000 steps; and just
//     below the limit the orbit of the top mode stretches (amplitude ∝ δ^(−1/2)) and passes
//     10|p0| within ~1e-5 of the limit.
//   * Rows predicted 0 grow at the smallest Δt tried: forward Euler multiplies each mode by
//     √(1 + (Δt ω)²) per step; the paper's ends grow at max Re λ = 0.7 (h/Δx = 1.1) to 16
//     (h/Δx = 2, a mode at the end growing at 0.164 c/Δx) per transit, whatever Δt is.
//
// Build and run:   make && ./examples/stability
// Sample runs:     ./examples/stability --scene bar --h-ratios 1.2,1.5 -o -
//                  ./examples/stability --scene rod --case both-hot      (the odd modes unexcited)
//                  ./examples/stability --h-ratios 1.2,2 --n 21 --tol 1e-3 --transits 10 --t-end 0.01
// Writes CSV:      scene,integrator,boundary,unit,h_ratio,n,predicted,converged,measured,ratio,steps,
//                  max_re_per_transit   (one row per scene, integrator, boundary and h/dx; the
//                  limits in the row's unit: c*dt/dx for the bar, kappa*dt/dx^2 for the rod;
//                  max_re_per_transit = max Re λ · L/c for the bar, nan for the rod)
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "bar.hpp"
#include "common.hpp"
#include "rod.hpp"
#include "sph.hpp"

namespace {

// One row of the table; limits in the row's unit (c·Δt/Δx or κ·Δt/Δx²).
struct Row {
  std::string scene, integrator, boundary, unit;
  double h_ratio = 0;
  std::size_t n = 0;
  double predicted = 0, converged = 0, measured = 0;
  std::size_t steps = 0;     // of the bounded run at the measured Δt (measured 0: where it grew)
  double max_re = NAN;       // max Re λ · L/c (bar)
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
    hi = lo, lo /= 2;
    if (lo < smallest) {
      const Run r = run(smallest);
      if (r.grew) {
        row.measured = 0, row.steps = r.steps;
        return;
      }
      lo = smallest, at_lo = r;
      break;
    }
    at_lo = run(lo);
  }
  Run at_hi = run(hi);
  for (int k = 0; k < 20 && !at_hi.grew; ++k) lo = hi, at_lo = at_hi, hi *= 2, at_hi = run(hi);
  while (hi - lo > tol * lo) {
    const double mid = (lo + hi) / 2;
    const Run r = run(mid);
    if (r.grew) hi = mid;
    else lo = mid, at_lo = r;
  }
  row.measured = lo, row.steps = at_lo.steps;
}

const char* name(sph::Integrator i) {
  return i == sph::Integrator::euler ? "euler" : i == sph::Integrator::symplectic ? "symplectic" : "leapfrog";
}

}  // namespace

int main(int argc, char** argv) {
  return ex::run("stability", [&] {
    // 1. Parameters.
    std::string scene = "both";          // bar | rod | both
    std::vector<double> h_ratios = {1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7, 1.8, 1.9, 2.0};  // h/Δx [-]
    long n = 0;                          // particles on [0, L]; 0: 101 for the bar, 41 for the rod
    double transits = 20;                // how long a bar run must stay bounded [L/c]
    double t_end = 0.1;                  // how long a rod run must stay bounded [s] (L²/κ = 0.01 s)
    double tol = 1e-4;                   // bisection: stop when (hi − lo) ≤ tol·lo [-]
    std::string ends = "insulated";      // the rod's case: insulated (Fig. 5b) | both-hot (Fig. 5a)
    std::string output = "out/stability.csv";
    const int converged_factor = 50;     // converged: this many times sph::spectral_radius's 500 iterations
    const double smallest = 0.1;         // a row predicted 0 is run at this fraction of the ghost limit
    const double unstable = 0.05;        // max Re λ·L/c above this: predicted 0 (noise floor ≤ 0.01)
    ex::Cli cli("stability",
                "Largest stable dt of the bar (Eq. 13) and the rod (Eq. 16): predicted from the spectral radius\n"
                "of the assembled operator and the integrator's stability region, measured by bisection on the run.\n"
                "Usage: stability [options]");
    cli.choice("--scene", scene, {"bar", "rod", "both"}, "which scene: the stress wave, the heated rod, or both");
    cli.reals("--h-ratios", h_ratios, 0.5, 10, "smoothing lengths h / dx to tabulate", true);
    cli.integer("--n", n, 0, 1000000, "particles on [0, L], at least 3; 0: 101 for the bar, 41 for the rod");
    cli.real("--transits", transits, 0, 1000, "bar: a run counts as stable if bounded for this many L/c", true);
    cli.real("--t-end", t_end, 0, 10, "rod: a run counts as stable if bounded up to this time [s]", true);
    cli.real("--tol", tol, 0, 0.1, "relative tolerance of the bisection", true);
    cli.choice("--case", ends, {"both-hot", "insulated"}, "rod: T = 1 at both ends, or T(0) = 1 and T_x(L) = 0");
    cli.text("--output", output, "FILE", "CSV file to write, - for standard output", "-o");
    cli.parse(argc, argv);
    if (n == 1 || n == 2) cli.error("--n expects 0 or an integer from 3 to 1000000, got '" + std::to_string(n) + "'");
    std::vector<Row> rows;

    // 2. The bar: for each h and each boundary, the operator's prediction once (symplectic
    //    Euler and leapfrog share it), then one measured row per integrator; the paper's
    //    one-sided ends with leapfrog only.
    if (scene != "rod") {
      bar::Config base;
      base.n = n ? std::size_t(n) : 101, base.modes = 0;
      const double c = bar::wave_speed(base), transit = base.L / c;
      base.t_end = transits * transit;
      for (double h_ratio : h_ratios) {
        base.h_ratio = h_ratio;
        bar::Config ghost = base;
        ghost.integrator = sph::Integrator::leapfrog;
        const double floor = smallest * bar::stable_cfl(ghost);  // the smallest Δt tried
        for (bar::Boundary boundary : {bar::Boundary::ghost, bar::Boundary::paper}) {
          bar::Config cfg = base;
          cfg.boundary = boundary, cfg.integrator = sph::Integrator::leapfrog;
          // Predicted: 2c/(ω_max Δx) if every eigenvalue is imaginary (max Re λ below the noise), else 0.
          const double max_re = bar::max_growth_rate(cfg) * transit, limit = bar::stable_cfl(cfg);
          double predicted = 0, converged = 0;
          if (max_re < unstable) {
            predicted = limit;
            const double omega = sph::spectral_radius(bar::linear_rhs(cfg), 2 * cfg.n, 500 * converged_factor);
            converged = 2 * c / (omega * bar::spacing(cfg));
          }
          std::vector<sph::Integrator> integrators = {sph::Integrator::leapfrog};
          if (boundary == bar::Boundary::ghost)
            integrators = {sph::Integrator::symplectic, sph::Integrator::leapfrog, sph::Integrator::euler};
          for (sph::Integrator integrator : integrators) {
            cfg.integrator = integrator;
            Row row{"bar", name(integrator), boundary == bar::Boundary::ghost ? "ghost" : "paper", "c*dt/dx"};
            row.h_ratio = h_ratio, row.n = cfg.n;
            if (integrator != sph::Integrator::euler)  // forward Euler: no Δt (its region misses iω)
              row.predicted = predicted, row.converged = converged, row.max_re = max_re;
            // Measured: bar::run from the pulse, bounded for the whole run or not.
            auto run = [cfg](double cfl) mutable {
              cfg.cfl = cfl;
              const bar::Result R = bar::run(cfg);
              return Run{R.blew_up, R.blew_up ? R.blowup_step : R.steps};
            };
            if (row.predicted > 0) {
              bisect(run, row.predicted, floor, tol, row);
            } else {
              const Run r = run(floor);
              if (r.grew) row.steps = r.steps;
              else bisect(run, limit, floor, tol, row);  // not seen growing: measure it after all
            }
            rows.push_back(row);
          }
        }
      }
    }

    // 3. The rod: forward Euler with mirror particles and with the paper's one-sided ends.
    if (scene != "bar") {
      rod::Config base;
      base.n = n ? std::size_t(n) : 41, base.times = {t_end};
      base.ends = ends == "insulated" ? rod::Case::insulated : rod::Case::both_hot;
      base.integrator = sph::Integrator::euler, base.weight = sph::Weight::absgrad;
      const double dx = rod::spacing(base), unit = base.kappa / (dx * dx);  // κ·Δt/Δx² per second of Δt
      for (double h_ratio : h_ratios)
        for (rod::Boundary boundary : {rod::Boundary::ghost, rod::Boundary::paper}) {
          rod::Config cfg = base;
          cfg.h_ratio = h_ratio, cfg.boundary = boundary;
          Row row{"rod", "euler", boundary == rod::Boundary::ghost ? "ghost" : "paper", "kappa*dt/dx^2"};
          row.h_ratio = h_ratio, row.n = cfg.n;
          const double dt_stable = rod::dt_stable(cfg);  // 2/ρ(κ D2), what rod::run uses
          row.predicted = dt_stable * unit;
          row.converged = 2 / sph::spectral_radius(rod::linear_rhs(cfg), cfg.n, 500 * converged_factor) * unit;
          // Measured: rod::run with Δt = dt_factor · 2/ρ(κ D2), i.e. κ·Δt/Δx² = D at dt_factor = D / predicted.
          auto run = [cfg, &row](double D) mutable {
            cfg.dt_factor = D / row.predicted;
            const rod::Result R = rod::run(cfg);
            return Run{R.blew_up, R.blew_up ? R.blowup_step : R.steps};
          };
          bisect(run, row.predicted, smallest * row.predicted, tol, row);
          rows.push_back(row);
        }
    }

    // 4. The table, one row per scene, integrator, boundary and h/Δx.
    ex::Output out(output);
    out.line("scene,integrator,boundary,unit,h_ratio,n,predicted,converged,measured,ratio,steps,max_re_per_transit");
    for (const Row& r : rows)
      out.row({r.h_ratio, double(r.n), r.predicted, r.converged, r.measured,
               r.predicted > 0 && r.measured > 0 ? r.predicted / r.measured : NAN, double(r.steps), r.max_re},
              r.scene + "," + r.integrator + "," + r.boundary + "," + r.unit);
    const std::string path = out.commit();

    // 5. Summary: the table for reading, then how far prediction and measurement lie apart.
    std::FILE* f = out.report();
    std::fprintf(f, "Largest stable dt, predicted (sph::spectral_radius, 500 iterations; converged: %d x) and measured\n",
                 converged_factor);
    std::fprintf(f, "(bisection to %g): bar in c*dt/dx, bounded for %g transits L/c; rod (%s) in kappa*dt/dx^2, to t = %g s\n",
                 tol, transits, ends.c_str(), t_end);
    std::fprintf(f, "  %-5s %-10s %-5s %5s %6s %10s %10s %10s %9s %7s %10s\n", "scene", "integrator", "ends", "h/dx",
                 "n", "predicted", "converged", "measured", "ratio", "steps", "ReL*L/c");
    std::fprintf(f, "  (ratio = predicted/measured; ReL*L/c = max Re lambda per transit, bar: above %g no dt is stable)\n",
                 unstable);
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
        if (r.predicted == 0) ++zero, zero_grew += r.measured == 0;
        if (r.predicted > 0 && r.measured > 0)
          pred = std::max(pred, std::abs(r.predicted / r.measured - 1)),
          conv = std::max(conv, std::abs(r.converged / r.measured - 1));
      }
      if (pred >= 0)
        std::fprintf(f, "  %s: where a dt is stable, |predicted/measured - 1| <= %.1e and |converged/measured - 1| <= %.1e\n",
                     which, pred, conv);
      if (zero > 0)
        std::fprintf(f, "  %s: %zu of the %zu rows predicted 0 (forward Euler; max Re lambda > %g per transit) grew at "
                     "%g x the ghost limit\n", which, zero_grew, zero, unstable, smallest);
    }
    if (path != "-") std::printf("wrote %s\n", path.c_str());
  });
}
