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

// Where a write to path lands: symbolic links followed to their final target (its real path when
// it exists; a relative link read from the link's directory; at most 40 hops), else path itself.
// When a link cannot be read (or loops), path as far as it was followed, and why says so.
std::string final_target(std::string path, std::string* why = nullptr);

// A CSV destination that never harms what it replaces (docs/programs.md says it for users):
//
//   ex::Output out(path, "-o");   // path as the user gave it; the flag only names it in messages
//   out.line("x,u"); out.row({x, u});
//   const std::string written = out.commit();
//
// A regular file, or nothing yet, symbolic links followed to their final target: written into a
// temporary "<target>.tmp.<pid>.<k>" beside it (k counts the process's Outputs), which commit()
// flushes, syncs and renames onto the target; until then the old file is untouched, and no reader
// sees half a file. A link stays a link; the new file keeps the permission bits of the one it
// replaces (not set-user-ID or set-group-ID). Missing parent directories are created, and removed
// again (deepest first, while empty) unless commit() is reached. Construct the Output before the
// work: the constructor opens it, so a path that cannot be written fails before any computing.
// Refused before the work: a directory; an immutable, append-only or write-protected file, or a
// directory that is immutable or append-only. The other targets (output_special.cpp): "-" or
// standard output's own file (report() is then standard error; refused with 2>&1, and a path that
// is standard error's file is refused); a device, fifo or socket, written through (a fifo that no
// process reads refused); a file with hard links, another user's file in a sticky directory, or
// one in a read-only directory, written over in place at commit() as a shell's > would, and said so.
// Under ex::run every output is finished first and all are moved into place together at the end,
// after the summary (defer, finish): a run that fails at any point replaces nothing.
//
// One file, one Output: a second live Output of the same file (same device and inode, or for a
// new file the same directory and name) is refused naming both spellings ("--field './out/a.csv'
// and -o 'out/a.csv' are the same file"), and so is a second one on standard output. Every write
// is checked: a failure throws std::runtime_error ("cannot write the output file 'x.csv': No space
// left on device"), which run() turns into exit status 2.
//
// Signals: the first Output installs a handler for SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE,
// SIGXFSZ, SIGXCPU, SIGALRM, SIGUSR1, SIGUSR2, SIGSEGV, SIGABRT, SIGFPE, SIGBUS, SIGILL and SIGSYS
// that removes every live temporary and created directory (async-signal-safe), puts back the
// action that was there before and raises the signal again, so the process still dies of it. A
// signal the parent ignores (nohup) stays ignored. After SIGKILL a "*.tmp.<pid>.<k>" may remain.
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
  bool noted_ = false;                    // in place: the note said (note_in_place)
  char* memory_ = nullptr;                // in place: the CSV until commit()
  std::size_t memory_size_ = 0;
  std::size_t slot_ = std::size_t(-1);    // its entry in the signal handler's table (output.cpp)
  std::vector<std::string> created_;

  // How (output.cpp): open() decides by what the path names; every failure throws.
  void open();
  std::string follow(const std::string& p) const;  // final_target, its failure thrown
  void enlist();
  bool make_directories(const std::string& dir);  // false: a parent vanished meanwhile (try again)
  bool create_temporary(const struct stat* replaced, const std::string& name);
  void attach(int fd);
  void check_replaceable(const std::string& p, const struct stat& st, const std::string& dir);
  void check_directory(const std::string& dir) const;
  // The special targets (output_special.cpp): standard output; a device or fifo written through;
  // a file written in place.
  void use_standard(Mode m);
  void open_direct(const std::string& p, bool fifo);
  bool write_in_place_because(const std::string& why);
  void note_in_place();  // says (once, at commit()) that it is written in place, and why
  void attach_memory();
  void write_in_place();
  static int write_over(const std::string& target, const char* data, std::size_t size);  // 0 or errno
  void abandon();  // everything undone that commit() did not keep; safe to call twice
  std::string quoted() const { return (flag_.empty() ? "" : flag_ + " ") + "'" + path_ + "'"; }
  [[noreturn]] void fail(int err) const;
  [[noreturn]] void fail(const std::string& why) const;
};

}  // namespace ex
