// plane.cpp — the square's particles, their volumes, neighbours in O(N), sparse operators and
// mirror particles (plane.hpp). The estimates are in plane_estimates.cpp.
#include "plane.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

namespace plane {

namespace {

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("plane: " + what); }
std::string num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}
double uniform01(std::mt19937& gen) { return gen() / 4294967296.0; }  // [0, 1), the same on every machine

// The edges a point of [0, L]² lies on (exactly: layouts put edge particles at 0 or L).
unsigned char edges_of(double x, double y, double L) {
  return (x == 0 ? left : 0) | (x == L ? right : 0) | (y == 0 ? bottom : 0) | (y == L ? top : 0);
}

// An n × n tensor lattice on the 1D positions q (both ends included), x fastest, with the
// volumes Δx_i·Δy_j: the products of the 1D cells, which are the Voronoi cells of the lattice.
Plate tensor_lattice(double L, const Vec& q) {
  const sph::Particles line(q, 1.0);  // its cells Δx_i (h plays no part in them)
  Plate P;
  P.L = L;
  P.dx = L / double(q.size() - 1);
  for (std::size_t j = 0; j < q.size(); ++j)
    for (std::size_t i = 0; i < q.size(); ++i) {
      P.x.push_back(q[i]);
      P.y.push_back(q[j]);
      P.V.push_back(line.dx[i] * line.dx[j]);
      P.edge.push_back(edges_of(q[i], q[j], L));
    }
  return P;
}

// The Voronoi cell of particle I clipped to the square, by the half-planes of its neighbours in
// increasing distance: {p : (p − m)·d ≤ 0}, m the midpoint and d = x_K − x_I (Sutherland–Hodgman).
// A neighbour farther than twice the cell's farthest vertex cannot cut it, so the loop stops there;
// `near` must hold every particle within that distance (checked).
struct Pt {
  double x, y;
};
std::vector<Pt> clip(const std::vector<Pt>& poly, Pt m, Pt d) {
  std::vector<Pt> out;
  const auto side = [&](Pt p) { return (p.x - m.x) * d.x + (p.y - m.y) * d.y; };
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Pt a = poly[k], b = poly[(k + 1) % poly.size()];
    const double sa = side(a), sb = side(b);
    if (sa <= 0) out.push_back(a);
    if ((sa < 0 && sb > 0) || (sa > 0 && sb < 0)) {
      const double t = sa / (sa - sb);
      out.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
    }
  }
  return out;
}
double area(const std::vector<Pt>& poly) {  // the shoelace formula
  double A = 0;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Pt a = poly[k], b = poly[(k + 1) % poly.size()];
    A += a.x * b.y - b.x * a.y;
  }
  return A / 2;
}
double voronoi_volume(const Plate& P, std::size_t I, std::vector<std::pair<double, Index>> near, double radius) {
  std::sort(near.begin(), near.end());
  std::vector<Pt> cell = {{0, 0}, {P.L, 0}, {P.L, P.L}, {0, P.L}};
  const Pt c = {P.x[I], P.y[I]};
  double reach = 0;  // the farthest vertex of the cell from x_I, squared
  for (const Pt& v : cell) reach = std::max(reach, (v.x - c.x) * (v.x - c.x) + (v.y - c.y) * (v.y - c.y));
  for (const auto& [d2, K] : near) {
    if (d2 > 4 * reach) break;  // |x_K − x_I| > 2·reach: the bisector misses the cell
    const Pt d = {P.x[K] - c.x, P.y[K] - c.y};
    cell = clip(cell, {c.x + d.x / 2, c.y + d.y / 2}, d);
    reach = 0;
    for (const Pt& v : cell) reach = std::max(reach, (v.x - c.x) * (v.x - c.x) + (v.y - c.y) * (v.y - c.y));
  }
  if (4 * reach > radius * radius)
    fail("the Voronoi cell of particle " + std::to_string(I) + " reaches beyond the neighbours searched");
  return area(cell);
}
void voronoi_volumes(Plate& P) {
  const double radius = 3 * P.dx;  // these layouts' cells reach less than 1.5Δx (checked in voronoi_volume)
  const CellList cells(P.x, P.y, radius);
  P.V.assign(P.size(), 0);
  std::vector<std::pair<double, Index>> near;
  for (std::size_t I = 0; I < P.size(); ++I) {
    near.clear();
    cells.around(P.x[I], P.y[I], [&](Index K) {
      const double d2 = (P.x[K] - P.x[I]) * (P.x[K] - P.x[I]) + (P.y[K] - P.y[I]) * (P.y[K] - P.y[I]);
      if (K != I && d2 < radius * radius) near.push_back({d2, K});
    });
    P.V[I] = voronoi_volume(P, I, near, radius);
  }
}

// Each lattice site moved by up to ±J·Δx in x and y; an edge particle only along its edge, so
// the square keeps its edges; the corners stay.
Plate jittered_lattice(double L, std::size_t n, double J, unsigned seed) {
  if (!(J >= 0 && J < 0.5)) fail("jitter J = " + num(J) + " must lie in [0, 0.5)");
  Plate P = tensor_lattice(L, sph::uniform_layout(0, L, n));
  std::mt19937 gen(seed);
  for (std::size_t I = 0; I < P.size(); ++I) {
    const double ax = J * P.dx * (2 * uniform01(gen) - 1), ay = J * P.dx * (2 * uniform01(gen) - 1);
    if (!(P.edge[I] & (left | right))) P.x[I] += ax;
    if (!(P.edge[I] & (bottom | top))) P.y[I] += ay;
  }
  voronoi_volumes(P);
  return P;
}

// The edges at spacing Δx (corners included), then inside a Poisson-disk set (Bridson's
// algorithm: darts around the points already accepted, each kept if no point lies within r):
// no two particles closer than r = 0.8 Δx, none within r/2 of an edge, and none of the square
// farther than about r from a particle. N comes out near n² (tests/test_plane.cpp bounds it).
Plate scattered(double L, std::size_t n, unsigned seed) {
  Plate P;
  P.L = L;
  P.dx = L / double(n - 1);
  const Vec q = sph::uniform_layout(0, L, n);
  for (std::size_t i = 0; i + 1 < n; ++i)  // the four edges, anticlockwise from (0, 0)
    for (const Pt p : {Pt{q[i], 0}, Pt{L, q[i]}, Pt{L - q[i], L}, Pt{0, L - q[i]}}) {
      P.x.push_back(p.x);
      P.y.push_back(p.y);
    }
  const double r = 0.8 * P.dx, side = r / std::sqrt(2.0);  // a grid bin holds at most one point
  const std::size_t m = std::size_t(std::ceil(L / side));
  std::vector<long> grid(m * m, -1);
  const auto bin = [&](double v) { return std::min(std::size_t(v / side), m - 1); };
  const auto place = [&](double x, double y) {
    grid[bin(y) * m + bin(x)] = long(P.x.size());
    P.x.push_back(x);
    P.y.push_back(y);
  };
  for (std::size_t k = 0; k < P.x.size(); ++k) grid[bin(P.y[k]) * m + bin(P.x[k])] = long(k);
  const auto free_at = [&](double x, double y) {
    if (x < r / 2 || y < r / 2 || x > L - r / 2 || y > L - r / 2) return false;
    const long bx = long(bin(x)), by = long(bin(y));
    for (long j = std::max(by - 2, 0L); j <= std::min(by + 2, long(m) - 1); ++j)
      for (long i = std::max(bx - 2, 0L); i <= std::min(bx + 2, long(m) - 1); ++i) {
        const long k = grid[std::size_t(j) * m + std::size_t(i)];
        if (k >= 0 && (P.x[k] - x) * (P.x[k] - x) + (P.y[k] - y) * (P.y[k] - y) < r * r) return false;
      }
    return true;
  };
  std::mt19937 gen(seed);
  place(L / 2 + r * (uniform01(gen) - 0.5), L / 2 + r * (uniform01(gen) - 0.5));
  for (std::size_t active = P.x.size() - 1; active < P.x.size(); ++active)  // each point, once, in turn
    for (int tries = 0; tries < 30; ++tries) {
      const double rho = r * (1 + uniform01(gen)), phi = 2 * 3.14159265358979323846 * uniform01(gen);
      const double x = P.x[active] + rho * std::cos(phi), y = P.y[active] + rho * std::sin(phi);
      if (free_at(x, y)) place(x, y);
    }
  for (std::size_t I = 0; I < P.x.size(); ++I) P.edge.push_back(edges_of(P.x[I], P.y[I], L));
  voronoi_volumes(P);
  return P;
}

}  // namespace

bool corner(unsigned char e) { return (e & (left | right)) && (e & (bottom | top)); }

std::string Layout::describe() const {
  std::ostringstream os;
  switch (kind) {
    case Kind::lattice: return "lattice";
    case Kind::jittered: os << "jittered J = " << jitter << " (seed " << seed << ")"; break;
    case Kind::graded: os << "graded beta = " << beta; break;
    case Kind::scattered: os << "scattered (Poisson disk, seed " << seed << ")"; break;
  }
  return os.str();
}

Kind kind_named(const std::string& name) {
  if (name == "lattice") return Kind::lattice;
  if (name == "jittered") return Kind::jittered;
  if (name == "graded") return Kind::graded;
  if (name == "scattered") return Kind::scattered;
  fail("unknown layout '" + name + "' (known: lattice, jittered, graded, scattered)");
}

Plate make_plate(double L, std::size_t n, const Layout& layout) {
  if (!(L > 0 && std::isfinite(L))) fail("the side L = " + num(L) + " must be finite and > 0");
  if (n < 3) fail("a plate needs n >= 3 particles a side, got " + std::to_string(n));
  switch (layout.kind) {
    case Kind::jittered: return jittered_lattice(L, n, layout.jitter, layout.seed);
    case Kind::graded: return tensor_lattice(L, sph::graded_layout(0, L, n, layout.beta));
    case Kind::scattered: return scattered(L, n, layout.seed);
    case Kind::lattice: break;
  }
  return tensor_lattice(L, sph::uniform_layout(0, L, n));
}

// ---- neighbours -----------------------------------------------------------------------------

// Bins of side ≥ radius over the particles' bounding box, filled by a counting sort: O(N).
CellList::CellList(const Vec& x, const Vec& y, double radius) {
  if (!(radius > 0 && std::isfinite(radius))) fail("cell list radius " + num(radius) + " must be finite and > 0");
  if (x.empty() || x.size() != y.size()) fail("cell list: positions x and y must be non-empty and of one size");
  const auto [xlo, xhi] = std::minmax_element(x.begin(), x.end());
  const auto [ylo, yhi] = std::minmax_element(y.begin(), y.end());
  x0_ = *xlo;
  y0_ = *ylo;
  side_ = radius;
  nx_ = std::size_t((*xhi - x0_) / side_) + 1;
  ny_ = std::size_t((*yhi - y0_) / side_) + 1;
  start_.assign(nx_ * ny_ + 1, 0);
  std::vector<std::size_t> b(x.size());
  for (std::size_t J = 0; J < x.size(); ++J) {
    b[J] = std::size_t(bin(y[J], y0_, ny_)) * nx_ + std::size_t(bin(x[J], x0_, nx_));
    ++start_[b[J] + 1];
  }
  for (std::size_t k = 0; k + 1 < start_.size(); ++k) start_[k + 1] += start_[k];
  order_.resize(x.size());
  std::vector<Index> fill(start_.begin(), start_.end() - 1);
  for (std::size_t J = 0; J < x.size(); ++J) order_[fill[b[J]]++] = Index(J);  // in increasing J per bin
}

Neighbours neighbours(const Vec& x, const Vec& y, std::size_t rows, double radius) {
  const CellList cells(x, y, radius);
  Neighbours N;
  N.first.reserve(rows + 1);
  N.first.push_back(0);
  for (std::size_t I = 0; I < rows; ++I) {
    // (room for all rows at the first rows' mean and a tenth more: growth by doubling would hold
    // up to three times the list at its peak, the old array and the new)
    if (I == 64) N.J.reserve(std::size_t(1.1 * double(N.J.size()) / double(I) * double(rows)) + 64);
    cells.around(x[I], y[I], [&](Index J) {
      if ((x[J] - x[I]) * (x[J] - x[I]) + (y[J] - y[I]) * (y[J] - y[I]) < radius * radius) N.J.push_back(J);
    });
    std::sort(N.J.begin() + long(N.first.back()), N.J.end());
    N.first.push_back(N.J.size());
  }
  return N;
}

Neighbours brute_force(const Vec& x, const Vec& y, std::size_t rows, double radius) {
  Neighbours N;
  N.first.push_back(0);
  for (std::size_t I = 0; I < rows; ++I) {
    for (std::size_t J = 0; J < x.size(); ++J)
      if ((x[J] - x[I]) * (x[J] - x[I]) + (y[J] - y[I]) * (y[J] - y[I]) < radius * radius) N.J.push_back(Index(J));
    N.first.push_back(N.J.size());
  }
  return N;
}

// ---- the sparse operator ---------------------------------------------------------------------

void Sparse::apply(const Vec& u, Vec& out, double g) const {
  out.resize(rows());
  // Raw pointers, read once: a store to out[I] could otherwise alias the vectors' own storage
  // for the compiler, which would reload every one of them at each row (the march's hot loop).
  const std::size_t* f = first.data();
  const Index* j = col.data();
  const double *cc = c.data(), *bb = b.data(), *uu = u.data();
  double* o = out.data();
  for (std::size_t I = 0, n = rows(); I < n; ++I) {
    double s = bb[I] * g;
    for (std::size_t k = f[I], end = f[I + 1]; k < end; ++k) s += cc[k] * uu[j[k]];
    o[I] = s;
  }
}
Vec Sparse::apply(const Vec& u, double g) const {
  std::size_t need = 0;
  for (Index J : col) need = std::max(need, std::size_t(J) + 1);
  if (u.size() < need) fail("an operator reading " + std::to_string(need) + " values was given " + std::to_string(u.size()));
  Vec out;
  apply(u, out, g);
  return out;
}
Sparse& Sparse::scale(double s) {
  for (double& v : c) v *= s;
  for (double& v : b) v *= s;
  return *this;
}
double gershgorin_bound(const Sparse& D) {
  double bound = 0;
  for (std::size_t I = 0; I < D.rows(); ++I) {
    double sum = 0;
    for (std::size_t k = D.first[I]; k < D.first[I + 1]; ++k) sum += std::abs(D.c[k]);
    bound = std::max(bound, sum);
  }
  return bound;
}

// ---- the cloud and its mirrors -----------------------------------------------------------

Cloud::Cloud(const Plate& P, double h_, const sph::Kernel& K_) : x(P.x), y(P.y), V(P.V), h(h_), K(K_), rows(P.size()) {
  if (!(h > 0 && std::isfinite(h))) fail("smoothing length h = " + num(h) + " must be finite and > 0");
  near = neighbours(x, y, rows, support());
}

Cloud with_mirrors(const Plate& P, double h, const sph::Kernel& K, unsigned odd_edges) {
  Cloud C(P, h, K);
  const double R = C.support(), L = P.L;
  if (R > L) {  // (worded for ex::run, which then names the flags that set h and the particles)
    std::ostringstream os;
    os.precision(4);
    os << "the support " << R << " exceeds the side L = " << L << ": mirrors would need mirrors; use h <= "
       << L / K.support << " (h/dx <= " << L / (K.support * P.dx) << " at dx = " << P.dx << "), or more particles";
    fail(os.str());
  }
  const auto sigma = [&](unsigned e) { return (odd_edges & e) ? -1.0 : 1.0; };
  // The cells of the extended cloud: a particle on an edge is its own image there, so its cell is
  // its clipped cell and that cell's mirror image, twice the clipped one; at a corner four times.
  // (In 1D sph::assemble's end particle likewise gets a whole cell from its mirrors.)
  for (std::size_t I = 0; I < P.size(); ++I) {  // (first: a mirror takes its source's whole cell)
    if (P.edge[I] & (left | right)) C.V[I] *= 2;
    if (P.edge[I] & (bottom | top)) C.V[I] *= 2;
  }
  for (std::size_t I = 0; I < P.size(); ++I) {
    // The images across x = 0 and x = L (or none: ix = 0), and across y = 0 and y = L.
    struct Image { double v, s; bool used; };
    const double x = P.x[I], y = P.y[I];
    const Image ix[3] = {{x, 1, true}, {-x, sigma(left), x > 0 && x < R}, {2 * L - x, sigma(right), x < L && L - x < R}};
    const Image iy[3] = {{y, 1, true}, {-y, sigma(bottom), y > 0 && y < R}, {2 * L - y, sigma(top), y < L && L - y < R}};
    for (const Image& a : ix)
      for (const Image& b : iy) {
        if (!a.used || !b.used || (&a == ix && &b == iy)) continue;  // (the particle itself)
        C.x.push_back(a.v);
        C.y.push_back(b.v);
        C.V.push_back(double(C.V[I]));  // (a copy: push_back may move the vector)
        C.source.push_back(Index(I));
        C.sign.push_back(a.s * b.s);
      }
  }
  C.near = neighbours(C.x, C.y, C.rows, R);
  return C;
}

Sparse fold(const Cloud& C, Sparse D) {
  Sparse F;
  F.first.reserve(D.rows() + 1);
  F.col.reserve(D.col.size());  // (at most D's entries: a mirror's merge into its source only removes)
  F.c.reserve(D.col.size());
  F.first.push_back(0);
  F.b = D.b;
  std::vector<std::pair<Index, double>> row;
  for (std::size_t I = 0; I < D.rows(); ++I) {
    row.clear();
    for (std::size_t k = D.first[I]; k < D.first[I + 1]; ++k) {
      const Index J = D.col[k];
      if (J < C.rows) {
        row.push_back({J, D.c[k]});
        continue;
      }
      const double s = C.sign[J - C.rows];  // u_mirror = σ u_source + (1 − σ) g
      row.push_back({C.source[J - C.rows], s * D.c[k]});
      F.b[I] += (1 - s) * D.c[k];
    }
    std::stable_sort(row.begin(), row.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (std::size_t k = 0; k < row.size(); ++k) {
      if (k > 0 && row[k].first == F.col.back()) F.c.back() += row[k].second;
      else {
        F.col.push_back(row[k].first);
        F.c.push_back(row[k].second);
      }
    }
    F.first.push_back(F.col.size());
  }
  return F;
}

}  // namespace plane
