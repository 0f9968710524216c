// bench — how fast the bar of Fig. 4 (examples/scenes/bar.hpp) marches, against the loop a skilled
// person would write for speed, measured as ratios of timings taken in the same run (the
// machine is shared: absolute times drift, ratios less). Every time is the median of --repeats
// timings; within each repeat every size and variant is timed in turn, so that a slow spell of
// the machine hits all of them alike.
//
// The scene is bar::Config's: uniform layout, h/Δx = 1.2 (cubic kernel: support 2.4Δx, so a row
// of Eq. 10 reads 5 particles), c·Δt/Δx = 0.3, leapfrog, mirror ends (bar::Boundary::ghost).
//   1. The march, in ns per particle-step, at each --sizes n over --work / n steps, at least
//      --min-steps (the same steps for every variant; at the largest n the minimum gives more
//      particle-steps than --work, so that what a run pays once does not swamp the few steps).
//      What bar::run pays once is the first touch of its state and scratch (the kernel zeroes
//      each fresh page: about 20 ns a particle at 10⁶, 50 at 10⁷) and its first and last energy:
//      a few per cent of 1000 steps at 10⁶ (--work 1e9) and about 0.15 ns a particle-step over
//      500 at 10⁷ (the minimum), where 200 steps left 0.1–0.3 ns above the steady rate:
//        fused      — the baseline (struct Fused): a hand-written leapfrog in its staggered form
//                     (one kick and one drift a step), σ and v in arrays with two ghost cells at
//                     each end for the mirror values, the 5-tap stencil of Eq. 10 on the uniform
//                     layout, one pass over the particles per half-step, no temporaries;
//        cspm-run   — what the program runs: bar::run on a bar::System built beforehand (modal
//                     reference off), i.e. sph::march through the System's fields() plus bar::run's
//                     bookkeeping at every level (growth test, probe, exact solution);
//        cspm-march — the same march without the bookkeeping (sph::march, a level that does
//                     nothing): run minus march is what the bookkeeping costs;
//        fd-run, fd-march — the same two with method fd (three-point differences);
//        sbp-run    — bar::run with method sbp (the summation-by-parts operator, its own ends);
//        triad      — the bandwidth bound (Triad below): two passes a step of y = y + s·x over two
//                     arrays of n, the 48 bytes per particle-step any march of the bar moves;
//        riemann-run — with --riemann only: bar::run with method riemann (the Riemann flux, limiter
//                     mc, one MUSCL-Hancock pass a step), in a table of its own against cspm-run.
//      fused and cspm-march must end on the same σ to round-off; the output says how close.
//      Building bar::System is timed apart (the build column).
//   2. The whole program a user runs: examples/fig4_stress_wave --n N (otherwise its defaults)
//      end to end as a child process, its CSV formatted and written to -o /dev/null, at each --whole-sizes N
//      over --work / N steps (at least --min-steps; equal particle-steps at every N otherwise):
//      its wall time per particle-step, its ratio to cspm-run at the same N, and its peak resident
//      memory per particle (getrusage RUSAGE_CHILDREN ru_maxrss, the children run in increasing
//      N). A child that takes longer than --long seconds is timed once.
//
// What to look at: the ratios cspm-run / fused, fd-run / fused and sbp-run / fused at every n
// (how far the program's march is from the hand-written loop, both compiled with the same
// flags: the fused loop at 10⁴, in cache, is the machine's compute bound for this stencil);
// cspm-run / triad at 10⁶ and 10⁷ (how far from the bandwidth bound once the state leaves the
// caches); run / march (the bookkeeping); whether ns per particle-step stays flat from 10³ to
// 10⁷; and for the whole program, whether its time per particle-step at 10⁶ stays near that at
// 10⁴ (work done once per run, a power iteration or a build, grows the ratio as the steps
// shrink), and its bytes per particle. Every program links examples/support/huge_pages.cpp:
// without it, the page faults of the ~70 MB a 10⁶-particle build first touches can cost more
// than its arithmetic on a virtual machine, a whole-program ratio that grows with n.
//
// Build and run:   make && ./examples/bench           (make bench runs it and pastes the tables
//                                                      into docs/speed.md; it prints its duration)
// Sample runs:     ./examples/bench --quick -o -      (a few seconds: a smoke test, too small to judge)
//                  ./examples/bench --sizes 1e4,1e6 --work 4e7 --repeats 9 --whole-sizes 1e4
// Writes CSV:      experiment,variant,n,steps,repeats,seconds,ns_per_particle_step,ratio,bytes_per_particle,max_diff
//                  (one row per measurement; seconds: the median; ratio: to fused at the same n
//                  (march) or to cspm-run (whole); bytes_per_particle: the child's peak resident
//                  memory / n (whole), nan otherwise; max_diff: |σ − σ_fused|/|p0| (cspm-march), nan
//                  where not compared)
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "examples/scenes/bar.hpp"
#include "examples/support/fast.hpp"
#include "examples/support/cli.hpp"
#include "examples/support/output.hpp"
#include "sph.hpp"
#include "examples/support/estimate.hpp"
#include "examples/studies/timing.hpp"

namespace {

using sph::Vec;
using timing::Clock;
using timing::median;
using timing::seconds_since;
// Times each task once per repeat, in turn; returns the median time of each. done() is called
// after every timing (a progress display).
std::vector<double> medians(const std::vector<std::function<void()>>& tasks, int repeats,
                            const std::function<void()>& done) {
  std::vector<std::vector<double>> t(tasks.size());
  for (int r = 0; r < repeats; ++r)
    for (std::size_t k = 0; k < tasks.size(); ++k) {
      const auto t0 = Clock::now();
      tasks[k]();
      t[k].push_back(seconds_since(t0));
      done();
    }
  std::vector<double> m;
  for (const auto& v : t) m.push_back(median(v));
  return m;
}

// The baseline: the bar's leapfrog written for speed. Eq. 10 on a uniform layout is one
// antisymmetric stencil, u_,x,I = c1 (u_{I+1} − u_{I−1}) + c2 (u_{I+2} − u_{I−2}), with
// c_k = W_k / (Δx Σ_j j W_j), W_k = ∂w/∂x at distance kΔx (the cells are all Δx); the mirrors
// (ghost cells 0, 1 and N + 2, N + 3 of the padded arrays) make every real row that stencil.
struct Fused {
  static constexpr std::size_t G = 2;  // ghost cells at each end: the stencil's reach (the loops' offsets)
  bar::Config cfg;
  std::size_t N;
  double dt, k1, k2, s1, s2;  // the stencil scaled for the kick (1/ρ) and the drift (E)
  Vec v, sigma;               // N + 2G values: ghosts, the particles, ghosts

  explicit Fused(const bar::Config& c) : cfg(c), N(c.n), dt(bar::time_step(c)), v(c.n + 2 * G), sigma(c.n + 2 * G) {
    const double dx = bar::spacing(cfg), h = cfg.h_ratio * dx;
    if (!(cfg.kernel.support * h > 2 * dx && cfg.kernel.support * h <= 3 * dx))
      throw std::invalid_argument("the fused loop is written for 5 taps: kernel support between 2 and 3 spacings");
    const auto W = [&](double k) { return cfg.kernel.dw_ds(k * dx / h, h) / h; };  // ∂w/∂x at x_J − x_I = kΔx > 0
    const double D = 2 * dx * dx * (1 * W(1) + 2 * W(2));  // Σ_j (x_j − x_I) W_j Δx_j over j = ±1, ±2 (W odd in j)
    const double c1 = W(1) * dx / D, c2 = W(2) * dx / D;  // Eq. 10: W_k Δx_J / Σ_j (x_j − x_I) W_j Δx_j
    k1 = c1 / cfg.rho;
    k2 = c2 / cfg.rho;
    s1 = c1 * cfg.E;
    s2 = c2 * cfg.E;
  }
  // v += a·D_σ σ / ρ (σ's ghosts: odd about p(t) at x = 0, even at x = L), then v_N = 0.
  FAST_INLINE void kick(double t, double a) {
    double* s = sigma.data() + G;
    const double g = bar::p(cfg, t);
    s[-1] = 2 * g - s[1];
    s[-2] = 2 * g - s[2];
    s[N] = s[N - 2];
    s[N + 1] = s[N - 3];
    double* u = v.data() + G;
    stencil(N, a * k1, a * k2, sigma.data(), u);  // σ_{I+k} = sigma[I + G + k]: unsigned indices only
    u[N - 1] = 0;  // fixed at x = L (Eq. 15)
  }
  // σ += a·E D_v v (v's ghosts: even at x = 0, odd about 0 at x = L), then σ_1 = p(t) at the time t
  // σ reaches.
  FAST_INLINE void drift(double t, double a) {
    double* u = v.data() + G;
    u[-1] = u[1];
    u[-2] = u[2];
    u[N] = -u[N - 2];
    u[N + 1] = -u[N - 3];
    double* s = sigma.data() + G;
    stencil(N, a * s1, a * s2, v.data(), s);  // v_{I+k} = v[I + G + k]
    s[0] = bar::p(cfg, t);  // σ(0, t) = p(t) (Eq. 14)
  }
  // out_I += b1 (q_{I+1} − q_{I−1}) + b2 (q_{I+2} − q_{I−2}), q padded by G: the arrays as restrict
  // parameters, as a skilled hand writes it (the compiler takes restrict on parameters only, and
  // guards a loop over local pointers with overlap tests: 0.67 against 0.56–0.6 ns a
  // particle-step at 10⁶ here); kick and drift are this loop.
  static FAST_INLINE void stencil(std::size_t N, double b1, double b2, const double* __restrict q, double* __restrict out) {
    // hot loop: fused stencil (scripts/bench reports whether it vectorized)
    for (std::size_t I = 0; I < N; ++I) out[I] += b1 * (q[I + 3] - q[I + 1]) + b2 * (q[I + 4] - q[I]);
  }
  // From rest, `steps` steps: the opening half kick, then a drift and a (double) kick a step.
  // From fast::narrow_from particles on with vectors of at most 256 bits, as the program's march
  // (examples/support/fast.hpp says why): the two are compiled and chosen alike.
  void march(std::size_t steps) {
    if (FAST_HAS_NARROW && N >= fast::narrow_from) march_narrow(steps);
    else march_body(steps);
  }
  FAST_NARROW_VECTORS void march_narrow(std::size_t steps) { march_body(steps); }
  FAST_INLINE void march_body(std::size_t steps) {
    std::fill(v.begin(), v.end(), 0.0);
    std::fill(sigma.begin(), sigma.end(), 0.0);
    sigma[G] = bar::p(cfg, 0);
    kick(0, dt / 2);
    for (std::size_t n = 1; n <= steps; ++n) {
      const double t = double(n) * dt;
      drift(t, dt);
      kick(t, n == steps ? dt / 2 : dt);
    }
  }
  Vec sigma_real() const { return Vec(sigma.begin() + G, sigma.begin() + long(G + N)); }
};

// The bandwidth bound: each half-step of any march of the bar reads one field and updates the
// other (the kick reads σ and rewrites v, the drift reads v and rewrites σ), 24 bytes per
// particle at the least, 48 a step. The triad y = y + s·x (STREAM's triad with its result in
// one of its inputs) over two arrays of n moves exactly that, so two passes of it take the
// least time a step of n particles can take when the state does not fit in a cache: no march
// can beat it by more than what its neighbours' reuse saves (nothing: each value is read once a
// pass). Within a cache it measures that cache, and the fused loop's arithmetic is the bound.
struct Triad {
  Vec x, y;  // the state's two fields, touched once here (no first touch in the timings)
  explicit Triad(std::size_t n) : x(n, 1.0), y(n, 0.0) {}
  void march(std::size_t steps) {
    const std::size_t n = x.size();
    const double* __restrict xp = x.data();
    double* __restrict yp = y.data();
    for (std::size_t k = 0; k < 2 * steps; ++k) {  // two passes a step; ± keeps y bounded
      const double s = k % 2 ? -1e-3 : 1e-3;
      // hot loop: triad (scripts/bench reports whether it vectorized)
      for (std::size_t i = 0; i < n; ++i) yp[i] += s * xp[i];
      // (the passes stay apart: without this fence the compiler may interchange the two loops,
      // which keeps each y_I in a register over every pass and measures no memory at all)
      std::atomic_signal_fence(std::memory_order_seq_cst);
    }
  }
};

// One size of the march experiment: the fused loop and the program's systems (cspm, fd), built once.
struct Size {
  std::size_t n, steps;
  std::unique_ptr<bar::System> cspm, fd, sbp, riemann;  // riemann: with --riemann only
  std::unique_ptr<Fused> fused;
  std::unique_ptr<Triad> triad;
  double build_s = 0;  // building bar::System for cspm [s]
  Vec sigma_march;     // σ after cspm-march's steps, to compare with fused
  Size(const bar::Config& base, std::size_t n_, std::size_t steps_, bool with_riemann) : n(n_), steps(steps_) {
    bar::Config c = base;
    c.n = n;
    const auto t0 = Clock::now();
    cspm = std::make_unique<bar::System>(c);
    build_s = seconds_since(t0);
    c.method = "fd";
    fd = std::make_unique<bar::System>(c);
    c.method = "sbp";
    sbp = std::make_unique<bar::System>(c);
    if (with_riemann) {
      c.method = "riemann";
      riemann = std::make_unique<bar::System>(c);
    }
    c.method = "cspm";
    fused = std::make_unique<Fused>(c);
    triad = std::make_unique<Triad>(n);
  }
  // The march of bar::run without its bookkeeping.
  static Vec march(const bar::System& S, std::size_t steps) {
    Vec v(S.cfg.n, 0), sigma(S.cfg.n, 0);
    sigma[0] = bar::p(S.cfg, 0);
    sph::march(S.cfg.integrator, S.fields(), 0, S.dt, steps, v, sigma,
               [](std::size_t, double, const Vec&, const Vec&) { return true; });
    return sigma;
  }
};

double max_diff(const Vec& a, const Vec& b, double scale) {
  double d = 0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return a.size() == b.size() ? d / scale : NAN;
}

std::vector<std::size_t> counts(const ex::Cli& cli, const std::string& flag, const std::vector<double>& v) {
  std::vector<std::size_t> n;
  for (double x : v) {
    if (x != std::floor(x)) cli.error(flag + " expects whole numbers of particles, got " + ex::fmt(x, 6) + " (not an integer)");
    n.push_back(std::size_t(x));
  }
  std::sort(n.begin(), n.end());
  return n;
}

// The directory of this executable (the figure programs are built beside it).
std::string own_directory() {
  char buf[4096];
  const ssize_t k = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (k <= 0) return "examples";
  const std::string p(buf, std::size_t(k));
  const auto slash = p.find_last_of('/');
  return slash == std::string::npos ? "." : p.substr(0, slash);
}

std::string quoted(const std::string& s) {  // for the shell: '…' with ' as '\''
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

struct Child {
  double seconds = 0;
  std::size_t steps = 0;   // as the program reported them
  double peak_bytes = 0;   // ru_maxrss of the children so far, bytes
};
// Runs command (a figure program writing its CSV to /dev/null, formatted and written as to any
// file, and its summary to standard output, read here), returns its wall time, the steps it
// reports ("N steps to t = ...") and the peak resident memory of all children so far.
Child run_child(const std::string& command) {
  Child c;
  const auto t0 = Clock::now();
  std::FILE* p = ::popen(("exec " + command).c_str(), "r");
  if (!p) throw std::runtime_error("cannot start: " + command);
  std::string text;
  char buf[4096];
  for (std::size_t got; (got = std::fread(buf, 1, sizeof buf, p)) > 0;) text.append(buf, got);
  const int status = ::pclose(p);
  c.seconds = seconds_since(t0);
  if (status != 0) throw std::runtime_error("'" + command + "' failed (status " + std::to_string(status) + "):\n" + text);
  const auto at = text.find(" steps to t =");
  std::size_t k = at == std::string::npos ? 0 : at;
  while (k > 0 && std::isdigit(static_cast<unsigned char>(text[k - 1]))) --k;
  if (at == std::string::npos || k == at) throw std::runtime_error("'" + command + "' did not report its steps:\n" + text);
  c.steps = std::stoul(text.substr(k, at - k));
  struct rusage ru {};
  ::getrusage(RUSAGE_CHILDREN, &ru);
  c.peak_bytes = double(ru.ru_maxrss) * 1024;  // Linux: kilobytes
  return c;
}
// The options (--help lists them); the scene is bar::Config's: uniform, h/Δx = 1.2,
// Δt = 0.3 Δx/c, leapfrog, ghost ends.
struct Options {
  long repeats = 5;                                      // timings per measurement (median)
  std::vector<double> sizes = {1e3, 1e4, 1e5, 1e6, 1e7};  // particles of the march [-]
  std::vector<double> whole_sizes = {1e4, 1e6, 1e7};     // particles of the whole-program runs [-]
  double work = 1e9;                                     // particle-steps per size and variant [-] (see the banner)
  long min_steps = 500;                                  // at least this many steps per size [-]
  double long_s = 30;                                    // a whole-program run longer than this [s]: timed once
  std::string program;                                   // the figure program (default: beside bench)
  bool no_whole = false, with_riemann = false, quick = false, show_progress = false;
  std::string output = "out/bench.csv";
  std::size_t steps_for(std::size_t n) const {  // --work / n steps, at least --min-steps
    return std::max(std::size_t(min_steps), std::size_t(work / double(n)));
  }
};

// Fills o from the command line; the Cli is returned for the refusals that follow.
ex::Cli parse(int argc, char** argv, Options& o) {
  ex::Cli cli("bench",
              "Speed of the bar (Fig. 4): the program's march (cspm, fd) against a hand-fused leapfrog loop,\n"
              "in ns per particle-step from 1e3 to 1e7 particles, and the whole fig4_stress_wave program end to end.\n"
              "Usage: bench [options]");
  cli.integer("--repeats", o.repeats, 1, 999, "timings per measurement; the median is kept");
  cli.reals("--sizes", o.sizes, 51, 1e8, "particle counts of the march (whole numbers)");
  cli.reals("--whole-sizes", o.whole_sizes, 51, 1e8, "particle counts of the whole-program runs (whole numbers)");
  cli.flag("--no-whole", o.no_whole, "skip the whole-program runs");
  cli.real("--work", o.work, 1, 1e12, "particle-steps per size and variant (steps = work / n, at least --min-steps)");
  cli.integer("--min-steps", o.min_steps, 1, 1000000000, "steps per size at least (the largest n: more than --work)");
  cli.real("--long", o.long_s, 0, 1e6, "a whole-program run longer than this [s] is timed once");
  cli.text("--program", o.program, "PATH", "the figure program to run whole (default: fig4_stress_wave beside bench)");
  cli.flag("--riemann", o.with_riemann, "also time bar::run with method riemann (against cspm-run, in a table of its own)");
  cli.flag("--quick", o.quick, "a run of a few seconds (smoke test), too small to judge the ratios");
  cli.flag("--progress", o.show_progress, "show progress on standard error (shown anyway on a terminal for long runs)");
  cli.text("--output", o.output, "FILE", "CSV file to write, - for standard output", "-o");
  for (int i = 1; i < argc; ++i)  // --quick sets the defaults; the other flags apply on top of it
    if (std::string(argv[i]) == "--quick") {
      o.sizes = {1e3, 1e4};
      o.whole_sizes = {1e3, 1e4};
      o.work = 2e6;
      o.repeats = 1;
    }
  cli.parse(argc, argv);
  return cli;
}

// One run of the whole program: --t-end (steps + 1/2)·Δt, from which it counts `steps` steps
// itself (floor(t_end/Δt)), and what time_whole_program measured.
struct WholeRun {
  std::size_t n, steps;
  std::string t_end;
  double wall = NAN, ns_ps = NAN, bytes = NAN;  // median wall time [s], per particle-step [ns], peak memory per particle [B]
  std::size_t timings = 0;
};

// The whole program's runs, one per --whole-sizes n (none with --no-whole); refuses sizes that
// are not whole, a program that is not there, and an end time past fig4_stress_wave's 1 s.
std::vector<WholeRun> whole_runs(const ex::Cli& cli, Options& o, const bar::Config& base) {
  const std::vector<std::size_t> whole_ns = counts(cli, "--whole-sizes", o.whole_sizes);
  if (o.program.empty()) o.program = own_directory() + "/fig4_stress_wave";
  if (!o.no_whole && ::access(o.program.c_str(), X_OK) != 0)
    cli.error("--program '" + o.program + "' is not an executable (build it: make examples/fig4_stress_wave)");
  std::vector<WholeRun> runs;
  if (!o.no_whole)
    for (std::size_t n : whole_ns) {
      bar::Config c = base;
      c.n = n;
      const std::size_t steps = o.steps_for(n);
      const double dt = bar::time_step(c), t_end = (double(steps) + 0.5) * dt;
      if (t_end > 1)
        cli.error("--work / --min-steps: " + std::to_string(steps) + " steps at n = " + std::to_string(n) +
                  " (--whole-sizes) would need fig4_stress_wave --t-end " + ex::fmt(t_end, 4) +
                  " s, above its limit of 1 s; give a smaller --work");
      if (ex::step_count(t_end, dt, "--work / --whole-sizes") != steps)
        throw std::logic_error("bench: --t-end " + ex::fmt(t_end) + " does not give " + std::to_string(steps) + " steps");
      runs.push_back({n, steps, ex::fmt(t_end)});
    }
  return runs;
}

// The work, estimated before any timing, in particle-steps at about 3 ns each (the marches
// measured here run at 2–3 ns; a build of bar::System costs about 170 of them per particle,
// the whole program about 230 per particle beyond its steps). Memory: every size of the march
// is built before the timings and kept (about 160 B per particle: positions, the three systems'
// state, the fused arrays, the march's own v and σ); the whole-program children run first, one
// at a time (about 120 B per particle, fig4_stress_wave's own estimate). Returns the timings.
double estimate_work(const Options& o, const std::vector<std::size_t>& ns, const std::vector<WholeRun>& whole) {
  const double unit_ns = 3;  // a particle-step here, in ns
  constexpr double variants = 7;
  double cost = 0, rows = 0, march_memory = 0, child_memory = 0, timings = 0;
  for (std::size_t n : ns) {
    const double riemann = o.with_riemann ? 3 : 0;  // (riemann: up to three times the others a particle-step)
    cost += (variants + riemann) * double(o.repeats) * double(n) * double(o.steps_for(n)) + 3 * 170 * double(n);
    march_memory += (176 + riemann * 16) * double(n);
    timings += (variants + (o.with_riemann ? 1 : 0)) * double(o.repeats);
    rows += variants;
  }
  for (const WholeRun& run : whole) {
    const double one = double(run.n) * (double(run.steps) + 230);
    cost += one * (one * unit_ns * 1e-9 > o.long_s ? 1 : double(o.repeats));
    child_memory = std::max(child_memory, 120 * double(run.n));
    timings += double(o.repeats);
    rows += 1;
  }
  ex::Work(cost, rows, 10, std::max(march_memory, child_memory))
      .ns_each(unit_ns).noting("a whole-program run over " + ex::fmt(o.long_s, 3) + " s is timed once")
      .check("bench", o.output);
  return timings;
}

struct Timings {  // the timings counted off as they finish (--progress)
  ex::Progress& shown;
  double done = 0;
  void tick() { shown.tick(done += 1); }
};

// Each whole-program run, repeated (once when it takes longer than --long): its median wall
// time, per particle-step, and the children's peak memory per particle. The child writes its
// CSV to standard output, read here through the pipe (and dropped): no file of its own, so an
// interrupt, which ends the child too (a broken pipe), leaves none.
void time_whole_program(const Options& o, std::vector<WholeRun>& whole, Timings& timed) {
  for (WholeRun& run : whole) {
    const std::string command = quoted(o.program) + " --n " + std::to_string(run.n) + " --t-end " + run.t_end + " -o /dev/null 2>&1";
    std::vector<double> walls;
    Child ch;
    for (long k = 0; k < o.repeats; ++k) {
      ch = run_child(command);
      walls.push_back(ch.seconds);
      timed.tick();
      if (ch.seconds > o.long_s) {
        timed.done += double(o.repeats - k - 1);  // not repeated: counted off
        break;
      }
    }
    if (ch.steps != run.steps)
      throw std::runtime_error(o.program + " took " + std::to_string(ch.steps) + " steps, expected " + std::to_string(run.steps));
    run.wall = median(walls);
    run.ns_ps = run.wall / (double(run.n) * double(run.steps)) * 1e9;
    run.bytes = ch.peak_bytes / double(run.n);
    run.timings = walls.size();
  }
}

constexpr int V = 7;  // the march's variants, timed at every size in this order
const char* const variants[V] = {"fused", "cspm-run", "cspm-march", "fd-run", "fd-march", "sbp-run", "triad"};
struct March {
  std::vector<std::unique_ptr<Size>> sizes;
  std::vector<double> t;                      // median times: V per size, then riemann-run's per size (--riemann)
  std::vector<std::array<double, V>> ns_ps;   // per size and variant: ns per particle-step
  std::vector<bar::Result> results, riemann;  // bar::run's: cspm, fd, sbp per size; riemann per size
};

// Every size built first, then every size and variant timed in turn per repeat.
March time_march(const Options& o, const bar::Config& base, const std::vector<std::size_t>& ns, Timings& timed) {
  March m;
  for (std::size_t n : ns) m.sizes.push_back(std::make_unique<Size>(base, n, o.steps_for(n), o.with_riemann));
  std::vector<std::function<void()>> tasks;
  m.results.resize(m.sizes.size() * 3);
  m.riemann.resize(m.sizes.size());
  for (std::size_t i = 0; i < m.sizes.size(); ++i) {
    Size& s = *m.sizes[i];
    tasks.push_back([&s] { s.fused->march(s.steps); });
    tasks.push_back([&s, &m, i] { m.results[3 * i] = bar::run(*s.cspm, s.steps); });
    tasks.push_back([&s] { s.sigma_march = Size::march(*s.cspm, s.steps); });
    tasks.push_back([&s, &m, i] { m.results[3 * i + 1] = bar::run(*s.fd, s.steps); });
    tasks.push_back([&s] { Size::march(*s.fd, s.steps); });
    tasks.push_back([&s, &m, i] { m.results[3 * i + 2] = bar::run(*s.sbp, s.steps); });
    tasks.push_back([&s] { s.triad->march(s.steps); });
  }
  if (o.with_riemann)  // timed in turn with the others, after them in each repeat
    for (std::size_t i = 0; i < m.sizes.size(); ++i)
      tasks.push_back([&s = *m.sizes[i], &m, i] { m.riemann[i] = bar::run(*s.riemann, s.steps); });
  m.t = medians(tasks, int(o.repeats), [&] { timed.tick(); });
  m.ns_ps.resize(m.sizes.size());
  for (std::size_t i = 0; i < m.sizes.size(); ++i)
    for (int k = 0; k < V; ++k) m.ns_ps[i][k] = m.t[V * i + k] / (double(m.sizes[i]->n) * double(m.sizes[i]->steps)) * 1e9;
  return m;
}

// One CSV row of the march: a variant's median time at one size.
void record(ex::Output& out, const std::string& variant, const Size& s, long repeats, double t, double ratio, double diff) {
  const double n = double(s.n), steps = double(s.steps);
  out.row({n, steps, double(repeats), t, t / (n * steps) * 1e9, ratio, NAN, diff}, "march," + variant);
}

// Table 1 and its CSV rows: every variant at every size, in ns per particle-step and as ratios;
// returns the largest |σ_cspm-march − σ_fused| / |p0|.
double write_march_table(std::FILE* r, ex::Output& out, const Options& o, const bar::Config& base, const March& m) {
  std::fprintf(r, "1. the march of the bar (uniform, h/dx = %g, leapfrog, ghost ends), %.3g particle-steps per size and\n"
               "   variant (at least %ld steps), ns per particle-step (median of %ld); ratios to fused at the same n,\n"
               "   and of cspm-run to the bandwidth bound (triad: 48 B per particle-step at the triad's rate)\n"
               "   %8s %6s | %6s %8s %10s %6s %8s %7s %6s | %8s %8s %8s %8s %8s | %8s %6s | %9s %8s\n", base.h_ratio,
               o.work, o.min_steps, o.repeats, "n", "steps", "fused", "cspm-run", "cspm-march", "fd-run", "fd-march",
               "sbp-run", "triad", "cspm-run", "fd-run", "cspm-mch", "fd-march", "sbp-run", "/triad", "GB/s", "|diff|", "build");
  double worst_diff = 0;
  for (std::size_t i = 0; i < m.sizes.size(); ++i) {
    const Size& s = *m.sizes[i];
    const double diff = max_diff(s.sigma_march, s.fused->sigma_real(), std::abs(base.p0));
    worst_diff = std::max(worst_diff, diff);
    const auto& v = m.ns_ps[i];
    for (int k = 0; k < V; ++k) record(out, variants[k], s, o.repeats, m.t[V * i + k], v[k] / v[0], k == 2 ? diff : NAN);
    for (int k = 0; k < 3; ++k)
      if (m.results[3 * i + k].steps != s.steps || m.results[3 * i + k].blew_up)
        throw std::runtime_error("bar::run did not take the steps asked for at n = " + std::to_string(s.n));
    std::fprintf(r, "   %8zu %6zu | %6.2f %8.2f %10.2f %6.2f %8.2f %7.2f %6.2f | %7.2fx %7.2fx %7.2fx %7.2fx %7.2fx | "
                 "%7.2fx %6.1f | %9.2g %7.2gs\n", s.n, s.steps, v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[1] / v[0],
                 v[3] / v[0], v[2] / v[0], v[4] / v[0], v[5] / v[0], v[1] / v[6], 48 / v[6], diff, s.build_s);
  }
  std::fprintf(r, "   |diff|: largest |sigma_cspm-march - sigma_fused| / |p0| after the same steps; build: bar::System "
               "(cspm), once.\n"
               "   triad: two passes of y = y + s*x over n values (what a step must read and write: 48 B per\n"
               "   particle); GB/s: 48 B / its time. In a cache it is that cache's rate; the state of 1e6 particles\n"
               "   (16 MB) may still fit in the last level; at 1e7 (160 MB) it is main memory's.\n");
  return worst_diff;
}

// With --riemann: riemann-run against cspm-run, both bar::run, and its CSV rows.
void write_riemann_table(std::FILE* r, ex::Output& out, const Options& o, const March& m) {
  std::fprintf(r, "\n   riemann (--riemann: the Riemann flux, limiter mc, MUSCL-Hancock) against cspm, both bar::run\n"
               "   %8s %6s | %11s %8s | %8s\n", "n", "steps", "riemann-run", "cspm-run", "ratio");
  for (std::size_t i = 0; i < m.sizes.size(); ++i) {
    const Size& s = *m.sizes[i];
    if (m.riemann[i].steps != s.steps || m.riemann[i].blew_up)
      throw std::runtime_error("riemann did not take the steps asked for at n = " + std::to_string(s.n));
    const double t = m.t[V * m.sizes.size() + i], ns_r = t / (double(s.n) * double(s.steps)) * 1e9;
    record(out, "riemann-run", s, o.repeats, t, ns_r / m.ns_ps[i][0], NAN);
    std::fprintf(r, "   %8zu %6zu | %11.2f %8.2f | %7.2fx\n", s.n, s.steps, ns_r, m.ns_ps[i][1], ns_r / m.ns_ps[i][1]);
  }
}

// Table 2 and its CSV rows: the whole program, against the march of table 1 at the same n.
void write_whole_table(std::FILE* r, ex::Output& out, const Options& o, const std::vector<WholeRun>& whole, const March& m) {
  const std::string shown = o.program == own_directory() + "/fig4_stress_wave" ? "fig4_stress_wave" : o.program;
  std::fprintf(r, "\n2. the whole program: %s --n N --t-end (steps + 1/2)*dt -o /dev/null, %.3g particle-steps per size\n"
               "   (at least %ld steps), wall time the median of up to %ld timings (once above %g s)\n"
               "   %8s %6s %8s %10s %12s %14s %10s\n", shown.c_str(), o.work, o.min_steps, o.repeats, o.long_s, "n",
               "steps", "timings", "wall [s]", "ns/part-step", "/ cspm-run", "B/particle");
  for (const WholeRun& w : whole) {
    double march_ns = NAN;  // cspm-run at the same n, if measured
    for (std::size_t i = 0; i < m.sizes.size(); ++i)
      if (m.sizes[i]->n == w.n) march_ns = m.ns_ps[i][1];
    out.row({double(w.n), double(w.steps), double(w.timings), w.wall, w.ns_ps, w.ns_ps / march_ns, w.bytes, NAN},
            "whole,fig4_stress_wave");
    std::fprintf(r, "   %8zu %6zu %8zu %10.3g %12.4g %13.3gx %10.0f\n", w.n, w.steps, w.timings, w.wall, w.ns_ps,
                 w.ns_ps / march_ns, w.bytes);
  }
  std::fprintf(r, "   / cspm-run: ratio to the march of table 1 at the same n (nan: n not among --sizes); B/particle:\n"
               "   peak resident memory of the children so far (they run in increasing n) / n.\n");
}

// The summary: the ratios the speed work aims at, all measured in this run (total: seconds).
void print_summary(std::FILE* r, const Options& o, const March& m, const std::vector<WholeRun>& whole, double worst_diff,
                   double total) {
  const auto& v = m.ns_ps;
  const auto per_size = [&](const char* what, int a, int b) {  // what, then variant a / variant b at each n
    std::fprintf(r, "%s", what);
    for (std::size_t i = 0; i < v.size(); ++i) std::fprintf(r, "%s n = %zu: %.2fx", i ? "," : "", m.sizes[i]->n, v[i][a] / v[i][b]);
  };
  std::fprintf(r, "\nSummary (medians of %ld timings, all in this run; %.0f s in all)%s:\n", o.repeats, total,
               o.quick ? "\n(--quick: too few sizes, steps and timings to judge)" : "");
  per_size("  cspm-run / fused:", 1, 0);
  per_size("\n  fd-run / fused:  ", 3, 0);
  per_size("\n  sbp-run / fused: ", 5, 0);
  per_size("\n  cspm-run / the bandwidth bound (triad):", 1, 6);
  std::fprintf(r, "\n  triad rate: ");
  for (std::size_t i = 0; i < v.size(); ++i) std::fprintf(r, "%s n = %zu: %.0f GB/s", i ? "," : "", m.sizes[i]->n, 48 / v[i][6]);
  double lo = 1e300, hi = 0;
  for (const auto& x : v) { lo = std::min(lo, x[1]); hi = std::max(hi, x[1]); }
  std::fprintf(r, "\n  cspm-run ns per particle-step from n = %zu to %zu: %.3g to %.3g (max/min %.2f)\n",
               m.sizes.front()->n, m.sizes.back()->n, lo, hi, hi / lo);
  if (whole.size() >= 2) {
    std::fprintf(r, "  whole program per particle-step against n = %zu:", whole.front().n);
    for (std::size_t w = 1; w < whole.size(); ++w)
      std::fprintf(r, "%s n = %zu: %.2fx", w > 1 ? "," : "", whole[w].n, whole[w].ns_ps / whole.front().ns_ps);
    std::fprintf(r, "; peak memory at n = %zu: %.0f B per particle\n", whole.back().n, whole.back().bytes);
  }
  std::fprintf(r, "  fused and cspm-march end on the same sigma to %.2g |p0|\n", worst_diff);
}

}  // namespace

int main(int argc, char** argv) {
  return ex::run("bench", [&] {
    // 1. Parameters, and the output, opened now: a path that cannot be written fails before the work.
    Options o;
    const ex::Cli cli = parse(argc, argv, o);
    ex::Output out(o.output);
    std::FILE* r = out.report();

    // 2. What to time (refused when it cannot run), and the work, estimated before any timing.
    bar::Config base;
    base.modes = 0;  // bar::Config's defaults otherwise: h/Δx = 1.2, leapfrog, ghost ends
    const std::vector<std::size_t> ns = counts(cli, "--sizes", o.sizes);
    std::vector<WholeRun> whole = whole_runs(cli, o, base);
    ex::Progress progress(estimate_work(o, ns, whole), o.show_progress);
    Timings timed{progress};
    out.line("experiment,variant,n,steps,repeats,seconds,ns_per_particle_step,ratio,bytes_per_particle,max_diff");
    const auto t_all = Clock::now();

    // 3. The whole program, end to end, at equal particle-steps per size. First, before the march
    //    allocates its systems: a child starts as a copy of this process, and ru_maxrss counts that
    //    copy's resident memory too, so this process must be small while the children run.
    time_whole_program(o, whole, timed);

    // 4. The march, each variant at each size (the variants: the banner).
    const March m = time_march(o, base, ns, timed);

    // 5. The tables; the whole program's last, now that the march it is compared with has been measured.
    const double worst_diff = write_march_table(r, out, o, base, m);
    if (o.with_riemann) write_riemann_table(r, out, o, m);
    if (!o.no_whole) write_whole_table(r, out, o, whole, m);

    // 6. Summary.
    print_summary(r, o, m, whole, worst_diff, seconds_since(t_all));
    const std::string path = out.commit();
    if (path != "-") std::fprintf(r, "wrote %s\n", path.c_str());
  });
}
