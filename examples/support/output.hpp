// output.hpp — CSV output that never leaves a half-written file and never harms what it
// replaces (class Output). This header says what it guarantees; output.cpp, compiled once, how.
#pragma once
#include <cstddef>
#include <cstdio>
#include <string>
#include <sys/stat.h>
#include <vector>

namespace ex {

// A number as the CSVs write it: 17 significant digits read back to the same double.
inline std::string fmt(double v, int digits = 17) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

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
  explicit Output(const std::string& path, const std::string& flag = "-o");
  Output(const Output&) = delete;
  Output& operator=(const Output&) = delete;
  ~Output() { abandon(); }

  // One line (a newline is added); throws std::runtime_error if it cannot be written.
  void line(const std::string& s);
  void row(const std::vector<double>& values, const std::string& prefix = "");
  // Where the closing summary goes: standard output, or standard error when the CSV goes to
  // standard output.
  std::FILE* report() const { return mode_ == Mode::standard_output ? stderr : stdout; }
  // Finishes the file and moves it into place; returns the path as given, or "-" when the CSV
  // went to standard output (also when spelled /dev/stdout). Throws std::runtime_error when
  // anything written is lost.
  std::string commit();

  const std::string& path() const { return path_; }           // as given
  const std::string& target() const { return target_; }       // resolved ("" for stdout)
  const std::string& temporary() const { return tmp_; }       // "" when written through
  bool direct() const { return mode_ != Mode::temporary; }    // no temporary, no rename
  bool is_stdout() const { return mode_ == Mode::standard_output; }
  // Whether this and o write the same file (see the class comment).
  bool same_target(const Output& o) const;
  // The directories this Output created and will remove unless committed, shallowest first.
  const std::vector<std::string>& created_directories() const { return created_; }

 private:
  enum class Mode { temporary, direct, standard_output, standard_error };
  struct Key {  // the file's identity (same_target): its inode, or for a new file its directory's and name
    bool has_ino = false, has_dir = false;
    dev_t dev = 0, dir_dev = 0;
    ino_t ino = 0, dir_ino = 0;
    std::string name;
  };
  std::string path_, flag_, target_, tmp_;  // as given, the flag that named it, resolved, the temporary
  std::FILE* file_ = nullptr;
  Mode mode_ = Mode::temporary;
  bool committed_ = false, registered_ = false, chr_ = false;  // chr_: a character device
  Key key_;
  std::size_t slot_ = std::size_t(-1);  // its entry in the signal handler's table (output.cpp)
  std::vector<std::string> created_;

  // How (output.cpp): open() decides by what the path names; every failure throws.
  void open();
  void use_standard(Mode m);
  std::string follow(std::string p) const;
  void enlist();
  void make_directories(const std::string& dir);
  void create_temporary(bool exists, mode_t bits);
  void abandon();  // everything undone that commit() did not keep; safe to call twice
  std::string quoted() const { return (flag_.empty() ? "" : flag_ + " ") + "'" + path_ + "'"; }
  [[noreturn]] void fail(int err) const;
  [[noreturn]] void fail(const std::string& why) const;
  [[noreturn]] void is_directory() const;

 public:
  // What the signal handler does, callable for a test: unlink every live temporary, then rmdir
  // the directories created for them, deepest first. Async-signal-safe.
  static void remove_all_temporaries();
};


}  // namespace ex
