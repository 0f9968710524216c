// bench — how fast the bar of Fig. 4 (examples/bar.hpp) marches with CSPM, measured as ratios
// of timings taken in the same run (the machine is shared: absolute times drift, ratios less).
// Every time is the median of --repeats timings (an odd number); within each repeat every size
// and variant is timed in turn, so that a slow spell of the machine hits all of them alike.
// What is timed is what bar::run does: bar::System's A_v = compress(D_σ/ρ), A_σ = compress(E·D_v),
// and sph::step's leapfrog keeping v̇ between steps (one P and one Q per step).
//
//   1. CSPM against literal (Eq. 10 summed over ALL J, the kernel recomputed at every step):
//      bar::run at n = 101 … 501 over the figure's 150 µs (modal reference off). literal is O(N²)
//      per step, so it is timed over its first --literal-steps steps and compared per step (at the
//      smallest n also over the whole window, to check that). Target: ≥ 100× at n = 501, the
//      ratio growing in proportion to N (least-squares exponent 1 ± 0.2).
//   2. The time per particle-step of the march (sph::step as bar::run calls it: leapfrog,
//      h/Δx = 1.2, ghost ends), --work particle-steps per size, n = 51 … 10⁶; building bar::System
//      is timed apart. Target: flat within 30 % from 10³ to 10⁶. Also the memory per particle
//      (bar::System's operators and x, the march's state) and the bytes a particle-step must move,
//      against the bandwidth of a triad loop measured here.
//   3. CSPM against a bare fixed-stencil loop, the same n and steps, the same sph::step:
//        fd     — bar::Method::fd, the 3-point central difference (target: CSPM within 2×);
//      and what the speed is owed to:
//        csr    — the march on A_v, A_σ built here from the System's D_σ, D_v as bar.hpp builds
//                 them, but not compressed: every row read through its column indices;
//        direct — the same leapfrog written out, bar::System called without std::function.
//      csr and direct must end on cspm's σ to round-off (fd is another scheme), the march on
//      bar::run's σ exactly; the output says how close.
//
// What to look at (2 shared cores, AMD EPYC, 1 MB L2, 32 MB L3; at times a core runs this code up
// to 2× slower for tens of seconds, and absolute times move between runs by that much): literal
// is 540–770× slower per step at n = 501, the ratio growing as n^0.96–1.05. Where compress() keeps
// the interior rows as one stencil (n ≤ 10⁴) cspm takes 4.5–10 ns per particle-step, 1.3–1.6× fd,
// but 2.1–2.4× in a slow spell (apply()'s stencil loop suffers more than fd's), and csr 1.2–1.85×
// cspm. From n ≈ 5000 on compress() keeps almost none (3.9 % of the rows at 10⁵, 0.5 % at 10⁶):
// the rows of a uniform layout differ by ≈ ε·n relative (positions i·L/(n − 1) rounded on a Δx
// that shrinks as 1/n), beyond its 1e-12 tolerance. cspm then runs as csr, 10–17 ns, 3–3.3× fd:
// targets 2 and 3 are NOT met. A particle-step moves 104 B with the rows compressed, 312 B as csr;
// the triad measures 25–35 GB/s (≥ 3–4, ≥ 9–12 ns). bar::System holds 420–530 B per particle:
// D_σ + D_v (208 B used), which the march never reads, and A_v + A_σ at 208 B, as compress() keeps
// the capacity of the arrays it empties (48 B used). std::function dispatch is not measurable.
//
// Build and run:   make && ./examples/bench           (about 50 s; make bench runs it)
// Sample runs:     ./examples/bench --quick -o -      (under a second; a smoke test, assesses no target)
//                  ./examples/bench --sizes 1e4,1e6 --work 3e7 --repeats 9
// Writes CSV:      experiment,variant,n,steps,seconds,ns_per_particle_step,max_diff
//                  (one row per timing; seconds: median over the repeats; max_diff: the largest
//                  |σ − σ_cspm| / |p0| after the same steps, nan where not comparable)
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "bar.hpp"
#include "common.hpp"
#include "sph.hpp"

namespace {

using sph::Vec;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
// Times each task once per repeat, in turn; returns the median time of each (repeats is odd).
std::vector<double> medians(const std::vector<std::function<void()>>& tasks, int repeats) {
  std::vector<double> m;
  std::vector<std::vector<double>> t(tasks.size());
  for (int r = 0; r < repeats; ++r)
    for (std::size_t k = 0; k < tasks.size(); ++k) {
      const auto t0 = Clock::now();
      tasks[k]();
      t[k].push_back(seconds_since(t0));
    }
  for (auto& v : t) std::nth_element(v.begin(), v.begin() + repeats / 2, v.end()), m.push_back(v[repeats / 2]);
  return m;
}

// Bytes an operator holds: allocated (capacity) or used (sizes).
double bytes(const sph::Operator& D, bool allocated) {
  auto b = [allocated](const auto& v) { return 8.0 * double(allocated ? v.capacity() : v.size()); };
  return b(D.start) + b(D.col) + b(D.c) + b(D.bL) + b(D.bR) + b(D.run_c);
}
// Bytes one apply() must move per row: a compressed row reads u, writes out (its stencil stays in
// cache); a CSR row also reads its start, bL, bR and (col, c) per entry (u's neighbours are cached).
double traffic(const sph::Operator& D) {
  const double run = double(D.run_last - D.run_first), csr = double(D.rows()) - run;
  return (16 * run + 40 * csr + 16 * double(D.col.size())) / double(D.rows());
}

sph::Operator scaled(sph::Operator D, double s) {  // as bar::System scales D_σ, D_v
  for (double& c : D.c) c *= s;
  for (double& b : D.bL) b *= s;
  for (double& b : D.bR) b *= s;
  return D;
}

// The bar at n particles, with every variant of its right-hand side ready to march.
struct Bench {
  bar::Config cfg;
  std::size_t steps;                 // steps of each march: --work / n
  std::unique_ptr<bar::System> S, S_fd;
  sph::Operator csr_v, csr_sigma;    // D_σ/ρ and E·D_v, not compressed
  sph::TwoFields F[3];               // cspm (bar::System's own fields), csr, fd
  double build_s = 0;                // building bar::System (cspm) [s]
  // Per particle: rows compressed; bytes held (allocated, used) and moved per step (cspm, csr).
  double comp = 0, held_D = 0, used_D = 0, held_A = 0, used_A = 0, x = 0, step_B = 0, step_B_csr = 0;
  double ns[4] = {};                 // measured: ns per particle-step of cspm, csr, fd, direct

  Bench(const bar::Config& c, double work) : cfg(c), steps(std::max<std::size_t>(1, std::size_t(work / double(c.n)))) {
    const auto t0 = Clock::now();
    S = std::make_unique<bar::System>(cfg);
    build_s = seconds_since(t0);
    bar::Config f = cfg;
    f.method = bar::Method::fd;
    S_fd = std::make_unique<bar::System>(f);
    csr_v = scaled(S->D_sigma, 1 / cfg.rho), csr_sigma = scaled(S->D_v, cfg.E);
    F[0] = F[1] = S->fields(), F[2] = S_fd->fields();
    F[1].P = [this](double t, const Vec& sigma, Vec& out) { sph::apply(csr_v, sigma, out, bar::p(cfg, t), 0); };
    F[1].Q = [this](double, const Vec& v, Vec& out) { sph::apply(csr_sigma, v, out, 0, 0); };
    // bar::System holds D_σ, D_v (CSR; the tests and csr here read them, the march never does), x and
    // A_v, A_σ (private: built again here as bar.hpp builds them); a step moves 2 applies and
    // leapfrog's 3 updates y += a·x (24 B each).
    const sph::Operator A_v = sph::compress(csr_v), A_sigma = sph::compress(csr_sigma);
    const double N = double(cfg.n);
    comp = double(A_v.run_last - A_v.run_first) / N, x = 8.0 * double(S->x.capacity()) / N;
    held_D = (bytes(S->D_sigma, true) + bytes(S->D_v, true)) / N, held_A = (bytes(A_v, true) + bytes(A_sigma, true)) / N;
    used_D = (bytes(S->D_sigma, false) + bytes(S->D_v, false)) / N, used_A = (bytes(A_v, false) + bytes(A_sigma, false)) / N;
    step_B = traffic(A_v) + traffic(A_sigma) + 72, step_B_csr = traffic(csr_v) + traffic(csr_sigma) + 72;
  }
  Bench(const Bench&) = delete;  // F[1] refers to *this
  // The march of bar::run without its bookkeeping: from rest, `steps` steps of sph::step.
  Vec march(const sph::TwoFields& F, std::size_t steps) const {
    Vec v(cfg.n, 0), sigma(cfg.n, 0), v_rate;  // v_rate: leapfrog's last v̇, kept as bar::run keeps it
    sigma[0] = bar::p(cfg, 0);
    for (std::size_t k = 0; k < steps; ++k) sph::step(cfg.integrator, F, double(k) * S->dt, S->dt, v, sigma, v_rate);
    return sigma;
  }
  // sph::step's leapfrog (v̇ kept between steps) written out, bar::System called directly.
  Vec direct(std::size_t steps) const {
    const double dt = S->dt;
    Vec v(cfg.n, 0), sigma(cfg.n, 0), vd, sd;
    auto kick = [](Vec& y, double a, const Vec& x) { for (std::size_t i = 0; i < y.size(); ++i) y[i] += a * x[i]; };
    sigma[0] = bar::p(cfg, 0);
    S->v_dot(0, sigma, vd);
    for (std::size_t k = 0; k < steps; ++k) {
      const double t = double(k) * dt;
      kick(v, dt / 2, vd), v.back() = 0;
      S->sigma_dot(v, sd);
      kick(sigma, dt, sd), sigma[0] = bar::p(cfg, t + dt);
      S->v_dot(t + dt, sigma, vd);
      kick(v, dt / 2, vd), v.back() = 0;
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
  const double t = medians({[&] { for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + 0.5 * c[i]; }}, repeats)[0];
  if (a[n / 2] != 2) std::fprintf(stderr, "bench: triad check failed\n");
  return 24.0 * double(n) / t;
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
    cli.flag("--quick", quick, "a run of under a second (smoke test), too small to assess the targets");
    cli.text("--output", output, "FILE", "CSV file to write, - for standard output", "-o");
    cli.parse(argc, argv);
    if (repeats % 2 == 0) cli.error("--repeats expects an odd number, got " + std::to_string(repeats));
    if (quick) literal_n = {51, 101}, literal_steps = 20, sizes = {51, 1e3, 1e4}, work = 1e6, repeats = 1;
    std::sort(literal_n.begin(), literal_n.end()), std::sort(sizes.begin(), sizes.end());
    bar::Config base;
    base.modes = 0, base.h_ratio = h_ratio;  // bar::Config's defaults: leapfrog, ghost ends
    ex::Output out(output);
    out.line("experiment,variant,n,steps,seconds,ns_per_particle_step,max_diff");
    auto record = [&](const char* experiment, const char* variant, std::size_t n, std::size_t steps, double s, double d) {
      out.row({double(n), double(steps), s, s / double(n * steps) * 1e9, d}, std::string(experiment) + "," + variant);
    };
    std::FILE* r = out.report();
    const auto t_all = Clock::now();

    // 2. CSPM against literal over the figure's window; literal per step from a short window.
    std::fprintf(r, "1. bar::run, %g us, h/dx = %g, leapfrog, ghost ends: cspm (operators built once) vs literal (Eq. 10\n"
                 "   over all J, kernel recomputed each step); literal timed over its first %ld steps and compared per step\n"
                 "   %6s %7s %10s %10s %14s %8s %9s %15s %12s\n", base.t_end * 1e6, h_ratio, literal_steps, "n", "steps",
                 "cspm [s]", "[us/step]", "literal [us/st]", "ratio", "ratio/n", "literal, whole", "|diff|/|p0|");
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
      if (k > 0) continue;
      const double d = max_diff(Rl_full.snapshots.back().sigma, Rc.snapshots.back().sigma, std::abs(c.p0));
      record("literal", "literal-whole", c.n, Rl_full.steps, t[2], d);
      std::fprintf(r, "   (n = %zu: literal over all %zu steps took %.4g s = %.3f x the extrapolation; |diff|/|p0| %.2g)\n",
                   c.n, Rl_full.steps, t[2], t[2] / (literal_step * double(Rl_full.steps)), d);
    }
    double mx = 0, my = 0, sxx = 0, sxy = 0, m = double(ns.size());  // least-squares slope, log ratio vs log n
    for (std::size_t k = 0; k < ns.size(); ++k) mx += std::log(ns[k]) / m, my += std::log(ratios[k]) / m;
    for (std::size_t k = 0; k < ns.size(); ++k)
      sxx += std::pow(std::log(ns[k]) - mx, 2), sxy += (std::log(ns[k]) - mx) * (std::log(ratios[k]) - my);
    const double slope = sxx > 0 ? sxy / sxx : NAN;
    std::fprintf(r, "   * extrapolated: literal per step x the window's steps. |diff|/|p0|: largest |sigma_literal -\n"
                 "   sigma_cspm| after the same steps, over |p0|. The ratio grows as n^%.2f (least squares, n = %g..%g).\n\n",
                 slope, ns.front(), ns.back());

    // 3. The march at each size, every size and variant timed in turn within each repeat.
    std::fprintf(r, "2./3. the march (sph::step as bar::run calls it), %.3g particle-steps per size and variant, in ns\n"
                 "   per particle-step\n"
                 "   %8s %6s %6s %6s %6s %6s %6s | %7s %8s %7s | %6s %8s %7s\n", work, "n", "steps", "comp%", "cspm", "csr",
                 "fd", "direct", "cspm/fd", "csr/cspm", "/direct", "B/part", "|diff|", "build");
    const char* names[] = {"cspm", "csr", "fd", "direct"};
    std::vector<std::unique_ptr<Bench>> B;  // every size built first
    for (double size : sizes) {
      bar::Config c = base;
      c.n = std::size_t(size);
      B.push_back(std::make_unique<Bench>(c, work));
    }
    bar::Config cr = B[0]->cfg;  // the march is bar::run's: the same σ, bit for bit, after the same steps
    cr.t_end = double(std::min<std::size_t>(B[0]->steps, 2000)) * B[0]->S->dt, cr.snapshots = {cr.t_end};
    const bar::Result R = bar::run(cr);
    const double same_as_run = max_diff(B[0]->march(B[0]->F[0], R.steps), R.snapshots.back().sigma, std::abs(cr.p0));
    std::vector<std::array<Vec, 4>> s(B.size());
    std::vector<std::function<void()>> tasks;
    for (std::size_t i = 0; i < B.size(); ++i) {
      const Bench& b = *B[i];
      for (int k = 0; k < 3; ++k) tasks.push_back([&b, &s, i, k] { s[i][k] = b.march(b.F[k], b.steps); });
      tasks.push_back([&b, &s, i] { s[i][3] = b.direct(b.steps); });
    }
    const std::vector<double> t = medians(tasks, int(repeats));
    double worst_diff = 0;
    for (std::size_t i = 0; i < B.size(); ++i) {
      Bench& b = *B[i];
      double diff = 0;
      for (int k = 0; k < 4; ++k) {
        const double d = k == 2 ? NAN : max_diff(s[i][k], s[i][0], std::abs(b.cfg.p0));  // fd is another scheme
        if (k != 2) diff = std::max(diff, d);
        record("march", names[k], b.cfg.n, b.steps, t[4 * i + k], d);
        b.ns[k] = t[4 * i + k] / (double(b.cfg.n) * double(b.steps)) * 1e9;
      }
      worst_diff = std::max(worst_diff, diff);
      const double* v = b.ns;
      std::fprintf(r, "   %8zu %6zu %6.1f %6.2f %6.2f %6.2f %6.2f | %7.2f %8.2f %7.2f | %6.0f %8.1g %6.2gs\n", b.cfg.n,
                   b.steps, 100 * b.comp, v[0], v[1], v[2], v[3], v[0] / v[2], v[1] / v[0], v[0] / v[3],
                   b.held_D + b.held_A + b.x, diff, b.build_s);
    }
    std::fprintf(r, "   comp%%: rows of A_v that compress() keeps as one stencil; csr: A_v, A_sigma not compressed; direct:\n"
                 "   sph::step's leapfrog written out, no std::function; B/part: bytes bar::System holds per particle;\n"
                 "   |diff|: largest |sigma - sigma_cspm|/|p0| of csr and direct. The march vs bar::run: %.2g.\n", same_as_run);

    // 4. The three targets; memory and traffic against the bandwidth of a triad loop.
    const int triad_log2 = quick ? 22 : 24;
    const double bw = triad_bandwidth(std::size_t(1) << triad_log2, int(repeats));
    const Bench& L = *B.back();
    const double b_comp = 2 * 16 + 72, b_fd = 2 * (16 + 16) + 72;  // fd's v_dot, sigma_dot rescale in a second pass
    auto verdict = [&](bool measurable, bool met, const char* why) -> std::string {
      if (quick) return "not assessed (--quick)";
      return !measurable ? std::string("not assessed, ") + why : met ? "met" : "NOT MET";
    };
    auto range = [&](auto f, bool in_1e3_1e6) {  // smallest and largest f(b) over the sizes
      double lo = 1e300, hi = 0;
      for (const auto& b : B)
        if (!in_1e3_1e6 || (b->cfg.n >= 1000 && b->cfg.n <= 1000000)) lo = std::min(lo, f(*b)), hi = std::max(hi, f(*b));
      return std::pair<double, double>(lo, hi);
    };
    std::fprintf(r, "\nSpeed ratios (medians of %ld timings, all in this run; %.0f s in all)%s:\n", repeats,
                 seconds_since(t_all), quick ? "\n(--quick: too few sizes and timings to assess the targets)" : "");
    std::fprintf(r, "  1. literal / cspm per step at n = %g: %.0fx (target >= 100x at n = 501: %s);\n"
                 "     it grows as n^%.2f over n = %g..%g (target n^1 +- 0.2: %s)\n", ns.back(), ratios.back(),
                 verdict(ns.back() >= 501, ratios.back() >= 100, "n too small").c_str(), slope, ns.front(), ns.back(),
                 verdict(ns.back() / ns.front() >= 4 && ns.back() >= 401, std::abs(slope - 1) <= 0.2,
                         "sizes too small to measure it; the full run fits n = 101..501").c_str());
    double lo[4], hi[4];
    for (int k = 0; k < 4; ++k) std::tie(lo[k], hi[k]) = range([k](const Bench& b) { return b.ns[k]; }, true);
    const bool span = B.front()->cfg.n <= 1000 && L.cfg.n >= 1000000;
    std::fprintf(r, "  2. cspm ns per particle-step over the sizes in 1e3..1e6: %.2f to %.2f, max/min %.2f (target <= 1.30:\n"
                 "     %s); max/min of csr %.2f, fd %.2f, direct %.2f.\n     Rows compressed:", lo[0], hi[0], hi[0] / lo[0],
                 verdict(span, hi[0] <= 1.3 * lo[0], "the sizes do not span 1e3..1e6").c_str(), hi[1] / lo[1],
                 hi[2] / lo[2], hi[3] / lo[3]);
    for (const auto& b : B) std::fprintf(r, " %.3g%%", 100 * b->comp);
    std::fprintf(r, "\n     memory per particle at n = %zu: bar::System holds %.0f B: D_sigma + D_v %.0f B (%.0f used; the\n"
                 "     march never reads them), A_v + A_sigma %.0f B (%.0f used), x %.0f B; the march's state (v, sigma,\n"
                 "     v_rate, sph::step's q_dot) 32 B.\n", L.cfg.n, L.held_D + L.held_A + L.x, L.held_D, L.used_D, L.held_A,
                 L.used_A, L.x);
    std::fprintf(r, "     bytes a particle-step moves: %.0f B with the interior rows compressed, %.0f B csr, %.0f B fd, %.0f B\n"
                 "     cspm at n = %zu; at the triad's %.1f GB/s (2^%d doubles x 3) at least %.1f, %.1f, %.1f, %.1f ns\n",
                 b_comp, L.step_B_csr, b_fd, L.step_B, L.cfg.n, bw * 1e-9, triad_log2, b_comp / bw * 1e9,
                 L.step_B_csr / bw * 1e9, b_fd / bw * 1e9, L.step_B / bw * 1e9);
    std::fprintf(r, "  3. cspm / fd (3-point) per step at n =");
    for (const auto& b : B) std::fprintf(r, "%s %zu: %.2f", b == B.front() ? "" : ",", b->cfg.n, b->ns[0] / b->ns[2]);
    const auto ratio = range([](const Bench& b) { return b.ns[0] / b.ns[2]; }, false);
    const auto gain = range([](const Bench& b) { return b.ns[1] / b.ns[0]; }, false);
    const auto dispatch = range([](const Bench& b) { return b.ns[0] / b.ns[3]; }, false);
    std::fprintf(r, "\n     (target <= 2 at every n: %s);\n     csr / cspm (the gain of compress) %.2f..%.2f, "
                 "cspm / direct (std::function dispatch) %.2f..%.2f;\n     csr and direct end on cspm's sigma to %.2g |p0|, "
                 "the march on bar::run's to %.2g.\n", verdict(true, ratio.second <= 2, "").c_str(), gain.first,
                 gain.second, dispatch.first, dispatch.second, worst_diff, same_as_run);
    const std::string path = out.commit();
    if (path != "-") std::printf("wrote %s\n", path.c_str());
  });
}
