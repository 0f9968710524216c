// examples/common.hpp — what every example program shares, kept out of the core module:
// command-line flags with named errors and --help, and CSV output that never leaves a
// half-written file and never harms what it replaces (class Output). The work estimate a program checks before computing is in work.hpp.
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
#include <atomic>
#include <exception>
#include <functional>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <fcntl.h>
#include <linux/fs.h>
#include <sys/ioctl.h>
#include <new>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#include "methods.hpp"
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
  // An integer in [lo, hi], written as one ("1000000") or as a real that is exactly one
  // ("1e6", "2.0e3"); "3.7" and values out of range are refused.
  void integer(const std::string& name, long& v, long lo, long hi, const std::string& help) {
    const std::string accepts = "an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
    add(name, "N", help, std::to_string(v), [&v, lo, hi](const std::string& s) {
      long x;
      if (!to_integer(s, x) || x < lo || x > hi) return false;
      v = x;
      return true;
    }, true, accepts);
  }
  static bool to_integer(const std::string& s, long& x) {
    if (!decimal(s)) return false;  // the one number rule (to_real's): no spaces, no hex
    char* end = nullptr;
    errno = 0;
    const long i = std::strtol(s.c_str(), &end, 10);
    if (!*end) return errno == 0 && (x = i, true);
    if (s.find_first_not_of("+-0123456789.eE") != std::string::npos) return false;  // no hex, inf, nan
    double d;
    if (!to_real(s, d) || d != std::floor(d) || std::abs(d) > 9e18) return false;
    x = long(d);
    return true;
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
  void choice(const std::string& name, std::string& v, const std::vector<std::string>& allowed,
              const std::string& help) {
    std::string accepts;
    for (const auto& a : allowed) accepts += (accepts.empty() ? "" : "|") + a;
    add(name, "WORD", help, v, [&v, allowed](const std::string& s) {
      for (const auto& a : allowed)
        if (s == a) return v = s, true;
      return false;
    }, true, "one of " + accepts);
    opts_.back().choices = accepts;  // --help lists them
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
  // Whether any Cli of this program defines the flag (run() names only flags that exist).
  static bool defines(const std::string& name) {
    return std::find(defined().begin(), defined().end(), name) != defined().end();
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
    std::string choices;  // choice(): "a|b|c"
  };
  std::string program_, usage_;
  std::vector<Opt> opts_;

 public:
  // One rule for every number of every flag: decimal, [+-]digits[.digits][e[+-]digits], no
  // spaces, no hex (strtod alone would take "0x1.8p0" and " 1.5"), finite.
  static bool decimal(const std::string& s) {
    std::size_t i = 0, digits = 0;
    const auto run = [&] { std::size_t k = 0; while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i, ++k; return k; };
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    digits += run();
    if (i < s.size() && s[i] == '.') ++i, digits += run();
    if (digits == 0) return false;
    if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
      ++i;
      if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
      if (run() == 0) return false;
    }
    return i == s.size();
  }
  static bool to_real(const std::string& s, double& x) {
    if (!decimal(s)) return false;
    char* end = nullptr;
    errno = 0;
    x = std::strtod(s.c_str(), &end);
    return !*end && !errno && std::isfinite(x);
  }
  // A comma-separated list: no empty item (a trailing comma is a mistake), each item once, in
  // the order given (a repeated value would run twice and be counted twice).
  static bool list_items(const std::string& s, std::vector<std::string>& items) {
    items.clear();
    if (s.empty() || s.back() == ',') return false;
    std::stringstream ss(s);
    for (std::string item; std::getline(ss, item, ',');) {
      if (item.empty()) return false;
      if (std::find(items.begin(), items.end(), item) == items.end()) items.push_back(item);
    }
    return !items.empty();
  }

 private:
  void add(const std::string& name, const std::string& meta, const std::string& help, const std::string& def,
           std::function<bool(const std::string&)> set, bool takes_value, const std::string& accepts = "",
           const std::string& alias = "") {
    opts_.push_back({name, alias, meta, help, def, accepts, std::move(set), takes_value, ""});
    defined().push_back(name);
  }
  static std::vector<std::string>& defined() {
    static std::vector<std::string> v;
    return v;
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
      if (!o.choices.empty()) std::cout << " (one of " << o.choices << (o.def.empty() ? "" : "; default " + o.def) << ")";
      else if (!o.def.empty()) std::cout << " (default " << o.def << ")";
      std::cout << "\n";
    }
    std::cout << "  -h, --help                show this help and exit\n";
  }
};

// A CSV destination that never harms what it replaces:
//
//   ex::Output out(path, "-o");   // path as the user gave it; the flag only names it in messages
//   out.line("x,u"); out.row({x, u});
//   const std::string written = out.commit();
//
// The constructor resolves path (symbolic links are followed to their final target) and
// decides by what it finds there:
//   * a regular file, or nothing yet: the CSV goes to a temporary "<target>.tmp.<pid>.<k>"
//     in the target's own directory (k counts the Outputs of the process: each has its own
//     name), and commit() flushes, syncs and renames it onto the resolved target. Until then
//     the old file is untouched, and readers never see half a file. A symbolic link to a file
//     stays a link, its target gets the new content; the new file keeps the permission bits of
//     the file it replaces.
//   * "-" (or a path that is the file standard output already writes, as /dev/stdout with
//     stdout redirected to a file or a pipe): standard output, written directly; report() is
//     then standard error, so the summary does not mix into the CSV.
//   * anything else that exists (a character or block device such as /dev/null or a terminal,
//     a fifo, a socket): written through, never replaced: no temporary, no rename; commit()
//     flushes and checks for errors.
//   * a directory, or a path ending in '/': refused ("-o 'x/' is a directory; give a file name").
// The output is opened (its temporary created) in the constructor, so an unwritable path fails
// in the first milliseconds, before any computing: construct the Output before the work.
//
// Directories. Missing parent directories are created by the constructor (the temporary needs
// them, and that is when a bad path should fail). The Output remembers which directories it
// created and removes them again, deepest first and only while empty, when it is destroyed
// without commit() or the process dies of a signal: a failed run leaves the file system as it
// found it. After commit() they stay.
//
// One file, one Output. A second live Output whose resolved target is the same file as another
// one's (the same device and inode, or for a new file the same directory, by identity, and
// name) is refused with a std::runtime_error naming both spellings:
// "--field './out/a.csv' and -o 'out/a.csv' are the same file". Standard output too is written
// by one Output at most ("--field - and -o - both write standard output"): two CSVs in one
// stream could not be read back apart, so refusing is the honest answer. Character devices
// (/dev/null, a terminal) may be shared: nothing is lost there.
//
// Errors. Every write is checked; a failed write or commit throws std::runtime_error
// ("cannot write standard output: No space left on device", "cannot write the output file
// 'x.csv': ..."), which run() turns into exit status 2.
//
// Signals. The first Output installs (sigaction) a handler for SIGINT, SIGTERM, SIGHUP,
// SIGQUIT, SIGPIPE, SIGXFSZ, SIGXCPU, SIGALRM, SIGUSR1, SIGUSR2 and the crash signals SIGSEGV,
// SIGABRT, SIGFPE, SIGBUS, SIGILL, SIGSYS. It removes the temporary and the created directories
// of every live Output (fixed static buffers, unlink() and rmdir() only: async-signal-safe),
// puts back the action that was there before and raises the signal again, so the process
// still dies of it (or, if another handler was installed before, that one runs: a test
// framework's crash report). A signal the parent set to be ignored (nohup's SIGHUP) stays
// ignored. SIGKILL cannot be caught: after kill -9 a "*.tmp.<pid>.<k>" file may remain.
class Output {
 public:
  explicit Output(const std::string& path, const std::string& flag = "-o") : path_(path), flag_(flag) {
    try {
      open();
    } catch (...) {
      abandon();
      throw;
    }
  }
  Output(const Output&) = delete;
  Output& operator=(const Output&) = delete;
  ~Output() { abandon(); }

  // One line (a newline is added); throws std::runtime_error if it cannot be written.
  void line(const std::string& s) {
    if (!file_ || committed_) throw std::logic_error("ex::Output: write to '" + path_ + "' after commit()");
    if (std::fwrite(s.data(), 1, s.size(), file_) != s.size() || std::fputc('\n', file_) == EOF) fail(errno);
  }
  void row(const std::vector<double>& values, const std::string& prefix = "") {
    std::string s = prefix;
    for (std::size_t i = 0; i < values.size(); ++i) s += (i || !prefix.empty() ? "," : "") + fmt(values[i]);
    line(s);
  }
  // Where the closing summary goes: standard output, or standard error when the CSV goes to
  // standard output.
  std::FILE* report() const { return mode_ == Mode::standard_output ? stderr : stdout; }
  // Finishes the file and moves it into place; returns the path as given, or "-" when the CSV
  // went to standard output (also when spelled /dev/stdout). Throws std::runtime_error when
  // anything written is lost.
  std::string commit() {
    if (committed_) return mode_ == Mode::standard_output ? "-" : path_;
    if (!file_) throw std::logic_error("ex::Output: commit() of '" + path_ + "' after a failed commit()");
    errno = 0;
    if (std::fflush(file_) != 0 || std::ferror(file_)) fail(errno ? errno : EIO);
    if (mode_ == Mode::standard_output) return committed_ = true, "-";
    if (mode_ == Mode::standard_error) return committed_ = true, path_;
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
      s.tmp[0] = 0, s.ncut = 0;  // renamed: nothing to remove any more, the directories stay
      tmp_.clear(), created_.clear();
    }
    committed_ = true;
    return path_;
  }

  const std::string& path() const { return path_; }           // as given
  const std::string& target() const { return target_; }       // resolved ("" for stdout)
  const std::string& temporary() const { return tmp_; }       // "" when written through
  bool direct() const { return mode_ != Mode::temporary; }    // no temporary, no rename
  bool is_stdout() const { return mode_ == Mode::standard_output; }
  // Whether this and o write the same file (see the class comment).
  bool same_target(const Output& o) const {
    if (mode_ == Mode::standard_output || o.mode_ == Mode::standard_output) return mode_ == o.mode_;
    if (chr_ || o.chr_) return false;
    if (key_.has_ino && o.key_.has_ino && key_.dev == o.key_.dev && key_.ino == o.key_.ino) return true;
    return key_.has_dir && o.key_.has_dir && key_.dir_dev == o.key_.dir_dev && key_.dir_ino == o.key_.dir_ino &&
           key_.name == o.key_.name;
  }
  // The directories this Output created and will remove unless committed, shallowest first.
  const std::vector<std::string>& created_directories() const { return created_; }

 private:
  enum class Mode { temporary, direct, standard_output, standard_error };
  struct Key {
    bool has_ino = false, has_dir = false;
    dev_t dev = 0, dir_dev = 0;
    ino_t ino = 0, dir_ino = 0;
    std::string name;
  };
  // What a signal handler must remove, in memory it may touch: one slot per live Output.
  static constexpr std::size_t max_slots = 32, path_max = 4096, max_levels = 128;
  struct Slot {
    volatile std::sig_atomic_t used;
    char tmp[path_max];                 // the temporary ("" when none)
    char dirs[path_max];                // the deepest directory path this Output may have created
    std::size_t cut[max_levels];        // lengths of the prefixes of dirs it created
    volatile std::sig_atomic_t ncut;
  };
  static Slot* slots() {
    static Slot s[max_slots];
    return s;
  }
  static std::vector<Output*>& live() {
    static std::vector<Output*> v;
    return v;
  }
  static constexpr int signals[] = {SIGINT,  SIGTERM, SIGHUP,  SIGQUIT, SIGPIPE, SIGXFSZ, SIGXCPU, SIGALRM,
                                    SIGUSR1, SIGUSR2, SIGSEGV, SIGABRT, SIGFPE,  SIGBUS,  SIGILL,  SIGSYS};
  static constexpr std::size_t nsignals = sizeof signals / sizeof signals[0];
  static struct sigaction* previous() {
    static struct sigaction p[nsignals];
    return p;
  }

  std::string path_, flag_, target_, tmp_;
  std::FILE* file_ = nullptr;
  Mode mode_ = Mode::temporary;
  bool committed_ = false, registered_ = false, chr_ = false;
  Key key_;
  std::size_t slot_ = max_slots;
  std::vector<std::string> created_;

  std::string quoted() const { return (flag_.empty() ? "" : flag_ + " ") + "'" + path_ + "'"; }
  [[noreturn]] void fail(int err) const {
    if (mode_ == Mode::standard_output)
      throw std::runtime_error(std::string("cannot write standard output: ") + std::strerror(err));
    if (mode_ == Mode::standard_error)
      throw std::runtime_error(std::string("cannot write standard error: ") + std::strerror(err));
    throw std::runtime_error("cannot write the output file '" + path_ + "': " + std::strerror(err));
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error("cannot write the output file '" + path_ + "': " + why);
  }
  [[noreturn]] void is_directory() const {
    throw std::runtime_error((flag_.empty() ? "" : flag_ + " ") + "'" + path_ + "' is a directory; give a file name");
  }

  void open() {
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
      exists = true, chr_ = S_ISCHR(st.st_mode);
      key_.has_ino = true, key_.dev = st.st_dev, key_.ino = st.st_ino;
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
    key_.has_dir = true, key_.dir_dev = ds.st_dev, key_.dir_ino = ds.st_ino, key_.name = name;
    enlist();
    create_temporary(exists, bits);
  }
  void use_standard(Mode m) {
    mode_ = m;
    file_ = m == Mode::standard_output ? stdout : stderr;
    enlist();
  }
  static bool same_file(int fd, const struct stat& st) {
    struct stat fs;
    return ::fstat(fd, &fs) == 0 && fs.st_dev == st.st_dev && fs.st_ino == st.st_ino;
  }
  // Follows symbolic links at the last component to a name that is not one: the real path of
  // what a link points to, or, for a dangling link, the name it would create.
  std::string follow(std::string p) const {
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
  // Refuses a second Output of the same file; then this one is live.
  void enlist() {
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
  static std::size_t take_slot() {
    for (std::size_t k = 0; k < max_slots; ++k) {
      Slot& s = slots()[k];
      if (s.used) continue;
      s.tmp[0] = 0, s.dirs[0] = 0, s.ncut = 0;
      s.used = 1;
      return k;
    }
    throw std::runtime_error("more than " + std::to_string(max_slots) + " output files open at once");
  }
  // mkdir -p of dir, recording (before each mkdir, for a signal) what it creates.
  void make_directories(const std::string& dir) {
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
  void create_temporary(bool exists, mode_t bits) {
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
  // Everything undone that commit() did not keep; safe to call twice.
  void abandon() {
    if (file_ && file_ != stdout && file_ != stderr) std::fclose(file_);
    file_ = nullptr;
    if (slot_ < max_slots) {
      Slot& s = slots()[slot_];
      s.used = 0;
      s.tmp[0] = 0, s.ncut = 0;
      slot_ = max_slots;
    }
    if (!tmp_.empty()) ::unlink(tmp_.c_str());
    tmp_.clear();
    for (auto d = created_.rbegin(); d != created_.rend(); ++d) ::rmdir(d->c_str());
    created_.clear();
    if (registered_) live().erase(std::find(live().begin(), live().end(), this));
    registered_ = false;
  }

  static void install_handlers() {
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
 public:
  // What the signal handler does, callable for a test: unlink every live temporary, then rmdir
  // the directories created for them, deepest first. Async-signal-safe. Every temporary goes
  // before any directory (one output's new directory may hold another's temporary), and the
  // directories are tried twice (two outputs' new directories may nest: d1/d2 and d1/d3, where
  // d1 empties only once the other's d1/d3 is gone). Truncating a path at its cuts is what
  // rmdir's each prefix; on the second pass the path is its shortest prefix already.
  static void remove_all_temporaries() {
    for (std::size_t k = 0; k < max_slots; ++k) {
      Slot& s = slots()[k];
      if (s.used && s.tmp[0]) ::unlink(s.tmp), s.tmp[0] = 0;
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

 private:
  static void on_signal(int sig) {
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
};

// The flags shared by every program that builds an estimate: the kernel, and where the
// particles sit (--graded, or --jitter J --seed S; uniform by default).
struct EstimateFlags {
  std::string kernel = "cubic";
  bool graded = false;
  double jitter = 0;
  long seed = 1;
  void add(Cli& cli, bool with_layout = true) {
    std::vector<std::string> names;
    for (const sph::Kernel* K : sph::kernels()) names.push_back(K->name);
    cli.choice("--kernel", kernel, names, "smoothing kernel: cubic = Eq. 4's spline (support 2h), quintic (3h), wendland_c2 (2h)");
    if (!with_layout) return;
    cli.flag("--graded", graded, "finer spacing near both ends (the paper's remedy, beta = 0.5); not with --jitter");
    cli.real("--jitter", jitter, 0, 0.5, "move each interior particle by up to +-X mean spacings; not with --graded", false, true);
    cli.integer("--seed", seed, 0, 2147483647, "seed of --jitter (the same seed gives the same layout)");
  }
  // After cli.parse(): the chosen kernel and layout; refuses --graded with --jitter.
  const sph::Kernel& K() const { return sph::kernel_named(kernel); }
  methods::Layout layout(const Cli& cli) const {
    if (graded && jitter > 0) cli.error("--graded and --jitter cannot be combined (choose one layout)");
    methods::Layout L;
    L.graded = graded, L.jitter = jitter, L.seed = unsigned(seed);
    return L;
  }
};

// (tradeoff, fronts: --layouts)
// A layout of --layouts by its name: uniform, graded, or jitterJ with 0 < J < 0.5.
struct NamedLayout {
  std::string name;
  methods::Layout layout;
};
inline std::vector<NamedLayout> layouts(const Cli& cli, const std::string& list, unsigned seed) {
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


// For a work estimate made before any operator is built: the neighbours of the widest row
// (sph::neighbour_operator's band width, which every operator on the layout shares) of n
// particles placed by layout, h = h_ratio × the mean spacing, kernel K. Counted on the layout
// itself, at up to 100001 particles: h scales with the spacing, so beyond that the count no
// longer grows with n. Costs O(n log n) for n ≤ 100001, nothing above.
// The same for particles already placed: counted on all of them.
inline std::size_t band_width(const sph::Particles& P) {
  std::size_t width = 1;
  for (std::size_t I = 0; I < P.size(); ++I) {
    const auto [a, b] = P.near(P.x[I]);
    width = std::max(width, b - a);
  }
  return width;
}
inline std::size_t band_width(const methods::Layout& layout, std::size_t n, double h_ratio, const sph::Kernel& K) {
  const sph::Vec x = layout.on(0, 1, std::min<std::size_t>(n, 100001));
  return band_width(sph::Particles(x, h_ratio * sph::mean_spacing(x), K));
}
// The bytes of a banded operator of rows × width coefficients (8 B each, plus the row's first
// index), as sph::Operator stores it.
inline double operator_bytes(double rows, double width) { return rows * (width * 8 + 8); }

// The paper's virtual points (Figs. 2–3, convergence): K more particles beyond each end,
// continuing the end spacing, where u is known (only then is this possible); the operator op
// is built on the extended layout and read back at the original particles x.
template <class U, class Op>
std::vector<double> at_virtual(const std::vector<double>& x, double h, const sph::Kernel& kernel, std::size_t K, U u,
                               Op op) {
  const sph::Particles P(sph::with_virtual(x, K), h, kernel);
  std::vector<double> uv;
  for (double xj : P.x) uv.push_back(u(xj));
  const std::vector<double> all = op(P).apply(uv);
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

// The independent rows of a sweep on every core: methods::parallel_for (examples/methods.hpp,
// where sbp's blocks use it too).
using methods::parallel_for;
using methods::worker_threads;

// Whether argv names the flag (as `--flag value` or `--flag=value`): a program whose flags
// depend on each other (a mode, --quick) checks what was given.
inline bool given(int argc, char** argv, const std::string& flag) {
  for (int i = 1; i < argc; ++i)
    if (argv[i] == flag || std::strncmp(argv[i], (flag + "=").c_str(), flag.size() + 1) == 0) return true;
  return false;
}

// main()'s frame: runs body, turns Exit and errors into exit statuses (an error: its message,
// status 2). A library error whose remedy is another smoothing length names the flag that sets
// h in this program (h_flag: "--h-ratio", "--h", "--h-ratios"), if the program defines it.
// Standard output is flushed at the end and a failed flush (summary lines written to a full
// disk, a closed pipe) is status 2 with a message, never a silent success.
inline int run(const char* program, const std::function<void()>& body, const std::string& h_flag = "--h-ratio") {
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
