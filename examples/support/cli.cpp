// cli.cpp — the command line (cli.hpp): flags, the layouts of --layouts, main()'s frame.
#include "cli.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <new>
#include <sstream>
#include <stdexcept>

namespace ex {

void Cli::flag(const std::string& name, bool& v, const std::string& help) {
  add(name, "", help, "", [&v](const std::string&) { v = true; return true; }, false);
}

void Cli::integer(const std::string& name, long& v, long lo, long hi, const std::string& help) {
  const std::string accepts = "an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
  add(name, "N", help, std::to_string(v), [&v, lo, hi](const std::string& s) {
    long x;
    if (!to_integer(s, x) || x < lo || x > hi) return false;
    v = x;
    return true;
  }, true, accepts);
}

bool Cli::to_integer(const std::string& s, long& x) {
  if (!decimal(s)) return false;  // the one number rule (to_real's): no spaces, no hex
  char* end = nullptr;
  errno = 0;
  const long i = std::strtol(s.c_str(), &end, 10);
  if (!*end) {
    if (errno != 0) return false;
    x = i;
    return true;
  }
  if (s.find_first_not_of("+-0123456789.eE") != std::string::npos) return false;  // no hex, inf, nan
  double d;
  if (!to_real(s, d) || d != std::floor(d) || std::abs(d) > 9e18) return false;
  x = long(d);
  return true;
}

void Cli::real(const std::string& name, double& v, double lo, double hi, const std::string& help,
               bool lo_open, bool hi_open) {
  const std::string accepts = "a number in " + std::string(lo_open ? "(" : "[") + fmt(lo, 6) + ", " + fmt(hi, 6) +
                              (hi_open ? ")" : "]");
  add(name, "X", help, fmt(v, 6), [&v, lo, hi, lo_open, hi_open](const std::string& s) {
    double x;
    if (!to_real(s, x) || x < lo || x > hi || (lo_open && x == lo) || (hi_open && x == hi)) return false;
    v = x;
    return true;
  }, true, accepts);
}

void Cli::reals(const std::string& name, std::vector<double>& v, double lo, double hi,
                const std::string& help, bool lo_open) {
  const std::string accepts = "a comma-separated list of numbers in " + std::string(lo_open ? "(" : "[") +
                              fmt(lo, 6) + ", " + fmt(hi, 6) + "]";
  std::string def;
  for (double x : v) def += (def.empty() ? "" : ",") + fmt(x, 6);
  add(name, "LIST", help, def, [&v, lo, hi, lo_open](const std::string& s) {
    std::vector<std::string> items;
    if (!list_items(s, items)) return false;
    std::vector<double> out;
    for (const std::string& item : items) {
      double x;
      if (!to_real(item, x) || x < lo || x > hi || (lo_open && x == lo)) return false;
      if (std::find(out.begin(), out.end(), x) == out.end()) out.push_back(x);  // 1 and 1.0: once
    }
    v = out;
    return true;
  }, true, accepts);
}

void Cli::choice(const std::string& name, std::string& v, const std::vector<std::string>& allowed,
                 const std::string& help) {
  std::string accepts;
  for (const auto& a : allowed) accepts += (accepts.empty() ? "" : "|") + a;
  add(name, "WORD", help, v, [&v, allowed](const std::string& s) {
    for (const auto& a : allowed)
      if (s == a) {
        v = s;
        return true;
      }
    return false;
  }, true, "one of " + accepts);
  opts_.back().choices = accepts;  // --help lists them
}

void Cli::text(const std::string& name, std::string& v, const std::string& meta,
               const std::string& help, const std::string& alias) {
  add(name, meta, help, v, [&v](const std::string& s) {
    if (s.empty()) return false;
    v = s;
    return true;
  }, true, "a non-empty " + meta, alias);
}

void Cli::parse(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i], value;
    if (a == "-h" || a == "--help") {
      help();
      throw Exit{0};
    }
    bool has_value = false;
    if (const auto eq = a.find('='); a.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = a.substr(eq + 1);
      a = a.substr(0, eq);
      has_value = true;
    }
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

bool Cli::defines(const std::string& name) {
  return std::find(defined().begin(), defined().end(), name) != defined().end();
}

void Cli::error(const std::string& what) const {
  std::cerr << program_ << ": " << what << "\n";
  throw Exit{2};
}

bool Cli::decimal(const std::string& s) {
  std::size_t i = 0, digits = 0;
  const auto run = [&] {  // past the digits at i; how many
    std::size_t k = 0;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') {
      ++i;
      ++k;
    }
    return k;
  };
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  digits += run();
  if (i < s.size() && s[i] == '.') {
    ++i;
    digits += run();
  }
  if (digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    if (run() == 0) return false;
  }
  return i == s.size();
}

bool Cli::to_real(const std::string& s, double& x) {
  if (!decimal(s)) return false;
  char* end = nullptr;
  errno = 0;
  x = std::strtod(s.c_str(), &end);
  return !*end && !errno && std::isfinite(x);
}

bool Cli::list_items(const std::string& s, std::vector<std::string>& items) {
  items.clear();
  if (s.empty() || s.back() == ',') return false;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) {
    if (item.empty()) return false;
    if (std::find(items.begin(), items.end(), item) == items.end()) items.push_back(item);
  }
  return !items.empty();
}

void Cli::add(const std::string& name, const std::string& meta, const std::string& help,
              const std::string& def, std::function<bool(const std::string&)> set, bool takes_value,
              const std::string& accepts, const std::string& alias) {
  opts_.push_back({name, alias, meta, help, def, accepts, std::move(set), takes_value, ""});
  defined().push_back(name);
}

std::vector<std::string>& Cli::defined() {
  static std::vector<std::string> v;
  return v;
}

const Cli::Opt* Cli::find(const std::string& a) const {
  for (const auto& o : opts_)
    if (a == o.name || (!o.alias.empty() && a == o.alias)) return &o;
  return nullptr;
}

void Cli::help() const {
  std::cout << usage_ << "\nOptions:\n";
  for (const auto& o : opts_) {
    std::string left = "  " + (o.alias.empty() ? "" : o.alias + ", ") + o.name + (o.meta.empty() ? "" : " " + o.meta);
    if (left.size() < 28) left.resize(28, ' ');
    else left += "\n" + std::string(28, ' ');
    std::cout << left << o.help;
    if (!o.choices.empty()) std::cout << " (one of " << o.choices << (o.def.empty() ? "" : "; default " + o.def) << ")";
    else if (!o.def.empty()) std::cout << " (default " << o.def << ")";
    std::cout << "\n";
  }
  std::cout << "  -h, --help                show this help and exit\n";
}

bool given(int argc, char** argv, const std::string& flag) {
  for (int i = 1; i < argc; ++i)
    if (argv[i] == flag || std::strncmp(argv[i], (flag + "=").c_str(), flag.size() + 1) == 0) return true;
  return false;
}

int run(const char* program, const std::function<void()>& body, const std::string& h_flag) {
  int status = 0;
  try {
    body();
  } catch (const Exit& e) {
    status = e.status;
  } catch (const std::bad_alloc&) {
    std::cerr << program << ": out of memory (std::bad_alloc): the run is too large for this machine\n";
    status = 2;
  } catch (const std::exception& e) {
    std::string what = e.what();
    if ((what.find("larger h") != std::string::npos || what.find("use h <=") != std::string::npos) &&
        what.find("(h is set by ") == std::string::npos && !h_flag.empty() && Cli::defines(h_flag))
      what += " (h is set by " + h_flag + ")";
    std::cerr << program << ": " << what << "\n";
    status = 2;
  }
  errno = 0;
  std::cout.flush();  // through stdout's buffer: the first failed flush sets errno
  int err = errno;
  const bool flushed = std::fflush(stdout) == 0;
  if (!err) err = errno ? errno : EIO;
  if ((!flushed || std::ferror(stdout) || !std::cout) && status == 0) {
    std::cerr << program << ": cannot write standard output: " << std::strerror(err) << "\n";
    status = 2;
  }
  // The summary on standard error (with -o -) lost to a full disk or a closed pipe: a run whose
  // report went nowhere is not a success either (there is nowhere left to say so).
  if ((std::ferror(stderr) || !std::cerr) && status == 0) status = 2;
  return status;
}

}  // namespace ex
