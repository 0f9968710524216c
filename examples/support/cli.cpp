// cli.cpp — the command line (cli.hpp): flags, main()'s frame.
#include "cli.hpp"

#include <algorithm>
#include <cerrno>
#include <cfloat>
#include <fcntl.h>
#include <unistd.h>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <new>
#include <sstream>
#include <stdexcept>

namespace ex {

namespace {

std::vector<std::string>& defined() {  // the flags every Cli of the program defines
  static std::vector<std::string> v;
  return v;
}

// Read as a double: exact to 2^53, beyond the range of every integer flag.
bool to_integer(const std::string& s, long& x) {
  double d;
  if (!Cli::to_real(s, d) || d != std::floor(d) || std::abs(d) > 9e18) return false;
  x = long(d);
  return true;
}

bool in_range(double x, double lo, double hi, bool lo_open, bool hi_open) {
  return x >= lo && x <= hi && !(lo_open && x == lo) && !(hi_open && x == hi);
}

std::string interval(double lo, double hi, bool lo_open, bool hi_open) {  // "[0, 0.5)"
  return (lo_open ? "(" : "[") + fmt(lo, 10) + ", " + fmt(hi, 10) + (hi_open ? ")" : "]");
}

// A flag's setter: read(s, x) parses and checks the value; v takes it only if it passes.
template <class T, class Read>
std::function<bool(const std::string&)> setter(T& v, Read read) {
  return [&v, read](const std::string& s) {
    T x;
    if (!read(s, x)) return false;
    v = x;
    return true;
  };
}

}  // namespace

void Cli::flag(const std::string& name, bool& v, const std::string& help) {
  add({name, "", "", help, "", "", [&v](const std::string&) { return v = true; }, false});
}

void Cli::integer(const std::string& name, long& v, long lo, long hi, const std::string& help) {
  add({name, "", "N", help, std::to_string(v), "an integer from " + std::to_string(lo) + " to " + std::to_string(hi),
       setter(v, [=](const std::string& s, long& x) { return to_integer(s, x) && x >= lo && x <= hi; }), true});
}

void Cli::real(const std::string& name, double& v, double lo, double hi, const std::string& help,
               bool lo_open, bool hi_open) {
  add({name, "", "X", help, fmt(v, 6), "a number in " + interval(lo, hi, lo_open, hi_open),
       setter(v, [=](const std::string& s, double& x) { return to_real(s, x) && in_range(x, lo, hi, lo_open, hi_open); }),
       true});
}

void Cli::reals(const std::string& name, std::vector<double>& v, double lo, double hi,
                const std::string& help, bool lo_open, bool hi_open) {
  std::string def;
  for (double x : v) def += (def.empty() ? "" : ",") + fmt(x, 6);
  const auto read = [=](const std::string& s, std::vector<double>& out) {
    std::vector<std::string> items;
    if (!list_items(s, items)) return false;
    for (const std::string& item : items) {
      double x;
      if (!to_real(item, x) || !in_range(x, lo, hi, lo_open, hi_open)) return false;
      if (std::find(out.begin(), out.end(), x) == out.end()) out.push_back(x);  // 1 and 1.0: once
    }
    return true;
  };
  add({name, "", "LIST", help, def, "a comma-separated list of numbers in " + interval(lo, hi, lo_open, hi_open),
       setter(v, read), true});
}

void Cli::choice(const std::string& name, std::string& v, const std::vector<std::string>& allowed,
                 const std::string& help) {
  std::string words;
  for (const auto& a : allowed) words += (words.empty() ? "" : "|") + a;
  add({name, "", "WORD", help, v, "one of " + words, setter(v, [allowed](const std::string& s, std::string& x) {
         x = s;
         return std::find(allowed.begin(), allowed.end(), s) != allowed.end();
       }), true});
}

void Cli::text(const std::string& name, std::string& v, const std::string& meta,
               const std::string& help, const std::string& alias) {
  // (a value that starts with - is a flag whose value was forgotten, "--field --n 51"; "-" is
  // standard output, and a file named -x is written ./-x)
  add({name, alias, meta, help, v, "a non-empty " + meta + " (not starting with -; write ./-x for a file named -x)",
       setter(v, [](const std::string& s, std::string& x) {
         x = s;
         return !s.empty() && (s == "-" || s[0] != '-');
       }), true});
}

void Cli::parse(int argc, char** argv) {
  std::vector<std::pair<const Opt*, std::string>> seen;  // each flag once: which of two would count is a guess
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
    for (const auto& [opt, spelled] : seen)
      if (opt == o) error(o->name + " given twice" + (spelled == a ? "" : " (as " + spelled + " and " + a + ")") + ": give it once");
    seen.push_back({o, a});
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

bool Cli::to_real(const std::string& s, double& x) {
  // Only the characters of a decimal number: what strtod then reads whole is one (no hex, no
  // inf or nan, no spaces).
  if (s.empty() || s.find_first_not_of("+-.0123456789eE") != std::string::npos) return false;
  char* end = nullptr;
  errno = 0;
  x = std::strtod(s.c_str(), &end);
  // (an underflow, ERANGE with a subnormal or zero result, is still the number written, rounded;
  // an overflow is not finite)
  return !*end && (!errno || (errno == ERANGE && std::abs(x) <= DBL_MIN)) && std::isfinite(x);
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

void Cli::add(Opt o) {
  defined().push_back(o.name);
  opts_.push_back(std::move(o));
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
    // What it accepts (a choice's words, a number's range; not a file's rule), then the default.
    const std::string accepts = o.accepts.rfind("a non-empty", 0) == 0 ? "" : o.accepts;
    if (!accepts.empty() || !o.def.empty())
      std::cout << " (" << accepts << (accepts.empty() || o.def.empty() ? "" : "; ") << (o.def.empty() ? "" : "default " + o.def) << ")";
    std::cout << "\n";
  }
  std::cout << "  -h, --help                show this help and exit\n";
}

bool given(int argc, char** argv, const std::string& flag) {
  for (int i = 1; i < argc; ++i)
    if (argv[i] == flag || std::strncmp(argv[i], (flag + "=").c_str(), flag.size() + 1) == 0) return true;
  return false;
}

void refuse_unread(const Cli& cli, int argc, char** argv, const std::string& method,
                   const std::vector<std::string>& flags, const std::string& why) {
  for (const std::string& flag : flags)
    if (given(argc, argv, flag))
      cli.error(flag + " does not apply to --method " + method + " (" + why + "): drop it");
}

namespace {
// A library error whose remedy is another h, or more particles: the flags that set them here.
std::string flag_hint(const std::string& what, const std::string& h_flag) {
  if (what.find("(h is set by ") != std::string::npos) return "";
  std::string hint;
  if ((what.find("larger h") != std::string::npos || what.find("use h <=") != std::string::npos) && !h_flag.empty() &&
      Cli::defines(h_flag))
    hint = "h is set by " + h_flag;
  if (what.find("more particles") != std::string::npos)
    for (const char* n : {"--n", "--n0"})
      if (Cli::defines(n)) {
        hint += (hint.empty() ? "" : ", ") + std::string("the particles by ") + n;
        break;
      }
  return hint.empty() ? "" : " (" + hint + ")";
}
}  // namespace

int run(const char* program, const std::function<void()>& body, const std::string& h_flag) {
  // Standard input, output and error kept open (on /dev/null where the caller closed one), so that
  // no file the program opens takes their numbers and receives what is meant for them.
  for (int fd = 0; fd <= 2; ++fd)
    if (::fcntl(fd, F_GETFD) < 0 && errno == EBADF) {
      ::open("/dev/null", fd == 0 ? O_RDONLY : O_WRONLY);
      if (fd == 1) Output::stdout_closed = true;
    }
  Output::defer();  // every output moved into place at the end, together, or none (below)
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
    what += flag_hint(what, h_flag);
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
  if (status != 0) {
    Output::discard();  // a failed run replaces nothing
    return status;
  }
  try {
    Output::finish();
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    status = 2;
  }
  return status;
}

}  // namespace ex
