// plate_bench — how fast the plate of Fig. 5 on the square (examples/scenes/plate.hpp) is built and
// marches, and how much memory it takes, at 10⁴ to 10⁶ particles, against the loop a skilled
// person would write over the same sparse rows. As in examples/bench (the bar's), every time is
// the median of --repeats timings, and within a repeat every variant is timed in turn, so that a
// slow spell of the shared machine hits all of them alike: read the ratios.
//
// The scene is plate::Config's: case (a), the lattice, h/Δx = 1.5 (cubic kernel: support 3Δx, a
// row of the corrected Laplacian reads 29 particles), forward Euler. At each --sizes n (particles
// a side, N = n²):
//   search — plane::neighbours on the plate's particles: the cell list (bins of the support's
//            side, the particles sorted into them) and every particle's neighbours within it;
//   build  — plate::System whole, once: layout, mirrors, neighbours, kernel sums, the 6 × 6 (or
//            5 × 5) solves of the corrected Laplacian, folding the mirrors in;
//   march  — plate::run for --work / N steps (at least --min-steps) at Δt half of Gershgorin's
//            step: sph::step's forward Euler through a std::function, the growth test every step;
//            without what it does once at the end, the error against the exact product at every
//            particle (timed alone as `end`: at 10⁶ particles and 100 steps it costs about as much
//            as the steps, and the fused loop would pay it too);
//   fused  — the baseline: the same Euler steps over the same rows written as one loop, T' = T +
//            Δt (b T_hot + Σ c T_col), two arrays swapped, no temporaries; the two must end on the
//            same T to round-off (the output says how close);
//   memory — the peak resident memory of this process during the size's build and march, above
//            what it held before, per particle (Linux: the peak is reset before each size).
// What to look at: march / fused (the aim: within 1.5×; it comes out near or below 1, for a row's
// 29 products are summed in order, one dependent chain of additions: the sum's latency, not the
// memory, bounds both loops, and no loop that keeps the sum's order (the project's rule: the same
// bits at every optimisation level) can do much better); ns per particle-step from 10⁴ to 10⁶
// (flat within 1.3×: the rows stream from memory at every size above the caches); the search
// at 10⁶ (seconds at most); bytes per particle (at most 1 kB at every size: the neighbour lists
// and the folded operator are reserved, not grown by doubling).
//
// Build and run:   make && ./examples/plate_bench        (make bench runs it into docs/speed.md)
// Sample runs:     ./examples/plate_bench --sizes 101 --repeats 3 -o -    (a second: a smoke test)
// Writes CSV:      experiment,n,N,steps,repeats,seconds,ns_per_particle_step,ratio,bytes_per_particle,max_diff
//                  (one row per measurement, experiment search, build, march, end, fused or memory;
//                  seconds: the median; ratio: march / fused, nan otherwise;
//                  bytes_per_particle: the memory row only; max_diff: |T_march − T_fused| (march))
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "examples/scenes/plate.hpp"
#include "examples/support/cli.hpp"
#include "examples/support/estimate.hpp"
#include "examples/support/output.hpp"
#include "examples/support/plane_cli.hpp"
#include "sph.hpp"
#include "examples/studies/timing.hpp"

namespace {

using sph::Vec;
using timing::Clock;
using timing::median;
using timing::seconds_since;
// This process's resident memory now and at its peak since the last reset (Linux's
// /proc/self/status, VmRSS and VmHWM, in kB; writing 5 to /proc/self/clear_refs resets the peak
// to the present). Elsewhere the peak is getrusage's, since the start, and the present 0.
double status_bytes(const char* key) {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  double kb = -1;
  char line[256];
  while (f && std::fgets(line, sizeof line, f))
    if (std::strncmp(line, key, std::strlen(key)) == 0) kb = std::atof(line + std::strlen(key) + 1);
  if (f) std::fclose(f);
  return kb * 1024;
}
double reset_peak() {  // returns the present resident memory
  if (std::FILE* f = std::fopen("/proc/self/clear_refs", "w")) {
    std::fputs("5", f);
    std::fclose(f);
  }
  return std::max(0.0, status_bytes("VmRSS:"));
}
double peak_bytes() {
  const double hwm = status_bytes("VmHWM:");
  if (hwm >= 0) return hwm;
  rusage ru{};
  ::getrusage(RUSAGE_SELF, &ru);
  return double(ru.ru_maxrss) * 1024;  // Linux: kilobytes
}

struct Options {
  std::vector<double> sizes = {101, 317, 1001};
  double work = 1e8;
  long min_steps = 20, repeats = 5;
  std::string output = "out/plate_bench.csv";
};

// The baseline: forward Euler over the assembled rows, fused into one pass a step (the held rows
// are zero, so their T stays; b carries the held edges' value into the rows beside them).
void fused(const plate::System& S, double dt, std::size_t steps, Vec& T, Vec& T_new) {
  const plane::Sparse& K = S.K;
  const std::size_t N = K.rows();
  const double g = S.cfg.T_hot;
  const std::size_t* first = K.first.data();
  const plane::Index* col = K.col.data();
  const double *c = K.c.data(), *b = K.b.data();
  for (std::size_t s = 0; s < steps; ++s) {
    const double* u = T.data();
    double* out = T_new.data();
    for (std::size_t I = 0; I < N; ++I) {
      double r = b[I] * g;
      for (std::size_t k = first[I]; k < first[I + 1]; ++k) r += c[k] * u[col[k]];
      out[I] = u[I] + dt * r;
    }
    T.swap(T_new);
  }
}

// One size: every measurement, as CSV rows and as the summary's line.
struct Line {
  std::size_t n, N, steps;
  double search, build, march, end, fused, max_diff, bytes;
};

Line measure(const Options& o, std::size_t n) {
  plate::Config cfg;
  cfg.n = n;
  Line L{n, n * n, 0, 0, 0, 0, 0, 0, 0, 0};
  const double before = reset_peak();
  const auto b0 = Clock::now();
  plate::System S(cfg);
  L.build = seconds_since(b0);
  // Half of Gershgorin's step, a lower bound of the stable one (no power iteration to time), and
  // one output time: the march takes exactly `steps` steps of it.
  const double dt = 0.5 * plate::dt_safe(S);
  L.steps = std::size_t(std::max(double(o.min_steps), std::ceil(o.work / double(L.N))));
  S.cfg.times = {double(L.steps) * dt};
  S.cfg.dt_factor = 1;
  const double radius = cfg.kernel.support * cfg.h_ratio * S.P.dx;
  std::vector<double> t_search, t_march, t_end, t_fused;
  Vec T, T_new(L.N);
  for (long r = 0; r < o.repeats; ++r) {
    auto t0 = Clock::now();
    const plane::Neighbours near = plane::neighbours(S.P.x, S.P.y, L.N, radius);
    t_search.push_back(seconds_since(t0));
    t0 = Clock::now();
    const plate::Result R = plate::run(S, dt, r == 0);  // the fields once, to compare
    t_march.push_back(seconds_since(t0));
    S.initial(T);
    t0 = Clock::now();
    fused(S, dt, R.steps, T, T_new);
    t_fused.push_back(seconds_since(t0));
    // What plate::run does once at the end, apart from its steps: the error against the exact
    // product at every particle (as plate.cpp's profile()), timed alone to be left out of both.
    t0 = Clock::now();
    double e = 0;
    for (std::size_t I = 0; I < L.N; ++I) e = std::max(e, std::abs(T[I] - plate::T_exact(S.cfg, S.P.x[I], S.P.y[I], S.cfg.times[0])));
    t_end.push_back(seconds_since(t0));
    if (!(std::abs(e - R.profiles.back().max_error) <= 1e-12))
      throw std::runtime_error("the fused loop's error " + ex::fmt(e, 6) + " is not the march's " + ex::fmt(R.profiles.back().max_error, 6));
    if (R.steps != L.steps || near.J.empty())
      throw std::runtime_error("the march took " + std::to_string(R.steps) + " steps, not " + std::to_string(L.steps));
    if (r == 0)
      for (std::size_t I = 0; I < L.N; ++I) L.max_diff = std::max(L.max_diff, std::abs(R.profiles.back().T[I] - T[I]));
    if (!(L.max_diff <= 1e-10))  // the same steps on the same rows: only the last step's rounding differs
      throw std::runtime_error("the fused loop ends " + ex::fmt(L.max_diff, 3) + " from the march: not the same march");
  }
  L.search = median(t_search);
  L.end = median(t_end);
  L.march = median(t_march) - L.end;
  L.fused = median(t_fused);
  L.bytes = (peak_bytes() - before) / double(L.N);
  return L;
}

ex::Cli command_line(Options& o) {
  ex::Cli cli("plate_bench",
              "How fast the plate (Fig. 5 on the square, h = 1.5 dx, corrected Laplacian, forward Euler) is built and marches\n"
              "against a hand-fused loop over the same sparse rows, and its memory per particle (medians of --repeats timings).\n"
              "Usage: plate_bench [options]");
  cli.reals("--sizes", o.sizes, 11, 3001, "particles a side n, N = n^2, in increasing order (each an integer)");
  cli.real("--work", o.work, 1e4, 1e11, "particle-steps per timing of the march: --work / N steps at each size");
  cli.integer("--min-steps", o.min_steps, 1, 100000, "the fewest steps a timing takes");
  cli.integer("--repeats", o.repeats, 1, 99, "timings of each measurement (their median is reported)");
  cli.text("--output", o.output, "FILE", "CSV file to write, - for standard output", "-o");
  return cli;
}

// The work: each size's build (about 5 us a particle), and --repeats times its march and fused loop
// (about 20 ns a particle-step each), its search and its end (2.5 us a particle); the memory of the
// largest size (about 1 kB a particle).
void estimate(const Options& o) {
  double cost = 0, N_max = 0;
  for (double n : o.sizes) {
    if (n != std::floor(n)) throw std::runtime_error("--sizes: " + ex::fmt(n, 6) + " is not a whole number of particles a side");
    const double N = n * n, steps = std::max(double(o.min_steps), std::ceil(o.work / N));
    cost += 500 * N + double(o.repeats) * (2 * 2 * N * steps + 250 * N);
    N_max = std::max(N_max, N);
  }
  for (std::size_t k = 1; k < o.sizes.size(); ++k)
    if (!(o.sizes[k] > o.sizes[k - 1])) throw std::runtime_error("--sizes: " + ex::fmt(o.sizes[k], 6) + " after " + ex::fmt(o.sizes[k - 1], 6) + ": give them in increasing order");
  ex::Work(cost, double(o.sizes.size()) * 6, 10, 1000 * N_max).no_progress_flag().check("plate_bench", o.output);
}

void summary(std::FILE* r, const Options& o, const std::vector<Line>& lines) {
  std::fprintf(r, "The plate: lattice, h = 1.5 dx, cubic kernel, corrected Laplacian, mirror edges, forward Euler; medians of %ld timings\n",
               o.repeats);
  std::fprintf(r, "%6s %9s %6s %10s %9s %8s %10s %10s %7s %9s %10s\n", "n", "N", "steps", "search [s]", "build [s]", "end [s]",
               "march [ns]", "fused [ns]", "ratio", "max diff", "B/particle");
  for (const Line& L : lines) {
    const double ps = double(L.N) * double(L.steps);
    std::fprintf(r, "%6zu %9zu %6zu %10.3g %9.3g %8.3g %10.3g %10.3g %7.2f %9.1e %10.0f\n", L.n, L.N, L.steps, L.search, L.build,
                 L.end, 1e9 * L.march / ps, 1e9 * L.fused / ps, L.march / L.fused, L.max_diff, L.bytes);
  }
  if (lines.size() > 1) {
    const Line &a = lines.front(), &b = lines.back();
    std::fprintf(r, "march per particle-step at N = %zu over N = %zu: %.2f; fused: %.2f\n", b.N, a.N,
                 (b.march / double(b.N * b.steps)) / (a.march / double(a.N * a.steps)),
                 (b.fused / double(b.N * b.steps)) / (a.fused / double(a.N * a.steps)));
  }
  std::fprintf(r, "(march: plate::run, the program's, without its end (the error against the exact product at every particle,\n"
                  " end); fused: one loop a step over the same rows; ns per particle-step; search: plane::neighbours, the cell\n"
                  " list and every neighbour list; B/particle: this process's peak memory during the size / N)\n");
}

}  // namespace

int main(int argc, char** argv) {
  return ex::run("plate_bench", [&] {
    // 1. Parameters; the output opened and the work estimated before any of it.
    Options o;
    ex::Cli cli = command_line(o);
    cli.parse(argc, argv);
    ex::Output out(o.output);
    estimate(o);

    // 2. Each size in turn, in increasing order (the peak memory is then the largest's).
    std::vector<Line> lines;
    ex::Progress progress(double(o.sizes.size()), false);
    for (double n : o.sizes) {
      lines.push_back(measure(o, std::size_t(n)));
      progress.tick(double(lines.size()));
    }

    // 3. The CSV: one row per measurement.
    out.line("experiment,n,N,steps,repeats,seconds,ns_per_particle_step,ratio,bytes_per_particle,max_diff");
    for (const Line& L : lines) {
      const double ps = double(L.N) * double(L.steps), nan = NAN;
      const std::string head = std::to_string(L.n) + "," + std::to_string(L.N) + ",";
      auto row = [&](const char* what, double steps, double seconds, double ns, double ratio, double bytes, double diff) {
        out.line(std::string(what) + "," + head + ex::fmt(steps) + "," + std::to_string(o.repeats) + "," + ex::fmt(seconds) + "," +
                 ex::fmt(ns) + "," + ex::fmt(ratio) + "," + ex::fmt(bytes) + "," + ex::fmt(diff));
      };
      row("search", 0, L.search, nan, nan, nan, nan);
      row("build", 0, L.build, nan, nan, nan, nan);
      row("march", double(L.steps), L.march, 1e9 * L.march / ps, L.march / L.fused, nan, L.max_diff);
      row("end", 0, L.end, nan, nan, nan, nan);
      row("fused", double(L.steps), L.fused, 1e9 * L.fused / ps, 1, nan, nan);
      row("memory", 0, nan, nan, nan, L.bytes, nan);
    }

    // 4. The summary.
    const std::string path = out.commit();
    summary(out.report(), o, lines);
    if (path != "-") std::printf("wrote %s\n", path.c_str());
  });
}
