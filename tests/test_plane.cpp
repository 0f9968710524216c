// test_plane.cpp — the square's particles and estimates (examples/operators/plane.hpp): the
// volumes tile the square on every layout; the cell list finds exactly what a brute-force search
// finds; CSPM's value, gradient (2D Eq. 10) and the corrected Laplacian are exact for constants,
// linears and quadratics at every particle of every layout, corners included, while SPH's
// (Eqs. 3, 6, 11) lose the truncated kernel's share at edges and corners; the pair Laplacian is
// symmetric (stable) and wrong off the lattice; mirror particles fold as their rule says.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "examples/operators/plane.hpp"
#include "sph.hpp"

namespace {

using plane::Vec;
const double eps = 2.220446049250313e-16;

std::vector<plane::Layout> all_layouts() {
  std::vector<plane::Layout> v(4);
  v[0].kind = plane::Kind::lattice;
  v[1].kind = plane::Kind::jittered;  // J = 0.3
  v[1].seed = 11;
  v[2].kind = plane::Kind::graded;
  v[3].kind = plane::Kind::scattered;
  v[3].seed = 12;  // seeds 11, 12: none of them chose anything (the programs' default is 1)
  return v;
}
Vec sample(const plane::Plate& P, const std::function<double(double, double)>& u) {
  Vec v(P.size());
  for (std::size_t I = 0; I < P.size(); ++I) v[I] = u(P.x[I], P.y[I]);
  return v;
}
// Round-off: an estimate is Σ_J c_IJ u_J, a sum whose terms cancel; it is off by about
// (neighbours)·ε·Σ_J |c_IJ u_J|. "Exact" below: within k ε Σ |c_IJ u_J| at each row.
double row_scale(const plane::Sparse& D, std::size_t I, const Vec& u) {
  double s = 0;
  for (std::size_t k = D.first[I]; k < D.first[I + 1]; ++k) s += std::abs(D.c[k] * u[D.col[k]]);
  return s;
}
// The largest |D u − exact| at each kind of particle, and whether each row is within k ε of its scale.
struct Check {
  double corner = 0, edge = 0, inside = 0;
  bool exact = true;
};
Check check(const plane::Plate& P, const plane::Sparse& D, const Vec& u, const Vec& exact, double k) {
  const Vec out = D.apply(u);
  Check c;
  for (std::size_t I = 0; I < P.size(); ++I) {
    const double e = std::abs(out[I] - exact[I]);
    double& m = plane::corner(P.edge[I]) ? c.corner : P.edge[I] ? c.edge : c.inside;
    m = std::max(m, e);
    if (!(e <= k * eps * row_scale(D, I, u) + 1e-300)) c.exact = false;
  }
  return c;
}

}  // namespace

TEST_CASE("the volumes tile the square: lattice cells Δx², half on an edge, a quarter at a corner; Σ ΔV = L² on every layout") {
  const double L = 0.1;
  const plane::Plate P = plane::make_plate(L, 11, plane::Layout{});
  const double dx2 = P.dx * P.dx;
  for (std::size_t I = 0; I < P.size(); ++I) {
    const double expect = plane::corner(P.edge[I]) ? dx2 / 4 : P.edge[I] ? dx2 / 2 : dx2;
    CHECK(P.V[I] == doctest::Approx(expect).epsilon(1e-13));
  }
  for (const plane::Layout& lay : all_layouts())
    for (const std::size_t n : {7, 21}) {
      const plane::Plate Q = plane::make_plate(L, n, lay);
      double sum = 0, smallest = 1;
      for (double v : Q.V) {
        sum += v;
        smallest = std::min(smallest, v / (Q.dx * Q.dx));
      }
      INFO(lay.describe() << ", n = " << n);
      CHECK(sum == doctest::Approx(L * L).epsilon(1e-13));
      CHECK(smallest > 0.05);  // no particle without a cell
    }
}

TEST_CASE("the layouts keep their promises: jitter within J dx, edges kept; scattered at least 0.8 dx apart, N near n²") {
  const double L = 1;
  plane::Layout J;
  J.kind = plane::Kind::jittered;
  J.jitter = 0.3;
  J.seed = 5;
  const plane::Plate lattice = plane::make_plate(L, 21, plane::Layout{}), jit = plane::make_plate(L, 21, J);
  double moved = 0;
  for (std::size_t I = 0; I < jit.size(); ++I) {
    moved = std::max({moved, std::abs(jit.x[I] - lattice.x[I]), std::abs(jit.y[I] - lattice.y[I])});
    CHECK(jit.edge[I] == lattice.edge[I]);  // an edge particle stays on its edge
  }
  CHECK(moved <= 0.3 * jit.dx);
  CHECK(moved > 0.25 * jit.dx);  // and it does move
  plane::Layout S;
  S.kind = plane::Kind::scattered;
  S.seed = 6;
  const plane::Plate sc = plane::make_plate(L, 41, S);
  double closest = 1;
  for (std::size_t I = 0; I < sc.size(); ++I)
    for (std::size_t K = I + 1; K < sc.size(); ++K)
      closest = std::min(closest, std::hypot(sc.x[I] - sc.x[K], sc.y[I] - sc.y[K]));
  CHECK(closest >= 0.8 * sc.dx * (1 - 1e-12));
  CHECK(double(sc.size()) > 0.9 * 41 * 41);
  CHECK(double(sc.size()) < 1.1 * 41 * 41);
  std::size_t corners = 0;
  for (unsigned char e : sc.edge) corners += plane::corner(e);
  CHECK(corners == 4);
}

TEST_CASE("the cell list finds exactly the neighbours a brute-force search finds, on every layout, with mirrors") {
  for (const plane::Layout& lay : all_layouts())
    for (const double h_ratio : {0.7, 1.5, 2.3}) {
      const plane::Plate P = plane::make_plate(1, 17, lay);
      const plane::Cloud C = plane::with_mirrors(P, h_ratio * P.dx, sph::cubic, plane::left | plane::top);
      const plane::Neighbours B = plane::brute_force(C.x, C.y, C.rows, C.support());
      INFO(lay.describe() << ", h = " << h_ratio << " dx");
      CHECK(C.near.first == B.first);
      CHECK(C.near.J == B.J);
      CHECK(C.x.size() > C.rows);  // there are mirrors to find
    }
}

TEST_CASE("CSPM: Eq. 5 exact on constants, Eq. 10 in 2D on linears, the corrected Laplacian on quadratics, every particle of every layout") {
  const auto lin = [](double x, double y) { return 2 + 3 * x - 5 * y; };
  const auto quad = [](double x, double y) { return 1 - 2 * x + 3 * y + 4 * x * x - 5 * x * y + 6 * y * y; };
  for (const plane::Layout& lay : all_layouts())
    for (const sph::Kernel* K : sph::kernels()) {
      const plane::Plate P = plane::make_plate(1, 15, lay);
      const plane::Cloud C(P, 1.5 * P.dx, *K);
      INFO(lay.describe() << ", kernel " << K->name);
      CHECK(check(P, plane::cspm_value(C), sample(P, [](double, double) { return 7.0; }), Vec(P.size(), 7), 64).exact);
      const plane::Gradient G = plane::cspm_grad(C);
      CHECK(check(P, G.x, sample(P, lin), Vec(P.size(), 3), 64).exact);
      CHECK(check(P, G.y, sample(P, lin), Vec(P.size(), -5), 64).exact);
      const Check c = check(P, plane::corrected_lap(C), sample(P, quad), Vec(P.size(), 20), 8);
      CHECK(c.exact);
      CHECK(c.corner < 1e-10);  // the 1e-10 (the round-off ε·Σ|c u| ≈ 1e-16 · 1e3·10
      CHECK(c.edge < 1e-10);    // is 1e-12 here)
      CHECK(c.inside < 1e-10);
      CHECK(check(P, plane::least_norm_lap(C), sample(P, quad), Vec(P.size(), 20), 8).exact);
    }
}

TEST_CASE("the corrected Laplacian at larger sizes and smaller h: a nearly singular row is rebuilt least-norm, and every row is exact to round-off") {
  // Off the lattice at h = 1.2 dx some rows' MSPH 5 × 5 systems are nearly singular: their terms
  // reached 1e10 and the error on a quadratic 7.4e-6 (jitter 0.45, n = 65, seed 1234). Such a row
  // takes the least-norm coefficients over the same neighbours (plane_estimates.cpp), and every
  // row left off its quadratics by more than round-off is corrected to them: no row's sum
  // |c_J| h² is then above 200 here (the lattice's 12; MSPH's reached 4.4e6, 1.5e3 at a graded
  // corner), and the error is the round-off of the sum, a few ε Σ|c_J||u_J| (5e-10 at n = 65:
  // with Σ|c_J| about 100/h², ε Σ|c_J u_J| itself is that large).
  const auto quad = [](double x, double y) { return 0.3 + 0.5 * x - 0.2 * y + 1.1 * x * x - 0.6 * x * y + 0.9 * y * y; };
  std::vector<plane::Layout> layouts(4);
  layouts[0].kind = plane::Kind::graded;
  layouts[0].beta = 0.8;
  for (std::size_t k = 1; k < layouts.size(); ++k) {
    layouts[k].kind = plane::Kind::jittered;
    layouts[k].jitter = 0.45;
    layouts[k].seed = std::vector<unsigned>{4242, 1234, 77}[k - 1];
  }
  for (const plane::Layout& lay : layouts)
    for (const double h_ratio : {1.2, 1.5}) {
      const plane::Plate P = plane::make_plate(1, 65, lay);
      const plane::Cloud C(P, h_ratio * P.dx, sph::cubic);
      INFO(lay.describe() << ", h = " << h_ratio << " dx");
      const plane::Sparse D = plane::corrected_lap(C);
      const Check c = check(P, D, sample(P, quad), Vec(P.size(), 2 * 1.1 + 2 * 0.9), 8);
      CHECK(c.exact);
      CHECK(std::max({c.corner, c.edge, c.inside}) < 1e-9);
      double gain = 0;
      for (std::size_t I = 0; I < P.size(); ++I) {
        double row = 0;
        for (std::size_t k = D.first[I]; k < D.first[I + 1]; ++k) row += D.col[k] == I ? 0 : std::abs(D.c[k]);
        gain = std::max(gain, row * C.h * C.h);
      }
      CHECK(gain <= 200);
    }
  // A corner with five neighbours: the system is square, the coefficients unique and large (sum
  // |c_J| h² = 2232). A rebuild that took any smaller sum swapped in a least-norm row smaller only
  // by round-off and left 4.5e-6 on the quadratic; the row now stays MSPH. One solve in double
  // left it 7.4e-9 off (z's terms cancel); corrected to the quadratics it is at round-off,
  // and so is its least-norm row (5.8e-6 before).
  plane::Layout corner;
  corner.kind = plane::Kind::jittered;
  corner.jitter = 0.49;
  corner.seed = 600003;
  const plane::Plate P = plane::make_plate(1, 17, corner);
  const plane::Cloud C(P, 1.2 * P.dx, sph::wendland_c2);
  const Check c = check(P, plane::corrected_lap(C), sample(P, quad), Vec(P.size(), 2 * 1.1 + 2 * 0.9), 8);
  CHECK(c.exact);
  CHECK(c.corner < 1e-10);
  CHECK(check(P, plane::least_norm_lap(C), sample(P, quad), Vec(P.size(), 2 * 1.1 + 2 * 0.9), 8).corner < 1e-10);
}

TEST_CASE("the corrected and least-norm Laplacians exact for quadratics to the round-off of their sums on 112 layouts at the extreme (J = 0.49, h = 1.2 dx, n = 17)") {
  // Rows whose first solve in double is far off its quadratics (up to 6e6 times the round-off on
  // these seeds before they were corrected: 1.6e-4 on the quadratic) are corrected to them; every
  // row is then within 8 ε Σ_J |c_J u_J| (4.1 measured), and under 1e-10 wherever that round-off
  // is below 1e-11.
  const auto quad = [](double x, double y) { return 1 - 2 * x + 3 * y + 4 * x * x - 5 * x * y + 6 * y * y; };
  std::size_t layouts = 0;
  for (unsigned seed = 700001; seed <= 700040; ++seed)
    for (const sph::Kernel* K : sph::kernels()) {
      plane::Layout lay;
      lay.kind = plane::Kind::jittered;
      lay.jitter = 0.49;
      lay.seed = seed;
      const plane::Plate P = plane::make_plate(1, 17, lay);
      const plane::Cloud C(P, 1.2 * P.dx, *K);
      INFO(lay.describe() << ", kernel " << std::string(K->name));
      const Vec u = sample(P, quad);
      std::vector<plane::Sparse> Ds;
      try {
        Ds = {plane::corrected_lap(C), plane::least_norm_lap(C)};
      } catch (const std::invalid_argument&) {  // a corner with fewer than five neighbours
        continue;
      }
      for (const plane::Sparse& D : Ds) {
        CHECK(check(P, D, u, Vec(P.size(), 20), 8).exact);
        const Vec out = D.apply(u);
        for (std::size_t I = 0; I < P.size(); ++I)
          if (eps * row_scale(D, I, u) < 1e-11) CHECK(std::abs(out[I] - 20) < 1e-10);
      }
      ++layouts;
    }
  CHECK(layouts == 112);  // eight have a corner with too few neighbours for any such row
}

TEST_CASE("every row meets its five moment conditions to 2 eps of their terms: quadratics small where the row's terms are large stay within 8 eps of their sums") {
  // A row accepted after one solve whose moments were within 16 ε of their terms (the first rule)
  // left such quadratics up to 51 times ε Σ|c_J u_J| off (the first below, on this layout at
  // particle 7; 66 times for 1e3 xy with least-norm on another); within 2 ε, 3.1 here and at most
  // 5.4 and 5.6 on 2.5 million rows of fresh layouts (docs/findings-record.md, 10).
  const std::vector<std::function<double(double, double)>> quads = {
      [](double x, double y) { return 1e3 * (x - 0.5) * (x - 0.5) - 1e3 * (y - 0.37) * (y - 0.37); },  // ∇² = 0
      [](double x, double y) { return 1e3 * x * y; }};                                                   // ∇² = 0
  plane::Layout lay;
  lay.kind = plane::Kind::jittered;
  lay.jitter = 0.499;
  lay.seed = 123456789;
  const plane::Plate P = plane::make_plate(1, 11, lay);
  for (const double h_ratio : {1.15, 1.25})
    for (const sph::Kernel* K : sph::kernels()) {
      const plane::Cloud C(P, h_ratio * P.dx, *K);
      INFO("h = " << h_ratio << " dx, kernel " << std::string(K->name));
      for (const plane::Sparse& D : {plane::corrected_lap(C), plane::least_norm_lap(C)})
        for (const auto& q : quads) CHECK(check(P, D, sample(P, q), Vec(P.size(), 0), 8).exact);
    }
}

TEST_CASE("SPH loses the truncated kernel: Eq. 3 gives 1/4 of a constant at a corner, 1/2 on an edge; Eq. 6 1/4 of the slope at a corner") {
  // Σ_J w_IJ ΔV_J → ∫ w dA over the part of the support inside the square: a quarter disc at a
  // corner, half a disc on an edge. Eq. 6 for u = x at the corner (0, 0): −Σ x_J ∂_x w ΔV_J →
  // −∫ x (x/r) w'(r) dA, which over the whole plane is ∫ w dA = 1 (by parts) and over a quarter
  // of it (cos² θ has the same integral on every quadrant) 1/4. The lattice's sums are within 3 %.
  const plane::Plate P = plane::make_plate(1, 41, plane::Layout{});
  const plane::Cloud C(P, 2 * P.dx, sph::cubic);
  const Vec one = plane::sph_value(C).apply(Vec(P.size(), 1));
  const Vec slope = plane::sph_grad(C).x.apply(sample(P, [](double x, double) { return x; }));
  const std::size_t corner = 0, edge = 20, inside = 20 * 41 + 20;
  CHECK(one[corner] == doctest::Approx(0.25).epsilon(0.03));
  CHECK(one[edge] == doctest::Approx(0.5).epsilon(0.03));
  CHECK(one[inside] == doctest::Approx(1).epsilon(0.03));
  CHECK(slope[corner] == doctest::Approx(0.25).epsilon(0.03));
  CHECK(slope[inside] == doctest::Approx(1).epsilon(0.03));
  // And Eq. 11 off the lattice: the Laplacian of x² + y² (4) is not found inside either.
  plane::Layout J;
  J.kind = plane::Kind::jittered;
  J.seed = 13;
  const plane::Plate Q = plane::make_plate(1, 41, J);
  const Check c = check(Q, plane::sph_lap(plane::Cloud(Q, 1.5 * Q.dx, sph::cubic)),
                        sample(Q, [](double x, double y) { return x * x + y * y; }), Vec(Q.size(), 4), 64);
  CHECK(c.inside > 0.5);
  CHECK(c.corner > 2);
}

TEST_CASE("the pair Laplacian: symmetric pairs (real, non-positive spectrum) on any layout, but not consistent off the lattice") {
  plane::Layout J;
  J.kind = plane::Kind::jittered;
  J.seed = 14;
  const plane::Plate P = plane::make_plate(1, 21, J);
  const plane::Cloud C = plane::with_mirrors(P, 1.5 * P.dx, sph::cubic, plane::left | plane::right | plane::bottom | plane::top);
  const plane::Sparse D = plane::pair_lap(plane::Cloud(P, 1.5 * P.dx, sph::cubic));
  // c_IJ / ΔV_J = 2 F_IJ is symmetric, c_IJ ≥ 0 off the diagonal, rows sum to 0: D = S·diag(ΔV)
  // with S symmetric and negative semi-definite (a weighted graph Laplacian).
  double asym = 0, most_negative = 0;
  for (std::size_t I = 0; I < D.rows(); ++I)
    for (std::size_t k = D.first[I]; k < D.first[I + 1]; ++k) {
      const std::size_t Jc = D.col[k];
      if (Jc == I) continue;
      most_negative = std::min(most_negative, D.c[k]);
      for (std::size_t m = D.first[Jc]; m < D.first[Jc + 1]; ++m)
        if (D.col[m] == I) asym = std::max(asym, std::abs(D.c[k] / P.V[Jc] - D.c[m] / P.V[I]) / (D.c[k] / P.V[Jc]));
    }
  CHECK(asym < 1e-13);
  CHECK(most_negative == 0);
  // Inside (two supports from every edge) x² + y² has Laplacian 4: the pair form misses it by
  // O(1) on the jittered particles, and by far less on the lattice (its sums are nearly the integrals).
  const auto inside = [](const plane::Plate& Q, std::size_t I) {
    const double m = 2 * 3 * Q.dx;
    return Q.x[I] > m && Q.y[I] > m && Q.x[I] < Q.L - m && Q.y[I] < Q.L - m;
  };
  const auto worst = [&](const plane::Plate& Q) {
    const Vec out = plane::pair_lap(plane::Cloud(Q, 1.5 * Q.dx, sph::cubic)).apply(sample(Q, [](double x, double y) { return x * x + y * y; }));
    double e = 0;
    for (std::size_t I = 0; I < Q.size(); ++I)
      if (inside(Q, I)) e = std::max(e, std::abs(out[I] - 4));
    return e;
  };
  CHECK(worst(P) > 0.4);
  CHECK(worst(plane::make_plate(1, 21, plane::Layout{})) < 0.05);
  CHECK(C.x.size() > C.rows);
}

TEST_CASE("mirror particles fold as their rule says: u_mirror = σ u_source + (1 − σ) g, corners imaged twice") {
  plane::Layout S;
  S.kind = plane::Kind::scattered;
  S.seed = 15;
  const plane::Plate P = plane::make_plate(1, 13, S);
  const unsigned odd = plane::left | plane::bottom | plane::top;  // x = 1 even (insulated)
  const plane::Cloud C = plane::with_mirrors(P, 1.5 * P.dx, sph::cubic, odd);
  const plane::Sparse E = plane::corrected_lap(C), F = plane::fold(C, E);
  const double g = 0.75;
  Vec u = sample(P, [](double x, double y) { return std::sin(3 * x + 1) * std::cos(2 * y); });
  Vec extended = u;
  std::size_t corners = 0;
  for (std::size_t k = 0; k < C.source.size(); ++k) {
    extended.push_back(C.sign[k] * u[C.source[k]] + (1 - C.sign[k]) * g);
    const double dx = C.x[C.rows + k] - P.x[C.source[k]], dy = C.y[C.rows + k] - P.y[C.source[k]];
    if (dx != 0 && dy != 0) {  // an image across two edges: its sign is the product of theirs
      ++corners;
      const double sx = C.x[C.rows + k] > 1 ? 1.0 : -1.0, sy = -1.0;
      CHECK(C.sign[k] == sx * sy);
    }
  }
  CHECK(corners > 0);
  const Vec a = E.apply(extended), b = F.apply(u, g);
  for (std::size_t I = 0; I < P.size(); ++I) CHECK(b[I] == doctest::Approx(a[I]).epsilon(1e-12).scale(row_scale(E, I, extended)));
}

TEST_CASE("with mirrors the lattice's cells are whole: Δx² at every particle, edges and corners included (as in 1D)") {
  const plane::Plate P = plane::make_plate(1, 11, plane::Layout{});
  const plane::Cloud C = plane::with_mirrors(P, 1.5 * P.dx, sph::cubic, plane::left | plane::right);
  for (double V : C.V) CHECK(V == doctest::Approx(P.dx * P.dx).epsilon(1e-13));
}
