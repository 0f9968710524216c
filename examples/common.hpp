// examples/common.hpp — what every example program shares, kept out of the core module:
// command-line flags with named errors and --help, and CSV output that never leaves a
// half-written file (it is written to a temporary file and renamed when complete).
//
// Flags accept `--flag value` and `--flag=value`. A bad flag prints one line naming the flag
// and what it accepts, and the program exits with status 2 without writing anything.
#pragma once
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <functional>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#include "sph.hpp"

namespace ex {

// Thrown to end a program with an exit status after its message is printed; main() catches
// it, so destructors run and no temporary file is left behind.
struct Exit {
  int status;
};

inline std::string fmt(double v, int digits = 17) {  // 17 digits: reads back to the same double
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

class Cli {
 public:
  Cli(std::string program, std::string usage) : program_(std::move(program)), usage_(std::move(usage)) {}

  void flag(const std::string& name, bool& v, const std::string& help) {
    add(name, "", help, "", [&v](const std::string&) { v = true; return true; }, false);
  }
  void integer(const std::string& name, long& v, long lo, long hi, const std::string& help) {
    const std::string accepts = "an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
    add(name, "N", help, std::to_string(v), [&v, lo, hi](const std::string& s) {
      char* end = nullptr;
      errno = 0;
      const long x = std::strtol(s.c_str(), &end, 10);
      if (s.empty() || *end || errno || x < lo || x > hi) return false;
      v = x;
      return true;
    }, true, accepts);
  }
  // A real number in [lo, hi]; lo_open / hi_open exclude that end.
  void real(const std::string& name, double& v, double lo, double hi, const std::string& help,
            bool lo_open = false, bool hi_open = false) {
    const std::string accepts = "a number in " + std::string(lo_open ? "(" : "[") + fmt(lo, 6) + ", " + fmt(hi, 6) +
                                (hi_open ? ")" : "]");
    add(name, "X", help, fmt(v, 6), [&v, lo, hi, lo_open, hi_open](const std::string& s) {
      double x;
      if (!to_real(s, x) || x < lo || x > hi || (lo_open && x == lo) || (hi_open && x == hi)) return false;
      v = x;
      return true;
    }, true, accepts);
  }
  void reals(const std::string& name, std::vector<double>& v, double lo, double hi, const std::string& help,
             bool lo_open = false) {
    const std::string accepts = "a comma-separated list of numbers in " + std::string(lo_open ? "(" : "[") +
                                fmt(lo, 6) + ", " + fmt(hi, 6) + "]";
    std::string def;
    for (double x : v) def += (def.empty() ? "" : ",") + fmt(x, 6);
    add(name, "LIST", help, def, [&v, lo, hi, lo_open](const std::string& s) {
      std::vector<double> out;
      std::stringstream ss(s);
      std::string item;
      while (std::getline(ss, item, ',')) {
        double x;
        if (!to_real(item, x) || x < lo || x > hi || (lo_open && x == lo)) return false;
        out.push_back(x);
      }
      if (out.empty() || s.back() == ',') return false;
      v = out;
      return true;
    }, true, accepts);
  }
  void choice(const std::string& name, std::string& v, const std::vector<std::string>& allowed,
              const std::string& help) {
    std::string accepts;
    for (const auto& a : allowed) accepts += (accepts.empty() ? "" : "|") + a;
    add(name, "WORD", help, v, [&v, allowed](const std::string& s) {
      for (const auto& a : allowed)
        if (s == a) return v = s, true;
      return false;
    }, true, "one of " + accepts);
  }
  void text(const std::string& name, std::string& v, const std::string& meta, const std::string& help,
            const std::string& alias = "") {
    add(name, meta, help, v, [&v](const std::string& s) { return !s.empty() && (v = s, true); }, true,
        "a non-empty " + meta, alias);
  }

  // Parses argv; prints help and throws Exit{0} on --help, prints the error and throws Exit{2}.
  void parse(int argc, char** argv) {
    for (int i = 1; i < argc; ++i) {
      std::string a = argv[i], value;
      if (a == "-h" || a == "--help") {
        help();
        throw Exit{0};
      }
      bool has_value = false;
      if (const auto eq = a.find('='); a.rfind("--", 0) == 0 && eq != std::string::npos)
        value = a.substr(eq + 1), a = a.substr(0, eq), has_value = true;
      const Opt* o = find(a);
      if (!o) error("unknown flag '" + a + "' (see --help)");
      if (!o->takes_value) {
        if (has_value) error(o->name + " takes no value");
        o->set("");
        continue;
      }
      if (!has_value) {
        if (i + 1 >= argc) error(o->name + " needs a value: " + o->accepts);
        value = argv[++i];
      }
      if (!o->set(value)) error(o->name + " expects " + o->accepts + ", got '" + value + "'");
    }
  }
  [[noreturn]] void error(const std::string& what) const {
    std::cerr << program_ << ": " << what << "\n";
    throw Exit{2};
  }

 private:
  struct Opt {
    std::string name, alias, meta, help, def, accepts;
    std::function<bool(const std::string&)> set;
    bool takes_value;
  };
  std::string program_, usage_;
  std::vector<Opt> opts_;

  static bool to_real(const std::string& s, double& x) {
    char* end = nullptr;
    errno = 0;
    x = std::strtod(s.c_str(), &end);
    return !s.empty() && !*end && !errno && std::isfinite(x);
  }
  void add(const std::string& name, const std::string& meta, const std::string& help, const std::string& def,
           std::function<bool(const std::string&)> set, bool takes_value, const std::string& accepts = "",
           const std::string& alias = "") {
    opts_.push_back({name, alias, meta, help, def, accepts, std::move(set), takes_value});
  }
  const Opt* find(const std::string& a) const {
    for (const auto& o : opts_)
      if (a == o.name || (!o.alias.empty() && a == o.alias)) return &o;
    return nullptr;
  }
  void help() const {
    std::cout << usage_ << "\nOptions:\n";
    for (const auto& o : opts_) {
      std::string left = "  " + (o.alias.empty() ? "" : o.alias + ", ") + o.name + (o.meta.empty() ? "" : " " + o.meta);
      if (left.size() < 28) left.resize(28, ' ');
      else left += "\n" + std::string(28, ' ');
      std::cout << left << o.help;
      if (!o.def.empty()) std::cout << " (default " << o.def << ")";
      std::cout << "\n";
    }
    std::cout << "  -h, --help                show this help and exit\n";
  }
};

// A CSV destination: "-" is standard output; any other path is written to "<path>.tmp.<pid>"
// and renamed onto <path> by commit(). Destroyed without commit (an error, a blow-up) or
// interrupted by a signal (SIGINT, SIGTERM, a crash), it removes the temporary file: no
// half-written CSV remains.
class Output {
 public:
  explicit Output(const std::string& path) : path_(path) {
    if (path_ == "-") return;
    make_parent(path_);
    tmp_ = path_ + ".tmp." + std::to_string(::getpid());
    file_ = std::fopen(tmp_.c_str(), "w");
    if (!file_) throw std::runtime_error("cannot write the output file '" + path_ + "': " + std::strerror(errno));
    for (slot_ = 0; slot_ < slots && pending(slot_)[0]; ++slot_) {}
    if (slot_ < slots) std::snprintf(pending(slot_), 4096, "%s", tmp_.c_str());
    for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGSEGV, SIGABRT, SIGFPE, SIGBUS}) std::signal(sig, on_signal);
  }
  Output(const Output&) = delete;
  Output& operator=(const Output&) = delete;
  ~Output() {
    if (file_) std::fclose(file_), std::remove(tmp_.c_str());
    if (!tmp_.empty() && slot_ < slots) pending(slot_)[0] = 0;
  }
  void line(const std::string& s) { std::fputs((s + "\n").c_str(), file_ ? file_ : stdout); }
  void row(const std::vector<double>& values, const std::string& prefix = "") {
    std::string s = prefix;
    for (std::size_t i = 0; i < values.size(); ++i) s += (i || !prefix.empty() ? "," : "") + fmt(values[i]);
    line(s);
  }
  // Where the closing summary goes: standard output, or standard error when the CSV does.
  std::FILE* report() const { return path_ == "-" ? stderr : stdout; }
  // Finishes the file and moves it into place; returns the path written ("-" for stdout).
  std::string commit() {
    if (!file_) return std::fflush(stdout), path_;
    const bool ok = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!ok || std::rename(tmp_.c_str(), path_.c_str()) != 0) {
      const int err = errno;
      std::remove(tmp_.c_str());
      throw std::runtime_error("cannot write the output file '" + path_ + "': " + std::strerror(err));
    }
    return path_;
  }

 private:
  std::string path_, tmp_;
  std::FILE* file_ = nullptr;
  static constexpr std::size_t slots = 4;  // files a program may have open at once
  std::size_t slot_ = slots;

  static char* pending(std::size_t k) {  // the temporary files a signal must remove
    static char buf[slots][4096];
    return buf[k];
  }
  static void on_signal(int sig) {  // remove the temporary files, then die of the same signal
    for (std::size_t k = 0; k < slots; ++k)
      if (pending(k)[0]) ::unlink(pending(k));
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
  static void make_parent(const std::string& p) {
    const auto slash = p.rfind('/');
    if (slash == std::string::npos || slash == 0) return;
    const std::string dir = p.substr(0, slash);
    make_parent(dir);
    ::mkdir(dir.c_str(), 0777);  // exists already: fine; cannot: fopen reports it
  }
};

// The paper's virtual points (Figs. 2–3, convergence): K more particles beyond each end,
// continuing the end spacing, where u is known (only then is this possible); the operator op
// is built on the extended layout and read back at the original particles x.
template <class U, class Op>
std::vector<double> at_virtual(const std::vector<double>& x, double h, std::size_t K, U u, Op op) {
  const sph::Particles P(sph::with_virtual(x, K), h);
  std::vector<double> uv;
  for (double xj : P.x) uv.push_back(u(xj));
  const std::vector<double> all = sph::apply(op(P), uv);
  return std::vector<double>(all.begin() + long(K), all.begin() + long(K + x.size()));
}

// Figs. 2–3: one CSV row per particle, `x,exact,<one column per estimate>`, then a table of
// each estimate's largest |error| at the two end particles and in the interior (all others),
// also relative to max |exact|, printed to out.report(). Returns the CSV's path.
struct Estimate {
  std::string column, name;   // CSV column, name in the table
  const std::vector<double>* values;
};
inline std::string write_at_particles(Output& out, const std::vector<double>& x, const std::vector<double>& exact,
                                      const std::vector<Estimate>& estimates) {
  std::string header = "x,exact";
  for (const auto& e : estimates) header += "," + e.column;
  out.line(header);
  struct Err { double ends = 0, interior = 0; };
  std::vector<Err> err(estimates.size());
  double scale = 0;
  const std::size_t N = x.size();
  for (std::size_t I = 0; I < N; ++I) {
    scale = std::max(scale, std::abs(exact[I]));
    std::vector<double> row = {x[I], exact[I]};
    for (std::size_t m = 0; m < estimates.size(); ++m) {
      const double v = (*estimates[m].values)[I];
      row.push_back(v);
      double& e = (I == 0 || I == N - 1) ? err[m].ends : err[m].interior;
      e = std::max(e, std::abs(v - exact[I]));
    }
    out.row(row);
  }
  const std::string path = out.commit();
  std::FILE* r = out.report();
  std::fprintf(r, "(ends: the particles at x = %.6g and x = %.6g; relative: divided by max|exact| = %.6g)\n", x.front(),
               x.back(), scale);
  std::fprintf(r, "%-20s %12s %12s %12s %12s\n", "method", "ends", "ends rel", "interior", "interior rel");
  for (std::size_t m = 0; m < estimates.size(); ++m)
    std::fprintf(r, "%-20s %12.4g %12.4g %12.4g %12.4g\n", estimates[m].name.c_str(), err[m].ends, err[m].ends / scale,
                 err[m].interior, err[m].interior / scale);
  return path;
}

// main()'s frame: runs body, turns Exit and library errors into exit statuses. A library error
// whose remedy is another smoothing length says which flag sets it (h_flag).
inline int run(const char* program, const std::function<void()>& body, const std::string& h_flag = "--h-ratio") {
  try {
    body();
    return 0;
  } catch (const Exit& e) {
    return e.status;
  } catch (const std::exception& e) {
    std::string what = e.what();
    if (what.find("larger h") != std::string::npos || what.find("use h <=") != std::string::npos)
      what += " (h is set by " + h_flag + ")";
    std::cerr << program << ": " << what << "\n";
    return 2;
  }
}

}  // namespace ex
