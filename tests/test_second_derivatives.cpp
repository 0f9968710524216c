// test_second_derivatives.cpp — second derivatives: Eq. 11 (SPH), Eq. 12 with either symmetric
// weight (CSPM; Eq. 17 with a slope datum), MSPH and methods::fd_dxx, by hand on small layouts;
// what each reproduces exactly (for every kernel) and why; the paper's zeros of Eq. 12 at the
// ends; observed orders.
#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "examples/operators/layout.hpp"
#include "examples/operators/by_name.hpp"
#include "sph.hpp"
#include "helpers.hpp"

using namespace helpers;

TEST_CASE("Eq. 11 and Eq. 12 (both weights) by hand on x = {0, 1, 2}, h = 1, u = {1, 2, 5}") {
  // f''(0) = −2, f''(1) = 1, f''(2) = 0 (cubic, α_1 = 1); cells {0.5, 1, 0.5}.
  const sph::Particles P({0, 1, 2}, 1.0);
  const Vec u = {1, 2, 5};
  // Eq. 11, Σ u_J ∂²w_IJ/∂x² Δx_J: I = 0: 1(−2)(0.5) + 2(1)(1) = 1; I = 1: 1(1)(0.5) + 2(−2)(1)
  // + 5(1)(0.5) = −1; I = 2: 2(1)(1) + 5(−2)(0.5) = −3 (the exact u_xx is 2).
  const Vec eq11 = sph::sph_dxx(P).apply(u);
  CHECK(eq11[0] == doctest::Approx(1).epsilon(1e-14));
  CHECK(eq11[1] == doctest::Approx(-1).epsilon(1e-14));
  CHECK(eq11[2] == doctest::Approx(-3).epsilon(1e-14));
  // Eq. 12 at I = 1 (r = ∓1, cells 0.5; u_x,1 = 2 from Eq. 10):
  //   absgrad, S = 1/2: A = (−1)(1/4) + 3(1/4) = 1/2, B = 0, C = 1/2 → (1/2)/(1/4) = 2;
  //   kernel,  S = 1/6: A = 2/12, B = 0, C = 2/12 → 2.
  // At I = 0 with its single neighbour: A = B = C = S·1, u_x,0 = 1: numerator S − S = 0.
  const Vec abs12 = sph::cspm_dxx(P, sph::Weight::absgrad).apply(u);
  const Vec ker12 = sph::cspm_dxx(P, sph::Weight::kernel).apply(u);
  CHECK(abs12[1] == doctest::Approx(2).epsilon(1e-14));
  CHECK(ker12[1] == doctest::Approx(2).epsilon(1e-14));
  for (std::size_t I : {std::size_t(0), std::size_t(2)}) {
    CHECK(std::abs(abs12[I]) <= 1e-14);
    CHECK(std::abs(ker12[I]) <= 1e-14);
  }
  // Eq. 17 at I = 0 with the slope datum g: (A − g B)/(C/2) with A = B = C = 1/2: 2(1 − g) (for
  // u = 1 + x², g = u'(0) = 0 gives 2, the exact value); the datum's weight is −B/(C/2) = −2.
  const sph::Operator D17 = sph::cspm_dxx(P, sph::Weight::absgrad, sph::End::slope, sph::End::free);
  CHECK(D17.apply(u, 0, 0)[0] == doctest::Approx(2).epsilon(1e-14));
  CHECK(D17.apply(u, 0.25, 0)[0] == doctest::Approx(1.5).epsilon(1e-14));
  CHECK(boundary_left(D17, 0) == doctest::Approx(-2).epsilon(1e-14));
  CHECK(D17.bR.empty());
}

// Layout B: x = {0, 1, 2, 3}, h = 2, u = x³ = {0, 1, 8, 27}. At I = 0 the neighbours sit at
// r = 1, 2, 3 (s = 0.5, 1, 1.5), cells {1, 1, 0.5}, α_1 = 1/2:
//   f  = 23/48, 8/48, 1/48  →  W2 = w Δx      = {46, 16, 1}/192
//   f' = −5/8, −1/2, −1/8   →  W1 = ∂w/∂x Δx = {−10, −8, −1}/64
//   B1 = Σ r W1 = −29/64, C1 = Σ r² W1 = −51/64, B2 = 27/64, C2 = 119/192,
//   A1 = Σ Δu W1 = −101/64, A2 = Σ Δu W2 = 67/64.
TEST_CASE("Eq. 12 (both weights) and MSPH by hand at the left end of x = {0, 1, 2, 3}, h = 2, u = x^3") {
  const sph::Particles P({0, 1, 2, 3}, 2.0);
  const Vec u = {0, 1, 8, 27};
  // absgrad: S = −W1, A = 101/64, B = 29/64, u_x = 101/29: A − u_x B = 0, the paper's zero.
  CHECK(std::abs(sph::cspm_dxx(P, sph::Weight::absgrad).apply(u)[0]) <= 1e-14);
  // kernel: [201/192 − (101/29)(81/192)] / (119/384) = −672/493.
  CHECK(sph::cspm_dxx(P, sph::Weight::kernel).apply(u)[0] == doctest::Approx(-672.0 / 493).epsilon(1e-14));
  // MSPH: det = (B1 C2 − B2 C1)/2 = 680/24576; u_x = (A1 C2 − A2 C1)/(2 det) = −13/5;
  // u_xx = (B1 A2 − B2 A1)/det = 588/85.
  const auto M = sph::msph_dx_dxx(P);
  CHECK(M.first.apply(u)[0] == doctest::Approx(-13.0 / 5).epsilon(1e-14));
  CHECK(M.second.apply(u)[0] == doctest::Approx(588.0 / 85).epsilon(1e-14));
  // the same sums for u = x² (A_k = C_k): u_x = 0, u_xx = 2.
  CHECK(std::abs(M.first.apply({0, 1, 4, 9})[0]) <= 1e-14);
  CHECK(M.second.apply({0, 1, 4, 9})[0] == doctest::Approx(2).epsilon(1e-14));
}

TEST_CASE("Eq. 12 reproduces a quadratic where symmetry makes it exact (uniform, inside), not on a jittered layout; Eq. 17 end rows are exact, every kernel") {
  for (const sph::Kernel* K : sph::kernels()) {
    INFO("kernel " << std::string(K->name));
    check_eq12_quadratics(*K);
  }
}

TEST_CASE("MSPH reproduces a quadratic's u_x and u_xx at every particle, ends included, every kernel and layout") {
  for (const sph::Kernel* K : sph::kernels()) {
    INFO("kernel " << std::string(K->name));
    check_msph_quadratics(*K);
  }
}

TEST_CASE("Eq. 12 with Weight::absgrad is 0 at both ends for any u, every kernel; with Weight::kernel it is not") {
  // At an end every neighbour is on one side, so |∂w/∂x| = ∓∂w/∂x: Eq. 12's first sum equals
  // Eq. 10's slope times its second sum, and the numerator cancels coefficient by coefficient. In
  // floating point each coefficient is a difference of terms of size ~1/h² that agree to round-off,
  // so |value| ≲ 10 ε max|u|/h².
  struct Field {
    const char* name;
    std::function<double(double)> u, u_xx;
  };
  const std::vector<Field> fields = {
      {"x^2", [](double x) { return x * x; }, [](double) { return 2.0; }},
      {"exp(2x)", [](double x) { return std::exp(2 * x); }, [](double x) { return 4 * std::exp(2 * x); }},
      {"1+cos 3x", [](double x) { return 1 + std::cos(3 * x); }, [](double x) { return -9 * std::cos(3 * x); }}};
  for (const sph::Kernel* K : sph::kernels())
    for (const Layout& L : layouts(0, 1, 41))
      for (double q : {1.1, 1.5, 2.3}) {
        const sph::Particles P(L.x, q * sph::mean_spacing(L.x), *K);
        const sph::Operator A = sph::cspm_dxx(P, sph::Weight::absgrad), W = sph::cspm_dxx(P, sph::Weight::kernel);
        const std::size_t N = L.x.size();
        for (const Field& F : fields) {
          const Vec u = sample(L.x, F.u), a = A.apply(u), k = W.apply(u);
          double max_u = 0;
          for (double v : u) keep_max(max_u, std::abs(v));
          const double tol = 10 * eps * max_u / (P.h * P.h);
          for (std::size_t I : {std::size_t(0), N - 1}) {
            INFO(std::string(K->name) << ", " << L.name << ", h/Δx = " << q << ", u = " << std::string(F.name) << ", end I = " << I
                                      << ": absgrad " << a[I] << " (allowed ±" << tol << "), kernel " << k[I]
                                      << ", exact u_xx " << F.u_xx(L.x[I]));
            CHECK(std::abs(a[I]) <= tol);
            // The control: with the kernel weight the same sum is no cancellation to round-off
            // (two or more neighbours). How far from 0 it lands depends on the kernel and the
            // layout (a raised cosine cos⁴(πs/4) gives −0.0068 for u_xx = 2 on one of these), so
            // the bound is round-off's, not a fraction of u_xx.
            const auto range = P.near(L.x[I]);
            if (range.second - range.first >= 3) CHECK(std::abs(k[I]) > 1e3 * tol);
          }
        }
      }
}

TEST_CASE("with Weight::kernel, Eq. 12 at an end gives about -23/75 of a quadratic's u_xx (cubic): the wrong sign") {
  // u = x² at x = 0 (u = u_x = 0, u_xx = 2), M_k(S) = Σ r^k S Δx. Eq. 10 gives u_x = M2(W)/M1(W),
  // and Eq. 12 with S = w gives 2·(1 − M2(W) M1(w) / (M1(W) M2(w))). In the continuum (cubic f):
  //   M1(W) = ∫_0^2 s f' ds = −1/2, M2(W) = −2h ∫_0^2 s f ds = −7h/15,
  //   M1(w) = h ∫_0^2 s f ds = 7h/30, M2(w) = h² ∫_0^2 s² f ds = h²/6,
  // ratio (14h/15)(7/(5h)) = 98/75, Eq. 12 = −(23/75) u_xx. The sums approach the integrals like
  // (Δx/h)²: the gap shrinks ~4× from h/Δx = 4 to 8.
  const Vec x = sph::uniform_layout(0, 1, 161);
  const Vec u = sample(x, [](double xx) { return xx * xx; });
  double gap4 = 0, gap8 = 0;
  for (double q : {4.0, 8.0}) {
    const sph::Particles P(x, q * sph::mean_spacing(x));
    const Vec k = sph::cspm_dxx(P, sph::Weight::kernel).apply(u);
    const double ratio = k[0] / 2;
    (q == 4 ? gap4 : gap8) = std::abs(ratio + 23.0 / 75);
    INFO("h/Δx = " << q << ": Eq. 12 (kernel) at x = 0 gives " << ratio << "·u_xx; continuum −23/75");
    CHECK(ratio < 0);
    // the right end mirrors the left; there u ≈ 1 and terms of size |u|/h² cancel: ~10 ε/h²
    CHECK(std::abs(k.back() / 2 - ratio) <= 10 * eps / (P.h * P.h));
  }
  CHECK_MESSAGE(gap8 <= 0.006, "gap to −23/75 at h/Δx = 8: " << gap8);
  CHECK_MESSAGE((gap4 / gap8 >= 3.5 && gap4 / gap8 <= 4.5), "gaps " << gap4 << " (h/Δx = 4), " << gap8 << " (8)");
}

TEST_CASE("Eq. 12 on u = (x - 0.5)^4: order 2 inside; at the ends absgrad stays at |u_xx| = 3, kernel at O(1), every kernel") {
  // Inside a uniform layout B = 0 and Eq. 12 = u_xx + (1/12)u_xxxx Σ r⁴ S Δx / Σ r² S Δx + …:
  // order 2. At an end u_xx = 12·(0.5)² = 3: absgrad gives 0 exactly (error 3 at every N);
  // kernel: Eq. 10's O(h) slope error times B/(C/2) = O(1/h) leaves an O(1) error, of the wrong
  // sign (the −23/75 test): larger than 3.
  const auto u = [](double x) { return std::pow(x - 0.5, 4); };
  const auto u_xx = [](double x) { return 12 * std::pow(x - 0.5, 2); };
  for (const sph::Kernel* K : sph::kernels()) {
    const Study A = convergence(1, 1.5, *K, u, u_xx, [](const sph::Particles& P) { return sph::cspm_dxx(P, sph::Weight::absgrad); });
    const Study W = convergence(1, 1.5, *K, u, u_xx, [](const sph::Particles& P) { return sph::cspm_dxx(P, sph::Weight::kernel); });
    {
      INFO("Eq. 12 (absgrad), " << std::string(K->name) << ", u = (x − 0.5)^4, h/Δx = 1.5:" << A.table);
      check_orders(A, A.interior, 1.95, 2.05, "absgrad interior");
      for (double e : A.end) CHECK(std::abs(e - 3) <= 1e-12);  // ~10 ε max|u|/h² at N = 321
    }
    {
      INFO("Eq. 12 (kernel), " << std::string(K->name) << ", u = (x − 0.5)^4, h/Δx = 1.5:" << W.table);
      check_orders(W, W.interior, 1.95, 2.05, "kernel interior");
      check_orders(W, W.end, -0.05, 0.05, "kernel ends");
      for (double e : W.end) CHECK(e > 3);
    }
  }
}

TEST_CASE("MSPH on u = (x - 0.5)^4: order 2 inside; at the ends order 2 for u_x and order 1 for u_xx, every kernel") {
  // Exact for quadratics, so the error starts with the cubic term (1/6)u_xxx M3_k: the u_x error
  // is O(h²) and the u_xx error O(h) where the neighbourhood is one-sided; inside a uniform layout
  // the odd moments vanish and both are O(h²). At N = 21 the quartic term (O(h³) in u_x) is not yet
  // negligible at the ends: a band down to 1.9.
  const auto u = [](double x) { return std::pow(x - 0.5, 4); };
  for (const sph::Kernel* K : sph::kernels()) {
    const Study X = convergence(1, 1.5, *K, u, [](double x) { return 4 * std::pow(x - 0.5, 3); },
                                [](const sph::Particles& P) { return sph::msph_dx_dxx(P).first; });
    const Study XX = convergence(1, 1.5, *K, u, [](double x) { return 12 * std::pow(x - 0.5, 2); },
                                 [](const sph::Particles& P) { return sph::msph_dx_dxx(P).second; });
    {
      INFO("MSPH u_x, " << std::string(K->name) << ", h/Δx = 1.5:" << X.table);
      check_orders(X, X.interior, 1.95, 2.05, "u_x interior");
      check_orders(X, X.end, 1.9, 2.05, "u_x ends");
    }
    {
      INFO("MSPH u_xx, " << std::string(K->name) << ", h/Δx = 1.5:" << XX.table);
      check_orders(XX, XX.interior, 1.95, 2.05, "u_xx interior");
      check_orders(XX, XX.end, 0.9, 1.05, "u_xx ends");
    }
  }
}

TEST_CASE("methods::fd_dxx by hand on x = {0, 1, 3, 4}: the second derivative of the interpolating quadratic") {
  // Inside I = 1: a = −1, b = 2: 2/(ab) = −1 (u_1), 2/(a(a − b)) = 2/3 (u_0), 2/(b(b − a)) = 1/3 (u_2).
  // The quadratic through three points is the field itself when u is quadratic: u = x² gives 2
  // everywhere, ends included (one-sided: a = 1, b = 3 at the left end).
  const sph::Particles P({0, 1, 3, 4}, 1.0);
  const sph::Operator D = methods::fd_dxx(P);
  CHECK(entry(D, 1, 0) == doctest::Approx(2.0 / 3).epsilon(1e-15));
  CHECK(entry(D, 1, 1) == doctest::Approx(-1).epsilon(1e-15));
  CHECK(entry(D, 1, 2) == doctest::Approx(1.0 / 3).epsilon(1e-15));
  for (const Layout& L : layouts(-1, 2, 41)) {
    const sph::Particles Q(L.x, 0.1);
    check_rows(methods::fd_dxx(Q), sample(L.x, [](double x) { return 1.3 + 0.7 * x - 2.1 * x * x; }),
               Vec(L.x.size(), -4.2), 16, "fd_dxx on " + L.name);
  }
  // uniform with mirrors: (u_{I−1} − 2u_I + u_{I+1})/Δx²; odd about g at the left end: the ghost
  // reads 2g − u_1, so (2g − 2u_0)/Δx² = 0 when u_0 = g (the hot end of the rod: T_,xx = 0 there).
  const Vec x = sph::uniform_layout(0, 2, 5), u = {3, 4, 2, 8, 5};  // Δx = 0.5, 1/Δx² = 4
  const Vec v = sph::assemble(methods::fd_dxx, x, 0.5, sph::cubic, sph::Reflect::odd, sph::Reflect::even).apply(u, 3, 0);
  const Vec expected = {0, 4 * (3 - 8 + 2), 4 * (4 - 4 + 8), 4 * (2 - 16 + 5), 4 * (8 - 10 + 8)};
  CHECK_MESSAGE(max_abs_diff(v, expected) <= 1e-13, v[0] << " " << v[1] << " " << v[2] << " " << v[3] << " " << v[4]);
}

TEST_CASE("methods::dxx_builder: the rod's second derivatives by name, and a clear refusal otherwise") {
  const Vec x = sph::uniform_layout(0, 1, 21);
  const sph::Particles P(x, 1.5 * 0.05);
  const Vec u = sample(x, [](double s) { return 1 + s - 2 * s * s; });  // u_xx = -4
  for (const std::string name : {"cspm", "fd"}) {
    CAPTURE(name);
    const Vec d2 = methods::dxx_builder(name)(P).apply(u);
    for (std::size_t I = 3; I + 3 < x.size(); ++I) CHECK(d2[I] == doctest::Approx(-4).epsilon(1e-9));  // inside
  }
  const Vec a = methods::dxx_builder("cspm", sph::Weight::kernel)(P).apply(u), b = sph::cspm_dxx(P, sph::Weight::kernel).apply(u);
  CHECK(a == b);
  CHECK_THROWS_WITH_AS(methods::dxx_builder("sbp2"), doctest::Contains("methods::sbp_dxx"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(methods::dxx_builder("nosuch"), doctest::Contains("unknown second-derivative method 'nosuch'"),
                       std::invalid_argument);
  CHECK(methods::dxx_names() == std::vector<std::string>{"cspm", "fd", "sbp", "sbp2"});
}
