// The examples' infrastructure (examples/support/cli.hpp, output.hpp, estimate.hpp): an Output never harms
// what it replaces (regular files replaced atomically, devices and fifos written through,
// symbolic links kept, the same file twice refused, directories it created removed when it
// fails), every write is checked, flags parse as documented, and the work estimate refuses
// what cannot fit. Everything happens in a fresh temporary directory; "devices" are made there
// with mknod (skipped when that is not permitted), never the real /dev.
#include <doctest/doctest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <stdio_ext.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "tests/files.hpp"
#include "examples/support/cli.hpp"
#include "examples/support/output.hpp"
#include "examples/support/band_width.hpp"
#include "examples/support/estimate.hpp"
#include "examples/operators/layout.hpp"

namespace fs = std::filesystem;

namespace {
using namespace files;
// What f writes on standard error (fd 2 sent to a file meanwhile): an announcement a test checks
// rather than shows on a passing run.
std::string stderr_of(const std::function<void()>& f) {
  char name[] = "/tmp/sph_test_stderr_XXXXXX";
  const int fd = ::mkstemp(name);
  REQUIRE(fd >= 0);
  std::fflush(stderr);
  const int saved = ::dup(2);
  ::dup2(fd, 2);
  f();
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  std::string text;
  char buf[4096];
  ::lseek(fd, 0, SEEK_SET);
  for (ssize_t k; (k = ::read(fd, buf, sizeof buf)) > 0;) text.append(buf, std::size_t(k));
  ::close(fd);
  ::unlink(name);
  return text;
}
// Parses args with a Cli holding one integer flag; returns the status Cli throws, or 0.
int parse_integer(const std::string& value, long& v) {
  ex::Cli cli("t", "usage");
  cli.integer("--n", v, 2, 10000000, "count");
  std::vector<std::string> args = {"t", "--n", value};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  std::streambuf* old = std::cerr.rdbuf();
  std::stringstream sink;
  std::cerr.rdbuf(sink.rdbuf());
  int status = 0;
  try {
    cli.parse(int(argv.size()), argv.data());
  } catch (const ex::Exit& e) {
    status = e.status;
  }
  std::cerr.rdbuf(old);
  return status;
}
}  // namespace

TEST_CASE("Output replaces a regular file atomically, keeping its permissions") {
  TempDir d;
  const std::string p = d / "a.csv";
  put(p, "old\n");
  REQUIRE(::chmod(p.c_str(), 0640) == 0);
  const ino_t before = info(p).st_ino;
  {
    ex::Output out(p);
    CHECK_FALSE(out.direct());
    CHECK(exists(out.temporary()));                                   // opened in the constructor
    CHECK(out.temporary().rfind(d.path + "/a.csv.tmp.", 0) == 0);     // next to its target
    out.line("x,u");
    out.row({1, 2.5});
    CHECK(slurp(p) == "old\n");                                       // untouched until commit
    CHECK(out.commit() == p);
    CHECK(slurp(p) == "x,u\n1,2.5\n");
  }
  CHECK(info(p).st_ino != before);  // a new file renamed into place, not rewritten
  CHECK((info(p).st_mode & 07777) == 0640);
  CHECK(temporaries(d.path) == 0);
}

TEST_CASE("Output writes through a character device without replacing it") {
  TempDir d;
  const std::string dev = d / "null";
  if (::mknod(dev.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0) {
    MESSAGE("mknod not permitted: character device case skipped");
    return;
  }
  {
    ex::Output out(dev);
    CHECK(out.direct());
    CHECK(out.temporary().empty());
    for (int i = 0; i < 10000; ++i) out.row({double(i), 1.0 / 3});
    CHECK(out.commit() == dev);
  }
  CHECK(S_ISCHR(info(dev).st_mode));
  CHECK(temporaries(d.path) == 0);
  // A full device: the write error is reported, not swallowed.
  const std::string full = d / "full";
  REQUIRE(::mknod(full.c_str(), S_IFCHR | 0666, makedev(1, 7)) == 0);
  ex::Output out(full);
  const std::string e = error_of([&] {
    for (int i = 0; i < 100000; ++i) out.row({double(i)});
    out.commit();
  });
  CHECK(contains(e, "No space left on device"));
  CHECK(contains(e, full));
  CHECK(S_ISCHR(info(full).st_mode));
}

TEST_CASE("Output reports a full standard output") {
  TempDir d;
  const std::string full = d / "full";
  if (::mknod(full.c_str(), S_IFCHR | 0666, makedev(1, 7)) != 0) {
    MESSAGE("mknod not permitted: full standard output case skipped");
    return;
  }
  std::fflush(stdout);
  const int saved = ::dup(1), fd = ::open(full.c_str(), O_WRONLY);
  REQUIRE(saved >= 0);
  REQUIRE(fd >= 0);
  ::dup2(fd, 1);
  std::string e;
  {
    ex::Output out("-");
    CHECK(out.is_stdout());
    CHECK(out.report() == stderr);
    e = error_of([&] {
      out.line("x,u");
      out.commit();
    });
  }
  __fpurge(stdout);  // what could not be written is dropped, not written later to the real stdout
  ::dup2(saved, 1);
  ::close(saved);
  ::close(fd);
  std::clearerr(stdout);
  CHECK(e == "cannot write standard output: No space left on device");
}

TEST_CASE("Output writes through a fifo") {
  TempDir d;
  const std::string fifo = d / "fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);  // a reader, so the writer's open returns
  REQUIRE(reader >= 0);
  {
    ex::Output out(fifo);
    CHECK(out.direct());
    out.line("x,u");
    out.row({3, 4});
    out.commit();
  }
  char buf[64] = {};
  const ssize_t n = ::read(reader, buf, sizeof buf - 1);
  ::close(reader);
  CHECK(std::string(buf, n > 0 ? std::size_t(n) : 0) == "x,u\n3,4\n");
  CHECK(S_ISFIFO(info(fifo).st_mode));
  CHECK(temporaries(d.path) == 0);
}

TEST_CASE("Output keeps a symbolic link and writes its target") {
  TempDir d;
  REQUIRE(::mkdir((d / "data").c_str(), 0777) == 0);
  put(d / "data/real.csv", "old\n");
  REQUIRE(::symlink("data/real.csv", (d / "link.csv").c_str()) == 0);
  {
    ex::Output out(d / "link.csv");
    CHECK(out.temporary().rfind(d.path + "/data/real.csv.tmp.", 0) == 0);  // in the target's directory
    out.line("new");
    out.commit();
  }
  CHECK(S_ISLNK(info(d / "link.csv", false).st_mode));
  CHECK(slurp(d / "data/real.csv") == "new\n");
  CHECK(temporaries(d.path) == 0);

  SUBCASE("a dangling link creates its target") {
    REQUIRE(::symlink("data/later.csv", (d / "dangling.csv").c_str()) == 0);
    {
      ex::Output out(d / "dangling.csv");
      out.line("made");
      out.commit();
    }
    CHECK(S_ISLNK(info(d / "dangling.csv", false).st_mode));
    CHECK(slurp(d / "data/later.csv") == "made\n");
  }
}

TEST_CASE("Output refuses the same file twice, however spelled") {
  TempDir d;
  REQUIRE(::mkdir((d / "out").c_str(), 0777) == 0);
  const std::string a = d / "out/a.csv";
  {  // a new file: its directory's identity and its name
    ex::Output first(a, "-o");
    const std::string e = error_of([&] { ex::Output second(d / "out/../out/./a.csv", "--field"); });
    CHECK(e == "--field '" + (d / "out/../out/./a.csv") + "' and -o '" + a + "' are the same file");
    ex::Output other(d / "out/b.csv", "--field");  // another file is fine
    CHECK_FALSE(other.same_target(first));
  }
  put(a, "x\n");
  REQUIRE(::link(a.c_str(), (d / "hard.csv").c_str()) == 0);
  REQUIRE(::symlink("out/a.csv", (d / "soft.csv").c_str()) == 0);
  Redirect notes(2, d / "notes.txt");  // ("written in place": a file with hard links)
  {  // an existing file: device and inode
    ex::Output first(d / "hard.csv");
    CHECK(contains(error_of([&] { ex::Output second(a); }), "are the same file"));
    CHECK(contains(error_of([&] { ex::Output second(d / "soft.csv"); }), "are the same file"));
  }
  {
    Redirect err(2, d / "stderr.txt");  // standard error apart from standard output, whatever the runner's
    ex::Output out("-", "-o");
    CHECK(error_of([&] { ex::Output second("-", "--field"); }) == "--field - and -o - both write standard output");
  }
  ex::Output again(a);  // once the first is gone, the file is free (written in place: it has a hard link)
  CHECK(again.direct());
  CHECK(temporaries(d.path) == 0);
}

TEST_CASE("every Output has its own temporary") {
  TempDir d;
  std::string t1, t2;
  {
    ex::Output o1(d / "a.csv"), o2(d / "b.csv");
    CHECK(o1.temporary() != o2.temporary());
    t1 = o1.temporary();
  }
  {
    ex::Output o3(d / "a.csv");
    t2 = o3.temporary();
  }
  CHECK(t1 != t2);  // the same target, later: a new name (the counter, not only the pid)
  CHECK(contains(t1, ".tmp." + std::to_string(::getpid()) + "."));
}

TEST_CASE("Output creates missing directories and removes them unless committed") {
  TempDir d;
  const std::string p = d / "new/deeper/x.csv";
  {
    ex::Output out(p);
    CHECK(out.created_directories().size() == 2);
    CHECK(exists(d / "new/deeper"));
    out.line("half");
  }  // destroyed without commit: an error, a blow-up
  CHECK_FALSE(exists(p));
  CHECK_FALSE(exists(d / "new"));  // the directories it created are gone
  CHECK(exists(d.path));           // not the ones that were there
  {
    ex::Output out(p);
    out.line("done");
    out.commit();
  }
  CHECK(slurp(p) == "done\n");  // committed: everything stays
  {
    ex::Output out(d / "new/other/y.csv");
    CHECK(out.created_directories().size() == 1);
  }
  CHECK_FALSE(exists(d / "new/other"));
  CHECK(exists(d / "new/deeper"));
}

TEST_CASE("what a signal removes: the temporaries and created directories of every live Output") {
  TempDir d;
  {
    ex::Output a(d / "s1/a.csv"), b(d / "b.csv");
    CHECK(temporaries(d.path) == 2);
    ex::Output::remove_all_temporaries();  // what the handler does, without dying
    CHECK(temporaries(d.path) == 0);
    CHECK_FALSE(exists(d / "s1"));
  }
  {  // two outputs in one new directory, and in two new directories of one new parent: the
     // first output's directories are not empty until the second's temporary is gone
    ex::Output a(d / "new/o.csv"), b(d / "new/f.csv");
    ex::Output c(d / "d1/d2/o.csv"), e(d / "d1/d3/f.csv");
    ex::Output::remove_all_temporaries();
    CHECK(temporaries(d.path) == 0);
    CHECK_FALSE(exists(d / "new"));
    CHECK_FALSE(exists(d / "d1"));
  }
  // A real signal in a child: SIGUSR1 (not one the test framework handles) kills it and cleans.
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    {
      ex::Output out(d / "s2/deep/c.csv");
      out.line("x");
      ::raise(SIGUSR1);
    }
    ::_exit(0);  // not reached if the handler works
  }
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  CHECK(WIFSIGNALED(status));
  CHECK(WTERMSIG(status) == SIGUSR1);
  CHECK_FALSE(exists(d / "s2"));
  CHECK(temporaries(d.path) == 0);
}

TEST_CASE("Output fails in the constructor for a path it cannot write") {
  TempDir d;
  put(d / "file", "x\n");
  CHECK(contains(error_of([&] { ex::Output out(d / "file/x.csv"); }), "Not a directory"));
  REQUIRE(::mkdir((d / "dir").c_str(), 0777) == 0);
  CHECK(error_of([&] { ex::Output out(d / "dir/", "-o"); }) == "-o '" + (d / "dir/") + "' is a directory; give a file name");
  CHECK(contains(error_of([&] { ex::Output out(d / "dir"); }), "is a directory; give a file name"));
  CHECK(contains(error_of([&] { ex::Output out(d / "dir/.."); }), "is a directory"));
  CHECK(temporaries(d.path) == 0);
}

TEST_CASE("Cli integers: written as integers or as exact reals, within range") {
  long v = 5;
  CHECK(parse_integer("1e6", v) == 0);
  CHECK(v == 1000000);
  CHECK(parse_integer("2.0e3", v) == 0);
  CHECK(v == 2000);
  CHECK(parse_integer("42", v) == 0);
  CHECK(v == 42);
  CHECK(parse_integer("3.7", v) == 2);
  CHECK(parse_integer("1e30", v) == 2);
  CHECK(parse_integer("1e7", v) == 0);
  CHECK(parse_integer("1.5e7", v) == 2);  // beyond the range
  CHECK(parse_integer("0x10", v) == 2);
  CHECK(parse_integer("12abc", v) == 2);
  CHECK(parse_integer("nan", v) == 2);
  CHECK(parse_integer("", v) == 2);
  CHECK(v == 10000000);  // refused values leave it alone
}

TEST_CASE("Cli reals: a subnormal in range is the number written; an overflow is refused") {
  double x = 0;
  CHECK(ex::Cli::to_real("5e-324", x));  // strtod says ERANGE for an underflow: still this number
  CHECK(x > 0);
  CHECK(x == std::numeric_limits<double>::denorm_min());
  CHECK(ex::Cli::to_real("1e-310", x));
  CHECK(x == 1e-310);
  CHECK(ex::Cli::to_real("-1e-310", x));
  CHECK(x == -1e-310);
  CHECK(ex::Cli::to_real("1e-400", x));  // below every subnormal: 0, which the flag's range then judges
  CHECK(x == 0);
  CHECK_FALSE(ex::Cli::to_real("1e400", x));
  CHECK_FALSE(ex::Cli::to_real("-1e400", x));
}

TEST_CASE("Cli file names: a value that starts with - is a forgotten value, except - itself") {
  const auto parse = [](std::vector<std::string> args, std::string& file) {
    ex::Cli cli("t", "usage");
    long n = 5;
    cli.integer("--n", n, 2, 100, "count");
    cli.text("--output", file, "FILE", "where", "-o");
    args.insert(args.begin(), "t");
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    std::streambuf* old = std::cerr.rdbuf();
    std::stringstream sink;
    std::cerr.rdbuf(sink.rdbuf());
    try {
      cli.parse(int(argv.size()), argv.data());
    } catch (const ex::Exit& e) {
      std::cerr.rdbuf(old);
      return sink.str();
    }
    std::cerr.rdbuf(old);
    return std::string("ok");
  };
  std::string file = "x.csv";
  CHECK(contains(parse({"-o", "--n", "51"}, file), "--output expects a non-empty FILE (not starting with -; write ./-x "
                                                   "for a file named -x), got '--n'"));
  CHECK(file == "x.csv");
  CHECK(contains(parse({"-o", "-x"}, file), "got '-x'"));
  CHECK(parse({"-o", "-"}, file) == "ok");
  CHECK(file == "-");
  CHECK(parse({"-o", "./-x"}, file) == "ok");
  CHECK(file == "./-x");
}

TEST_CASE("Cli --help lists a choice's words and a number's range, in the words of its refusal") {
  std::string method = "cspm", file = "out.csv";
  long n = 501;
  double cfl = 0.3, jitter = 0;
  std::vector<double> hs = {1.2, 1.5};
  ex::Cli cli("t", "usage");
  cli.choice("--method", method, {"cspm", "fd", "sbp"}, "how");
  cli.integer("--n", n, 3, 1000, "particles");
  cli.real("--cfl", cfl, 0, 10, "c dt / dx", true);
  cli.real("--jitter", jitter, 0, 0.5, "J", false, true);
  cli.reals("--h-ratios", hs, 0.5, 3, "h / dx", true);
  cli.text("--field", file, "FILE", "also this file");
  char a0[] = "t", a1[] = "--help";
  char* argv[] = {a0, a1};
  std::stringstream out;
  std::streambuf* old = std::cout.rdbuf(out.rdbuf());
  int status = -1;
  try {
    cli.parse(2, argv);
  } catch (const ex::Exit& e) {
    status = e.status;
  }
  std::cout.rdbuf(old);
  CHECK(status == 0);
  CHECK(contains(out.str(), "--method WORD"));
  CHECK(contains(out.str(), "how (one of cspm|fd|sbp; default cspm)"));
  CHECK(contains(out.str(), "particles (an integer from 3 to 1000; default 501)\n"));
  CHECK(contains(out.str(), "c dt / dx (a number in (0, 10]; default 0.3)\n"));
  CHECK(contains(out.str(), "J (a number in [0, 0.5); default 0)\n"));
  CHECK(contains(out.str(), "h / dx (a comma-separated list of numbers in (0.5, 3]; default 1.2,1.5)\n"));
  CHECK(contains(out.str(), "also this file (default out.csv)\n"));  // a file's rule is for its refusal
}

TEST_CASE("run() names the flag that sets h only if the program has it") {
  std::stringstream err;
  std::streambuf* old = std::cerr.rdbuf(err.rdbuf());
  ex::Cli cli("t", "usage");
  double h = 1;
  cli.real("--h-test-flag", h, 0, 10, "h");
  const auto fails = [] { throw std::runtime_error("too few neighbours: use a larger h"); };
  const int s1 = ex::run("t", fails, "--h-test-flag");
  const int s2 = ex::run("t", fails, "--no-such-flag");
  std::cerr.rdbuf(old);
  CHECK(s1 == 2);
  CHECK(s2 == 2);
  CHECK(contains(err.str(), "larger h (h is set by --h-test-flag)\n"));
  CHECK(contains(err.str(), "larger h\n"));
  CHECK_FALSE(contains(err.str(), "--no-such-flag"));
}

TEST_CASE("step_count refuses runaway and empty runs") {
  CHECK(ex::step_count(1, 0.1, "--t-end / --cfl") == 10);
  CHECK(ex::step_count(0.3, 0.1, "--t-end / --cfl") == 3);  // 2.9999999999999996: not one step short
  CHECK(ex::step_count(1, 0.3, "--t-end / --cfl") == 3);
  const std::string big = error_of([] { ex::step_count(1, 1e-300, "--t-end / --cfl"); });
  CHECK(contains(big, "--t-end / --cfl"));
  CHECK(contains(big, "more than"));
  CHECK(contains(error_of([] { ex::step_count(1e300, 1e-300, "--t-end / --cfl"); }), "--t-end / --cfl"));  // inf
  CHECK(contains(error_of([] { ex::step_count(1, 0, "--t-end / --cfl"); }), "--t-end / --cfl"));
  CHECK(contains(error_of([] { ex::step_count(NAN, 1, "--t-end / --cfl"); }), "--t-end / --cfl"));
  CHECK(contains(error_of([] { ex::step_count(1e13, 1, "--t-end"); }), "more than"));
  CHECK(error_of([] { ex::step_count(1e-9, 2e-8, "--t-end / --cfl"); }) ==
        "--t-end 1e-09 is shorter than one step dt = 2e-08 (--t-end / --cfl)");
  CHECK(contains(error_of([] { ex::step_count(0, 1, "--t-end"); }), "shorter than one step"));
}

TEST_CASE("Work::check refuses what cannot fit and announces long runs") {
  TempDir d;
  ex::Work w;
  w.memory = 1e30;
  CHECK(contains(error_of([&] { w.check("t", d / "a.csv"); }), "of memory"));
  w.memory = ex::available_memory() * 2;
  CHECK(contains(error_of([&] { w.check("t", d / "a.csv"); }), "available"));
  w.memory = 1e6;
  CHECK(error_of([&] { w.check("t", d / "a.csv"); }).empty());
  w.bytes = 1e30;
  CHECK(contains(error_of([&] { w.check("t", d / "a.csv"); }), "free on its file system"));
  CHECK(contains(error_of([&] { w.check("t", d / "new/dir/a.csv"); }), "free on its file system"));
  std::string said;  // standard output: no limit known, so it is only announced (10³⁰ bytes to write)
  CHECK(error_of([&] { said = stderr_of([&] { w.check("t", "-"); }); }).empty());
  CHECK(contains(said, "t: about "));
  CHECK(contains(said, "years of work"));
  // A second output is checked on its own file system; an estimate up to 12 times the free
  // space may still fit (its floor is 2 characters a number), so only beyond that is refused.
  w.bytes = 1e3;
  w.other_outputs = {{d / "field.csv", 1e30}};
  CHECK(contains(error_of([&] { w.check("t", d / "a.csv"); }), "'" + (d / "field.csv") + "' would be at least"));
  const double space = ex::free_bytes(d.path);
  REQUIRE(space > 0);
  w.other_outputs = {{d / "field.csv", 6 * space}};
  CHECK(error_of([&] { said = stderr_of([&] { w.check("t", d / "a.csv"); }); }).empty());
  CHECK(contains(said, "of work"));  // writing 6 times the free space takes long: announced
  w.other_outputs = {{d / "field.csv", 13 * space}};
  CHECK_FALSE(error_of([&] { w.check("t", d / "a.csv"); }).empty());
  w.other_outputs.clear();
  // A long run: one line on stderr (captured through a file on fd 2).
  w.particle_steps = 1e10;
  CHECK(w.seconds() == doctest::Approx(100));
  std::fflush(stderr);
  const int saved = ::dup(2), fd = ::open((d / "err").c_str(), O_WRONLY | O_CREAT, 0600);
  ::dup2(fd, 2);
  w.check("prog", d / "a.csv");
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  ::close(fd);
  CHECK(slurp(d / "err") == "prog: about 1.7 min of work (1e+10 particle-steps, 0 rows, 1.00 kB); --progress shows progress\n");
}

TEST_CASE("Progress prints a line per update, 100% at the end, nothing when disabled") {
  std::FILE* f = std::tmpfile();
  REQUIRE(f);
  {
    ex::Progress p(100, true, f);
    p.tick(37);
    for (int i = 38; i < 100; ++i) p.tick(i);  // within half a second: no more lines
    p.tick(100);
  }
  std::rewind(f);
  char buf[256] = {};
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  const std::string s(buf, n);
  CHECK(s.rfind("  37% done, ", 0) == 0);
  CHECK(contains(s, " elapsed, "));
  CHECK(contains(s, " left\n"));
  CHECK(contains(s, "\n  100% done, "));
  CHECK(std::count(s.begin(), s.end(), '\n') == 2);
  std::fclose(f);

  std::FILE* g = std::tmpfile();
  {
    ex::Progress p(10, false, g);  // not a terminal, no flag: silent
    CHECK_FALSE(p.enabled());
    for (int i = 0; i <= 10; ++i) p.tick(i);
  }
  CHECK(std::ftell(g) == 0);
  std::fclose(g);
}

TEST_CASE("human-readable sizes and durations") {
  CHECK(ex::human_bytes(512) == "512 B");
  CHECK(ex::human_bytes(1234567) == "1.23 MB");
  CHECK(ex::human_bytes(45.6e9) == "45.6 GB");
  CHECK(ex::human_seconds(0.35) == "0.35 s");
  CHECK(ex::human_seconds(45) == "45 s");
  CHECK(ex::human_seconds(150) == "2.5 min");
  CHECK(ex::human_seconds(7200) == "2.0 h");
  CHECK(ex::human_seconds(3 * 86400) == "3.0 days");
}

TEST_CASE("Work's one-statement form sets the fields the programs set one by one") {
  // fig4's estimate: 1e6 particle-steps, 100 rows of 4 numbers, 3.2 kB kept, a field file of
  // 50 rows of 6 numbers beside it.
  const ex::Work w = ex::Work(1e6, 100, 4, 3.2e3).counted_in("kernel sums").ns_each(7).noting("at most")
                         .no_progress_flag().also_writing("field.csv", 50, 6);
  CHECK(w.particle_steps == 1e6);
  CHECK(w.rows == 150);  // the field's rows count with the history's
  CHECK(w.bytes == ex::Work::csv_bytes(100, 4));
  CHECK(w.memory == 3.2e3);
  CHECK(std::string(w.unit) == "kernel sums");
  CHECK(w.ns == 7);
  CHECK(w.note == "at most");
  CHECK(w.progress_flag.empty());
  REQUIRE(w.other_outputs.size() == 1);
  CHECK(w.other_outputs[0].first == "field.csv");
  CHECK(w.other_outputs[0].second == ex::Work::csv_bytes(50, 6));  // against its own file system
  CHECK(ex::Work(1, 10, 2, 0).also_writing("", 5, 3).other_outputs.empty());  // "" for none
}

TEST_CASE("Work names its unit, its note and the progress flag; its time includes the writing") {
  ex::Work w;
  w.bytes = 1e9;  // writing alone: ns_per_byte each
  CHECK(w.seconds() == doctest::Approx(1e9 * ex::Work::ns_per_byte * 1e-9));
  w.bytes = 1e3;
  w.particle_steps = 4e9;
  w.ns = 5;
  CHECK(w.seconds() == doctest::Approx(20).epsilon(1e-6));
  w.unit = "kernel sums";
  w.note = "at most";
  w.progress_flag = "";
  TempDir d;
  std::fflush(stderr);
  const int saved = ::dup(2), fd = ::open((d / "err").c_str(), O_WRONLY | O_CREAT, 0600);
  ::dup2(fd, 2);
  w.check("prog", d / "a.csv");
  w.progress_flag = "--progress";
  w.check("prog", d / "a.csv");
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  ::close(fd);
  CHECK(slurp(d / "err") == "prog: about 20 s of work (4e+09 kernel sums, 0 rows, 1.00 kB; at most)\n"
                            "prog: about 20 s of work (4e+09 kernel sums, 0 rows, 1.00 kB; at most); --progress shows progress\n");
}

TEST_CASE("band_width is the band width of the operators built on the layout, without building one") {
  for (const sph::Kernel* K : sph::kernels())
    for (double h_ratio : {0.6, 1.0, 1.5, 2.5})
      for (int which = 0; which < 3; ++which) {
        methods::Layout L;
        L.graded = which == 1;
        L.jitter = which == 2 ? 0.3 : 0;
        L.seed = 7;
        const sph::Vec x = L.on(0, 1, 1001);
        const sph::Particles P(x, h_ratio * sph::mean_spacing(x), *K);
        CAPTURE(std::string(K->name));
        CAPTURE(h_ratio);
        CAPTURE(which);
        CHECK(ex::band_width(P) == sph::neighbour_operator(P).width);
        CHECK(ex::band_width(L, 1001, h_ratio, *K) == sph::neighbour_operator(P).width);
      }
  // Beyond 100001 particles the count is taken at 100001 (h scales with the spacing).
  methods::Layout uniform;
  CHECK(ex::band_width(uniform, 100000000, 1.5, sph::cubic) == ex::band_width(uniform, 100001, 1.5, sph::cubic));
  CHECK(ex::band_width(uniform, 5, 100, sph::cubic) == 5);  // every particle a neighbour of every other
  CHECK(ex::operator_bytes(1000, 7) == 1000 * (7 * 8 + 8));
}
