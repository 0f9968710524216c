// estimate.hpp — how much a run will cost, said before it starts, and how far it has got
// while it runs. A program computes its estimate from its flags and checks it before any
// computing, so that a mistyped flag (--t-end 1 instead of 1e-3, --n 1e7) is refused or
// announced in the first second instead of filling the disk or running all night:
//
//   ex::Output out(output);  // first: a path that cannot be written fails at once (output.hpp)
//   const std::size_t steps = ex::step_count(t_end, dt, "--t-end / --cfl");  // refuses 0 and runaway counts
//   const double rows = double(steps / every);
//   // the cost (n × steps particle-steps, ~10 ns each), the CSV (rows of 4 numbers), the memory
//   ex::Work(double(n) * double(steps), rows, 4, rows * 4 * 8).check("fig4_stress_wave", output);
//   ex::Progress progress(double(steps), show_progress);  // --progress, or stderr is a terminal
//   for (std::size_t k = 0; k < steps; ++k) { ...; progress.tick(double(k + 1)); }
//
// The limits are the machine's own: the memory available now (MemAvailable in /proc/meminfo,
// or the cgroup limit or the address space left under ulimit -v when lower), the free space of
// the file system the output lands on. Estimates are estimates: a check refuses only what
// certainly cannot fit. What a run costs is counted where it is known: a scene's march and
// operators by the scene (bar::run_cost), sbp's and sbp2's construction by sbp.cpp
// (methods::sbp_build_cost); tests/test_estimates.cpp measures both against the runs.
#pragma once
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>


namespace ex {

// Human-readable sizes: "512 B", "12.3 kB", "4.5 MB", "1.2 GB", "3.4 TB" (powers of 1000).
std::string human_bytes(double b);

// Human-readable durations: "0.35 s", "12 s", "3.5 min", "2.1 h", "4.2 days", "3.1 years".
std::string human_seconds(double s);

// Counts: "950", "1.2e+06" — three significant digits.
std::string human_count(double n);

// More steps than this are refused whatever the machine: at 10 ns a step, even one particle
// would take three hours; and beyond 2^53 a double step counter no longer counts.
constexpr double max_steps = 1e12;

// The number of time steps of a run to t_end with step dt: floor(t_end / dt) (the tolerance
// 1e-12 keeps t_end = k dt, rounded, from losing its last step). Throws std::runtime_error
// naming flags (the flags that set t_end and dt, as "--t-end / --cfl") when t_end / dt is not
// finite, above max_steps, or below one step.
std::size_t step_count(double t_end, double dt, const std::string& flags);

// The address space this process may still map under its limit (ulimit -v: RLIMIT_AS, less
// the size it has, /proc/self/statm's first field), or -1 when there is no limit.
double address_space_left();

// The memory this process could still get, in bytes: MemAvailable (/proc/meminfo), or the
// free physical pages (sysconf) where that is missing, lowered to the cgroup v2 limit
// (memory.max − memory.current) and to the address space left (address_space_left) when
// there is one. 0 if nothing can be read.
double available_memory();

// Free bytes (for an unprivileged user) of the file system holding path, or of its nearest
// existing ancestor directory when path does not exist yet; -1 when unknown.
double free_bytes(const std::string& path);

// A run's estimated cost, in plain units: particle_steps (particles × steps, or another count
// such as kernel sums: unit names it in the message), the CSV's rows and bytes, the bytes of
// memory held at once, and the other files of the run with their bytes. A unit costs ns
// nanoseconds (about 10 for the CSPM march on one core of a 2020s machine), a byte of CSV
// ns_per_byte more (17-digit numbers through printf). A program states it in one statement (as
// at the top of this file): the constructor takes what every estimate has (the cost, the CSV's
// rows and the numbers in a row, the memory in bytes), the setters below the rest where a program
// needs it, and check() ends it: ex::Work(...).counted_in("kernel terms").check(program, output).
struct Work {
  double particle_steps = 0, rows = 0, bytes = 0, memory = 0;
  double other_seconds = 0;  // work that is not counted in units (plus): an operator's construction
  std::vector<std::pair<std::string, double>> other_outputs;  // path and bytes (also_writing)
  const char* unit = "particle-steps";
  double ns = 10;
  static constexpr double ns_per_byte = 20;
  std::string note;                          // added to the announcement: what the estimate assumes
  std::string progress_flag = "--progress";  // named in the announcement; "" for a program without one

  Work() = default;
  Work(double cost, double csv_rows, double columns, double memory_bytes)
      : particle_steps(cost), rows(csv_rows), bytes(csv_bytes(csv_rows, columns)), memory(memory_bytes) {}
  Work& counted_in(const char* what) {  // the cost's unit, when not particle-steps
    unit = what;
    return *this;
  }
  Work& ns_each(double ns_per_unit) {  // when a unit costs other than 10 ns
    ns = ns_per_unit;
    return *this;
  }
  Work& noting(const std::string& what) {  // e.g. that a step count is an upper bound
    note = what;
    return *this;
  }
  Work& no_progress_flag() {  // for a program without --progress
    progress_flag = "";
    return *this;
  }
  // Seconds of work besides the units (what building sbp's operator takes: methods::sbp_build_cost),
  // named in the announcement ("building sbp2: 3.5 min") unless what is "".
  Work& plus(double seconds, const std::string& what = "") {
    other_seconds += seconds;
    if (!what.empty() && seconds >= 0.5) note += (note.empty() ? "" : "; ") + what + ": " + human_seconds(seconds);
    return *this;
  }
  // A second file (path "" for none): its rows count with the others, its bytes in the time and
  // against the free space of its own file system.
  Work& also_writing(const std::string& path, double csv_rows, double columns) {
    rows += csv_rows;
    if (!path.empty()) other_outputs.push_back({path, csv_bytes(csv_rows, columns)});
    return *this;
  }

  // Estimated wall time: the units at ns each, plus the writing.
  double seconds() const {
    double all = bytes;
    for (const auto& o : other_outputs) all += o.second;
    return (particle_steps * ns + all * ns_per_byte) * 1e-9 + other_seconds;
  }

  // Bytes of a CSV of rows × columns numbers at 17 significant digits (about 24 characters each).
  static double csv_bytes(double rows, double columns) { return rows * columns * 24; }

  // Before computing: throws std::runtime_error (run() prints it, status 2) when the memory
  // estimate exceeds available_memory(), or when an output certainly cannot fit in the free
  // space of the file system it lands on (a symbolic link's final target's: ex::final_target):
  // only the floor of its size, 2 characters a number (a digit and a comma: bytes / 12, where the estimate counts
  // 24), is held against the space (not for "-" or an existing device, fifo or socket). Prints
  // one line to stderr when the estimated time is above 10 s:
  //   "program: about 25 s of work (2.5e+09 particle-steps, 1000 rows, 0.1 MB); --progress shows progress"
  // (with the unit, the note and the progress flag of this Work).
  void check(const std::string& program, const std::string& output_path) const;
};

// A progress line on stderr for a long loop: tick(done) with done out of total (any unit:
// steps, rows). Shown when enabled (a --progress flag) or when the stream is a terminal; on a
// terminal without the flag only once the run has taken a second, so short runs stay quiet.
// At most two updates a second, "\r  37% done, 12 s elapsed, 20 s left" on a terminal (a line
// per update otherwise, for a log), ended with a newline at 100% or when destroyed. Cheap in the
// innermost loop: tick() reads the clock on its first call and every 64th after.
class Progress {
 public:
  Progress(double total, bool enabled, std::FILE* to = stderr)
      : total_(total), to_(to), tty_(::isatty(::fileno(to)) == 1), on_(enabled || tty_),
        quiet_for_(enabled ? 0.0 : 1.0), start_(clock::now()) {}
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  ~Progress() {
    if (shown_ && !ended_ && tty_) {
      std::fputc('\n', to_);
      std::fflush(to_);
    }
  }
  bool enabled() const { return on_; }

  void tick(double done);

 private:
  using clock = std::chrono::steady_clock;
  double total_;
  std::FILE* to_;
  bool tty_, on_, shown_ = false, ended_ = false;
  double quiet_for_, printed_at_ = -1;
  clock::time_point start_;
  unsigned long calls_ = 0;
  std::size_t width_ = 0;
};

}  // namespace ex
