// plate.cpp — the plate's exact solution, its assembled system, its march and its stable step
// (plate.hpp).
#include "plate.hpp"

#include <algorithm>
#include <cmath>

#include "examples/operators/spectral.hpp"
#include "examples/scenes/rod.hpp"
#include "examples/support/dense_eigen.hpp"

namespace plate {

double theta_rod(double x, double t, double ell, double kappa) { return 1 - rod::hot_ends(x, t, ell, kappa); }

double T_exact(const Config& cfg, double x, double y, double t) {
  const double ell_x = cfg.edges == Case::all_hot ? cfg.L : 2 * cfg.L;  // (b): x = L is a rod's middle
  return cfg.T_hot * (1 - theta_rod(x, t, ell_x, cfg.kappa) * theta_rod(y, t, cfg.L, cfg.kappa));
}

// The held edges: all four (a), or all but x = L (b); mirrors odd across them, even across x = L.
System::System(const Config& cfg_) : cfg(cfg_), P(plane::make_plate(cfg_.L, cfg_.n, cfg_.layout)) {
  const unsigned odd = plane::left | plane::bottom | plane::top | (cfg.edges == Case::all_hot ? unsigned(plane::right) : 0u);
  const plane::Cloud C = plane::with_mirrors(P, cfg.h_ratio * P.dx, cfg.kernel, odd);
  neighbours = C.near.J.size();
  K = plane::fold(C, plane::laplacian(C, cfg.method));
  K.scale(cfg.kappa);
  for (std::size_t I = 0; I < P.size(); ++I) {
    if (!(P.edge[I] & odd)) continue;
    held.push_back(plane::Index(I));
    for (std::size_t k = K.first[I]; k < K.first[I + 1]; ++k) K.c[k] = 0;  // Ṫ = 0: T stays T_hot
    K.b[I] = 0;
  }
}

void System::initial(Vec& T) const {
  T.assign(P.size(), 0);
  for (plane::Index I : held) T[I] = cfg.T_hot;
}

void System::linear(const Vec& in, Vec& out) const {
  thread_local Vec T;
  T = in;
  for (plane::Index I : held) T[I] = 0;  // the prescribed values carry no unknown
  K.apply(T, out, 0);
}

namespace {

Profile profile(const System& S, const Vec& T, double t, bool keep_fields) {
  Profile p{t, {}, {}, 0, 0};
  for (std::size_t I = 0; I < T.size(); ++I) {
    const double Te = T_exact(S.cfg, S.P.x[I], S.P.y[I], t), e = std::abs(T[I] - Te);
    if (!(e <= p.max_error)) {  // a NaN is the largest
      p.max_error = e;
      p.worst = I;
    }
    if (keep_fields) p.T_exact.push_back(Te);
  }
  if (keep_fields) p.T = T;
  return p;
}

bool grown(const Vec& T, double limit) {
  bool g = false;
  for (double v : T) g |= !(std::abs(v) <= limit);  // NaN counts as grown
  return g;
}

}  // namespace

Result run(const System& S, double dt_stable_, bool keep_fields, const std::function<void(std::size_t)>& on_step) {
  const Config& cfg = S.cfg;
  sph::OneField F;
  F.F = [&S](double, const Vec& T, Vec& T_dot) { S.rate(T, T_dot); };  // held rows are zero: no fix needed
  Result R;
  R.dt_stable = dt_stable_;
  R.dt = cfg.dt_factor * dt_stable_;
  Vec T, T_prev;
  S.initial(T);
  Vec times = cfg.times;
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  const double limit = cfg.blowup * std::abs(cfg.T_hot);
  double t = 0;
  for (double t_out : times) {
    while (t < t_out) {
      const bool last = t_out - t <= R.dt * (1 + 1e-9);
      const double dt = last ? t_out - t : R.dt;
      if (last && dt != R.dt) T_prev.clear();  // leapfrog needs equal steps: restart it
      sph::step(cfg.integrator, F, t, dt, T, T_prev);
      t = last ? t_out : t + dt;
      ++R.steps;
      if (on_step) on_step(R.steps);
      if (grown(T, limit)) {
        R.blew_up = true;
        R.blowup_step = R.steps;
        R.blowup_time = t;
        return R;
      }
    }
    R.profiles.push_back(profile(S, T, t, keep_fields));
  }
  return R;
}

double dt_stable(const System& S) {
  return 2 / methods::spectral_radius([&S](const Vec& in, Vec& out) { S.linear(in, out); }, S.P.size());
}
double dt_safe(const System& S) { return 2 / plane::gershgorin_bound(S.K); }

// The unknowns' block of K, densely, and its eigenvalues.
double max_growth_rate(const System& S) {
  std::vector<long> unknown(S.P.size(), -1);
  std::size_t m = 0;
  std::vector<bool> is_held(S.P.size(), false);
  for (plane::Index I : S.held) is_held[I] = true;
  for (std::size_t I = 0; I < S.P.size(); ++I)
    if (!is_held[I]) unknown[I] = long(m++);
  std::vector<double> A(m * m, 0);
  for (std::size_t I = 0; I < S.P.size(); ++I) {
    if (unknown[I] < 0) continue;
    for (std::size_t k = S.K.first[I]; k < S.K.first[I + 1]; ++k)
      if (unknown[S.K.col[k]] >= 0) A[std::size_t(unknown[I]) * m + std::size_t(unknown[S.K.col[k]])] += S.K.c[k];
  }
  return eigen::max_real_part(A, m);
}

namespace {
bool bounded(const System& S, double dt, std::size_t steps) {
  sph::OneField F;
  F.F = [&S](double, const Vec& in, Vec& out) { S.linear(in, out); };
  Vec u(S.P.size()), u_prev;
  for (std::size_t I = 0; I < u.size(); ++I) u[I] = std::sin(1.0 + 12.9898 * double(I));  // no symmetry
  for (plane::Index I : S.held) u[I] = 0;
  double start = 0, end = 0;
  for (double v : u) start += v * v;
  for (std::size_t k = 0; k < steps; ++k) sph::step(S.cfg.integrator, F, 0, dt, u, u_prev);
  for (double v : u) end += v * v;
  return end <= start;  // (a NaN is not bounded)
}
}  // namespace

double measured_limit(const System& S, double guess, std::size_t steps, double tol) {
  double lo = 0.5 * guess, hi = 1.5 * guess;
  if (!bounded(S, lo, steps)) return 0;
  if (bounded(S, hi, steps)) return hi;
  while (hi - lo > tol * lo) {
    const double mid = (lo + hi) / 2;
    (bounded(S, mid, steps) ? lo : hi) = mid;
  }
  return lo;
}

const char* case_name(Case c) { return c == Case::all_hot ? "all-hot" : "insulated"; }

std::string blowup_cause(const Config& cfg) {
  if (cfg.integrator == sph::Integrator::leapfrog)
    return "leapfrog (Richardson's two-step scheme) is unstable for diffusion at any dt; use --integrator euler or heun";
  if (cfg.dt_factor > 1) return "dt above the stability limit 2/rho(kappa*Laplacian); lower --dt-factor below 1";
  if (cfg.dt_factor > 0.99)
    return "dt at the stability limit, which power iteration over-estimates slightly; lower --dt-factor to 0.99 or less";
  if (cfg.method == "pair")  // symmetric negative semi-definite in the particles' volumes: no growth below the limit
    return "growth of the pair Laplacian below its limit: not expected (it is stable on any layout)";
  return "growth below the limit: the operator has eigenvalues with a positive real part (off the lattice the " +
         cfg.method + " Laplacian is not symmetrisable; plate_heat --growth-rate finds them); " +
         (cfg.method == "least_norm" ? "" : "--method least_norm grows far more rarely (finding 10), ") +
         "--method pair is stable on any layout (not consistent off the lattice)";
}

}  // namespace plate
