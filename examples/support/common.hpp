// examples/support/common.hpp — what every example program shares, kept out of the core module:
// command-line flags with named errors and --help, and CSV output that never leaves a
// half-written file and never harms what it replaces (class Output). The work estimate a
// program checks before computing is in work.hpp. This header says what each piece does;
// common.cpp, compiled once and linked into every program, holds how.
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
#include <sys/stat.h>
#include <vector>

#include "examples/operators/methods.hpp"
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

  void flag(const std::string& name, bool& v, const std::string& help);
  // An integer in [lo, hi], written as one ("1000000") or as a real that is exactly one
  // ("1e6", "2.0e3"); "3.7" and values out of range are refused.
  void integer(const std::string& name, long& v, long lo, long hi, const std::string& help);
  static bool to_integer(const std::string& s, long& x);
  // A real number in [lo, hi]; lo_open / hi_open exclude that end.
  void real(const std::string& name, double& v, double lo, double hi, const std::string& help,
            bool lo_open = false, bool hi_open = false);
  void reals(const std::string& name, std::vector<double>& v, double lo, double hi,
             const std::string& help, bool lo_open = false);
  void choice(const std::string& name, std::string& v, const std::vector<std::string>& allowed,
              const std::string& help);
  void text(const std::string& name, std::string& v, const std::string& meta, const std::string& help,
            const std::string& alias = "");

  // Parses argv; prints help and throws Exit{0} on --help, prints the error and throws Exit{2}.
  void parse(int argc, char** argv);
  // Whether any Cli of this program defines the flag (run() names only flags that exist).
  static bool defines(const std::string& name);
  [[noreturn]] void error(const std::string& what) const;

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
  static bool decimal(const std::string& s);
  static bool to_real(const std::string& s, double& x);
  // A comma-separated list: no empty item (a trailing comma is a mistake), each item once, in
  // the order given (a repeated value would run twice and be counted twice).
  static bool list_items(const std::string& s, std::vector<std::string>& items);

 private:
  void add(const std::string& name, const std::string& meta, const std::string& help, const std::string& def,
           std::function<bool(const std::string&)> set, bool takes_value, const std::string& accepts = "",
           const std::string& alias = "");
  static std::vector<std::string>& defined();
  const Opt* find(const std::string& a) const;
  void help() const;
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
  static Slot* slots();
  static std::vector<Output*>& live();
  static constexpr int signals[] = {SIGINT,  SIGTERM, SIGHUP,  SIGQUIT, SIGPIPE, SIGXFSZ, SIGXCPU, SIGALRM,
                                    SIGUSR1, SIGUSR2, SIGSEGV, SIGABRT, SIGFPE,  SIGBUS,  SIGILL,  SIGSYS};
  static constexpr std::size_t nsignals = sizeof signals / sizeof signals[0];
  static struct sigaction* previous();

  std::string path_, flag_, target_, tmp_;
  std::FILE* file_ = nullptr;
  Mode mode_ = Mode::temporary;
  bool committed_ = false, registered_ = false, chr_ = false;
  Key key_;
  std::size_t slot_ = max_slots;
  std::vector<std::string> created_;

  std::string quoted() const { return (flag_.empty() ? "" : flag_ + " ") + "'" + path_ + "'"; }
  [[noreturn]] void fail(int err) const;
  [[noreturn]] void fail(const std::string& why) const;
  [[noreturn]] void is_directory() const;

  void open();
  void use_standard(Mode m);
  static bool same_file(int fd, const struct stat& st);
  // Follows symbolic links at the last component to a name that is not one: the real path of
  // what a link points to, or, for a dangling link, the name it would create.
  std::string follow(std::string p) const;
  // Refuses a second Output of the same file; then this one is live.
  void enlist();
  static std::size_t take_slot();
  // mkdir -p of dir, recording (before each mkdir, for a signal) what it creates.
  void make_directories(const std::string& dir);
  void create_temporary(bool exists, mode_t bits);
  // Everything undone that commit() did not keep; safe to call twice.
  void abandon();

  static void install_handlers();
 public:
  // What the signal handler does, callable for a test: unlink every live temporary, then rmdir
  // the directories created for them, deepest first. Async-signal-safe. Every temporary goes
  // before any directory (one output's new directory may hold another's temporary), and the
  // directories are tried twice (two outputs' new directories may nest: d1/d2 and d1/d3, where
  // d1 empties only once the other's d1/d3 is gone). Truncating a path at its cuts is what
  // rmdir's each prefix; on the second pass the path is its shortest prefix already.
  static void remove_all_temporaries();

 private:
  static void on_signal(int sig);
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
    L.graded = graded;
    L.jitter = jitter;
    L.seed = unsigned(seed);
    return L;
  }
};

// (tradeoff, fronts: --layouts)
// A layout of --layouts by its name: uniform, graded, or jitterJ with 0 < J < 0.5.
struct NamedLayout {
  std::string name;
  methods::Layout layout;
};
std::vector<NamedLayout> layouts(const Cli& cli, const std::string& list, unsigned seed);


// For a work estimate made before any operator is built: the neighbours of the widest row
// (sph::neighbour_operator's band width, which every operator on the layout shares) of n
// particles placed by layout, h = h_ratio × the mean spacing, kernel K. Counted on the layout
// itself, at up to 100001 particles: h scales with the spacing, so beyond that the count no
// longer grows with n. Costs O(n log n) for n ≤ 100001, nothing above.
// The same for particles already placed: counted on all of them.
std::size_t band_width(const sph::Particles& P);
std::size_t band_width(const methods::Layout& layout, std::size_t n, double h_ratio, const sph::Kernel& K);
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
std::string write_at_particles(Output& out, const std::vector<double>& x,
                               const std::vector<double>& exact,
                               const std::vector<Estimate>& estimates);

// The independent rows of a sweep on every core: methods::parallel_for (examples/operators/methods.hpp,
// where sbp's blocks use it too).
using methods::parallel_for;
using methods::worker_threads;

// Whether argv names the flag (as `--flag value` or `--flag=value`): a program whose flags
// depend on each other (a mode, --quick) checks what was given.
bool given(int argc, char** argv, const std::string& flag);

// main()'s frame: runs body, turns Exit and errors into exit statuses (an error: its message,
// status 2). A library error whose remedy is another smoothing length names the flag that sets
// h in this program (h_flag: "--h-ratio", "--h", "--h-ratios"), if the program defines it.
// Standard output is flushed at the end and a failed flush (summary lines written to a full
// disk, a closed pipe) is status 2 with a message, never a silent success.
int run(const char* program, const std::function<void()>& body, const std::string& h_flag = "--h-ratio");

}  // namespace ex
