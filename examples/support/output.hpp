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
// What the path names, symbolic links followed to their final target, decides how it is written:
//   * a regular file, or nothing yet: into a temporary "<target>.tmp.<pid>.<k>" in the target's
//     own directory (k counts the process's Outputs: each has its own name), which commit()
//     flushes, syncs and renames onto the target. Until then the old file is untouched, and no
//     reader ever sees half a file; a symbolic link stays a link, and the new file keeps the
//     permission bits of the file it replaces (not its set-user-ID or set-group-ID bits).
//   * "-", or the file standard output already writes (/dev/stdout with stdout redirected to a
//     file or a pipe): standard output, directly; report() is then standard error, so the
//     summary stays out of the CSV. Refused when standard error is the same file (2>&1), and a
//     path that is standard error's file (2> it) is refused too: the warnings and the summary
//     would mix into the CSV.
//   * anything else that exists (a device such as /dev/null or a terminal, a fifo, a socket):
//     written through, never replaced; commit() flushes and checks for errors.
//   * a directory, or a path ending in '/': refused ("-o 'x/' is a directory; give a file name").
// The constructor opens the output, so a path that cannot be written fails before any
// computing: construct the Output before the work. Refused then: a fifo that no process reads; an
// immutable or append-only file; one this user may not write (as a shell's > refuses it); a
// directory that is append-only or immutable (a temporary could not be moved out of it). A name
// too long for a temporary beside it gets a short one in the same directory. Written over in place
// at commit(), as a shell's > would, and said so: a writable file in a directory that takes no
// new file (read-only), another user's writable file in a sticky directory (it may be written
// over, not replaced), a file with hard links (a replacement would leave them on the old data).
// Under ex::run every output of a program is finished first and moved into place together at the
// end (defer, finish), after the summary: a run that fails at any point replaces nothing.
// It creates missing parent directories, and removes them again (deepest first, only while
// empty) if the Output is destroyed without commit() or the process dies of a signal; after
// commit() they stay. A failed run leaves the file system as it found it.
//
// One file, one Output: a second live Output of the same file (the same device and inode, or for
// a new file the same directory, by identity, and name) is refused with a std::runtime_error
// naming both spellings ("--field './out/a.csv' and -o 'out/a.csv' are the same file"), and so is
// a second one on standard output ("--field - and -o - both write standard output"): two CSVs in
// one stream could not be read apart. Character devices (/dev/null, a terminal) may be shared.
//
// Every write is checked: a failed write or commit throws std::runtime_error ("cannot write
// standard output: No space left on device", "cannot write the output file 'x.csv': ..."), which
// run() turns into exit status 2.
//
// Signals: the first Output installs a handler for SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE,
// SIGXFSZ, SIGXCPU, SIGALRM, SIGUSR1, SIGUSR2, SIGSEGV, SIGABRT, SIGFPE, SIGBUS, SIGILL and SIGSYS.
// It removes the temporary and the created directories of every live Output (async-signal-safe:
// static buffers, unlink(), rmdir()), puts back the action that was there before and raises the
// signal again, so the process still dies of it (or the handler installed before runs: a test
// framework's crash report). A signal the parent ignores (nohup's SIGHUP) stays ignored. SIGKILL
// cannot be caught: after kill -9 a "*.tmp.<pid>.<k>" file may remain.
class Output {
 public:
  explicit Output(const std::string& path, const std::string& flag = "-o");
  Output(const Output&) = delete;
  Output& operator=(const Output&) = delete;
  ~Output() { abandon(); }

  // One line (a newline is added); throws std::runtime_error if it cannot be written.
  void line(const std::string& s);
  void row(const std::vector<double>& values, const std::string& prefix = "");
  // Where the closing summary goes: standard output, or standard error when the CSV goes there.
  std::FILE* report() const { return is_stdout() ? stderr : stdout; }
  // Finishes the file and moves it into place; returns the path as given, or "-" when the CSV
  // went to standard output (also when spelled /dev/stdout). Throws std::runtime_error when
  // anything written is lost.
  std::string commit();

  const std::string& temporary() const { return tmp_; }     // "" when written through
  bool direct() const { return mode_ != Mode::temporary; }  // no temporary, no rename
  bool is_stdout() const { return mode_ == Mode::standard_output; }
  bool same_target(const Output& o) const;  // whether this and o write the same file (see above)
  // The directories this Output created and will remove unless committed, shallowest first.
  const std::vector<std::string>& created_directories() const { return created_; }
  // What the signal handler does, callable for a test: unlink every live temporary, then rmdir
  // the directories created for them, deepest first. Async-signal-safe.
  static void remove_all_temporaries();
  // All or nothing across a program's outputs (ex::run calls these): after defer(), commit() only
  // finishes a temporary (flushed, synced, closed), and finish() moves every finished one into
  // place, once the program has written all it writes, its summary included; discard() removes
  // them instead (an error, a failed summary), with the directories their Outputs created. Either
  // ends the deferral: commit() renames at once again.
  static void defer();
  static void finish();
  static void discard();
  // Standard output closed by the caller (>&-; ex::run puts /dev/null there, and says so here):
  // -o - is refused, for the CSV would vanish.
  static inline bool stdout_closed = false;

 private:
  enum class Mode { temporary, direct, in_place, standard_output };
  std::string path_, flag_, target_, tmp_;  // as given, the flag that named it, resolved, the temporary
  // Identity (same_target): "device:inode" of the file if it exists, "device:inode/name" of its
  // directory and name if it is written through a temporary ("" when unknown).
  std::string id_, dir_id_;
  std::string in_place_;  // why the file is written over in place rather than replaced ("": it is replaced)
  std::FILE* file_ = nullptr;
  Mode mode_ = Mode::temporary;
  bool committed_ = false, chr_ = false;  // chr_: a character device
  char* memory_ = nullptr;                // in place: the CSV until commit()
  std::size_t memory_size_ = 0;
  std::size_t slot_ = std::size_t(-1);    // its entry in the signal handler's table (output.cpp)
  std::vector<std::string> created_;

  // How (output.cpp): open() decides by what the path names; every failure throws.
  void open();
  void use_standard(Mode m);
  void open_direct(const std::string& p, bool fifo);
  std::string follow(std::string p) const;
  void enlist();
  bool make_directories(const std::string& dir);  // false: a parent vanished meanwhile (try again)
  void check_replaceable(const std::string& p, const struct stat& st, const std::string& dir);
  bool create_temporary(const struct stat* replaced, const std::string& name);
  void attach(int fd);
  void attach_memory();
  bool write_in_place_because(const std::string& why);
  void write_in_place();
  void abandon();  // everything undone that commit() did not keep; safe to call twice
  std::string quoted() const { return (flag_.empty() ? "" : flag_ + " ") + "'" + path_ + "'"; }
  [[noreturn]] void fail(int err) const;
  [[noreturn]] void fail(const std::string& why) const;
};

}  // namespace ex
