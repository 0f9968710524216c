// output.cpp — how Output (output.hpp) keeps its promises.
#include "output.hpp"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <linux/fs.h>
#include <stdexcept>
#include <sys/ioctl.h>
#include <unistd.h>

namespace ex {

namespace {

// What a signal handler must remove, in memory it may touch: one slot per live Output that
// writes a temporary.
constexpr std::size_t max_slots = 32, path_max = 4096, max_levels = 128;
struct Slot {
  volatile std::sig_atomic_t used, ncut;  // ncut: how many of cut[] are set
  char tmp[path_max];                     // the temporary ("" when none)
  char dirs[path_max];                    // the deepest directory path this Output may have created
  std::size_t cut[max_levels];            // lengths of the prefixes of dirs it created
};
Slot slots[max_slots];
std::vector<Output*>& live() {  // the Outputs not yet destroyed (enlist refuses two of one file)
  static std::vector<Output*> v;
  return v;
}
constexpr int signals[] = {SIGINT,  SIGTERM, SIGHUP,  SIGQUIT, SIGPIPE, SIGXFSZ, SIGXCPU, SIGALRM,
                           SIGUSR1, SIGUSR2, SIGSEGV, SIGABRT, SIGFPE,  SIGBUS,  SIGILL,  SIGSYS};
constexpr std::size_t nsignals = sizeof signals / sizeof signals[0];
struct sigaction previous[nsignals];  // the actions the handler replaced, put back before it re-raises

// All or nothing (Output::defer): a committed temporary waits here, its signal slot still held, until
// finish() moves every one into place or discard() removes them.
bool deferring = false;
struct Pending {
  std::string tmp, target;
  std::size_t slot;
  std::vector<std::string> created;  // the directories its Output created, shallowest first
  std::string contents;              // written in place (tmp empty): the whole CSV
};
std::vector<Pending>& pending() {
  static std::vector<Pending> v;
  return v;
}

// The inode flags of a file or directory (chattr: FS_IMMUTABLE_FL, FS_APPEND_FL), 0 where unknown.
int inode_flags(const std::string& p) {
  int flags = 0;
  if (const int fd = ::open(p.c_str(), O_RDONLY | O_NOCTTY | O_CLOEXEC | O_NONBLOCK); fd >= 0) {
    if (::ioctl(fd, FS_IOC_GETFLAGS, &flags) != 0) flags = 0;
    ::close(fd);
  }
  return flags;
}

std::string identity(const struct stat& st) { return std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino); }

bool same_file(int fd, const struct stat& st) {
  struct stat fs;
  return ::fstat(fd, &fs) == 0 && fs.st_dev == st.st_dev && fs.st_ino == st.st_ino;
}

std::string real_path(const std::string& p) {  // "" when there is none (errno says why)
  char* r = ::realpath(p.c_str(), nullptr);
  if (!r) return "";
  const std::string s = r;
  std::free(r);
  return s;
}

std::size_t take_slot() {
  for (std::size_t k = 0; k < max_slots; ++k) {
    Slot& s = slots[k];
    if (s.used) continue;
    s.tmp[0] = 0;
    s.dirs[0] = 0;
    s.ncut = 0;
    s.used = 1;
    return k;
  }
  throw std::runtime_error("more than " + std::to_string(max_slots) + " output files open at once");
}

void on_signal(int sig) {
  const int saved = errno;
  Output::remove_all_temporaries();
  for (std::size_t i = 0; i < nsignals; ++i)
    if (signals[i] == sig) ::sigaction(sig, &previous[i], nullptr);
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, sig);
  ::sigprocmask(SIG_UNBLOCK, &set, nullptr);
  ::raise(sig);  // dies of it now (or the previous handler runs)
  errno = saved;
}

void install_handlers() {
  static bool installed = false;
  if (installed) return;
  installed = true;
  for (std::size_t i = 0; i < nsignals; ++i) {
    if (::sigaction(signals[i], nullptr, &previous[i]) != 0) continue;
    const struct sigaction& old = previous[i];
    if (!(old.sa_flags & SA_SIGINFO) && old.sa_handler == SIG_IGN) continue;  // nohup: stays ignored
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigfillset(&sa.sa_mask);  // one cleanup at a time
    ::sigaction(signals[i], &sa, nullptr);
  }
}

}  // namespace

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
  const std::string written = is_stdout() ? "-" : path_;
  if (committed_) return written;
  if (!file_) throw std::logic_error("ex::Output: commit() of '" + path_ + "' after a failed commit()");
  if (mode_ == Mode::in_place) note_in_place();
  errno = 0;
  if (std::fflush(file_) != 0 || std::ferror(file_)) fail(errno ? errno : EIO);
  if (mode_ != Mode::standard_output) {  // a file of its own (a temporary: synced first)
    if (mode_ == Mode::temporary && ::fsync(::fileno(file_)) != 0 && errno != EINVAL && errno != EROFS &&
        errno != ENOTSUP)
      fail(errno);
    const bool closed = std::fclose(file_) == 0;
    const int err = errno;
    file_ = nullptr;
    if (!closed) fail(err);
  }
  if (mode_ == Mode::in_place && deferring) {  // finish() writes it, after every rename
    pending().push_back({"", target_, max_slots, {}, std::string(memory_, memory_size_)});
    std::free(memory_);
    memory_ = nullptr;
  } else if (mode_ == Mode::in_place) {
    write_in_place();
  } else if (mode_ == Mode::temporary && deferring) {  // finish() renames it, with every other one
    pending().push_back({tmp_, target_, slot_, created_, ""});
    slot_ = max_slots;
    tmp_.clear();
    created_.clear();
  } else if (mode_ == Mode::temporary) {
    if (std::rename(tmp_.c_str(), target_.c_str()) != 0) fail(errno);
    slots[slot_].tmp[0] = 0;  // renamed: nothing to remove any more, the directories stay
    slots[slot_].ncut = 0;
    tmp_.clear();
    created_.clear();
  }
  committed_ = true;
  return written;
}

void Output::defer() { deferring = true; }

void Output::finish() {
  deferring = false;
  std::string failed;
  // The renames first: they fail only for a cause found late (the directory changed meanwhile);
  // the writes in place, which cannot be undone, only once every rename has succeeded.
  std::stable_partition(pending().begin(), pending().end(), [](const Pending& p) { return !p.tmp.empty(); });
  for (const Pending& p : pending()) {
    if (p.tmp.empty()) {
      if (const int err = failed.empty() ? write_over(p.target, p.contents.data(), p.contents.size()) : 0)
        failed = "cannot write '" + p.target + "' in place: " + std::strerror(err);
      continue;
    }
    if (failed.empty() && std::rename(p.tmp.c_str(), p.target.c_str()) != 0)
      failed = "cannot move '" + p.tmp + "' onto '" + p.target + "': " + std::strerror(errno);
    if (!failed.empty()) ::unlink(p.tmp.c_str());
    slots[p.slot].tmp[0] = 0;
    slots[p.slot].ncut = 0;
    slots[p.slot].used = 0;
  }
  pending().clear();
  if (!failed.empty()) throw std::runtime_error(failed);
}

void Output::discard() {
  deferring = false;
  for (const Pending& p : pending()) {
    if (p.tmp.empty()) continue;  // in place: nothing written yet
    ::unlink(p.tmp.c_str());
    for (auto d = p.created.rbegin(); d != p.created.rend(); ++d) ::rmdir(d->c_str());
    slots[p.slot].used = 0;  // after the removals: a signal meanwhile repeats them
  }
  pending().clear();
}

bool Output::same_target(const Output& o) const {
  if (is_stdout() || o.is_stdout()) return mode_ == o.mode_;
  if (chr_ || o.chr_) return false;
  return (!id_.empty() && id_ == o.id_) || (!dir_id_.empty() && dir_id_ == o.dir_id_);
}

void Output::fail(int err) const {
  if (mode_ == Mode::standard_output) throw std::runtime_error(std::string("cannot write standard output: ") + std::strerror(err));
  fail(std::strerror(err));
}

void Output::fail(const std::string& why) const {
  throw std::runtime_error("cannot write the output file '" + path_ + "': " + why);
}

void Output::open() {
  install_handlers();
  const auto is_directory = [this] { throw std::runtime_error(quoted() + " is a directory; give a file name"); };
  struct stat st;
  const bool same_streams = ::fstat(2, &st) == 0 && !S_ISCHR(st.st_mode) && same_file(1, st);  // (not a terminal, /dev/null)
  if (path_ == "-") {
    if (stdout_closed) fail("standard output is closed (>&-): the CSV would go nowhere; give -o FILE, or open it");
    if (same_streams)  // (2>&1 into a file or a pipe)
      fail("standard output and standard error are the same file (2>&1): the summary would mix into the CSV; "
           "drop 2>&1, or write the CSV with -o FILE");
    return use_standard(Mode::standard_output);
  }
  if (path_.empty()) fail("empty file name");
  if (path_.back() == '/') is_directory();
  const std::string p = follow(path_);
  if (p.back() == '/') is_directory();
  const auto slash = p.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : p.substr(0, slash);
  const std::string name = slash == std::string::npos ? p : p.substr(slash + 1);
  if (name == "." || name == "..") is_directory();
  const bool exists = ::stat(p.c_str(), &st) == 0;
  if (!exists && errno != ENOENT) fail(errno);
  if (exists) {
    if (S_ISDIR(st.st_mode)) is_directory();
    chr_ = S_ISCHR(st.st_mode);
    id_ = identity(st);
    if (!chr_ && same_file(2, st))  // (2> FILE): the warnings and the summary would go into the CSV
      fail("it is where standard error goes (2> it): the warnings and the summary would mix into the CSV; "
           "send standard error elsewhere or choose another file");
    if (!chr_ && same_file(1, st)) return use_standard(Mode::standard_output);
    if (!S_ISREG(st.st_mode)) return open_direct(p, S_ISFIFO(st.st_mode));
    check_replaceable(p, st, dir);
  }
  slot_ = take_slot();
  // (another run may create, or remove again, the same new directories meanwhile: try again)
  for (int attempt = 0;; ++attempt) {
    if (!exists && !make_directories(dir)) {
      if (attempt < 8) continue;
      fail("cannot create its directory '" + dir + "': another process keeps removing it");
    }
    const std::string real = real_path(dir);
    if (real.empty() && errno == ENOENT && attempt < 8) continue;
    if (real.empty()) fail(errno);
    target_ = real + (real == "/" ? "" : "/") + name;
    struct stat ds;
    if (::stat(dir.c_str(), &ds) != 0) {  // (once: a second look could fail where the first did not)
      if (errno == ENOENT && attempt < 8) continue;
      fail(errno);
    }
    check_directory(dir);
    dir_id_ = identity(ds) + "/" + name;
    if (attempt == 0) enlist();
    if (create_temporary(exists ? &st : nullptr, name)) return;
  }
}

// An existing regular file that the run will replace, refused now, before the work, where the
// replacement would fail or do what a shell's > would not.
void Output::check_replaceable(const std::string& p, const struct stat& st, const std::string& dir) {
  // An immutable or append-only file (chattr +i, +a): the rename at the end would fail after all
  // the work; its inode flags say so now (Linux; elsewhere the rename stays the check).
  if (const int flags = inode_flags(p); flags & (FS_IMMUTABLE_FL | FS_APPEND_FL))
    fail(std::string("it is ") + (flags & FS_IMMUTABLE_FL ? "immutable (chattr +i)" : "append-only (chattr +a)") +
         " and cannot be replaced; choose another file or clear the flag");
  // A file this user may not write (chmod a-w, or another user's): a shell's > refuses it, and so
  // does this (a rename would replace it all the same). Root may write anything, here as there.
  if (::access(p.c_str(), W_OK) != 0 && errno == EACCES) {
    const std::string mode = std::to_string((st.st_mode >> 6) & 7) + std::to_string((st.st_mode >> 3) & 7) +
                             std::to_string(st.st_mode & 7);
    if (st.st_uid != ::geteuid())
      fail("it belongs to another user (uid " + std::to_string(st.st_uid) + ", mode " + mode +
           ") who has not let you write it; a shell would refuse to overwrite it too: choose another file");
    fail("it is write-protected (mode " + mode + "); a shell would refuse to overwrite it too: chmod u+w it, or choose "
         "another file");
  }
  // Written over in place, as a shell's > would, where a replacement would do what > does not:
  // another user's file in a sticky directory (/tmp) may be written but not replaced; a file with
  // other names (hard links) would keep its old contents under them.
  struct stat ds;
  if (::stat(dir.c_str(), &ds) == 0 && (ds.st_mode & S_ISVTX) && ::geteuid() != 0 && st.st_uid != ::geteuid() &&
      ds.st_uid != ::geteuid())
    in_place_ = "it belongs to another user and its directory '" + dir + "' is sticky (mode +t): it may be written "
                "over but not replaced";
  else if (st.st_nlink > 1)
    in_place_ = "it has " + std::to_string(st.st_nlink - 1) + " other name(s) (hard links), which a replacement "
                "would leave on the old contents";
}

// A directory whose inode flags (chattr) forbid what a replacement does: refused before the work.
void Output::check_directory(const std::string& dir) const {
  if (inode_flags(dir) & FS_IMMUTABLE_FL)
    fail("its directory '" + dir + "' is immutable (chattr +i): no file can be created, replaced or removed there; "
         "choose another directory");
  if (inode_flags(dir) & FS_APPEND_FL)
    fail("its directory '" + dir + "' is append-only (chattr +a): a file can be created there but not moved into "
         "place or removed; choose another directory");
}

std::string final_target(std::string p, std::string* why) {
  for (int hops = 0;; ++hops) {
    struct stat st;
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    if (::stat(p.c_str(), &st) == 0) {  // resolves: its real path (a /proc/self/fd/1 pipe has none: p)
      const std::string real = real_path(p);
      return real.empty() ? p : real;
    }
    char buf[path_max];
    const ssize_t n = hops == 40 ? -1 : ::readlink(p.c_str(), buf, sizeof buf);
    if (n <= 0 || std::size_t(n) >= sizeof buf) {
      if (why) *why = hops == 40 ? std::strerror(ELOOP) : n < 0 ? std::strerror(errno) : "unreadable symbolic link";
      return p;
    }
    std::string t(buf, std::size_t(n));
    const auto slash = p.rfind('/');
    p = t[0] != '/' && slash != std::string::npos ? p.substr(0, slash + 1) + t : t;
  }
}

std::string Output::follow(const std::string& p) const {
  std::string why;
  const std::string target = final_target(p, &why);
  if (!why.empty()) fail(why);
  return target;
}

void Output::enlist() {
  const auto named = [](const Output& o) { return o.flag_.empty() ? "'" + o.path_ + "'" : o.flag_ + " " + o.path_; };
  for (const Output* o : live()) {
    if (!same_target(*o)) continue;
    if (is_stdout()) throw std::runtime_error(named(*this) + " and " + named(*o) + " both write standard output");
    throw std::runtime_error(quoted() + " and " + o->quoted() + " are the same file");
  }
  live().push_back(this);
}

bool Output::make_directories(const std::string& dir) {
  Slot& s = slots[slot_];
  if (dir.size() >= path_max) fail(std::strerror(ENAMETOOLONG));
  std::snprintf(s.dirs, path_max, "%s", dir.c_str());
  for (std::size_t pos = dir[0] == '/' ? 1 : 0, end = 0; pos < dir.size(); pos = end + 1) {
    end = std::min(dir.find('/', pos), dir.size());
    const std::string part = dir.substr(pos, end - pos), prefix = dir.substr(0, end);
    if (part.empty() || part == ".") continue;
    struct stat st;
    const bool there = ::stat(prefix.c_str(), &st) == 0;
    if (there && !S_ISDIR(st.st_mode)) fail("'" + prefix + "' is not a directory");
    if (there) continue;
    if (errno != ENOENT) fail("'" + prefix + "': " + std::strerror(errno));
    if (std::size_t(s.ncut) >= max_levels) fail(std::strerror(ENAMETOOLONG));
    s.cut[s.ncut] = end;  // before it exists: a signal removes it
    s.ncut = s.ncut + 1;
    if (::mkdir(prefix.c_str(), 0777) == 0) {
      created_.push_back(prefix);
      continue;
    }
    const int err = errno;
    s.ncut = s.ncut - 1;
    // its parent (or itself), made by another run, removed by that run meanwhile: start again
    const bool there_now = err == EEXIST && ::stat(prefix.c_str(), &st) == 0;
    if (err == ENOENT || (err == EEXIST && !there_now && errno == ENOENT)) return false;
    if (!there_now || !S_ISDIR(st.st_mode))
      fail("cannot create the directory '" + prefix + "': " + std::strerror(err));
  }
  return true;
}

// The temporary beside the target, "<target>.tmp.<pid>.<k>", or ".tmp.<pid>.<k>" in the same
// directory when that name would pass the file system's limit on a name. False when the directory
// was removed meanwhile (open() makes it again). A target that may be written but not replaced
// (a read-only directory; in_place_: a sticky one, hard links): written in place at commit() (the
// one case that is not all or nothing: said on standard error).
bool Output::create_temporary(const struct stat* replaced, const std::string& name) {
  static unsigned long counter = 0;  // per process: every Output has its own temporary
  Slot& s = slots[slot_];
  if (!in_place_.empty()) return write_in_place_because(in_place_);
  const std::string dir = target_.substr(0, target_.size() - name.size());
  int fd = -1;
  while (fd < 0) {
    const std::string suffix = ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
    tmp_ = name.size() + suffix.size() > 255 ? dir + suffix : target_ + suffix;
    if (tmp_.size() >= path_max) fail(std::strerror(ENAMETOOLONG));
    std::snprintf(s.tmp, path_max, "%s", tmp_.c_str());  // before it exists: a signal removes it
    fd = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) break;
    const int err = errno;
    s.tmp[0] = 0;
    tmp_.clear();
    if (err == ENOENT) return false;
    if (replaced && (err == EACCES || err == EROFS || err == EPERM) && ::access(target_.c_str(), W_OK) == 0)
      return write_in_place_because("its directory takes no new file, so it cannot be replaced whole");
    if (err != EEXIST) fail(std::string(std::strerror(err)) + " (a temporary file is written next to it, then renamed)");
  }
  // the permissions of the file it replaces, never its set-user-ID or set-group-ID bits, and (as
  // root, who may) its owner, as a shell's > keeps them
  if (replaced) (void)::fchmod(fd, replaced->st_mode & 0777);
  if (replaced && ::geteuid() == 0) (void)::fchown(fd, replaced->st_uid, replaced->st_gid);
  attach(fd);
  return true;
}

void Output::attach(int fd) {
  if ((file_ = ::fdopen(fd, "w"))) return;
  const int err = errno;
  ::close(fd);
  fail(err);
}

void Output::abandon() {
  if (file_ && file_ != stdout && file_ != stderr) std::fclose(file_);
  file_ = nullptr;
  std::free(memory_);
  memory_ = nullptr;
  if (!tmp_.empty()) ::unlink(tmp_.c_str());
  tmp_.clear();
  for (auto d = created_.rbegin(); d != created_.rend(); ++d) ::rmdir(d->c_str());
  created_.clear();
  if (slot_ < max_slots) slots[slot_].used = 0;  // after the removals: a signal meanwhile repeats them
  slot_ = max_slots;
  live().erase(std::remove(live().begin(), live().end(), this), live().end());
}

// Every temporary goes before any directory (one output's new directory may hold another's
// temporary), and the directories are tried twice (two outputs' new directories may nest: d1/d2
// and d1/d3, where d1 empties only once the other's d1/d3 is gone). Truncating a path at its cuts
// is what rmdir's each prefix; on the second pass the path is its shortest prefix already.
void Output::remove_all_temporaries() {
  for (Slot& s : slots)
    if (s.used && s.tmp[0]) {
      ::unlink(s.tmp);
      s.tmp[0] = 0;
    }
  for (int pass = 0; pass < 2; ++pass)
    for (Slot& s : slots)
      if (s.used)
        for (std::size_t i = std::size_t(s.ncut); i-- > 0;) {
          s.dirs[s.cut[i]] = 0;
          ::rmdir(s.dirs);
        }
  for (Slot& s : slots) s.ncut = 0;
}

}  // namespace ex
