// fig4_stress_wave — Fig. 4 of the paper: a 1 GPa compressive pulse, 5.561 µs long, applied at
// the free end x = 0 of a steel bar fixed at x = L = 0.1 m; the stress history at mid-bar from
// CSPM against the modal superposition the paper took from SAP2000 (rebuilt here in closed
// form, 100 undamped fixed–free modes) and the exact solution by the method of images.
// Equations: Eq. 13 (v̇ = σ_,x/ρ, σ̇ = E v_,x), Eq. 10 for both derivatives, Eq. 14–15 (data,
// Δt = 0.3 Δx/c); the scene itself (exact solutions, the assembled system) is
// examples/scenes/bar.hpp. The same run in one plain file: examples/figures/fig4_plain.cpp.
//
// What to look at: at mid-bar the pulse passes as −1 GPa at t = 0.5 L/c (9.3 µs), comes back
// from the fixed end with the SAME sign at 1.5 L/c, returns from the free end as +1 GPa
// (tension) at 2.5 L/c, and so on, with period 4L/c (74 µs). CSPM rings behind each front
// (dispersion of a discontinuous pulse: the ringing grows with every transit); the modal sum
// has Gibbs wiggles at the fronts only. In --field, the stress doubles (−2 GPa) where the
// incident and reflected waves overlap at the fixed end (t ≈ 21.3 µs) and cancels at the free
// end while v doubles there (t ≈ 39.9 µs).
// Beyond the paper (docs/programs.md has every flag): --boundary paper (the paper's one-sided
// ends) and --integrator euler grow and stop with exit status 3; off the lattice (--jitter J)
// Eq. 10 loses summation by parts, --method sbp or sbp2 keep it (docs/findings.md, findings 6, 8);
// --pulse smooth shows each method's order; --method riemann removes the ringing (finding 9).
// A --cfl above the predicted limit is warned about before the run, a run above ~10 s announced.
//
// Build and run:   make && ./examples/fig4_stress_wave
// Sample runs:     ./examples/fig4_stress_wave --every 10 --field out/fig4_field.csv
//                  ./examples/fig4_stress_wave --n 101 --h-ratio 1.5 --integrator symplectic --t-end 40e-6 -o -
//                  ./examples/fig4_stress_wave --boundary paper     (stops: exit status 3)
//                  ./examples/fig4_stress_wave --jitter 0.45 --seed 3 --method sbp --kernel quintic
//                  ./examples/fig4_stress_wave --pulse smooth --jitter 0.45 --method sbp2 --h-ratio 2.5
// Writes CSV:      t_us,sigma_METHOD_GPa,sigma_modal_GPa,sigma_exact_GPa   (one row per K-th step;
//                  METHOD is --method: cspm, fd, sbp or sbp2)
//   --field FILE:  t_us,x,sigma_GPa,v,sigma_exact_GPa,v_exact   (the whole bar at t = T/2 + k·L/(2c),
//                  T the pulse length, k = 0, 1, …: the step nearest each; v in m/s; with
//                  --field-every K, every K-th step instead: one block of n rows per snapshot)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "examples/scenes/bar.hpp"
#include "examples/support/cli.hpp"
#include "examples/support/estimate.hpp"
#include "examples/support/output.hpp"
#include "sph.hpp"

namespace {

// The run as the flags ask for it: the scene's parameters (bar::Config, the paper's by default)
// and what to write.
struct Options {
  bar::Config cfg;
  long n = long(cfg.n), modes = cfg.modes, every = 1, field_every = 0;
  std::string integrator = "leapfrog", boundary = "ghost", method = "cspm", pulse = "square";
  std::string variables = "characteristic", field, output = "out/fig4_stress_wave.csv";
  bool progress = false, own_h = false;  // own_h: sbp2's own h/dx, --h-ratio not given
  ex::EstimateFlags est;  // --kernel, --graded, --jitter, --seed
};

ex::Cli command_line(Options& o) {
  bar::Config& cfg = o.cfg;
  ex::Cli cli("fig4_stress_wave",
              "Fig. 4: stress wave in an elastic bar (Eq. 13, Eq. 10), CSPM vs modal sum vs exact.\n"
              "Usage: fig4_stress_wave [options]");
  cli.integer("--n", o.n, 3, 1000000000000, "particles on [0, L], both ends included (refused when it would not fit in memory)");
  cli.real("--h-ratio", cfg.h_ratio, 0.5, 10, "smoothing length h / dx, dx = L / (n - 1) (not for fd, riemann: no kernel)", true);
  cli.real("--cfl", cfg.cfl, 0, 100, "c * dt / dx", true);
  cli.real("--t-end", cfg.t_end, 0, 1, "end of the run [s]", true);
  cli.real("--probe", cfg.probe, 0, cfg.L, "where the stress history is taken [m]");
  cli.choice("--pulse", o.pulse, {"square", "smooth"},
             "p(t) on 0 <= t < T: square = p0 (the paper's), smooth = p0 sin^2(pi t/T) (shows each method's order)");
  cli.choice("--integrator", o.integrator, {"euler", "symplectic", "leapfrog"},
             "time update: forward Euler, symplectic Euler, leapfrog (kick-drift-kick)");
  cli.choice("--boundary", o.boundary, {"paper", "ghost"},
             "ends: one-sided sums (paper) or mirror particles (not for sbp, sbp2, riemann: they close their ends themselves)");
  std::vector<std::string> methods = bar::method_names();
  methods.push_back("riemann");
  cli.choice("--method", o.method, methods,
             "derivatives: cspm = Eq. 10, fd = three-point differences, sbp = summation-by-parts operator, "
             "sbp2 = the same exact for quadratics (it takes h = 2.5 dx, 2 dx with the quintic, unless --h-ratio is given), riemann = the exact acoustic Riemann "
             "flux between neighbours on a limited reconstruction (its own one-pass MUSCL-Hancock step; no ringing)");
  cli.choice("--limiter", cfg.limiter, {"minmod", "vanleer", "mc", "superbee", "none"},
             "riemann: the slope limiter of its reconstruction (none: first order)");
  cli.choice("--variables", o.variables, {"characteristic", "primitive"},
             "riemann: limit sigma -+ rho c v (characteristic) or sigma and v apart (primitive: the wrong ones, to compare)");
  cli.real("--viscosity", cfg.viscosity, 0, 100,
           "alpha of an artificial viscosity nu = alpha h c / 6 on approaching pairs (0: none, the scheme bit for bit)");
  o.est.add(cli);
  cli.integer("--modes", o.modes, 0, 1000000, "fixed-free modes in the modal reference (0: none)");
  cli.integer("--every", o.every, 1, 1000000000, "write every K-th step");
  cli.text("--field", o.field, "FILE", "also write the whole bar at several times to FILE");
  cli.integer("--field-every", o.field_every, 0, 1000000000,
              "with --field: the whole bar every K-th step instead of at the default times (an animation)");
  cli.flag("--progress", o.progress, "show progress on standard error (shown anyway on a terminal for long runs)");
  cli.text("--output", o.output, "FILE", "CSV file to write, - for standard output", "-o");
  return cli;
}

// The flags into the scene's Config; refuses the combinations that do not apply.
void configure(Options& o, const ex::Cli& cli, int argc, char** argv) {
  bar::Config& cfg = o.cfg;
  cfg.n = std::size_t(o.n);
  cfg.modes = int(o.modes);
  cfg.pulse = o.pulse == "smooth" ? bar::Pulse::smooth : bar::Pulse::square;
  cfg.integrator = o.integrator == "euler"        ? sph::Integrator::euler
                   : o.integrator == "symplectic" ? sph::Integrator::symplectic
                                                  : sph::Integrator::leapfrog;
  cfg.boundary = o.boundary == "paper" ? bar::Boundary::paper : bar::Boundary::ghost;
  cfg.method = o.method;
  cfg.kernel = o.est.K();
  // sbp2 needs three neighbours a side: its own h unless --h-ratio says otherwise (the summary says which)
  o.own_h = o.method == "sbp2" && !ex::given(argc, argv, "--h-ratio");
  if (o.own_h) cfg.h_ratio = bar::sbp2_h_ratio(cfg.kernel);
  cfg.layout = o.est.layout(cli);
  cfg.primitive = o.variables == "primitive";
  for (const char* flag : {"--limiter", "--variables"})
    if (ex::given(argc, argv, flag) && o.method != "riemann")
      cli.error(std::string(flag) + " is riemann's reconstruction: add --method riemann (or drop " + flag + ")");
  if (o.method == "riemann")
    for (const char* flag : {"--integrator", "--boundary"})
      if (ex::given(argc, argv, flag))
        cli.error(std::string(flag) + " does not apply to --method riemann (its own one-pass MUSCL-Hancock steps, "
                  "its ends closed by their Riemann states): drop it");
  if ((o.method == "fd" || o.method == "riemann") && cfg.viscosity == 0)  // (the viscosity's pairs take h and the kernel)
    ex::refuse_unread(cli, argc, argv, o.method, {"--h-ratio", "--kernel"}, "it uses no kernel, unless --viscosity: " +
                      std::string(o.method == "fd" ? "its differences reach the nearest neighbours" : "a flux between neighbouring cells"));
  if (o.method == "sbp" || o.method == "sbp2")
    ex::refuse_unread(cli, argc, argv, o.method, {"--boundary"}, "its ends are its own, built into the operator");
  if (o.method == "riemann") o.integrator = "muscl-hancock";
  if (o.field_every > 0 && o.field.empty()) cli.error("--field-every needs --field FILE");
}

// The work, estimated before it starts (examples/support/estimate.hpp): refused when it cannot
// fit, announced when long. The snapshots' times are set here, once the steps are counted.
std::size_t estimate(Options& o, const ex::Cli& cli) {
  bar::Config& cfg = o.cfg;
  const std::size_t steps = ex::step_count(cfg.t_end, bar::time_step(cfg), "--t-end / --cfl");
  if (!o.field.empty() && o.field_every == 0) cfg.snapshots = bar::snapshot_times(cfg, steps);
  if (o.field_every > 0) {
    if (double(steps) / double(o.field_every) > 1e6)
      cli.error("--field-every " + std::to_string(o.field_every) + " asks for more than 10^6 snapshots; take a larger K");
    for (std::size_t k = 0; k <= steps; k += std::size_t(o.field_every))
      cfg.snapshots.push_back(double(k) * bar::time_step(cfg));
  }
  const double N = double(cfg.n), levels = double(steps) + 1, snaps = double(cfg.snapshots.size());
  // The march and the operators' build as the scene counts them (bar::run_cost: they grow with
  // the neighbours of a row, so with h), plus the modal reference at every level: about 25 ns a
  // mode (square pulse; the smooth one's closed form about 45).
  const bar::Cost run = bar::run_cost(cfg);
  const double modal = (cfg.pulse == bar::Pulse::smooth ? 45e-9 : 25e-9) * double(cfg.modes) * levels;
  // memory: the run's peak; the history; the snapshots
  const double memory = run.bytes + levels * 32 + snaps * N * 16;
  // the history of 4 columns, and the field's snapshots of 6 on the field's own file system
  ex::Work(N * double(steps), levels / double(o.every), 4, memory)
      .ns_each(run.step_ns).plus(modal).plus(run.build_seconds, "building the " + cfg.method + " operators")
      .also_writing(o.field, snaps * N, 6).check("fig4_stress_wave", o.output);
  return steps;
}

// Warns when the requested step exceeds the predicted limit: Δt·ω_max ≤ 2 for symplectic Euler
// and leapfrog. The Gershgorin bound on ω_max costs nothing and never over-estimates the limit;
// only a --cfl above it pays for the power iteration that finds the limit itself. Forward Euler
// has no stable step on a wave.
void warn_about_step(const bar::System& S, const Options& o) {
  const bar::Config& cfg = S.cfg;
  if (bar::is_riemann(cfg)) {
    // The one-pass step upwinds each characteristic variable: a cell may pass on at most what
    // it holds, c·Δt ≤ H_I, in every reconstructed cell (on equal cells that is the bound under
    // which the limiters make no new extrema; the two end cells take their outflow implicitly
    // and have none). Measured: bounded up to about 1.1 on jitter 0.3, growth at 1.4.
    const double smallest = bar::riemann_smallest_cell(S);
    if (cfg.cfl > smallest * (1 + 1e-12))  // both in spacings
      std::fprintf(stderr, "fig4_stress_wave: warning: c*dt = %.3g of the smallest cell (%.3g dx): above 1 the "
                   "upwind step passes on more than a cell holds; expect new extrema or growth (--cfl %.3g or "
                   "less keeps it)\n", cfg.cfl / smallest, smallest, bar::three_digits_below(smallest));
  } else if (cfg.integrator == sph::Integrator::euler) {
    std::fprintf(stderr, "fig4_stress_wave: warning: forward Euler grows on an undamped wave for every dt (its "
                         "stability region misses the imaginary axis), so --cfl %g will too; use --integrator "
                         "symplectic or leapfrog\n", cfg.cfl);
  } else if (cfg.cfl > bar::safe_cfl(S)) {
    if (const double limit = bar::stable_cfl(S); cfg.cfl > limit)
      std::fprintf(stderr, "fig4_stress_wave: warning: --cfl %g exceeds the predicted stability limit c*dt/dx = %.6g "
                           "of %s at h/dx = %g (dt*omega_max <= 2, omega_max the spectral radius of the assembled "
                           "operator); expect growth\n", cfg.cfl, limit, o.integrator.c_str(), cfg.h_ratio);
  }
  // The viscous step is explicit too (bar_viscosity.cpp): within Δt ρ(N) ≤ 2 it only removes energy.
  if (const double number = S.viscous_number(); number > 2)
    std::fprintf(stderr, "fig4_stress_wave: warning: the viscous step dt*rho(N) = %.3g exceeds 2, the explicit viscous "
                 "step's own limit: the viscosity may make energy and the run grow; --viscosity %.3g or less keeps it\n",
                 number, bar::three_digits_below(cfg.viscosity * 2 / number));
}

// A run that grew: said, and the program stops with status 3 before any file is written.
void stop_if_grown(const bar::Result& R, const bar::Config& cfg) {
  if (!R.blew_up) return;
  std::fprintf(stderr, "fig4_stress_wave: the solution grew without bound at step %zu (t = %.4g us): %s.\nLikely cause: %s\n",
               R.blowup_step, R.blowup_time * 1e6,
               R.energy_grew ? (cfg.integrator == sph::Integrator::symplectic
                                    ? "its modified energy passed four times its start plus the work done on the bar"
                                    : "the energy passed twice the work done on the bar (the energy ledger)")
                             : ("|sigma| above " + ex::fmt(cfg.blowup * std::abs(cfg.p0) * 1e-9, 6) +
                                " GPa, not finite, or (forward Euler) the energy 1.5 times its value after the pulse").c_str(),
               bar::blowup_cause(cfg).c_str());
  throw ex::Exit{3};
}

// The history at the probe, every K-th step (the last step always), and the field.
void write(ex::Output& out, ex::Output* field, const bar::Result& R, const Options& o) {
  const bar::Config& cfg = o.cfg;
  out.line("t_us,sigma_" + o.method + "_GPa,sigma_modal_GPa,sigma_exact_GPa");
  for (std::size_t k = 0; k < R.t.size(); ++k)
    if (k % std::size_t(o.every) == 0 || k + 1 == R.t.size())
      out.row({R.t[k] * 1e6, R.sigma[k] * 1e-9, cfg.modes > 0 && cfg.probe > 0 ? R.sigma_modal[k] * 1e-9 : NAN, R.sigma_exact[k] * 1e-9});
  if (!field) return;
  field->line("t_us,x,sigma_GPa,v,sigma_exact_GPa,v_exact");
  for (const bar::Snapshot& s : R.snapshots)
    for (std::size_t I = 0; I < R.x.size(); ++I)
      field->row({s.t * 1e6, R.x[I], s.sigma[I] * 1e-9, s.v[I], bar::sigma_images(cfg, R.x[I], s.t) * 1e-9,
                  bar::v_images(cfg, R.x[I], s.t)});
}

// Why a scheme made energy, in a few words (finding 9 has the ledger).
std::string why_created(const bar::Config& cfg) {
  if (cfg.method == "riemann")
    return cfg.limiter == "superbee" ? "superbee is compressive, it steepens more than upwinding removes (finding 9)"
                                     : "a limited reconstruction can gain a little in a step where the cells vary (finding 9)";
  if (cfg.boundary == bar::Boundary::paper && !bar::own_ends(cfg)) return "the paper's one-sided ends are not summation by parts (finding 4)";
  if (!cfg.layout.uniform() && !bar::own_ends(cfg)) return "off the lattice " + cfg.method + " is not summation by parts (finding 6)";
  return "not expected here";
}

// The energy ledger (bar::run; docs/findings-record.md, finding 9) in words: per unit area of the bar's
// section, the energy the scheme keeps (leapfrog's modified energy), the work its ends did, and
// what it removed (> 0: viscosity, upwinding) or made (< 0) beyond round-off (1e-12 of the work).
void energy_summary(std::FILE* r, const bar::Result& R, const Options& o) {
  const double scale = std::max({std::abs(R.work), R.energy_start, R.energy_end});
  const double kept = scale > 0 ? R.dissipated / scale : 0.0, step = scale > 0 ? R.least_step / scale : 0.0;
  const double exact = bar::exact_work(o.cfg, R.t.back());
  std::fprintf(r, "  energy [J/m^2]: %.6g at the start%s, %.6g at the end; the scheme's work through its ends %.6g "
               "(the bar's, exactly: %.6g; %+.2g of it)\n", R.energy_start,
               R.energy_start < 0   ? " (negative: dt is above leapfrog's limit, the run cannot stay bounded)"
               : R.energy_start > 0 ? " (not 0: the pulse already acts on the end particle at t = 0)" : "",
               R.energy_end, R.work, exact, exact > 0 ? R.work / exact - 1 : 0.0);
  std::fprintf(r, "  dissipated (the work minus the change of energy) %.6g = %.3g of the work%s: %s\n", R.dissipated, kept,
               R.least_step < INFINITY ? (", least in one step " + ex::fmt(step, 3)).c_str() : "",
               kept < -1e-12 || step < -1e-12 ? ("the scheme CREATED energy: " + why_created(o.cfg)).c_str()
               : kept > 1e-12 ? "removed by the scheme" : "none beyond round-off");
}

// The error at the probe against the method of images, over every step, and the energy ledger.
void summary(std::FILE* r, const bar::Result& R, const Options& o) {
  const bar::Config& cfg = o.cfg;
  const std::string& method = o.method;
  const bool kernel_free = method == "fd" || method == "riemann";  // (only their viscosity takes h and a kernel)
  const std::string h = kernel_free && cfg.viscosity == 0
                            ? "no kernel"
                            : "h = " + ex::fmt(cfg.h_ratio, 6) + " dx" + (o.own_h ? " (sbp2's own)" : "") + ", " +
                                  cfg.kernel.name + " kernel" + (kernel_free ? " (the viscosity's)" : "");
  std::fprintf(r, "Fig. 4: stress at x = %g m, %s pulse; %zu particles (%s), %s, c*dt/dx = %g "
               "(dt = %.4g ns), %s, %s ends, %s\n", cfg.probe, o.pulse.c_str(), cfg.n, cfg.layout.describe().c_str(),
               h.c_str(), cfg.cfl, R.dt * 1e9, o.integrator.c_str(),
               bar::own_ends(cfg) ? "summation-by-parts" : method == "riemann" ? "Riemann-state" : o.boundary.c_str(),
               (method + (method == "riemann" ? " (" + cfg.limiter + ")" : "") +
                (method == "riemann" && cfg.primitive ? ", primitive variables" : "") +
                (cfg.viscosity > 0 ? ", viscosity alpha = " + ex::fmt(cfg.viscosity, 6) : "")).c_str());
  std::fprintf(r, "  %zu steps to t = %.4g us (%.2f transits L/c)\n", R.steps, R.t.back() * 1e6,
               R.t.back() / (cfg.L / bar::wave_speed(cfg)));
  std::fprintf(r, "  relative L1 error at the probe against the method of images (all steps):\n");
  std::fprintf(r, "    %-8s %.4f\n", method.c_str(), R.l1);
  if (cfg.modes > 0 && cfg.probe == 0)  // (bar::Modal: the series holds for x > 0 only)
    std::fprintf(r, "    modal    none at x = 0: every mode vanishes there, where sigma = p(t) (its CSV column is nan)\n");
  else if (cfg.modes > 0)
    std::fprintf(r, "    modal    %.4f  (%d modes)\n", R.l1_modal, cfg.modes);
  std::fprintf(r, "  largest |sigma| at the probe: %.4f GPa (exact %.4g); anywhere on the bar: %.4f GPa (exact %.4g, "
               "at the fixed end)\n", R.max_probe * 1e-9, std::abs(cfg.p0) * 1e-9, R.max_bar * 1e-9,
               2 * std::abs(cfg.p0) * 1e-9);
  if (cfg.pulse == bar::Pulse::square && method != "riemann" && R.l1 > 1e-3)
    std::fprintf(r, "  most of that error is ringing behind the fronts: a centred scheme disperses the pulse's jumps "
                 "(docs/findings.md, finding 9; --method riemann does not ring, --pulse smooth shows each method's order)\n");
  // cspm off the lattice is not summation by parts: it may grow too slowly for the run to stop
  // (docs/findings-record.md, finding 6: 3e-2 to 8e-2 per transit at jitter 0.1). Said, not silent.
  if (method == "cspm" && !cfg.layout.uniform())
    std::fprintf(r, "  note: cspm on this layout (%s) is not summation by parts: it may grow more slowly than this run "
                 "shows; ./examples/stability --map --n %zu --h-ratios %g --jitter %g --seeds %u gives its growth rate "
                 "(column %s), --method sbp does not grow\n",
                 cfg.layout.describe().c_str(), std::min<std::size_t>(cfg.n, bar::max_exact_n), cfg.h_ratio,
                 cfg.layout.jitter, cfg.layout.seed, cfg.layout.graded ? "graded" : ("j=" + ex::fmt(cfg.layout.jitter, 6)).c_str());
  if (R.ledger) energy_summary(r, R, o);
  else if (o.cfg.integrator == sph::Integrator::symplectic)
    std::fprintf(r, "  energy ledger: leapfrog's and riemann's; symplectic Euler's own modified energy only guards the run\n");
  else
    std::fprintf(r, "  energy ledger: leapfrog's and riemann's; forward Euler keeps no energy on a wave (it grows)\n");
}

}  // namespace

int main(int argc, char** argv) {
  return ex::run("fig4_stress_wave", [&] {
    // 1. Parameters: the paper's (bar::Config) unless a flag says otherwise.
    Options o;
    ex::Cli cli = command_line(o);
    cli.parse(argc, argv);
    configure(o, cli, argc, argv);

    // 2. The outputs, opened now so that a path that cannot be written fails before the work
    //    (two spellings of one file are refused by ex::Output), and the work, estimated first.
    //    Standard output stays pure CSV: the summary goes to standard error when either output
    //    is standard output, by file identity (ex::Output decides: "-", or a path that names it).
    ex::Output out(o.output);
    std::unique_ptr<ex::Output> field;  // committed only once the history is in place
    if (!o.field.empty()) field = std::make_unique<ex::Output>(o.field, "--field");
    std::FILE* r = (out.is_stdout() || (field && field->is_stdout())) ? stderr : stdout;
    const std::size_t steps = estimate(o, cli);

    // 3. The system of Eq. 13, built once, and its time step checked against the limit.
    const bar::System S(o.cfg);
    warn_about_step(S, o);

    // 4. March Eq. 13 (bar::run: leapfrog by default, the probe, the ledger, the guards).
    ex::Progress shown(double(steps), o.progress);
    const bar::Result R = bar::run(S, steps, [&](std::size_t k) { shown.tick(double(k)); });
    stop_if_grown(R, o.cfg);

    // 5. Write the history (and the field), 6. the summary.
    write(out, field.get(), R, o);
    const std::string path = out.commit();
    const std::string field_path = field ? field->commit() : "";
    summary(r, R, o);
    if (path != "-") std::fprintf(r, "wrote %s\n", path.c_str());
    if (!field_path.empty() && field_path != "-") std::fprintf(r, "wrote %s\n", field_path.c_str());
  });
}
