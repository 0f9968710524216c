// cli.hpp — the command line every example program shares, kept out of the core module: flags
// with named errors and --help, the flags for the kernel and the layout, and main()'s frame
// (run), which turns errors into exit statuses. cli.cpp, compiled once, holds how.
//
// Flags accept `--flag value` and `--flag=value`. A bad flag prints one line naming the flag
// and what it accepts, and the program exits with status 2 without writing anything.
#pragma once
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "examples/operators/layout.hpp"
#include "output.hpp"
#include "sph.hpp"

namespace ex {

// Thrown to end a program with an exit status after its message is printed; main() catches
// it, so destructors run and no temporary file is left behind.
struct Exit {
  int status;
};

// The flags of a program: each sets its variable when given, and the variable's value before
// parse() is the default --help shows.
class Cli {
 public:
  Cli(std::string program, std::string usage) : program_(std::move(program)), usage_(std::move(usage)) {}

  void flag(const std::string& name, bool& v, const std::string& help);
  // An integer in [lo, hi], written as one ("1000000") or as a real that is exactly one
  // ("1e6", "2.0e3"); "3.7" and values out of range are refused.
  void integer(const std::string& name, long& v, long lo, long hi, const std::string& help);
  // A real number in [lo, hi]; lo_open / hi_open exclude that end. reals: a list of them
  // (list_items), each value once, each in the same range.
  void real(const std::string& name, double& v, double lo, double hi, const std::string& help,
            bool lo_open = false, bool hi_open = false);
  void reals(const std::string& name, std::vector<double>& v, double lo, double hi,
             const std::string& help, bool lo_open = false, bool hi_open = false);
  void choice(const std::string& name, std::string& v, const std::vector<std::string>& allowed,
              const std::string& help);
  void text(const std::string& name, std::string& v, const std::string& meta, const std::string& help,
            const std::string& alias = "");

  // Parses argv; prints help and throws Exit{0} on --help, prints the error and throws Exit{2}.
  void parse(int argc, char** argv);
  // Whether any Cli of this program defines the flag (run() names only flags that exist).
  static bool defines(const std::string& name);
  [[noreturn]] void error(const std::string& what) const;

  // One rule for every number of every flag: decimal, [+-]digits[.digits][e[+-]digits], no
  // spaces, no hex (strtod alone would take "0x1.8p0" and " 1.5"), finite.
  static bool to_real(const std::string& s, double& x);
  // A comma-separated list: no empty item (a trailing comma is a mistake), each item once, in
  // the order given (a repeated value would run twice and be counted twice).
  static bool list_items(const std::string& s, std::vector<std::string>& items);

 private:
  struct Opt {
    std::string name, alias, meta, help, def;
    std::string accepts;                          // "an integer from 3 to 100", "one of a|b|c"
    std::function<bool(const std::string&)> set;  // false: the value is refused
    bool takes_value;
  };
  std::string program_, usage_;
  std::vector<Opt> opts_;

  void add(Opt o);
  const Opt* find(const std::string& a) const;
  void help() const;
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
    return {graded, jitter, unsigned(seed)};
  }
};

// Whether argv names the flag (as `--flag value` or `--flag=value`): a program whose flags
// depend on each other (a mode, --quick) checks what was given.
bool given(int argc, char** argv, const std::string& flag);
// Refuses any of flags given although --method `method` does not read them (a run that ignored
// one would look like its answer); why: what the method does instead ("it uses no kernel").
void refuse_unread(const Cli& cli, int argc, char** argv, const std::string& method,
                   const std::vector<std::string>& flags, const std::string& why);

// main()'s frame: runs body, turns Exit and errors into exit statuses (an error: its message,
// status 2). A library error whose remedy is another smoothing length names the flag that sets
// h in this program (h_flag: "--h-ratio", "--h", "--h-ratios"), if the program defines it.
// Standard output is flushed at the end and a failed flush (summary lines written to a full
// disk, a closed pipe) is status 2 with a message, never a silent success.
int run(const char* program, const std::function<void()>& body, const std::string& h_flag = "--h-ratio");

}  // namespace ex
