// test_estimates.cpp — the work estimates said before a run (examples/support/estimate.hpp) measured
// against what the run does: sbp's and sbp2's construction (methods::sbp_build_cost), the bar's
// operators and march (bar::run_cost), the rod's system (rod::build_cost), over h, n, layout and
// method. Each build runs in a forked child, which reports its CPU time (getrusage: every thread's,
// so another program's load on the machine slows it little) and how far its peak resident memory
// rose (VmHWM, reset to the pages resident after malloc_trim has handed back the freed memory of
// the tests before).
// The bounds: the estimate within a factor 3 of the CPU time, and within 0.7 to 2 times the
// memory (refused only what cannot fit, never accepted what needs far more), measured once here
// (ratios 0.9 to 2.2 in time, 0.8 to 1.0 in memory) and kept wide enough for a loaded machine.
// Also: the address space under ulimit -v is a limit, a link's free space is its target's, and
// the heat's exact solution decides its series without running it to its cap.
#include <doctest/doctest.h>

#include <malloc.h>
#include <sched.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <string>

#include "examples/operators/layout.hpp"
#include "examples/operators/sbp.hpp"
#include "examples/scenes/bar.hpp"
#include "examples/scenes/rod.hpp"
#include "examples/support/band_width.hpp"
#include "examples/support/estimate.hpp"
#include "examples/support/output.hpp"
#include "files.hpp"
#include "sph.hpp"

namespace {

// Under AddressSanitizer (make sanitize) the builds run at -O1 with shadow memory and red zones,
// several times slower and larger than the programs a user runs, and an address-space limit
// starves the sanitizer itself: the measured comparisons are the optimised build's to make.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool sanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool sanitized = true;
#else
constexpr bool sanitized = false;
#endif
#else
constexpr bool sanitized = false;
#endif

struct Measured {
  double cpu = 0, bytes = 0;  // CPU seconds of all threads; the rise of the peak resident memory
};
double cpu_seconds() {
  rusage r{};
  ::getrusage(RUSAGE_SELF, &r);
  return double(r.ru_utime.tv_sec + r.ru_stime.tv_sec) + 1e-6 * double(r.ru_utime.tv_usec + r.ru_stime.tv_usec);
}
// The peak resident memory since the last reset_peak() (VmHWM of /proc/self/status), in bytes.
double peak_bytes() {
  std::ifstream status("/proc/self/status");
  std::string key;
  double kb = 0;
  while (status >> key && key != "VmHWM:") status.ignore(1 << 20, '\n');
  status >> kb;
  return kb * 1024;
}
// The peak brought down to the pages resident now (clear_refs 5): a child starts with its parent's
// peak, above which the freed pages it uses again would not show.
void reset_peak() {
  std::ofstream clear("/proc/self/clear_refs");
  clear << "5";
}
// work() in a child of its own: what it took, from after prepare() (the layout, the particles).
Measured in_child(const std::function<void()>& prepare, const std::function<void()>& work) {
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::close(fds[0]);
    ::malloc_trim(0);
    prepare();
    reset_peak();
    const double peak0 = peak_bytes(), cpu0 = cpu_seconds();
    work();
    const Measured m{cpu_seconds() - cpu0, peak_bytes() - peak0};
    const bool sent = ::write(fds[1], &m, sizeof m) == ssize_t(sizeof m);
    ::_exit(sent ? 0 : 1);
  }
  ::close(fds[1]);
  Measured m{-1, -1};
  const bool read = ::read(fds[0], &m, sizeof m) == ssize_t(sizeof m);
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  REQUIRE(read);
  REQUIRE(WIFEXITED(status));
  return m;
}

// The bounds of the banner: time within a factor 3 (when long enough to measure: 50 ms), memory
// 0.7 to 2 times (when large enough against the process's own pages: 10 MB).
void check_against(double est_cpu, double est_bytes, const Measured& m) {
  INFO("estimated " << est_cpu << " s CPU, " << est_bytes / 1e6 << " MB; measured " << m.cpu << " s, " << m.bytes / 1e6
                    << " MB");
  if (sanitized) return;  // (what was measured is the sanitizer's cost: not the estimate's subject)
  if (m.cpu > 0.05) {
    CHECK(est_cpu <= 3 * m.cpu);
    CHECK(est_cpu >= m.cpu / 3);
  }
  if (m.bytes > 10e6) {
    CHECK(est_bytes >= 0.7 * m.bytes);
    CHECK(est_bytes <= 2 * m.bytes);
  }
}

methods::Layout jittered(double j) {
  methods::Layout L;
  L.jitter = j;
  return L;
}

}  // namespace

TEST_CASE("sbp_build_cost: the construction's CPU time and peak memory over h, n, layout and degree") {
  struct Case {
    std::size_t n;
    double h_ratio, jitter;
    int degree;
    const sph::Kernel* K;
  };
  // one solve (n ≤ about 2·4096) and blocks on every thread; the band from narrow to wide; a
  // layout every particle of which neighbours every other (h = 1000 dx: a dense factorization)
  const Case cases[] = {{2000, 5, 0.3, 1, &sph::cubic},       {2000, 6, 0, 2, &sph::cubic},
                        {6000, 4, 0.45, 2, &sph::wendland_c2}, {10000, 2.5, 0.3, 2, &sph::cubic},
                        {10000, 3, 0, 1, &sph::quintic},       {50, 1000, 0, 1, &sph::cubic}};
  for (const Case& c : cases) {
    CAPTURE(c.n);
    CAPTURE(c.h_ratio);
    CAPTURE(c.jitter);
    CAPTURE(c.degree);
    CAPTURE(c.K->name);
    const ex::BuildCost est = methods::sbp_build_cost(jittered(c.jitter), c.n, c.h_ratio, *c.K, c.degree);
    sph::Vec x;
    const Measured m = in_child([&] { x = jittered(c.jitter).on(0, 1, c.n); }, [&] {
      const sph::Particles P(x, c.h_ratio * sph::mean_spacing(x), *c.K);
      const methods::SBP S = c.degree == 2 ? methods::sbp2(P) : methods::sbp(P);
    });
    check_against(est.seconds * est.threads, est.bytes, m);
  }
}

TEST_CASE("sbp_build_cost grows as the issue's runs did: h cubed a particle, refused where it cannot fit") {
  // n = 10⁵, sbp2, h = 10 dx, quintic: measured 6.7 GB over 5 minutes; it was estimated at 12 MB
  const ex::BuildCost big = methods::sbp_build_cost(methods::Layout{}, 100000, 10, sph::quintic, 2);
  CHECK(big.bytes > 4e9);
  CHECK(big.seconds * big.threads > 300);
  // the paper's h: a few hundred bytes a particle, and a second per million particles or so
  const ex::BuildCost small = methods::sbp_build_cost(methods::Layout{}, 1000000, 1.2, sph::cubic, 1);
  CHECK(small.bytes / 1e6 < 400);
  CHECK(small.seconds * small.threads < 5);
  // fig2's n = 2000 at h = 100 dx (bad_alloc after 8 s): far beyond any machine's memory
  CHECK(methods::sbp_build_cost(methods::Layout{}, 2000, 100, sph::cubic, 1).bytes > 1e11);
}

TEST_CASE("bar::run_cost: the operators' build and the march of fig4_stress_wave over h, layout and method") {
  struct Case {
    std::size_t n;
    double h_ratio, jitter;
    std::string method;
    const sph::Kernel* K;
  };
  const Case cases[] = {{100000, 1.2, 0, "cspm", &sph::cubic},  {100000, 1.2, 0.3, "cspm", &sph::cubic},
                        {50000, 10, 0.3, "cspm", &sph::quintic}, {2500, 5, 0.3, "sbp", &sph::cubic},
                        {1500, 4, 0, "sbp2", &sph::quintic},     {100000, 1.2, 0.3, "fd", &sph::cubic}};
  for (const Case& c : cases) {
    CAPTURE(c.n);
    CAPTURE(c.h_ratio);
    CAPTURE(c.jitter);
    CAPTURE(c.method);
    CAPTURE(c.K->name);
    bar::Config cfg;
    cfg.n = c.n;
    cfg.h_ratio = c.h_ratio;
    cfg.layout = jittered(c.jitter);
    cfg.method = c.method;
    cfg.kernel = *c.K;
    cfg.modes = 0;
    const bar::Cost est = bar::run_cost(cfg);
    const std::size_t steps = std::max<std::size_t>(20, std::size_t(2e6 / double(c.n)));  // 2·10⁶ particle-steps
    double build_cpu = 0;
    const Measured built = in_child([] {}, [&] { const bar::System S(cfg); });
    check_against(est.build_seconds, est.bytes, built);
    build_cpu = built.cpu;
    const Measured marched = in_child([] {}, [&] { bar::run(bar::System(cfg), steps); });
    INFO("march: estimated " << est.step_ns << " ns a particle-step");
    check_against(est.build_seconds + est.step_ns * 1e-9 * double(c.n) * double(steps), est.bytes,
                  Measured{marched.cpu, marched.bytes});
    CHECK(marched.cpu >= build_cpu / 3);  // (the march's child builds too: a check that both were timed)
  }
}

TEST_CASE("rod::build_cost: fig5_heat's systems over h, layout and method") {
  struct Case {
    std::size_t n;
    double h_ratio, jitter;
    std::string method;
  };
  const Case cases[] = {{200000, 1.5, 0, "cspm"}, {100000, 8, 0.3, "cspm"}, {3000, 5, 0.3, "sbp"}, {4000, 4, 0, "sbp2"}};
  for (const Case& c : cases) {
    CAPTURE(c.n);
    CAPTURE(c.h_ratio);
    CAPTURE(c.method);
    rod::Config cfg;
    cfg.n = c.n;
    cfg.h_ratio = c.h_ratio;
    cfg.layout = jittered(c.jitter);
    cfg.method = c.method;
    const ex::BuildCost est = rod::build_cost(cfg);
    check_against(est.seconds * est.threads, est.bytes, in_child([] {}, [&] { const rod::System S(cfg); }));
  }
}

TEST_CASE("The exact heat solution chooses its series by the bound at 199 terms, as the count would") {
  // fourier_terms runs its count to the cap at a tiny κt (hundreds of thousands of terms for
  // every particle at t = 10⁻¹² s); the bound at 199 decides the same, at once
  for (double a = 1e-9; a < 10; a *= 1.7) {
    CAPTURE(a);
    CHECK((rod::fourier_terms(a) <= 199) == (rod::fourier_tail(a, 199) <= 1e-13));
  }
  const double pi = 3.14159265358979323846, ell = 1, kappa = 1;
  const double t = 1e-12, a = pi * pi * kappa * t;
  CHECK(rod::fourier_terms(a) > 100000);  // what it cost per particle before
  const double start = cpu_seconds();
  double sum = 0;
  for (int k = 0; k < 10000; ++k) sum += rod::hot_ends(1e-6 * k / 10000, t, ell, kappa);
  CHECK(cpu_seconds() - start < 0.5);
  CHECK(sum > 0);
  CHECK(rod::hot_ends(0.5, t, ell, kappa) == doctest::Approx(rod::hot_ends_images(0.5, t, ell, kappa)));
}

TEST_CASE("available_memory: under ulimit -v, the address space left is the limit") {
  if (sanitized) return;  // (AddressSanitizer's shadow needs more address space than any such limit)
  const Measured m = in_child([] {}, [] {
    rlimit limit{};
    ::getrlimit(RLIMIT_AS, &limit);
    limit.rlim_cur = rlim_t(3e9);
    if (::setrlimit(RLIMIT_AS, &limit) != 0) ::_exit(2);
    const double left = ex::available_memory();
    if (!(left > 0 && left <= 3e9 / 1.25)) ::_exit(3);  // (a run's address space is ~1.2 times its resident peak)
    ex::Work w(0, 0, 1, 3.5e9);  // more than the limit: refused before any allocation
    if (files::error_of([&] { w.check("t", "-"); }).find("of memory") == std::string::npos) ::_exit(4);
  });
  CHECK(m.cpu >= 0);  // (the child exits 0 only when all three held: in_child requires it)
}

TEST_CASE("Work::check holds an output behind a symbolic link against its target's file system") {
  // A 1 MB tmpfs mounted in a mount namespace of a child's own (gone with it: nothing is left
  // mounted), the link in the test's directory on a larger file system.
  files::TempDir d;
  const std::string small = d / "small", link = d / "link.csv", chain = d / "chain.csv";
  REQUIRE(::mkdir(small.c_str(), 0700) == 0);
  REQUIRE(::symlink("small/out.csv", link.c_str()) == 0);
  REQUIRE(::symlink("link.csv", chain.c_str()) == 0);  // a link to the link
  CHECK(ex::final_target(chain) == d / "small/out.csv");
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    if (::unshare(CLONE_NEWNS) != 0 || ::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0 ||
        ::mount("tmpfs", small.c_str(), "tmpfs", 0, "size=1m") != 0)
      ::_exit(10);  // not permitted here: skipped
    ex::Work w;
    w.bytes = 12 * 4e6;  // at least 4 MB: more than the tmpfs, far less than the directory's file system
    const bool direct = !files::error_of([&] { w.check("t", small + "/out.csv"); }).empty();
    const bool linked = files::contains(files::error_of([&] { w.check("t", link); }), "free on its file system");
    const bool chained = !files::error_of([&] { w.check("t", chain); }).empty();
    const bool beside = files::error_of([&] { w.check("t", d / "other.csv"); }).empty();
    ::_exit(direct && linked && chained && beside ? 0 : 1);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  REQUIRE(WIFEXITED(status));
  if (WEXITSTATUS(status) == 10) MESSAGE("mount namespaces not permitted: the symbolic-link case is skipped");
  else CHECK(WEXITSTATUS(status) == 0);
}
