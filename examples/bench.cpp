// bench — how fast the bar of Fig. 4 (examples/bar.hpp) marches with CSPM, measured as ratios
// of timings taken in the same run (the machine is shared: absolute times drift, ratios less).
// Every time is the median of --repeats timings (an odd number); variants compared with each
// other are timed in turn within each repeat, so that a change of load hits all of them alike.
// The code measured is the code bar::run uses: bar::System's operators A_v = compress(D_σ/ρ),
// A_σ = compress(E·D_v), and sph::step's leapfrog keeping v̇ between steps (one P, one Q a step).
//
//   1. CSPM against literal (Eq. 10 summed over ALL J, the kernel recomputed at every step):
//      bar::run at n = 101 … 501 over the figure's 150 µs (modal reference off). literal is
//      O(N²) per step, so it is timed over its first --literal-steps steps and compared per step
//      (at the smallest n also over the whole window, to check that extrapolation); the ratio
//      should grow in proportion to N. Target: ≥ 100× at n = 501, growing as n^1 (fit: 1 ± 0.2).
//   2. The time per particle-step of the march (sph::step as bar::run calls it: leapfrog,
//      h/Δx = 1.2, ghost ends), a fixed --work particle-steps per size, n = 51 … 10⁶; the build
//      of bar::System is timed apart. Target: flat within 30 % from 10³ to 10⁶. Also the memory
//      per particle (the operators and positions bar::System holds, the march's state) and the
//      bytes one particle-step must move, against the bandwidth of a triad loop measured here.
//   3. CSPM against a bare fixed-stencil loop, the same n and steps, the same sph::step:
//        fd     — bar::Method::fd, the 3-point central difference (target: CSPM within 2×);
//      and what the speed is owed to:
//        csr    — the same march with A_v, A_σ not compressed (built here from the System's D_σ, D_v
//                 as bar.hpp builds them, without compress): every row read through its indices;
//        direct — the same leapfrog written out, calling bar::System directly: the cost of the
//                 std::function dispatch in sph::TwoFields.
//      csr and direct must end on cspm's σ to round-off (the table says how close); fd is
//      another scheme and is not compared.
//
// What to look at (2 shared cores, AMD EPYC, 1 MB L2, 32 MB L3): literal is about 1000× slower
// per step at n = 501 and the ratio grows as n^1.1. Where compress() keeps the interior rows as
// one stencil (n ≤ 10⁴) cspm takes 2.4–2.8 ns per particle-step, 1.0–1.1× fd, and csr 1.6–1.9×
// cspm. At n ≥ 10⁵ compress() keeps almost none (0.5 % of the rows at 10⁶): the rows of a
// uniform layout differ by ≈ ε·n relative (positions i·L/(n−1) are rounded against a Δx that
// shrinks as 1/n), above its 1e-12 tolerance beyond n ≈ 5000; cspm then runs as csr, 7–8 ns,
// and 2.6–2.8× fd: targets 2 and 3 are NOT met there. A particle-step must move 104 B when the
// rows are compressed (312 B as csr); the triad loop measures about 26 GB/s (≥ 4 ns). std::function
// dispatch costs a few % at n = 51 and nothing measurable above.
//
// Build and run:   make && ./examples/bench           (about 70 s; make bench runs it)
// Sample runs:     ./examples/bench --quick -o -      (about 1 s)
//                  ./examples/bench --sizes 1e4,1e6 --work 3e7 --repeats 9
// Writes CSV:      experiment,variant,n,steps,seconds,ns_per_particle_step,max_diff
//                  (one row per timing; seconds: median over the repeats; max_diff: the largest
//                  |σ − σ_cspm| / |p0| after the same steps, nan where not comparable)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <unistd.h>
#include <vector>

#include "bar.hpp"
#include "common.hpp"
#include "sph.hpp"

namespace {

using sph::Vec;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size();
  return m % 2 ? v[m / 2] : (v[m / 2 - 1] + v[m / 2]) / 2;
}
// Times each task once per repeat, in turn; returns the median time of each.
std::vector<double> medians(const std::vector<std::function<void()>>& tasks, int repeats) {
  std::vector<std::vector<double>> t(tasks.size());
  for (int r = 0; r < repeats; ++r)
    for (std::size_t k = 0; k < tasks.size(); ++k) {
      const auto t0 = Clock::now();
      tasks[k]();
      t[k].push_back(seconds_since(t0));
    }
  std::vector<double> m;
  for (const auto& v : t) m.push_back(median(v));
  return m;
}

double resident_bytes() {  // current resident set, from /proc/self/statm (0 if unavailable)
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  long pages = 0, rss = 0;
  if (f) {
    if (std::fscanf(f, "%ld %ld", &pages, &rss) != 2) rss = 0;
    std::fclose(f);
  }
  return double(rss) * double(::sysconf(_SC_PAGESIZE));
}

// Bytes an operator holds (allocated), and bytes one apply() must move per row on average:
// a compressed row reads u and writes out (16 B; its stencil stays in cache); a CSR row reads
// its start, (col, c) per entry, bL and bR, u (the neighbours' values stay in cache), writes out.
double held(const sph::Operator& D) {
  return 8.0 * double(D.start.capacity() + D.col.capacity() + D.c.capacity() + D.bL.capacity() + D.bR.capacity() +
                      D.run_c.capacity());
}
double moved(const sph::Operator& D) {
  const double run = double(D.run_last - D.run_first), csr = double(D.rows()) - run;
  return (16 * run + 40 * csr + 16 * double(D.col.size())) / double(D.rows());
}
double compressed(const sph::Operator& D) { return double(D.run_last - D.run_first) / double(D.rows()); }

sph::Operator scaled(sph::Operator D, double s) {  // as bar::System scales D_σ, D_v
  for (double& c : D.c) c *= s;
  for (double& b : D.bL) b *= s;
  for (double& b : D.bR) b *= s;
  return D;
}

// The bar at n particles, with every variant of its right-hand side ready to march.
struct Bench {
  bar::Config cfg;
  std::unique_ptr<bar::System> S, S_fd;
  sph::Operator A_v, A_sigma;          // as bar::System holds them (its own are private)
  sph::Operator csr_v, csr_sigma;      // the same, not compressed
  double build_s = 0;                  // building bar::System (cspm) [s]

  explicit Bench(const bar::Config& c) : cfg(c) {
    const auto t0 = Clock::now();
    S = std::make_unique<bar::System>(cfg);
    build_s = seconds_since(t0);
    bar::Config f = cfg;
    f.method = bar::Method::fd;
    S_fd = std::make_unique<bar::System>(f);
    csr_v = scaled(S->D_sigma, 1 / cfg.rho), csr_sigma = scaled(S->D_v, cfg.E);
    A_v = sph::compress(csr_v), A_sigma = sph::compress(csr_sigma);
  }
  // The march of bar::run without its bookkeeping: from rest, `steps` steps of sph::step.
  Vec march(const sph::TwoFields& F, std::size_t steps) const {
    Vec v(cfg.n, 0), sigma(cfg.n, 0), v_rate;  // v_rate: leapfrog's last v̇, as bar::run keeps it
    sigma[0] = bar::p(cfg, 0);
    for (std::size_t k = 0; k < steps; ++k) sph::step(cfg.integrator, F, double(k) * S->dt, S->dt, v, sigma, v_rate);
    return sigma;
  }
  sph::TwoFields csr() const {  // the System's fields with the uncompressed operators
    sph::TwoFields F = S->fields();
    F.P = [this](double t, const Vec& sigma, Vec& out) { sph::apply(csr_v, sigma, out, bar::p(cfg, t), 0); };
    F.Q = [this](double, const Vec& v, Vec& out) { sph::apply(csr_sigma, v, out, 0, 0); };
    return F;
  }
  // sph::step's leapfrog (v̇ kept between steps) written out, bar::System called directly.
  Vec direct(std::size_t steps) const {
    const double dt = S->dt;
    Vec v(cfg.n, 0), sigma(cfg.n, 0), vd, sd;
    sigma[0] = bar::p(cfg, 0);
    S->v_dot(0, sigma, vd);
    for (std::size_t k = 0; k < steps; ++k) {
      for (std::size_t i = 0; i < v.size(); ++i) v[i] += dt / 2 * vd[i];
      v.back() = 0;
      S->sigma_dot(v, sd);
      for (std::size_t i = 0; i < v.size(); ++i) sigma[i] += dt * sd[i];
      sigma[0] = bar::p(cfg, double(k) * dt + dt);
      S->v_dot(double(k) * dt + dt, sigma, vd);
      for (std::size_t i = 0; i < v.size(); ++i) v[i] += dt / 2 * vd[i];
      v.back() = 0;
    }
    return sigma;
  }
};

double max_diff(const Vec& a, const Vec& b, double scale) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d / scale;
}

// A triad a = b + s·c over arrays far larger than the caches: sustained bandwidth [B/s],
// counting 24 bytes per element (two reads, one write), as STREAM does.
double triad_bandwidth(std::size_t n, int repeats) {
  Vec a(n, 0), b(n, 1), c(n, 2);
  const auto t = medians({[&] {
                            for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + 0.5 * c[i];
                          }},
                         repeats);
  if (a[n / 2] != 2) std::fprintf(stderr, "bench: triad check failed\n");
  return 24.0 * double(n) / t[0];
}

}  // namespace

int main(int argc, char** argv) {
  return ex::run("bench", [&] {
    // 1. Parameters (the scene is bar::Config's: 501 nodes, 150 µs, Δt = 0.3 Δx/c, leapfrog, ghost ends).
    long repeats = 5;                                           // timings per measurement (median; odd)
    std::vector<double> literal_n = {101, 201, 401, 501};       // sizes of the literal comparison [-]
    long literal_steps = 200;                                   // literal timed over this many steps
    std::vector<double> sizes = {51, 501, 1e3, 1e4, 1e5, 1e6};  // sizes of the march [-]
    double work = 3e7;                                          // particle-steps per size and variant [-]
    double h_ratio = 1.2;                                       // smoothing length h/Δx [-]
    bool quick = false;
    std::string output = "out/bench.csv";
    ex::Cli cli("bench",
                "Speed of the bar (Fig. 4) with CSPM, as ratios measured in one run: against literal O(N^2) sums,\n"
                "per particle-step from 1e3 to 1e6 particles, against a bare fixed-stencil loop (fd).\n"
                "Usage: bench [options]");
    cli.integer("--repeats", repeats, 1, 999, "timings per measurement, an odd number; the median is kept");
    cli.reals("--literal-n", literal_n, 3, 1e5, "particle counts of the literal comparison");
    cli.integer("--literal-steps", literal_steps, 1, 100000000, "literal is timed over this many steps");
    cli.reals("--sizes", sizes, 3, 1e8, "particle counts of the march (flatness: those in [1e3, 1e6])");
    cli.real("--work", work, 1, 1e12, "particle-steps per size and variant");
    cli.real("--h-ratio", h_ratio, 0.5, 4, "smoothing length h / dx", true);
    cli.flag("--quick", quick, "a tiny run of about a second (smoke test); too small to assess targets 1 and 2");
    cli.text("--output", output, "FILE", "CSV file to write, - for standard output", "-o");
    cli.parse(argc, argv);
    if (repeats % 2 == 0) cli.error("--repeats expects an odd number (the median of the timings is kept), got " +
                                    std::to_string(repeats));
    if (quick) literal_n = {51, 101}, literal_steps = 20, sizes = {51, 1e3, 1e4}, work = 1e6, repeats = 1;
    std::sort(literal_n.begin(), literal_n.end()), std::sort(sizes.begin(), sizes.end());
    bar::Config base;
    base.modes = 0, base.h_ratio = h_ratio, base.integrator = sph::Integrator::leapfrog, base.boundary = bar::Boundary::ghost;
    ex::Output out(output);
    out.line("experiment,variant,n,steps,seconds,ns_per_particle_step,max_diff");
    auto record = [&](const char* experiment, const std::string& variant, std::size_t n, std::size_t steps, double s,
                      double diff) {
      out.row({double(n), double(steps), s, s / (double(n) * double(steps)) * 1e9, diff},
              std::string(experiment) + "," + variant);
    };
    std::FILE* r = out.report();
    const auto t_all = Clock::now();

    // 2. The resident set grown by building bar::System at the largest size, while the heap is fresh.
    double rss_pp = 0;
    {
      bar::Config c = base;
      c.n = std::size_t(sizes.back());
      const double rss0 = resident_bytes();
      const bar::System S(c);
      rss_pp = (resident_bytes() - rss0) / double(c.n);
    }

    // 3. CSPM against literal over the figure's window; literal per step from a short window.
    std::fprintf(r, "1. bar::run, %g us, h/dx = %g, leapfrog, ghost ends: cspm (operators built once) vs literal (Eq. 10\n"
                 "   over all J, kernel recomputed each step); literal timed over its first %ld steps and compared per step\n",
                 base.t_end * 1e6, h_ratio, literal_steps);
    std::fprintf(r, "   %6s %7s %10s %10s %14s %8s %9s %15s %12s\n", "n", "steps", "cspm [s]", "[us/step]",
                 "literal [us/st]", "ratio", "ratio/n", "literal, whole", "|diff|/|p0|");
    std::vector<double> ratios, ns;
    for (std::size_t k = 0; k < literal_n.size(); ++k) {
      bar::Config c = base;
      c.n = std::size_t(literal_n[k]);
      bar::Config l = c, cs = c, lf = c;  // literal and cspm over the short window; literal over all of it
      l.method = lf.method = bar::Method::literal;
      l.t_end = cs.t_end = double(literal_steps) * bar::time_step(c);
      l.snapshots = cs.snapshots = {l.t_end};  // the whole bar after the short window, to compare
      c.snapshots = lf.snapshots = {c.t_end};  // the whole bar at the last step, to compare
      bar::Result Rc, Rl, Rl_full;
      std::vector<std::function<void()>> tasks = {[&] { Rc = bar::run(c); }, [&] { Rl = bar::run(l); }};
      if (k == 0) tasks.push_back([&] { Rl_full = bar::run(lf); });  // does the per-step extrapolation hold?
      const std::vector<double> t = medians(tasks, int(repeats));
      const double diff = max_diff(Rl.snapshots.back().sigma, bar::run(cs).snapshots.back().sigma, std::abs(c.p0));
      const double cspm_step = t[0] / double(Rc.steps), literal_step = t[1] / double(Rl.steps);
      ratios.push_back(literal_step / cspm_step), ns.push_back(double(c.n));
      record("literal", "cspm", c.n, Rc.steps, t[0], NAN);
      record("literal", "literal", c.n, Rl.steps, t[1], diff);
      std::fprintf(r, "   %6zu %7zu %10.4g %10.4g %14.4g %7.0fx %9.3g %13.3gs* %12.2g\n", c.n, Rc.steps, t[0],
                   cspm_step * 1e6, literal_step * 1e6, ratios.back(), ratios.back() / double(c.n),
                   literal_step * double(Rc.steps), diff);
      if (k == 0) {
        const double d = max_diff(Rl_full.snapshots.back().sigma, Rc.snapshots.back().sigma, std::abs(c.p0));
        record("literal", "literal-whole", c.n, Rl_full.steps, t[2], d);
        std::fprintf(r, "   (n = %zu: literal over all %zu steps took %.4g s = %.3f x the extrapolation; |diff|/|p0| %.2g)\n",
                     c.n, Rl_full.steps, t[2], t[2] / (literal_step * double(Rl_full.steps)), d);
      }
    }
    double mx = 0, my = 0, sxx = 0, sxy = 0;  // least-squares slope of log ratio against log n
    for (std::size_t k = 0; k < ns.size(); ++k) mx += std::log(ns[k]) / double(ns.size()), my += std::log(ratios[k]) / double(ns.size());
    for (std::size_t k = 0; k < ns.size(); ++k)
      sxx += std::pow(std::log(ns[k]) - mx, 2), sxy += (std::log(ns[k]) - mx) * (std::log(ratios[k]) - my);
    const double slope = sxx > 0 ? sxy / sxx : NAN;
    std::fprintf(r, "   * extrapolated: literal per step x the window's steps. The ratio grows as n^%.2f (least squares,\n"
                 "   n = %g..%g). |diff|/|p0|: largest |sigma_literal - sigma_cspm| on the bar after the same steps, over |p0|.\n\n",
                 slope, ns.front(), ns.back());

    // 4. The march at each size, every variant timed in turn within each repeat.
    std::fprintf(r, "2./3. the march (sph::step as bar::run calls it), %.3g particle-steps per size and variant: ns per particle-step\n"
                 "   %8s %6s %6s %6s %6s %6s %6s | %7s %8s %7s | %6s %8s %7s\n", work, "n", "steps", "comp%", "cspm", "csr",
                 "fd", "direct", "cspm/fd", "csr/cspm", "/direct", "B/part", "|diff|", "build");
    const char* names[] = {"cspm", "csr", "fd", "direct"};
    struct Size { std::size_t n; double ns[4], held, moved, comp; };
    std::vector<Size> rows;
    double worst_diff = 0, same_as_run = NAN;
    for (double size : sizes) {
      bar::Config c = base;
      c.n = std::size_t(size);
      const Bench B(c);
      const std::size_t steps = std::max<std::size_t>(1, std::size_t(work / double(c.n)));
      const sph::TwoFields F = B.S->fields(), F_csr = B.csr(), F_fd = B.S_fd->fields();
      if (rows.empty()) {  // the march is bar::run's: the same σ, bit for bit, after the same steps
        bar::Config cr = c;
        cr.t_end = double(std::min<std::size_t>(steps, 2000)) * B.S->dt, cr.snapshots = {cr.t_end};
        const bar::Result R = bar::run(cr);
        same_as_run = max_diff(B.march(F, R.steps), R.snapshots.back().sigma, std::abs(c.p0));
      }
      Vec s[4];
      const std::vector<double> t = medians({[&] { s[0] = B.march(F, steps); }, [&] { s[1] = B.march(F_csr, steps); },
                                             [&] { s[2] = B.march(F_fd, steps); }, [&] { s[3] = B.direct(steps); }},
                                            int(repeats));
      Size row{c.n, {}, 0, 0, compressed(B.A_v)};
      double diff = 0;
      for (int k = 0; k < 4; ++k) {
        const double d = k == 2 ? NAN : max_diff(s[k], s[0], std::abs(c.p0));  // fd is another scheme
        if (k != 2) diff = std::max(diff, d);
        record("march", names[k], c.n, steps, t[k], d);
        row.ns[k] = t[k] / (double(c.n) * double(steps)) * 1e9;
      }
      worst_diff = std::max(worst_diff, diff);
      // bar::System holds D_σ, D_v (CSR, for tests and linear_rhs; the march never reads them), A_v, A_σ and x.
      row.held = (held(B.S->D_sigma) + held(B.S->D_v) + held(B.A_v) + held(B.A_sigma) + 8.0 * double(B.S->x.capacity())) /
                 double(c.n);
      row.moved = moved(B.A_v) + moved(B.A_sigma) + 3 * 24;  // 2 applies and leapfrog's 3 updates y += a·x
      rows.push_back(row);
      const double* v = row.ns;
      std::fprintf(r, "   %8zu %6zu %6.1f %6.2f %6.2f %6.2f %6.2f | %7.2f %8.2f %7.2f | %6.0f %8.1g %6.2gs\n", c.n, steps,
                   100 * row.comp, v[0], v[1], v[2], v[3], v[0] / v[2], v[1] / v[0], v[0] / v[3], row.held, diff, B.build_s);
      std::fflush(r);
    }
    std::fprintf(r, "   comp%%: rows of A_v compress() keeps as one stencil; csr: A_v, A_sigma not compressed; direct: sph::step's\n"
                 "   leapfrog written out, no std::function; B/part: bytes bar::System holds per particle; |diff|: largest\n"
                 "   |sigma - sigma_cspm|/|p0| of csr and direct after the march. The march vs bar::run: %.2g.\n", same_as_run);

    // 5. Memory traffic: what one particle-step must move out of cache, against the bandwidth.
    const double bw = triad_bandwidth(std::size_t(1) << (quick ? 22 : 24), int(repeats));
    const double b_comp = 2 * 16 + 72, b_csr = 2 * (40 + 16 * 5.0) + 72, b_fd = 2 * (16 + 16) + 72;
    std::fprintf(r, "\n   triad bandwidth %.1f GB/s (2^%d doubles x 3). Bytes a particle-step moves (2 applies, 3 updates\n"
                 "   y += a*x at 24 B): %.0f B with every interior row compressed, %.0f B as csr (5 entries a row), %.0f B fd\n"
                 "   (its v_dot rescales in a second pass), %.0f B for cspm at n = %zu (%.1f%% compressed); at %.1f GB/s\n"
                 "   these take at least %.1f, %.1f, %.1f, %.1f ns once the working set leaves the cache\n",
                 bw * 1e-9, quick ? 22 : 24, b_comp, b_csr, b_fd, rows.back().moved, rows.back().n, 100 * rows.back().comp,
                 bw * 1e-9, b_comp / bw * 1e9, b_csr / bw * 1e9, b_fd / bw * 1e9, rows.back().moved / bw * 1e9);

    // 6. The three targets.
    std::fprintf(r, "\nSpeed ratios (medians of %ld timings, all in this run; %.0f s in all):\n", repeats, seconds_since(t_all));
    const bool at_501 = ns.back() >= 501, fit_ok = ns.back() / ns.front() >= 4 && ns.back() >= 401;
    std::fprintf(r, "  1. literal / cspm per step at n = %g: %.0fx (target >= 100x at n = 501: %s); it grows as n^%.2f over\n"
                 "     n = %g..%g (target n^1, 0.8..1.2: %s)\n", ns.back(), ratios.back(),
                 !at_501 ? "not assessed, n too small" : ratios.back() >= 100 ? "met" : "NOT MET", slope, ns.front(),
                 ns.back(), !fit_ok ? "not assessed, sizes too small to measure it; the full run fits n = 101..501"
                                    : std::abs(slope - 1) <= 0.2 ? "met" : "NOT MET");
    auto span = [&](int k, double& lo, double& hi) {  // over n in [1e3, 1e6]
      lo = 1e300, hi = 0;
      for (const Size& s : rows)
        if (s.n >= 1000 && s.n <= 1000000) lo = std::min(lo, s.ns[k]), hi = std::max(hi, s.ns[k]);
      return hi > 0;
    };
    double lo, hi;
    if (span(0, lo, hi)) {
      const bool full = rows.front().n <= 1000 && rows.back().n >= 1000000;
      std::fprintf(r, "  2. cspm ns per particle-step over n = 1e3..1e6: %.2f to %.2f, max/min %.2f (target <= 1.30: %s)\n     max/min of",
                   lo, hi, hi / lo, !full ? "not assessed, sizes do not reach 1e6" : hi / lo <= 1.3 ? "met" : "NOT MET");
      for (int k = 1; k < 4; ++k)
        if (span(k, lo, hi)) std::fprintf(r, " %s %.2f%s", names[k], hi / lo, k < 3 ? "," : ";");
      std::fprintf(r, " rows compressed by compress():");
      for (const Size& s : rows) std::fprintf(r, " %.3g%%", 100 * s.comp);
    }
    std::fprintf(r, "\n     memory per particle, bar::System (D_sigma, D_v, A_v, A_sigma, x):");
    for (const Size& s : rows) std::fprintf(r, " %.0f", s.held);
    std::fprintf(r, " B,\n     + 32 B the march's state (v, sigma, v_rate, sph::step's q_dot); the resident set grew %.0f B per\n"
                 "     particle building it at n = %zu. Bytes a particle-step moves: %.0f B compressed, %.0f B csr (triad %.1f GB/s)\n",
                 rss_pp, rows.back().n, b_comp, b_csr, bw * 1e-9);
    std::fprintf(r, "  3. cspm / fd (3-point) per step:");
    bool within = true;
    for (const Size& s : rows) std::fprintf(r, " %.2f", s.ns[0] / s.ns[2]), within &= s.ns[0] / s.ns[2] <= 2;
    std::fprintf(r, "  (target <= 2: %s)\n     csr / cspm (the gain of compress):", within ? "met at every n" : "NOT MET at every n");
    for (const Size& s : rows) std::fprintf(r, " %.2f", s.ns[1] / s.ns[0]);
    std::fprintf(r, "\n     cspm / direct (std::function dispatch):");
    for (const Size& s : rows) std::fprintf(r, " %.2f", s.ns[0] / s.ns[3]);
    std::fprintf(r, "\n     at n =");
    for (const Size& s : rows) std::fprintf(r, " %zu", s.n);
    std::fprintf(r, "\n  csr and direct end on cspm's sigma to %.2g |p0| (round-off); the march is bar::run's to %.2g.\n",
                 worst_diff, same_as_run);
    const std::string path = out.commit();
    if (path != "-") std::printf("wrote %s\n", path.c_str());
  });
}
