// test_first_derivatives.cpp — first derivatives at the particles: Eq. 6 (SPH), Eq. 10 (CSPM) and
// the three-point differences of examples/operators/fd.hpp (methods::fd_dx), by hand on small
// layouts; Eq. 10's exact reproduction of a linear field for every kernel on every layout; how
// Eq. 6 fails at the ends and inside, by the amounts the truncated kernel predicts; observed
// orders of Eq. 10 inside and at the ends.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "examples/operators/layout.hpp"
#include "examples/operators/by_name.hpp"
#include "sph.hpp"
#include "helpers.hpp"

using namespace helpers;

// Layout A: x = {0, 1, 2}, h = 1 (cubic), u = {1, 2, 5}; cells {0.5, 1, 0.5};
// ∂w/∂x = sign(x_J − x_I)·f'(1) = ∓1/2 for |x_J − x_I| = 1, 0 at s = 0 and 2.
TEST_CASE("Eq. 6 and Eq. 10 by hand on x = {0, 1, 2}, h = 1, u = {1, 2, 5}") {
  const sph::Particles P({0, 1, 2}, 1.0);
  const Vec u = {1, 2, 5};
  // Eq. 6, −Σ u_J ∂w_IJ/∂x Δx_J: I = 0: −[2·(−1/2)(1)] = 1; I = 1: −[1·(1/2)(0.5) + 5·(−1/2)(0.5)] = 1;
  // I = 2: −[2·(1/2)(1)] = −1.
  const Vec eq6 = sph::sph_dx(P).apply(u);
  CHECK(eq6[0] == doctest::Approx(1).epsilon(1e-14));
  CHECK(eq6[1] == doctest::Approx(1).epsilon(1e-14));
  CHECK(eq6[2] == doctest::Approx(-1).epsilon(1e-14));
  // Eq. 10: I = 0: (1)(−1/2)(1)/[(1)(−1/2)(1)] = 1; I = 1: [(−1)(1/2)(0.5) + 3(−1/2)(0.5)] /
  // [(−1)(1/2)(0.5) + (1)(−1/2)(0.5)] = (−1)/(−1/2) = 2; I = 2: (−3)(1/2)(1)/[(−1)(1/2)(1)] = 3.
  const Vec eq10 = sph::cspm_dx(P).apply(u);
  CHECK(eq10[0] == doctest::Approx(1).epsilon(1e-14));
  CHECK(eq10[1] == doctest::Approx(2).epsilon(1e-14));
  CHECK(eq10[2] == doctest::Approx(3).epsilon(1e-14));
}

TEST_CASE("Eq. 10 by hand at the left end of x = {0, 1, 2, 3}, h = 2, u = x^3") {
  // Neighbours of I = 0 at r = 1, 2, 3 (s = 0.5, 1, 1.5), cells {1, 1, 0.5}; f' = −5/8, −1/2, −1/8,
  // so ∂w/∂x Δx = (1/h²) f' Δx = {−10, −8, −1}/64. A1 = Σ (u_J − u_0) W1 = (−10 − 64 − 27)/64,
  // B1 = Σ r W1 = (−10 − 16 − 3)/64: u_x,0 = A1/B1 = 101/29 (the exact slope at 0 is 0).
  const sph::Particles P({0, 1, 2, 3}, 2.0);
  CHECK(sph::cspm_dx(P).apply({0, 1, 8, 27})[0] == doctest::Approx(101.0 / 29).epsilon(1e-14));
}

TEST_CASE("Eq. 10 reproduces a linear field's slope at every particle, ends included, for every kernel on every layout") {
  for (const sph::Kernel* K : sph::kernels()) {
    INFO("kernel " << std::string(K->name));
    check_eq10_linears(*K);
  }
}

TEST_CASE("Eq. 6 is not consistent: a linear field's slope is off inside (non-integer h/dx) and halved at an end") {
  // The counterpart of the test above, same layouts: Eq. 6 misses the slope of u = 2.5 − 3.7x by
  // more than 1 % somewhere on every layout and for every kernel (at an end by about half).
  for (const sph::Kernel* K : sph::kernels())
    for (const Layout& L : layouts(-1, 2, 41)) {
      const sph::Particles P(L.x, 1.5 * sph::mean_spacing(L.x), *K);
      const Vec v = sph::sph_dx(P).apply(sample(L.x, [](double x) { return 2.5 - 3.7 * x; }));
      double maxdiff = 0;
      for (double y : v) keep_max(maxdiff, std::abs(y + 3.7));
      CHECK_MESSAGE(maxdiff > 0.01 * 3.7, std::string(K->name) << ", " << L.name << ": Eq. 6 maxdiff " << maxdiff);
    }
}

// On a uniform layout the sums are trapezoid rules of integrals over the support
// (tests/test_fitted_values.cpp); for the cubic and integer h/Δx they are exact.
TEST_CASE("Eq. 6 gives half the slope at an end where u vanishes: the truncated kernel's first moment is -1/2") {
  // u = b(x − x_end): Eq. 6 = −b Σ r ∂w/∂x Δx ≈ −b ∫_0^{2h} r ∂w/∂x dr = −b ∫_0^2 s f'(s) ds = b/2.
  // By hand, h/Δx = 1: −b·[Δx·(−1/(2h²))·Δx] = b/2. Integer h/Δx: exact. Other h/Δx (measured
  // 0.5054, 0.4938, 0.5024 for 1.1, 1.5, 2.3): within [0.49, 0.51]·b. Eq. 10 gives b.
  const double b = -3.7;
  const Vec x = sph::uniform_layout(0, 1, 41);
  for (double q : {1.0, 2.0, 3.0, 1.1, 1.5, 2.3}) {
    const sph::Particles P(x, q * sph::mean_spacing(x));
    const bool integer = q == std::floor(q);
    for (std::size_t I : {std::size_t(0), x.size() - 1}) {
      const Vec u = sample(x, [&](double xx) { return b * (xx - x[I]); });
      const double v = sph::sph_dx(P).apply(u)[I];
      INFO("h/Δx = " << q << ", end I = " << I << ": Eq. 6 gives " << v / b << "·slope");
      if (integer)
        CHECK(std::abs(v / b - 0.5) <= 64 * eps);
      else
        CHECK((v / b >= 0.49 && v / b <= 0.51));
    }
  }
}

TEST_CASE("Eq. 6 at an end turns a constant c into a slope of c(2/(3h) - dx^2/(6h^3)), not 0") {
  // −c Σ ∂w/∂x Δx is the trapezoid rule of −c ∫_0^{2h} ∂w/∂x dr = c w(0) = 2c/(3h); with
  // g = ∂w/∂x its Euler–Maclaurin correction (Δx²/12)(g'(2h) − g'(0)) = (Δx²/12)(0 + 2/h³) is the
  // whole error for integer h/Δx: Eq. 6 = ±c(2/(3h) − Δx²/(6h³)) at the left/right end.
  // By hand, h/Δx = 1: −c·(−1/(2h²))·Δx = c/(2h) = c(2/3 − 1/6)/h.
  const double c = 1.7;
  const Vec x = sph::uniform_layout(0, 1, 41);
  const double dx = sph::mean_spacing(x);
  for (double q : {1.0, 2.0, 3.0}) {
    const sph::Particles P(x, q * dx);
    const double h = P.h, expected = c * (2 / (3 * h) - dx * dx / (6 * h * h * h));
    const Vec v = sph::sph_dx(P).apply(Vec(x.size(), c));
    INFO("h/Δx = " << q << ": Eq. 6 of a constant gives " << v.front() << " (left), " << v.back() << " (right); expected ±"
                   << expected);
    CHECK(v.front() == doctest::Approx(expected).epsilon(64 * eps));
    CHECK(v.back() == doctest::Approx(-expected).epsilon(64 * eps));
  }
}

TEST_CASE("Eq. 6 inside a uniform layout: exact slope for integer h/dx, within 1.5% otherwise, at every N") {
  // −Σ r ∂w/∂x Δx over a full neighbourhood is the trapezoid rule of −∫ r ∂w/∂x dr = 1. By hand,
  // h/Δx = 1: −[Δx(−1/(2h²))Δx + (−Δx)(1/(2h²))Δx] = 1. Other h/Δx: the sum depends on h/Δx
  // alone (measured 1.09 %, 1.23 %, 0.49 % for 1.1, 1.5, 2.3): refining does not reduce it.
  // Round-off: Eq. 6 has no (u_J − u_I) structure, so the rounding of x_J − x_I (ε|x|/Δx ≈ ε(N − 1)
  // relative) times Σ|c u| ≈ N − 1 gives ~ε(N − 1)².
  const double roundoff = eps * 160 * 160;
  for (double q : {1.0, 2.0, 3.0, 1.1, 1.5, 2.3}) {
    Vec errors;
    for (std::size_t N : {41, 161}) {
      const Vec x = sph::uniform_layout(0, 1, N);
      const sph::Particles P(x, q * sph::mean_spacing(x));
      const Vec v = sph::sph_dx(P).apply(x);
      double maxdiff = 0;
      for (std::size_t I = 0; I < N; ++I)
        if (inside(P, I)) keep_max(maxdiff, std::abs(v[I] - 1));
      errors.push_back(maxdiff);
    }
    INFO("h/Δx = " << q << ": interior maxdiff " << errors[0] << " (N = 41), " << errors[1] << " (N = 161)");
    if (q == std::floor(q)) {
      CHECK(errors[0] <= eps * 40 * 40);
      CHECK(errors[1] <= roundoff);
    } else {
      CHECK(errors[0] <= 0.015);
      CHECK(errors[0] > 1e-3);                             // the error is real …
      CHECK(std::abs(errors[1] - errors[0]) <= roundoff);  // … and the same at N = 161
    }
  }
}

// Taylor: u_J − u_I = u_x r + ½u_xx r² + (1/6)u_xxx r³ + …; with M_k = Σ r^k W Δx, Eq. 10 =
// u_x + ½u_xx M2/M1 + (1/6)u_xxx M3/M1 + …; inside a uniform layout M2 = 0 (W odd) and
// M3/M1 = O(h²): order 2. At an end M2/M1 = O(h): order 1, unless u_xx(end) = 0. Any kernel.
TEST_CASE("Eq. 10 on u = 100 sin x over [0, pi]: order 2 inside and, since u_xx(end) = 0, at the ends, every kernel") {
  for (const sph::Kernel* K : sph::kernels()) {
    const Study S = convergence(pi, 1.5, *K, [](double x) { return 100 * std::sin(x); },
                                [](double x) { return 100 * std::cos(x); }, sph::cspm_dx);
    INFO("Eq. 10, " << std::string(K->name) << ", u = 100 sin x, h/Δx = 1.5:" << S.table);
    check_orders(S, S.interior, 1.95, 2.05, "interior");
    check_orders(S, S.end, 1.95, 2.05, "ends");
  }
}

TEST_CASE("Eq. 10 on u = 100 cos x over [0, pi]: order 2 inside and order 1 at the ends, every kernel") {
  for (const sph::Kernel* K : sph::kernels()) {
    const Study S = convergence(pi, 1.5, *K, [](double x) { return 100 * std::cos(x); },
                                [](double x) { return -100 * std::sin(x); }, sph::cspm_dx);
    INFO("Eq. 10, " << std::string(K->name) << ", u = 100 cos x, h/Δx = 1.5:" << S.table);
    check_orders(S, S.interior, 1.95, 2.05, "interior");
    check_orders(S, S.end, 0.95, 1.05, "ends");
  }
}

// ---- three-point differences (examples/operators/fd.hpp) ----------------------------------------

TEST_CASE("methods::fd_dx by hand on x = {0, 1, 3, 4}: exact for quadratics, one-sided at the ends") {
  // Inside, a = −(x_I − x_{I−1}), b = x_{I+1} − x_I: I = 1: a = −1, b = 2: coefficients
  // −(1/a + 1/b) = 1/2 (u_1), b/(a(b − a)) = −2/3 (u_0), −a/(b(b − a)) = 1/6 (u_2).
  // For u = x² = {0, 1, 9, 16}: −2/3·0 + 1/2·1 + 1/6·9 = 2 = 2x at x = 1. At the left end
  // a = 1, b = 3: −4/3·0 + 3/2·1 − 1/6·9 = 0 = u'(0). Right end a = −1, b = −3: 8 = u'(4).
  const sph::Particles P({0, 1, 3, 4}, 1.0);
  const sph::Operator D = methods::fd_dx(P);
  CHECK(entry(D, 1, 0) == doctest::Approx(-2.0 / 3).epsilon(1e-15));
  CHECK(entry(D, 1, 1) == doctest::Approx(0.5).epsilon(1e-15));
  CHECK(entry(D, 1, 2) == doctest::Approx(1.0 / 6).epsilon(1e-15));
  const Vec u_x = D.apply({0, 1, 9, 16});
  CHECK(std::abs(u_x[0]) <= 1e-14);
  CHECK(u_x[1] == doctest::Approx(2).epsilon(1e-14));
  CHECK(u_x[2] == doctest::Approx(6).epsilon(1e-14));
  CHECK(u_x[3] == doctest::Approx(8).epsilon(1e-14));
  // and on every layout of the consistency tests, any quadratic (ends included)
  for (const Layout& L : layouts(-1, 2, 41)) {
    const sph::Particles Q(L.x, 0.1);
    check_rows(methods::fd_dx(Q), sample(L.x, [](double x) { return 1.3 + 0.7 * x - 2.1 * x * x; }),
               sample(L.x, [](double x) { return 0.7 - 4.2 * x; }), 16, "fd_dx on " + L.name);
  }
}

TEST_CASE("methods::fd_dx through sph::assemble with mirrors: (u_{I+1} - u_{I-1})/2dx inside, the reflections at the ends") {
  // x = {0, 0.5, 1, 1.5, 2} (Δx = 0.5), u = {1, 4, 2, 8, 5}, data gL = 3, gR = −1.
  // Inside: (u_{I+1} − u_{I−1})/(2Δx) = u_{I+1} − u_{I−1}: (2 − 1, 8 − 4, 5 − 2) = (1, 4, 3).
  // Left end, odd about gL: the ghost at −0.5 reads 2gL − u_1 = 2, so (u_1 − 2)/1 = 2;
  //           even:          the ghost reads u_1 = 4, so (4 − 4)/1 = 0.
  // Right end, odd about gR: the ghost at 2.5 reads 2gR − u_3 = −10, so (−10 − 8)/1 = −18;
  //           even:          the ghost reads u_3 = 8, so (8 − 8) = 0.
  const Vec x = sph::uniform_layout(0, 2, 5), u = {1, 4, 2, 8, 5};
  for (const sph::Kernel* K : sph::kernels())
    for (double h : {0.5, 0.6}) {  // the quintic's 3h must fit the layout
      INFO(std::string(K->name) << ", h = " << h);
      const sph::Operator odd = sph::assemble(methods::fd_dx, x, h, *K, sph::Reflect::odd, sph::Reflect::odd);
      const sph::Operator even = sph::assemble(methods::fd_dx, x, h, *K, sph::Reflect::even, sph::Reflect::even);
      const Vec a = odd.apply(u, 3, -1), b = even.apply(u, 3, -1);
      const Vec expect_odd = {2, 1, 4, 3, -18}, expect_even = {0, 1, 4, 3, 0};
      CHECK_MESSAGE(max_abs_diff(a, expect_odd) <= 1e-14, "odd: " << a[0] << " " << a[1] << " " << a[2] << " " << a[3] << " " << a[4]);
      CHECK_MESSAGE(max_abs_diff(b, expect_even) <= 1e-14, "even: " << b[0] << " " << b[1] << " " << b[2] << " " << b[3] << " " << b[4]);
      // the affine part by hand: odd rows 0 and N−1 carry −2gL/(2Δx) = −2·gL·1 and +2gR·1
      CHECK(boundary_left(odd, 0) == doctest::Approx(-2).epsilon(1e-15));
      CHECK(boundary_right(odd, 4) == doctest::Approx(2).epsilon(1e-15));
      CHECK(boundary_left(even, 0) == 0);
    }
}

TEST_CASE("with one neighbour per side (h = 2dx/support) and mirrors, Eq. 10 is the central difference: CSPM = fd") {
  // Each particle then sees x_{I±1} only (x_{I±2} lies on the edge of the support, weight 0), at
  // the same s: Eq. 10's weights are equal and opposite and give (u_{I+1} − u_{I−1})/(2Δx), mirrors
  // included. Entries of size 1/(2Δx) = 10: agreement to 1e-12 relative.
  const Vec x = sph::uniform_layout(0, 1, 21);
  const double dx = sph::mean_spacing(x);
  for (const sph::Kernel* K : sph::kernels())
    for (sph::Reflect left : {sph::Reflect::odd, sph::Reflect::even}) {
      const double h = 2 * dx / K->support;
      const sph::Operator C = sph::assemble(sph::cspm_dx, x, h, *K, left, sph::Reflect::odd);
      const sph::Operator F = sph::assemble(methods::fd_dx, x, h, *K, left, sph::Reflect::odd);
      const double d = max_diff(C, F, x.size());
      CHECK_MESSAGE(d <= 1e-12 / (2 * dx), std::string(K->name) << ": max |CSPM − fd| = " << d << " " << helpers::cut_hint);
    }
}
