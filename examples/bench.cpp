// bench — how fast the bar of Fig. 4 (examples/bar.hpp) marches with CSPM, measured as ratios
// of timings taken in the same run (the machine is shared: absolute times drift, ratios less).
// Every time is the median of --repeats timings; variants compared with each other are timed
// in turn within each repeat, so that a change of load hits all of them alike.
//
//   1. CSPM against literal (Eq. 10 summed over ALL J, the kernel recomputed at every step):
//      the bar at n = 101 … 501 over the figure's 150 µs. literal is O(N²) per step, so it is
//      timed over the first --literal-steps steps and compared per step (at the smallest n it
//      is also timed over the whole window, to check that extrapolation); the ratio should
//      grow in proportion to N. Target: ≥ 100× at n = 501.
//   2. The time per particle-step of the march (sph::step as bar::run calls it, leapfrog,
//      h/Δx = 1.2, ghost ends), a fixed --work particle-steps per size, n = 51 … 10⁶; the
//      operator build is timed apart. Target: flat within 30 % from 10³ to 10⁶. Also the
//      memory per particle — the operator and state vectors bar::System holds, and the
//      resident-set growth measured around building it — and the bytes one particle-step
//      must move, against the memory bandwidth of a triad loop measured here.
//   3. CSPM against bare fixed-stencil loops, the same n and steps, the same sph::step:
//        fd      — bar::Method::fd, the 3-point central difference (target: CSPM within 2×);
//        banded  — CSPM's own coefficients in a dense n × w band (w = the widest CSPM row,
//                  no column indices, no row starts, the few boundary weights in a short
//                  list): the arithmetic CSPM must do, so CSPM / banded is the cost of the
//                  sparse format itself;
//        cspm-u32 — sph::Operator with 32-bit row starts and column indices (a remedy when
//                  the working set leaves the cache);
//      and two costs of sph::step itself:
//        direct  — the same leapfrog written out, calling bar::System directly: the cost of
//                  the std::function dispatch in sph::TwoFields;
//        fsal    — leapfrog evaluating P once per step: sph::step's kick–drift–kick computes
//                  P(t + Δt, q) at the end of a step and again, from the same q, at the start
//                  of the next, 3 operator applies per step where 2 suffice;
//        banded+fsal — both remedies together.
//      Every variant must end on the same σ as cspm to round-off (the table says how close).
//
// What to look at (2 shared cores, AMD EPYC, 1 MB L2, 32 MB L3 per core complex): literal is
// about 580× slower per step at n = 501 and the ratio grows as n^1; CSPM takes about 10 ns per
// particle-step while its working set (≈ 240 B per particle) stays in the caches and 17–21 ns at
// 10⁶, where a leapfrog step must stream 432 B per particle and the triad loop measures about
// 29 GB/s (≥ 14.7 ns): the flatness target is NOT met there, and no stored-coefficient format
// meets it (fd, which stores none, comes closest). CSPM costs 2.0–2.2× fd in the caches and
// 2.5–2.9× out of them; 1.2–1.35× the banded loop in the caches, so the sparse format costs about
// a quarter and the wider rows (5 coefficients against fd's 2) the rest. std::function dispatch
// is not measurable; fsal saves about 30 % at every size.
//
// Build and run:   make && ./examples/bench           (about 40 s; make bench runs it)
// Sample runs:     ./examples/bench --quick -o -      (a few seconds)
//                  ./examples/bench --sizes 1e4,1e6 --work 3e7 --repeats 9
// Writes CSV:      experiment,variant,n,steps,seconds,ns_per_particle_step,max_diff
//                  (one row per timing; seconds: median over the repeats; max_diff: the largest
//                  |σ − σ_cspm| / |p0| after the same steps, nan where not comparable)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <sys/resource.h>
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
double peak_rss_bytes() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) * 1024;  // Linux reports kB
}

// Bytes an operator holds (allocated) and needs (its sizes).
double held(const sph::Operator& D) {
  return 8.0 * double(D.start.capacity() + D.col.capacity() + D.c.capacity() + D.bL.capacity() + D.bR.capacity());
}
double needed(const sph::Operator& D) {
  return 8.0 * double(D.start.size() + D.col.size() + D.c.size() + D.bL.size() + D.bR.size());
}

sph::Operator scaled(sph::Operator D, double s) {  // as bar::System builds its A_v, A_σ
  for (double& c : D.c) c *= s;
  for (double& b : D.bL) b *= s;
  for (double& b : D.bR) b *= s;
  return D;
}

// sph::Operator with 32-bit row starts and column indices; apply() as sph::apply.
struct Operator32 {
  std::vector<std::uint32_t> start, col;
  Vec c, bL, bR;
  explicit Operator32(const sph::Operator& D)
      : start(D.start.begin(), D.start.end()), col(D.col.begin(), D.col.end()), c(D.c), bL(D.bL), bR(D.bR) {}
};
void apply(const Operator32& D, const Vec& u, Vec& out, double gL, double gR) {
  const std::size_t n = D.start.size() - 1;
  out.resize(n);
  for (std::size_t I = 0; I < n; ++I) {
    double sum = D.bL[I] * gL + D.bR[I] * gR;
    for (std::uint32_t k = D.start[I]; k < D.start[I + 1]; ++k) sum += D.c[k] * u[D.col[k]];
    out[I] = sum;
  }
}

// The same coefficients in a dense band: row I reads u[f_I .. f_I + w), f_I = I − w/2 clamped
// to [0, n − w]; the nonzero boundary weights as a short list.
struct Banded {
  std::size_t n = 0, w = 0;
  Vec a;                                      // a[I·w + k]: the weight of u[f_I + k]
  std::vector<std::size_t> rows;              // rows with a boundary weight
  Vec wL, wR;                                 // their weights of gL, gR
  std::size_t first(std::size_t I) const { return std::min(I < w / 2 ? 0 : I - w / 2, n - w); }
  explicit Banded(const sph::Operator& D) : n(D.rows()) {
    for (std::size_t I = 0; I < n; ++I) w = std::max(w, D.start[I + 1] - D.start[I]);
    w += 1 - w % 2;  // odd: centred on the diagonal
    if (n < w) throw std::runtime_error("bench: " + std::to_string(n) + " rows are fewer than the band width");
    a.assign(n * w, 0);
    for (std::size_t I = 0; I < n; ++I) {
      for (std::size_t k = D.start[I]; k < D.start[I + 1]; ++k) {
        const std::size_t J = D.col[k], f = first(I);
        if (J < f || J >= f + w) throw std::runtime_error("bench: operator row " + std::to_string(I) + " is not banded");
        a[I * w + (J - f)] += D.c[k];
      }
      if (D.bL[I] != 0 || D.bR[I] != 0) rows.push_back(I), wL.push_back(D.bL[I]), wR.push_back(D.bR[I]);
    }
  }
};
template <std::size_t W>
void apply_band(const Banded& B, const Vec& u, Vec& out) {  // W = B.w, known to the compiler
  const std::size_t n = B.n, h = W / 2;
  const double* a = B.a.data();
  for (std::size_t I = 0; I < n; ++I) {
    const std::size_t f = I < h ? 0 : (I + W - h > n ? n - W : I - h);
    double sum = 0;
    for (std::size_t k = 0; k < W; ++k) sum += a[I * W + k] * u[f + k];
    out[I] = sum;
  }
}
void apply(const Banded& B, const Vec& u, Vec& out, double gL, double gR) {
  out.resize(B.n);
  switch (B.w) {
    case 3: apply_band<3>(B, u, out); break;
    case 5: apply_band<5>(B, u, out); break;
    case 7: apply_band<7>(B, u, out); break;
    case 9: apply_band<9>(B, u, out); break;
    default: throw std::runtime_error("bench: band width " + std::to_string(B.w) + " not instantiated (3, 5, 7, 9)");
  }
  for (std::size_t r = 0; r < B.rows.size(); ++r) out[B.rows[r]] += B.wL[r] * gL + B.wR[r] * gR;
}

// The bar at n particles, with every variant of its right-hand side ready to march.
struct Bench {
  bar::Config cfg;
  std::unique_ptr<bar::System> S, S_fd;
  sph::Operator A_v, A_sigma;  // D_σ/ρ and E·D_v, as the System holds them
  std::unique_ptr<Operator32> A_v32, A_sigma32;
  std::unique_ptr<Banded> B_v, B_sigma;
  double build_s = 0;  // building bar::System (cspm) [s]

  explicit Bench(const bar::Config& c) : cfg(c) {
    const auto t0 = Clock::now();
    S = std::make_unique<bar::System>(cfg);
    build_s = seconds_since(t0);
    bar::Config f = cfg;
    f.method = bar::Method::fd;
    S_fd = std::make_unique<bar::System>(f);
    A_v = scaled(S->D_sigma, 1 / cfg.rho), A_sigma = scaled(S->D_v, cfg.E);
    A_v32 = std::make_unique<Operator32>(A_v), A_sigma32 = std::make_unique<Operator32>(A_sigma);
    B_v = std::make_unique<Banded>(A_v), B_sigma = std::make_unique<Banded>(A_sigma);
  }
  // The march of bar::run without its bookkeeping: from rest, `steps` steps of sph::step.
  Vec march(const sph::TwoFields& F, std::size_t steps) const {
    Vec v(cfg.n, 0), sigma(cfg.n, 0);
    sigma[0] = bar::p(cfg, 0);
    for (std::size_t k = 0; k < steps; ++k) sph::step(cfg.integrator, F, double(k) * S->dt, S->dt, v, sigma);
    return sigma;
  }
  // sph::TwoFields on another operator format, with the System's boundary data and fixes.
  template <class Op>
  sph::TwoFields fields(const Op& Av, const Op& As) const {
    sph::TwoFields F = S->fields();
    const bar::Config* c = &cfg;
    F.P = [&Av, c](double t, const Vec& sigma, Vec& out) { apply(Av, sigma, out, bar::p(*c, t), 0); };
    F.Q = [&As](double, const Vec& v, Vec& out) { apply(As, v, out, 0, 0); };
    return F;
  }
  // Leapfrog written out, P and Q called directly (no std::function); fsal: P once per step.
  template <class P, class Q>
  Vec leapfrog(std::size_t steps, bool fsal, const P& v_dot, const Q& sigma_dot) const {
    const double dt = S->dt;
    Vec v(cfg.n, 0), sigma(cfg.n, 0), vd, sd;
    sigma[0] = bar::p(cfg, 0);
    v_dot(0, sigma, vd);
    for (std::size_t k = 0; k < steps; ++k) {
      const double t = double(k) * dt;
      if (!fsal && k > 0) v_dot(t, sigma, vd);
      for (std::size_t i = 0; i < v.size(); ++i) v[i] += dt / 2 * vd[i];
      v.back() = 0;
      sigma_dot(v, sd);
      for (std::size_t i = 0; i < v.size(); ++i) sigma[i] += dt * sd[i];
      sigma[0] = bar::p(cfg, t + dt);
      v_dot(t + dt, sigma, vd);
      for (std::size_t i = 0; i < v.size(); ++i) v[i] += dt / 2 * vd[i];
      v.back() = 0;
    }
    return sigma;
  }
  Vec direct(std::size_t steps, bool fsal) const {  // bar::System's own rates
    return leapfrog(
        steps, fsal, [this](double t, const Vec& s, Vec& o) { S->v_dot(t, s, o); },
        [this](const Vec& v, Vec& o) { S->sigma_dot(v, o); });
  }
  Vec banded_fsal(std::size_t steps) const {
    return leapfrog(
        steps, true, [this](double t, const Vec& s, Vec& o) { apply(*B_v, s, o, bar::p(cfg, t), 0); },
        [this](const Vec& v, Vec& o) { apply(*B_sigma, v, o, 0, 0); });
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
    long repeats = 5;                                           // timings per measurement (median)
    std::vector<double> literal_n = {101, 201, 401, 501};       // sizes of the literal comparison [-]
    long literal_steps = 200;                                   // literal timed over this many steps
    std::vector<double> sizes = {51, 501, 1e3, 1e4, 1e5, 1e6};  // sizes of the march [-]
    double work = 1e7;                                          // particle-steps per size and variant [-]
    double h_ratio = 1.2;                                       // smoothing length h/Δx [-]
    bool quick = false;
    std::string output = "out/bench.csv";
    ex::Cli cli("bench",
                "Speed of the bar (Fig. 4) with CSPM, as ratios measured in one run: against literal O(N^2) sums,\n"
                "per particle-step from 1e3 to 1e6 particles, against bare fixed-stencil loops.\n"
                "Usage: bench [options]");
    cli.integer("--repeats", repeats, 1, 1000, "timings per measurement; the median is kept");
    cli.reals("--literal-n", literal_n, 3, 1e5, "particle counts of the literal comparison");
    cli.integer("--literal-steps", literal_steps, 1, 100000000, "literal is timed over this many steps");
    cli.reals("--sizes", sizes, 3, 1e8, "particle counts of the march (flatness: those in [1e3, 1e6])");
    cli.real("--work", work, 1, 1e12, "particle-steps per size and variant");
    cli.real("--h-ratio", h_ratio, 0.5, 4, "smoothing length h / dx (band widths 3..9 are instantiated)", true);
    cli.flag("--quick", quick, "a tiny run of a few seconds (smoke test)");
    cli.text("--output", output, "FILE", "CSV file to write, - for standard output", "-o");
    cli.parse(argc, argv);
    if (quick) literal_n = {51, 101}, literal_steps = 20, sizes = {51, 1e3, 1e4}, work = 1e6, repeats = 1;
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

    // 2. Memory per particle, first, while the heap is fresh: bar::System at the largest size.
    const std::size_t n_mem = std::size_t(*std::max_element(sizes.begin(), sizes.end()));
    double needed_pp = 0, allocated_pp = 0, rss_pp = 0, peak_pp = 0;
    {
      bar::Config c = base;
      c.n = n_mem;
      const double rss0 = resident_bytes(), peak0 = peak_rss_bytes();
      const bar::System S(c);
      rss_pp = (resident_bytes() - rss0) / double(c.n), peak_pp = (peak_rss_bytes() - peak0) / double(c.n);
      // bar::System holds D_σ, D_v and their scaled copies A_v, A_σ (same sizes; the copies have
      // exact capacity) and x; a march adds the state v, σ and sph::step's two scratch rates.
      needed_pp = (2 * (needed(S.D_sigma) + needed(S.D_v)) + 8.0 * double(S.x.size())) / double(c.n);
      allocated_pp = (held(S.D_sigma) + held(S.D_v) + needed(S.D_sigma) + needed(S.D_v) + 8.0 * double(S.x.capacity())) /
                     double(c.n);
    }

    // 3. CSPM against literal over the figure's window; literal per step from a short window.
    std::fprintf(r, "1. bar, %g us, h/dx = %g, leapfrog, ghost ends: CSPM (operator built once) vs literal (Eq. 10 over\n"
                 "   all J, kernel recomputed each step); literal timed over its first %ld steps and compared per step\n",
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
      const double whole = std::floor(c.t_end / bar::time_step(c) * (1 + 1e-12)) * bar::time_step(c);
      c.snapshots = lf.snapshots = {whole};  // the whole bar at the last step, to compare
      bar::Result Rc, Rl, Rl_full;
      std::vector<std::function<void()>> tasks = {[&] { Rc = bar::run(c); }, [&] { Rl = bar::run(l); }};
      const bool check_full = k == 0;  // at the smallest n, does the per-step extrapolation hold?
      if (check_full) tasks.push_back([&] { Rl_full = bar::run(lf); });
      const std::vector<double> t = medians(tasks, int(repeats));
      const bar::Result Rcs = bar::run(cs);
      const double diff = max_diff(Rl.snapshots.back().sigma, Rcs.snapshots.back().sigma, std::abs(c.p0));
      const double cspm_step = t[0] / double(Rc.steps), literal_step = t[1] / double(Rl.steps);
      ratios.push_back(literal_step / cspm_step), ns.push_back(double(c.n));
      record("literal", "cspm", c.n, Rc.steps, t[0], NAN);
      record("literal", "literal", c.n, Rl.steps, t[1], diff);
      std::fprintf(r, "   %6zu %7zu %10.4g %10.4g %14.4g %7.0fx %9.3g %13.3gs* %12.2g\n", c.n, Rc.steps, t[0],
                   cspm_step * 1e6, literal_step * 1e6, ratios.back(), ratios.back() / double(c.n),
                   literal_step * double(Rc.steps), diff);
      if (check_full) {
        const bool both = !Rl_full.snapshots.empty() && !Rc.snapshots.empty();
        record("literal", "literal-whole", c.n, Rl_full.steps, t[2],
               both ? max_diff(Rl_full.snapshots.back().sigma, Rc.snapshots.back().sigma, std::abs(c.p0)) : NAN);
        std::fprintf(r, "   (n = %zu: literal over all %zu steps took %.4g s = %.3f x the extrapolation; l1 %.15g, cspm %.15g)\n",
                     c.n, Rl_full.steps, t[2], t[2] / (literal_step * double(Rl_full.steps)), Rl_full.l1, Rc.l1);
      }
    }
    const double slope = std::log(ratios.back() / ratios.front()) / std::log(ns.back() / ns.front());
    std::fprintf(r, "   * extrapolated: literal per step x the window's steps. The ratio grows as n^%.2f over n = %g..%g.\n"
                 "   |diff|/|p0|: largest |sigma_literal - sigma_cspm| on the bar after the short window, over |p0|.\n\n",
                 slope, ns.front(), ns.back());

    // 4. The march at each size, every variant timed in turn within each repeat.
    std::fprintf(r, "2./3. the march (leapfrog, h/dx = %g, ghost ends), %.3g particle-steps per size and variant: ns per particle-step\n",
                 h_ratio, work);
    std::fprintf(r, "   %8s %6s %7s %7s %7s %7s %7s %7s %7s | %7s %6s %6s %7s %6s | %8s\n", "n", "steps", "cspm", "fd",
                 "banded", "u32", "direct", "fsal", "bnd+fsl", "cspm/fd", "/band", "/u32", "/direct", "/fsal", "build");
    const char* names[] = {"cspm", "fd", "banded", "cspm-u32", "direct", "fsal", "banded+fsal"};
    struct Size { std::size_t n; double ns[7]; };
    std::vector<Size> rows;
    double nnz_row = 0, worst_diff = 0;
    std::size_t width = 0;
    for (double size : sizes) {
      bar::Config c = base;
      c.n = std::size_t(size);
      const Bench B(c);
      const std::size_t steps = std::max<std::size_t>(1, std::size_t(work / double(c.n)));
      const sph::TwoFields F = B.S->fields(), F_fd = B.S_fd->fields();
      const sph::TwoFields F_band = B.fields(*B.B_v, *B.B_sigma), F_u32 = B.fields(*B.A_v32, *B.A_sigma32);
      Vec s[7];
      const std::vector<double> t = medians({[&] { s[0] = B.march(F, steps); }, [&] { s[1] = B.march(F_fd, steps); },
                                             [&] { s[2] = B.march(F_band, steps); }, [&] { s[3] = B.march(F_u32, steps); },
                                             [&] { s[4] = B.direct(steps, false); }, [&] { s[5] = B.direct(steps, true); },
                                             [&] { s[6] = B.banded_fsal(steps); }},
                                            int(repeats));
      Size row{c.n, {}};
      for (int k = 0; k < 7; ++k) {
        const double diff = k == 1 ? NAN : max_diff(s[k], s[0], std::abs(c.p0));  // fd is another scheme
        if (k != 1) worst_diff = std::max(worst_diff, diff);
        record("march", names[k], c.n, steps, t[k], diff);
        row.ns[k] = t[k] / (double(c.n) * double(steps)) * 1e9;
      }
      rows.push_back(row);
      width = B.B_v->w, nnz_row = double(B.S->D_sigma.col.size()) / double(c.n);
      const double* v = row.ns;
      std::fprintf(r, "   %8zu %6zu %7.2f %7.2f %7.2f %7.2f %7.2f %7.2f %7.2f | %7.2f %6.2f %6.2f %7.2f %6.2f | %7.2gs\n",
                   c.n, steps, v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[0] / v[1], v[0] / v[2], v[0] / v[3],
                   v[0] / v[4], v[0] / v[5], B.build_s);
      std::fflush(r);
    }
    std::fprintf(r, "   banded: CSPM's coefficients in a dense band; u32: 32-bit indices; direct: leapfrog without\n"
                 "   std::function; fsal: P once per step; bnd+fsl: both. Largest |sigma - sigma_cspm|/|p0| of any\n"
                 "   variant after its march: %.2g (round-off).\n", worst_diff);

    // 5. Memory traffic: what one particle-step must move out of cache, against the bandwidth.
    const double bw = triad_bandwidth(std::size_t(1) << 24, int(repeats));
    const double per_apply = 8 + 16 * nnz_row + 16 + 8 + 8;  // start, (col, c), bL + bR, u, out
    const double per_apply32 = 4 + 12 * nnz_row + 16 + 8 + 8, per_band = 8 * double(width) + 8 + 8;
    const double axpy = 3 * 24;                              // leapfrog: 3 updates y += a·x
    const double b_cspm = 3 * per_apply + axpy, b_u32 = 3 * per_apply32 + axpy, b_band = 3 * per_band + axpy,
                 b_band_fsal = 2 * per_band + axpy;
    std::fprintf(r, "\n   rows hold %.2f entries on average (band width %zu); triad bandwidth %.1f GB/s (2^24 doubles x 3)\n",
                 nnz_row, width, bw * 1e-9);
    std::fprintf(r, "   bytes a particle-step moves (3 applies, 3 axpy): cspm %.0f, u32 %.0f, banded %.0f, banded+fsal %.0f;\n"
                 "   at %.1f GB/s that takes at least %.1f, %.1f, %.1f, %.1f ns once the working set leaves the cache\n",
                 b_cspm, b_u32, b_band, b_band_fsal, bw * 1e-9, b_cspm / bw * 1e9, b_u32 / bw * 1e9, b_band / bw * 1e9,
                 b_band_fsal / bw * 1e9);

    // 6. The three ratios.
    auto span = [&](int k, double& lo, double& hi) {  // over n in [1e3, 1e6]
      lo = 1e300, hi = 0;
      for (const Size& s : rows)
        if (s.n >= 1000 && s.n <= 1000000) lo = std::min(lo, s.ns[k]), hi = std::max(hi, s.ns[k]);
      return hi > 0;
    };
    std::fprintf(r, "\nSpeed ratios (medians of %ld timings, all in this run; %.0f s in all):\n", repeats,
                 seconds_since(t_all));
    std::fprintf(r, "  1. literal / cspm per step at n = %g: %.0fx (target >= 100x: %s); it grows as n^%.2f (target n^1)\n",
                 ns.back(), ratios.back(), ratios.back() >= 100 ? "met" : "NOT MET", slope);
    double lo, hi;
    if (span(0, lo, hi)) {
      std::fprintf(r, "  2. cspm ns per particle-step over n = 1e3..1e6: %.2f to %.2f, max/min %.2f (target <= 1.30: %s)\n", lo,
                   hi, hi / lo, hi / lo <= 1.3 ? "met" : "NOT MET");
      std::fprintf(r, "     max/min of the others:");
      for (int k = 1; k < 7; ++k)
        if (span(k, lo, hi)) std::fprintf(r, " %s %.2f%s", names[k], hi / lo, k < 6 ? "," : "\n");
    }
    std::fprintf(r, "     memory per particle: %.0f B needed by bar::System (4 operators + x; half of it is D_sigma,\n"
                 "     D_v, which the march never reads) + 32 B state and scratch; %.0f B allocated (vector capacity);\n"
                 "     resident set grew %.0f B, peak %.0f B per particle building it at n = %zu\n",
                 needed_pp, allocated_pp, rss_pp, peak_pp, n_mem);
    std::fprintf(r, "  3. cspm / fd (3-point) per step:");
    for (const Size& s : rows) std::fprintf(r, " %.2f", s.ns[0] / s.ns[1]);
    std::fprintf(r, "  (target <= 2)\n     cspm / banded (same %zu coefficients per row, no indices):", width);
    for (const Size& s : rows) std::fprintf(r, " %.2f", s.ns[0] / s.ns[2]);
    std::fprintf(r, "\n     banded / fd (the arithmetic itself):");
    for (const Size& s : rows) std::fprintf(r, " %.2f", s.ns[2] / s.ns[1]);
    std::fprintf(r, "\n     at n =");
    for (const Size& s : rows) std::fprintf(r, " %zu", s.n);
    std::fprintf(r, "\n  std::function dispatch in sph::step (cspm / direct):");
    for (const Size& s : rows) std::fprintf(r, " %.2f", s.ns[0] / s.ns[4]);
    std::fprintf(r, "\n  leapfrog's repeated P evaluation (cspm / fsal; 3 applies vs 2):");
    for (const Size& s : rows) std::fprintf(r, " %.2f", s.ns[0] / s.ns[5]);
    std::fprintf(r, "\n  remedies at n = %zu, ns per particle-step: cspm %.2f, u32 %.2f, banded %.2f, fsal %.2f, banded+fsal %.2f\n",
                 rows.back().n, rows.back().ns[0], rows.back().ns[3], rows.back().ns[2], rows.back().ns[5], rows.back().ns[6]);
    const std::string path = out.commit();
    if (path != "-") std::printf("wrote %s\n", path.c_str());
  });
}
