// test_fast.cpp — the speed layer of the march (examples/support/fast.hpp) computes what the core's
// operator computes: the shared stencil of a uniform layout's interior, its antisymmetric
// form, the rows kept as they are, the boundary data, and the largest |out| it reports for
// the growth check (nan when a value is not finite).
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "examples/scenes/bar.hpp"
#include "examples/support/fast.hpp"
#include "examples/operators/layout.hpp"
#include "examples/operators/by_name.hpp"
#include "sph.hpp"

namespace {
// max_I |a_I − b_I| / T_I, T_I = |out_I| + |k|·Σ_J |D_IJ u_J| the size of the terms row I adds up
// (the round-off scale: the two sum them in different orders, and they cancel in a derivative;
// fast::Operator also takes rows whose coefficients agree to 1e-12 relative as one stencil).
double rel_diff(const sph::Vec& a, const sph::Vec& b, const sph::Operator& D, const sph::Vec& u, double k) {
  double d = 0;
  for (std::size_t I = 0; I < a.size(); ++I) {
    double T = std::abs(b[I]);
    for (std::size_t j = 0; j < D.width; ++j) T += std::abs(k * D.c[I * D.width + j] * u[D.first[I] + j]);
    d = std::max(d, std::abs(a[I] - b[I]) / T);
  }
  return d;
}
sph::Vec field(std::size_t n) {  // a smooth field with no symmetry
  sph::Vec u(n);
  for (std::size_t I = 0; I < n; ++I) u[I] = std::sin(0.37 * double(I)) + 0.01 * double(I);
  return u;
}
// out += 0.3·D u from 1 by both operators on field(n): their rel_diff
double both_ways(const sph::Operator& D, const fast::Operator& F) {
  const std::size_t n = D.rows();
  const sph::Vec u = field(n);
  sph::Vec a(n, 1.0), b(n, 1.0);
  D.apply_add(u, a, 0.3);
  F.apply_add(u, b, 0.3);
  return rel_diff(b, a, D, u, 0.3);
}
}  // namespace

TEST_CASE("fast::Operator: from fast::narrow_from particles on (the version with narrower vectors), the same result") {
  // g++ on x86 compiles the march twice and takes the second from narrow_from particles on
  // (examples/support/fast.hpp): it must agree with the core's apply as the first does, and its band
  // rows to the last bit.
  for (const methods::Layout& layout : {methods::Layout{}, methods::Layout{false, 0.3, 5}}) {
    bar::Config cfg;
    cfg.n = fast::narrow_from + 7;
    cfg.layout = layout;
    const sph::Vec x = layout.on(0, cfg.L, cfg.n);
    const auto [D_sigma, D_v] = bar::derivatives(cfg, x);
    const fast::Operator F(D_sigma);
    const sph::Vec u = field(cfg.n);
    sph::Vec a(cfg.n, 1.0), b(cfg.n, 1.0);
    D_sigma.apply_add(u, a, 0.3, 2.5, 0);
    const double big = F.apply_add_max(u, b, 0.3, 2.5, 0);
    INFO("layout " << layout.describe());
    CHECK(rel_diff(b, a, D_sigma, u, 0.3) < 2e-12);
    double largest = 0;
    std::size_t same = 0;
    for (std::size_t I = 0; I < cfg.n; ++I) { largest = std::max(largest, std::abs(b[I])); same += a[I] == b[I]; }
    CHECK(big == largest);
    if (!layout.uniform()) CHECK(same >= F.band_rows());
  }
}

TEST_CASE("fast::Operator: the same result as sph::Operator::apply_add, uniform and jittered, with boundary data") {
  for (const methods::Layout& layout : {methods::Layout{}, methods::Layout{false, 0.3, 5}})
    for (double h_ratio : {1.0, 1.2, 1.5, 2.0, 2.5})  // 1, 1.5, 2, 2.5: particles at exactly the support's distance
      for (const char* method : {"cspm", "fd", "sbp"}) {
      bar::Config cfg;
      cfg.n = 301;
      cfg.layout = layout;
      cfg.method = method;
      cfg.h_ratio = h_ratio;
      const sph::Vec x = layout.on(0, cfg.L, cfg.n);
      const auto [D_sigma, D_v] = bar::derivatives(cfg, x);
      for (const sph::Operator* D : {&D_sigma, &D_v}) {
        const fast::Operator F(*D);
        const sph::Vec u = field(cfg.n);
        sph::Vec a(cfg.n, 1.0), b(cfg.n, 1.0);
        D->apply_add(u, a, -0.7, 2.5, -1.5);
        const double big = F.apply_add_max(u, b, -0.7, 2.5, -1.5);
        INFO("layout " << layout.describe() << ", method " << std::string(method) << ", h/dx " << h_ratio);
        CHECK(rel_diff(b, a, *D, u, -0.7) < 2e-12);
        double largest = 0;
        for (double v : b) largest = std::max(largest, std::abs(v));
        CHECK(big == largest);
        // A uniform layout keeps a handful of rows (the ends) and one stencil; a jittered one all rows.
        if (layout.uniform() && std::string(method) != "sbp") CHECK(F.stored_rows() < 20);
        if (!layout.uniform()) CHECK(F.stored_rows() >= cfg.n - 2);
        if (!layout.uniform()) {
          CHECK(F.band_rows() > cfg.n - 40);  // the band: all but the ends
          // padding a window with zeros changes no sum: the band's rows agree to the last bit
          std::size_t same = 0;
          for (std::size_t I = 0; I < cfg.n; ++I) same += a[I] == b[I];
          CHECK(same >= F.band_rows());
        }
      }
    }
  // sbp's correction at the ends fades over some 50–120 rows each (measured; it reaches the
  // round-off of the rows by then), so at n = 2001 nearly all of its rows share one stencil too.
  for (double h_ratio : {1.0, 1.2, 1.5, 2.0}) {
    bar::Config cfg;
    cfg.n = 2001;
    cfg.method = "sbp";
    cfg.h_ratio = h_ratio;
    const sph::Operator D = bar::derivatives(cfg, cfg.layout.on(0, cfg.L, cfg.n)).first;
    CAPTURE(h_ratio);
    CHECK(fast::Operator(D).stored_rows() < 300);
  }
}

TEST_CASE("fast::Operator: a symmetric stencil (Eq. 12's second derivative) of widths 9 and 11, h/dx = 2 and 2.5") {
  // The first derivatives above are antisymmetric; a second derivative is symmetric, the other
  // loop of each width (fast.hpp's run<W, false>).
  const std::size_t n = 301;
  const sph::Vec x = sph::uniform_layout(0, 1, n);
  for (const auto& [h_ratio, width] : {std::pair{2.0, std::size_t(9)}, std::pair{2.5, std::size_t(11)}}) {
    const sph::Operator D = sph::cspm_dxx(sph::Particles(x, h_ratio / double(n - 1)), sph::Weight::absgrad);
    const fast::Operator F(D);
    CAPTURE(h_ratio);
    REQUIRE(D.width == width);
    CHECK(F.stored_rows() < 40);  // one shared stencil, and the rows near the ends
    CHECK(both_ways(D, F) < 2e-12);
  }
}

TEST_CASE("fast::Operator: sbp2 on a uniform layout, whose rows agree only in stretches, goes to the band, not the rows' loop") {
  // sbp2's rows on a uniform layout agree to its solver's round-off, so its longest run of
  // equal rows is a few hundred long; kept, it would cut the band in two and leave one part to
  // the loop over rows as they are (6260 of 20 000 rows before the choice in fast.cpp).
  for (double h_ratio : {2.0, 2.5}) {
    const std::size_t n = 20000;
    const sph::Particles P(sph::uniform_layout(0, 1, n), h_ratio / double(n - 1));
    const sph::Operator D = methods::sbp2(P).D;
    const fast::Operator F(D);
    CAPTURE(h_ratio);
    // the ends only: sbp2's correction there fades over some 50–120 rows, and the band takes
    // one end's (measured: 61 rows at h/Δx = 2, 12 at 2.5)
    CHECK(F.rest_rows() <= n / 100);
    CHECK(both_ways(D, F) < 2e-12);
  }
}

TEST_CASE("fast::Operator: the reported maximum is nan for a value that is not finite, and includes the boundary data") {
  // uniform: the shared stencil and the end rows; jittered: every row kept as it is
  for (const methods::Layout& layout : {methods::Layout{}, methods::Layout{false, 0.3, 5}}) {
    bar::Config cfg;
    cfg.n = 101;
    cfg.layout = layout;
    cfg.method = "sbp";
    const sph::Vec x = cfg.layout.on(0, cfg.L, cfg.n);
    const fast::Operator F(bar::derivatives(cfg, x).first);
    for (std::size_t bad : {std::size_t(0), std::size_t(50), std::size_t(100)}) {
      sph::Vec u = field(cfg.n), out(cfg.n, 0);
      u[bad] = INFINITY;
      CAPTURE(bad);
      CHECK(std::isnan(F.apply_add_max(u, out, 1)));
    }
  }
  CHECK(std::isnan(fast::max_abs({1, NAN, 2})));
  // The reported maximum is that of the final values, boundary data included: here the datum
  // cancels what row 0 held, so the maximum is that of the other rows.
  bar::Config cfg;
  cfg.n = 101;
  const sph::Operator D = bar::derivatives(cfg, cfg.layout.on(0, cfg.L, cfg.n)).first;
  REQUIRE(!D.bL.empty());
  const fast::Operator F(D);
  sph::Vec u(cfg.n, 0), out(cfg.n, 0.25);
  out[0] = 5;
  const double big = F.apply_add_max(u, out, 1, -5 / D.bL[0], 0);
  CHECK(std::abs(out[0]) < 1e-12);
  CHECK(big == fast::max_abs(out));
  CHECK(fast::max_abs({1, -3, 2}) == 3);
}

TEST_CASE("bar::System: the speed layer is a drop-in (the same march to round-off), taken from Config::fast_from particles on") {
  // The kick's and the drift's operators through sph::Operator (fast_from above n) and through
  // fast::Operator (fast_from 0): the same history at the probe and the same energy ledger.
  for (const char* method : {"cspm", "sbp"})
    for (const double jitter : {0.0, 0.3}) {
      bar::Config cfg;
      cfg.n = 201;
      cfg.method = method;
      cfg.layout.jitter = jitter;
      cfg.modes = 0;
      cfg.t_end = 40e-6;
      CAPTURE(method);
      CAPTURE(jitter);
      const bar::System plain(cfg);
      CHECK((!plain.fast_v && !plain.fast_sigma && plain.A_v.rows() == cfg.n));
      cfg.fast_from = 0;
      const bar::System quick(cfg);
      CHECK((quick.fast_v && quick.fast_sigma && quick.A_v.rows() == 0));
      const bar::Result a = bar::run(plain, bar::steps_to(cfg)), b = bar::run(quick, bar::steps_to(cfg));
      REQUIRE(a.sigma.size() == b.sigma.size());
      double d = 0;
      for (std::size_t k = 0; k < a.sigma.size(); ++k) d = std::max(d, std::abs(a.sigma[k] - b.sigma[k]));
      // measured: 2e-14 |p0| for cspm, 3.4e-12 for sbp on the lattice (fast::Operator takes rows that
      // agree to 1e-12 as one stencil), 0 for sbp off it (its rows kept as they are); the ledger's
      // dissipated energy to 7e-15 of the work
      const bool shared_stencil = std::string(method) == "sbp" && jitter == 0;
      CHECK(d < (shared_stencil ? 2e-11 : 2e-13) * std::abs(cfg.p0));
      CHECK(std::abs(a.dissipated - b.dissipated) < 1e-13 * a.work);
      CHECK(a.max_bar == doctest::Approx(b.max_bar).epsilon(1e-12));
    }
  bar::Config paper;  // the paper's 501 particles march through the core's operator
  CHECK(paper.n < paper.fast_from);
}
