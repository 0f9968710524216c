// examples/support/common.cpp — the bodies of examples/support/common.hpp's command line (Cli), safe output
// (Output) and program frame (run), in the header's order; the header says what each does and
// guarantees, this file how. Compiled once; every program and the tests link it.
#include "common.hpp"

#include <fcntl.h>
#include <linux/fs.h>
#include <new>
#include <sys/ioctl.h>
#include <unistd.h>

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

Output::Output(const std::string& path, const std::string& flag) : path_(path), flag_(flag) {
  try {
    open();
  } catch (...) {
    abandon();
    throw;
  }
}

void Output::line(const std::string& s) {
  if (!file_ || committed_) throw std::logic_error("ex::Output: write to '" + path_ + "' after commit()");
  if (std::fwrite(s.data(), 1, s.size(), file_) != s.size() || std::fputc('\n', file_) == EOF) fail(errno);
}

void Output::row(const std::vector<double>& values, const std::string& prefix) {
  std::string s = prefix;
  for (std::size_t i = 0; i < values.size(); ++i) s += (i || !prefix.empty() ? "," : "") + fmt(values[i]);
  line(s);
}

std::string Output::commit() {
  if (committed_) return mode_ == Mode::standard_output ? "-" : path_;
  if (!file_) throw std::logic_error("ex::Output: commit() of '" + path_ + "' after a failed commit()");
  errno = 0;
  if (std::fflush(file_) != 0 || std::ferror(file_)) fail(errno ? errno : EIO);
  if (mode_ == Mode::standard_output) {
    committed_ = true;
    return "-";
  }
  if (mode_ == Mode::standard_error) {
    committed_ = true;
    return path_;
  }
  if (mode_ == Mode::temporary && ::fsync(::fileno(file_)) != 0 && errno != EINVAL && errno != EROFS &&
      errno != ENOTSUP)
    fail(errno);
  const bool closed = std::fclose(file_) == 0;
  const int err = errno;
  file_ = nullptr;
  if (!closed) fail(err);
  if (mode_ == Mode::temporary) {
    if (std::rename(tmp_.c_str(), target_.c_str()) != 0) fail(errno);
    Slot& s = slots()[slot_];
    // renamed: nothing to remove any more, the directories stay
    s.tmp[0] = 0;
    s.ncut = 0;
    tmp_.clear();
    created_.clear();
  }
  committed_ = true;
  return path_;
}

bool Output::same_target(const Output& o) const {
  if (mode_ == Mode::standard_output || o.mode_ == Mode::standard_output) return mode_ == o.mode_;
  if (chr_ || o.chr_) return false;
  if (key_.has_ino && o.key_.has_ino && key_.dev == o.key_.dev && key_.ino == o.key_.ino) return true;
  return key_.has_dir && o.key_.has_dir && key_.dir_dev == o.key_.dir_dev && key_.dir_ino == o.key_.dir_ino &&
         key_.name == o.key_.name;
}

Output::Slot* Output::slots() {
  static Slot s[max_slots];
  return s;
}

std::vector<Output*>& Output::live() {
  static std::vector<Output*> v;
  return v;
}

struct sigaction* Output::previous() {
  static struct sigaction p[nsignals];
  return p;
}

void Output::fail(int err) const {
  if (mode_ == Mode::standard_output)
    throw std::runtime_error(std::string("cannot write standard output: ") + std::strerror(err));
  if (mode_ == Mode::standard_error)
    throw std::runtime_error(std::string("cannot write standard error: ") + std::strerror(err));
  throw std::runtime_error("cannot write the output file '" + path_ + "': " + std::strerror(err));
}

void Output::fail(const std::string& why) const {
  throw std::runtime_error("cannot write the output file '" + path_ + "': " + why);
}

void Output::is_directory() const {
  throw std::runtime_error((flag_.empty() ? "" : flag_ + " ") + "'" + path_ + "' is a directory; give a file name");
}

void Output::open() {
  install_handlers();
  if (path_ == "-") return use_standard(Mode::standard_output);
  if (path_.empty()) fail(std::string("empty file name"));
  if (path_.back() == '/') is_directory();
  const std::string p = follow(path_);
  if (p.back() == '/') is_directory();
  const auto slash = p.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : p.substr(0, slash);
  const std::string name = slash == std::string::npos ? p : p.substr(slash + 1);
  if (name == "." || name == "..") is_directory();
  struct stat st;
  mode_t bits = 0;
  bool exists = false;
  if (::stat(p.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) is_directory();
    exists = true;
    chr_ = S_ISCHR(st.st_mode);
    key_.has_ino = true;
    key_.dev = st.st_dev;
    key_.ino = st.st_ino;
    if (!chr_ && same_file(1, st)) return use_standard(Mode::standard_output);
    if (!chr_ && same_file(2, st)) return use_standard(Mode::standard_error);
    if (!S_ISREG(st.st_mode)) {  // a device, a fifo, a socket: written through, never replaced
      mode_ = Mode::direct;
      target_ = p;
      enlist();
      // A fifo is opened without blocking: with no reader, opening it would wait for one
      // forever before any work; it fails at once instead (ENXIO, said as such below).
      const bool fifo = S_ISFIFO(st.st_mode);
      const int fd = ::open(p.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC | (fifo ? O_NONBLOCK : 0));
      if (fd < 0 && fifo && errno == ENXIO)
        fail(std::string("it is a fifo that no process reads (start its reader first)"));
      if (fd < 0) fail(errno);
      if (fifo) ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);  // then written as any file
      if (!(file_ = ::fdopen(fd, "w"))) {
        const int err = errno;
        ::close(fd);
        fail(err);
      }
      return;
    }
    bits = st.st_mode & 07777;
    // An immutable or append-only file (chattr +i, +a) cannot be replaced: the rename at the
    // end would fail after all the work. Its inode flags say so now (Linux; elsewhere, or on
    // a file system without flags, the rename stays the check).
    const int probe = ::open(p.c_str(), O_RDONLY | O_NOCTTY | O_CLOEXEC | O_NONBLOCK);
    int flags = 0;
    if (probe >= 0) {
      if (::ioctl(probe, FS_IOC_GETFLAGS, &flags) != 0) flags = 0;
      ::close(probe);
    }
    if (flags & (FS_IMMUTABLE_FL | FS_APPEND_FL))
      fail(std::string("it is ") + (flags & FS_IMMUTABLE_FL ? "immutable (chattr +i)" : "append-only (chattr +a)") +
           " and cannot be replaced; choose another file or clear the flag");
  } else if (errno != ENOENT) {
    fail(errno);
  }
  slot_ = take_slot();
  if (!exists) make_directories(dir);
  char* real = ::realpath(dir.c_str(), nullptr);
  if (!real) fail(errno);
  target_ = std::string(real) + (std::strcmp(real, "/") == 0 ? "" : "/") + name;
  std::free(real);
  struct stat ds;
  if (::stat(dir.c_str(), &ds) != 0) fail(errno);
  key_.has_dir = true;
  key_.dir_dev = ds.st_dev;
  key_.dir_ino = ds.st_ino;
  key_.name = name;
  enlist();
  create_temporary(exists, bits);
}

void Output::use_standard(Mode m) {
  mode_ = m;
  file_ = m == Mode::standard_output ? stdout : stderr;
  enlist();
}

bool Output::same_file(int fd, const struct stat& st) {
  struct stat fs;
  return ::fstat(fd, &fs) == 0 && fs.st_dev == st.st_dev && fs.st_ino == st.st_ino;
}

std::string Output::follow(std::string p) const {
  for (int hops = 0;; ++hops) {
    struct stat ls, st;
    if (::lstat(p.c_str(), &ls) != 0 || !S_ISLNK(ls.st_mode)) return p;
    if (::stat(p.c_str(), &st) == 0) {  // resolves: its real path (a /proc/self/fd/1 pipe has none: p)
      char* real = ::realpath(p.c_str(), nullptr);
      if (!real) return p;
      const std::string r = real;
      std::free(real);
      return r;
    }
    if (hops == 40) fail(std::strerror(ELOOP));
    std::vector<char> buf(path_max);
    const ssize_t n = ::readlink(p.c_str(), buf.data(), buf.size());
    if (n <= 0 || std::size_t(n) >= buf.size()) fail(n < 0 ? std::strerror(errno) : "unreadable symbolic link");
    std::string t(buf.data(), std::size_t(n));
    if (t[0] != '/') {
      const auto slash = p.rfind('/');
      if (slash != std::string::npos) t = p.substr(0, slash + 1) + t;
    }
    p = t;
  }
}

void Output::enlist() {
  for (const Output* o : live()) {
    if (!same_target(*o)) continue;
    if (mode_ == Mode::standard_output)
      throw std::runtime_error((flag_.empty() ? "'" + path_ + "'" : flag_ + " " + path_) + " and " +
                               (o->flag_.empty() ? "'" + o->path_ + "'" : o->flag_ + " " + o->path_) +
                               " both write standard output");
    throw std::runtime_error(quoted() + " and " + o->quoted() + " are the same file");
  }
  live().push_back(this);
  registered_ = true;
}

std::size_t Output::take_slot() {
  for (std::size_t k = 0; k < max_slots; ++k) {
    Slot& s = slots()[k];
    if (s.used) continue;
    s.tmp[0] = 0;
    s.dirs[0] = 0;
    s.ncut = 0;
    s.used = 1;
    return k;
  }
  throw std::runtime_error("more than " + std::to_string(max_slots) + " output files open at once");
}

void Output::make_directories(const std::string& dir) {
  Slot& s = slots()[slot_];
  if (dir.size() >= path_max) fail(std::strerror(ENAMETOOLONG));
  std::snprintf(s.dirs, path_max, "%s", dir.c_str());
  std::size_t pos = dir[0] == '/' ? 1 : 0;
  while (pos < dir.size()) {
    std::size_t end = dir.find('/', pos);
    if (end == std::string::npos) end = dir.size();
    const std::string part = dir.substr(pos, end - pos), prefix = dir.substr(0, end);
    pos = end + 1;
    if (part.empty() || part == ".") continue;
    struct stat st;
    if (::stat(prefix.c_str(), &st) == 0) {
      if (!S_ISDIR(st.st_mode)) fail("'" + prefix + "' is not a directory");
      continue;
    }
    if (errno != ENOENT) fail("'" + prefix + "': " + std::strerror(errno));
    if (std::size_t(s.ncut) >= max_levels) fail(std::strerror(ENAMETOOLONG));
    s.cut[s.ncut] = end;
    s.ncut = s.ncut + 1;
    if (::mkdir(prefix.c_str(), 0777) == 0) {
      created_.push_back(prefix);
      continue;
    }
    const int err = errno;
    s.ncut = s.ncut - 1;
    if (err != EEXIST || ::stat(prefix.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
      fail("cannot create the directory '" + prefix + "': " + std::strerror(err));
  }
}

void Output::create_temporary(bool exists, mode_t bits) {
  static unsigned long counter = 0;  // per process: every Output has its own temporary
  Slot& s = slots()[slot_];
  int fd = -1;
  while (fd < 0) {
    tmp_ = target_ + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
    if (tmp_.size() >= path_max) fail(std::strerror(ENAMETOOLONG));
    std::snprintf(s.tmp, path_max, "%s", tmp_.c_str());  // before it exists: a signal removes it
    fd = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) {
      const int err = errno;
      s.tmp[0] = 0;
      tmp_.clear();
      if (err != EEXIST)
        fail(std::string(std::strerror(err)) + " (a temporary file is written next to it, then renamed)");
    }
  }
  if (exists) (void)::fchmod(fd, bits);  // the replacement keeps the permissions of the file it replaces
  if (!(file_ = ::fdopen(fd, "w"))) {
    const int err = errno;
    ::close(fd);
    fail(err);
  }
}

void Output::abandon() {
  if (file_ && file_ != stdout && file_ != stderr) std::fclose(file_);
  file_ = nullptr;
  if (slot_ < max_slots) {
    Slot& s = slots()[slot_];
    s.used = 0;
    s.tmp[0] = 0;
    s.ncut = 0;
    slot_ = max_slots;
  }
  if (!tmp_.empty()) ::unlink(tmp_.c_str());
  tmp_.clear();
  for (auto d = created_.rbegin(); d != created_.rend(); ++d) ::rmdir(d->c_str());
  created_.clear();
  if (registered_) live().erase(std::find(live().begin(), live().end(), this));
  registered_ = false;
}

void Output::install_handlers() {
  static bool installed = false;
  if (installed) return;
  installed = true;
  for (std::size_t i = 0; i < nsignals; ++i) {
    struct sigaction old {};
    if (::sigaction(signals[i], nullptr, &old) != 0) continue;
    previous()[i] = old;
    if (!(old.sa_flags & SA_SIGINFO) && old.sa_handler == SIG_IGN) continue;  // nohup: stays ignored
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigfillset(&sa.sa_mask);  // one cleanup at a time
    ::sigaction(signals[i], &sa, nullptr);
  }
}

void Output::remove_all_temporaries() {
  for (std::size_t k = 0; k < max_slots; ++k) {
    Slot& s = slots()[k];
    if (s.used && s.tmp[0]) {
      ::unlink(s.tmp);
      s.tmp[0] = 0;
    }
  }
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t k = 0; k < max_slots; ++k) {
      Slot& s = slots()[k];
      if (!s.used) continue;
      for (std::size_t i = std::size_t(s.ncut); i-- > 0;) {
        s.dirs[s.cut[i]] = 0;
        ::rmdir(s.dirs);
      }
    }
  for (std::size_t k = 0; k < max_slots; ++k) slots()[k].ncut = 0;
}

void Output::on_signal(int sig) {
  const int saved = errno;
  remove_all_temporaries();
  for (std::size_t i = 0; i < nsignals; ++i)
    if (signals[i] == sig) ::sigaction(sig, &previous()[i], nullptr);
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, sig);
  ::sigprocmask(SIG_UNBLOCK, &set, nullptr);
  ::raise(sig);  // dies of it now (or the previous handler runs)
  errno = saved;
}

std::vector<NamedLayout> layouts(const Cli& cli, const std::string& list, unsigned seed) {
  std::vector<NamedLayout> out;
  std::vector<std::string> names;
  if (!Cli::list_items(list, names))
    cli.error("--layouts expects a comma-separated list without empty items, got '" + list + "'");
  for (const std::string& s : names) {
    NamedLayout L{s, {}};
    L.layout.seed = seed;
    double J = 0;
    if (s == "graded") L.layout.graded = true;
    else if (s.rfind("jitter", 0) == 0) {
      if (!Cli::to_real(s.substr(6), J) || !(J > 0 && J < 0.5))  // the one number rule: no hex, no spaces
        cli.error("--layouts: '" + s + "' is not a layout: jitterJ needs 0 < J < 0.5 (e.g. jitter0.2)");
      L.layout.jitter = J;
    } else if (s != "uniform") {
      cli.error("--layouts expects a comma-separated list of uniform, graded, jitterJ (0 < J < 0.5), got '" + s + "'");
    }
    out.push_back(L);
  }
  if (out.empty()) cli.error("--layouts needs at least one layout");
  return out;
}

std::size_t band_width(const sph::Particles& P) {
  std::size_t width = 1;
  for (std::size_t I = 0; I < P.size(); ++I) {
    const auto [a, b] = P.near(P.x[I]);
    width = std::max(width, b - a);
  }
  return width;
}

std::size_t band_width(const methods::Layout& layout, std::size_t n, double h_ratio, const sph::Kernel& K) {
  const sph::Vec x = layout.on(0, 1, std::min<std::size_t>(n, 100001));
  return band_width(sph::Particles(x, h_ratio * sph::mean_spacing(x), K));
}

std::string write_at_particles(Output& out, const std::vector<double>& x,
                               const std::vector<double>& exact,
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
      const double d = std::abs(v - exact[I]);
      e = std::isnan(d) || std::isnan(e) ? NAN : std::max(e, d);  // a nan column stays nan
    }
    out.row(row);
  }
  const std::string path = out.commit();
  std::FILE* r = out.report();
  std::fprintf(r, "(ends: the particles at x = %.6g and x = %.6g; relative: divided by max|exact| = %.6g%s)\n",
               x.front(), x.back(), scale, scale > 0 ? "" : ", so none");
  std::fprintf(r, "%-20s %12s %12s %12s %12s\n", "method", "ends", "ends rel", "interior", "interior rel");
  const auto rel = [scale](double e) { return scale > 0 ? fmt(e / scale, 4) : std::string("-"); };
  for (std::size_t m = 0; m < estimates.size(); ++m)
    std::fprintf(r, "%-20s %12.4g %12s %12.4g %12s\n", estimates[m].name.c_str(), err[m].ends, rel(err[m].ends).c_str(),
                 err[m].interior, rel(err[m].interior).c_str());
  return path;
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
