// plate_plain — Fig. 5 on the square in one plain file, on sph.hpp and plane.hpp alone: heat
// conduction in the plate [0, L]², L = 0.1, κ = k/(ρc) = 1, initially at T = 0; (a) T = 1 on all
// four edges, (b) T = 1 on three edges and the edge x = L insulated. The corrected Laplacian
// (MSPH in 2D) on the particles and their mirrors, forward Euler, against the exact product of
// two rod solutions. Read it top to bottom; examples/figures/plate_heat.cpp is the same run with
// flags, safety and more methods, and tests/test_plain_programs.cpp checks that the two agree.
//
// Build and run:   make && ./examples/plate_plain      (writes out/plate_plain.csv; -o FILE to choose)
// Writes CSV:      case,t,x,y,T,T_exact   (one row per case, output time and particle)
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "examples/operators/plane.hpp"
#include "sph.hpp"

// 1. The scene and the discretisation (plate_heat's defaults).
const double kappa = 1, L = 0.1, T_hot = 1;   // diffusivity [m²/s], side [m], the hot edges' T
const std::size_t n = 41;                     // particles a side, both ends included
const double h_ratio = 1.5, dt_factor = 0.5;  // h/Δx; Δt as a fraction of the stable step
const std::vector<double> times = {1e-4, 5e-4, 1e-3, 2e-3, 5e-3};  // output times [s]
const double pi = 3.14159265358979323846;

// 2. The exact solution. θ = 1 − T/T_hot is 1 at t = 0 and 0 on a hot edge, and so is the
//    product of two rods' θ₁: T/T_hot = 1 − θ₁(x)θ₁(y), with for a rod of length ℓ hot at both ends
//    θ₁ = Σ_{m odd} 4/(mπ) sin(mπx/ℓ) e^{−(mπ/ℓ)² κt}   (200 terms: enough for t ≥ 1e-4 s).
//    The insulated edge x = L is the middle of a rod of length 2L: ℓ = 2L in x for (b).
double theta(double x, double t, double ell) {
  double sum = 0;
  const double a = pi * pi / (ell * ell) * kappa * t;
  for (int m = 1; m < 400; m += 2) sum += 4 / (m * pi) * std::sin(m * pi * x / ell) * std::exp(-a * m * m);
  return sum;
}
double T_exact(bool insulated, double x, double y, double t) {
  return T_hot * (1 - theta(x, t, insulated ? 2 * L : L) * theta(y, t, L));
}

// 3. κ∇²T on the particles and their mirrors: T odd about T_hot across a hot edge, even across
//    the insulated one (the corners imaged twice, the signs multiplied). Ṫ = K T + b T_hot, with
//    the rows of the particles on hot edges zero: their T stays T_hot.
struct Plate {
  plane::Plate P;
  plane::Sparse K;
  std::vector<bool> held;
};
Plate plate(bool insulated) {
  Plate S{plane::make_plate(L, n, plane::Layout{}), {}, {}};
  const unsigned odd = plane::left | plane::bottom | plane::top | (insulated ? 0u : unsigned(plane::right));
  const plane::Cloud C = plane::with_mirrors(S.P, h_ratio * S.P.dx, sph::cubic, odd);
  S.K = plane::fold(C, plane::corrected_lap(C));
  S.K.scale(kappa);
  for (std::size_t I = 0; I < S.P.size(); ++I) {
    S.held.push_back((S.P.edge[I] & odd) != 0);
    if (!S.held[I]) continue;
    for (std::size_t k = S.K.first[I]; k < S.K.first[I + 1]; ++k) S.K.c[k] = 0;
    S.K.b[I] = 0;
  }
  return S;
}

// 4. The stable step of forward Euler: Δt ≤ 2/ρ, ρ the spectral radius of K with zero data and
//    zero held values, by power iteration (|λ|² from two products a step, averaged over the
//    second half of 500).
double stable_step(const Plate& S) {
  const std::size_t N = S.P.size();
  sph::Vec u(N), y(N), z(N);
  for (std::size_t I = 0; I < N; ++I) u[I] = std::sin(1.0 + 12.9898 * double(I));
  const auto A = [&](sph::Vec w, sph::Vec& out) {
    for (std::size_t I = 0; I < N; ++I)
      if (S.held[I]) w[I] = 0;
    S.K.apply(w, out, 0);
  };
  double log_growth = 0;
  for (int k = 0; k < 500; ++k) {
    double nu = 0, nz = 0;
    for (double v : u) nu += v * v;
    A(u, y);
    A(y, z);
    for (double v : z) nz += v * v;
    if (k >= 250) log_growth += 0.5 * std::log(nz / nu);
    const double scale = 1 / std::sqrt(nz);
    for (std::size_t I = 0; I < N; ++I) u[I] = z[I] * scale;
  }
  return 2 / std::exp(log_growth / (2 * 250));
}

int write_failed(const std::string& path) {
  std::fprintf(stderr, "plate_plain: cannot write '%s' (not new, nor a regular file of yours with one name; or '%s.tmp' "
               "is there) or the summary (plate_heat -o writes the rest)\n", path.c_str(), path.c_str());
  return 2;
}
// The CSV's file: a new one, or a regular file of yours with one name (never a device, a fifo or
// one of two hard links); asked before the work too, so that a bad -o fails at once.
bool replaceable(const std::string& path) {
  std::error_code e;
  std::FILE* old = std::filesystem::is_regular_file(path, e) ? std::fopen(path.c_str(), "r+") : nullptr;
  return old ? std::fclose(old) == 0 && std::filesystem::hard_link_count(path, e) == 1 : !std::filesystem::exists(path, e);
}

int main(int argc, char** argv) {
  std::string path = "out/plate_plain.csv";  // -o FILE (a name, not a flag)
  const std::string a1 = argc > 1 ? argv[1] : "";
  if (argc == 3 && a1 == "-o" && argv[2][0] && argv[2][0] != '-')
    path = argv[2];
  else if (argc != 1) {
    const bool help = a1 == "-h" || a1 == "--help";
    std::fprintf(help ? stdout : stderr, "%splate_plain [-o FILE]: Fig. 5 on the square, CSV to FILE "
                 "(default out/plate_plain.csv); plate_heat has the flags\n", help ? "" : ("bad argument '" + a1 + "'; usage: ").c_str());
    return help ? 0 : 2;
  }
  if (!replaceable(path) || std::filesystem::exists(path + ".tmp")) return write_failed(path);
  std::string csv = "case,t,x,y,T,T_exact\n", summary;
  for (const bool insulated : {false, true}) {
    const char* name = insulated ? "insulated" : "all-hot";
    const Plate S = plate(insulated);
    const std::size_t N = S.P.size();
    const double dt_stable = stable_step(S), dt = dt_factor * dt_stable;

    // 5. March Ṫ = K T + b T_hot by forward Euler from T = 0 (the hot edges at T_hot); the last
    //    step before each output time is shortened to land on it.
    sph::Vec T(N, 0), T_dot(N);
    for (std::size_t I = 0; I < N; ++I)
      if (S.held[I]) T[I] = T_hot;
    double t = 0;
    std::size_t steps = 0;
    char line[200], row[200];
    std::snprintf(line, sizeof line, "  %s: dt = %.4g s = %g x the stable step 2/rho = %.4g s; ", name, dt, dt_factor, dt_stable);
    std::snprintf(row, sizeof row, "    %12s %16s\n", "t [s]", "max |T - T_exact|");
    std::string table = row;
    for (double t_out : times) {
      while (t < t_out) {
        const bool last = t_out - t <= dt * (1 + 1e-9);
        const double step = last ? t_out - t : dt;
        S.K.apply(T, T_dot, T_hot);
        for (std::size_t I = 0; I < N; ++I) T[I] += step * T_dot[I];
        t = last ? t_out : t + step;
        ++steps;
      }
      // 6. The field against the exact solution.
      double max_error = 0;
      for (std::size_t I = 0; I < N; ++I) {
        const double Te = T_exact(insulated, S.P.x[I], S.P.y[I], t);
        max_error = std::max(max_error, std::abs(T[I] - Te));
        std::snprintf(row, sizeof row, "%s,%.17g,%.17g,%.17g,%.17g,%.17g\n", name, t, S.P.x[I], S.P.y[I], T[I], Te);
        csv += row;
      }
      std::snprintf(row, sizeof row, "    %12g %16.4e\n", t, max_error);
      table += row;
    }
    summary += line + std::to_string(steps) + " steps\n" + table;
  }

  // 7. How far it is from the exact answer (plate_heat --case both prints the same numbers).
  std::printf("Fig. 5 on the plate: %zu x %zu particles, h = %g dx, cubic kernel, corrected Laplacian, mirror edges, euler\n%s",
              n, n, h_ratio, summary.c_str());
  // 8. The CSV, whole to a new temporary, then moved into place; a new file or a regular one of yours.
  std::error_code e;  // (a missing directory is made; a failure shows at the fopen)
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), e);
  const std::string tmp = path + ".tmp";
  std::FILE* f = replaceable(path) ? std::fopen(tmp.c_str(), "wx") : nullptr;  // (x: never another file of that name)
  const bool opened = f != nullptr, written = opened && std::fputs(csv.c_str(), f) >= 0;
  const bool closed = !opened || std::fclose(f) == 0;
  if (!written || !closed || std::fflush(stdout) != 0 || std::rename(tmp.c_str(), path.c_str()) != 0) {
    if (opened) std::remove(tmp.c_str());
    return write_failed(path);
  }
  std::printf("wrote %s\n", path.c_str());
}
