// What an Output refuses before any work, and what a program's run (ex::run) never loses: the
// summary and the CSV kept apart however the streams are redirected, descriptors 0-2 never handed
// to a CSV, all outputs moved into place together or none, no write-protected file replaced and
// no set-user-ID bit copied, the sticky, append-only, immutable and read-only cases found before
// the work, long names, and two runs making the same new directories at once. Everything happens
// in a fresh temporary directory; the unprivileged cases run in a child as the user nobody
// (skipped when this test does not run as root).
#include <doctest/doctest.h>

#include <fcntl.h>
#include <linux/fs.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "tests/files.hpp"
#include "examples/support/cli.hpp"
#include "examples/support/output.hpp"

namespace {
using namespace files;

// In a child: its messages on standard error (expected, checked by status) go to a removed file.
void quiet_stderr() {
  char name[] = "/tmp/test_output_child_XXXXXX";
  const int fd = ::mkstemp(name);
  if (fd >= 0) {
    ::unlink(name);
    ::dup2(fd, 2);
    ::close(fd);
  }
}
// f run in a child process as the user nobody; what it returns (a message) comes back through a
// pipe. "skip" when this process may not become nobody (not root).
std::string as_nobody(const std::function<std::string()>& f) {
  if (::geteuid() != 0) return "skip";
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::close(fds[0]);
    quiet_stderr();
    std::string said = ::setgid(65534) == 0 && ::setuid(65534) == 0 ? f() : "skip";
    if (::write(fds[1], said.data(), said.size()) < 0) ::_exit(1);
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string said;
  char buf[512];
  for (ssize_t k; (k = ::read(fds[0], buf, sizeof buf)) > 0;) said.append(buf, std::size_t(k));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return said;
}
std::string refusal(const std::string& path) {
  return error_of([&] { ex::Output out(path); });
}
// A program's body run by ex::run in a child (ex::run defers every rename to its end, for the
// whole process): its exit status.
int run_in_child(const std::function<void()>& body, const std::function<void()>& before = [] {}) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    quiet_stderr();
    before();
    ::_exit(ex::run("t", body));
  }
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}
// Sets or clears an inode flag (chattr +a, +i); false when not permitted here.
bool set_flag(const std::string& p, int flag, bool on) {
  const int fd = ::open(p.c_str(), O_RDONLY);
  if (fd < 0) return false;
  int flags = 0;
  bool ok = ::ioctl(fd, FS_IOC_GETFLAGS, &flags) == 0;
  flags = on ? flags | flag : flags & ~flag;
  ok = ok && ::ioctl(fd, FS_IOC_SETFLAGS, &flags) == 0;
  ::close(fd);
  return ok;
}
}  // namespace

TEST_CASE("the CSV and the summary never share a file") {
  TempDir d;
  const std::string both = d / "both.txt", err = d / "err.txt";
  std::string e1, e2;
  {  // -o - with 2>&1 into a file
    Redirect out(1, both), er(2, both);
    e1 = error_of([] { ex::Output o("-"); });
  }
  CHECK(contains(e1, "standard output and standard error are the same file (2>&1)"));
  {  // -o F with 2> F
    Redirect er(2, err);
    e2 = refusal(err);
  }
  CHECK(contains(e2, "it is where standard error goes (2> it)"));
  CHECK(slurp(both).empty());
}

TEST_CASE("descriptors 0-2 closed by the caller are never given to a CSV") {
  TempDir d;
  const std::string p = d / "x.csv";
  const int status = run_in_child(
      [&] {
        ex::Output out(p);
        std::fprintf(stderr, "warning: said on standard error\n");
        out.line("x,u");
        out.commit();
      },
      [] { ::close(2); });
  CHECK(status == 0);
  CHECK(slurp(p) == "x,u\n");
  // -o - with standard output closed (>&-): refused, for the CSV would go to /dev/null unseen
  const auto to_stdout = [] {
    ex::Output out("-");
    out.line("x,u");
    out.commit();
  };
  CHECK(run_in_child(to_stdout, [] { ::close(1); }) == 2);
  CHECK(run_in_child(to_stdout, [&] { ::dup2(::open((d / "out").c_str(), O_WRONLY | O_CREAT, 0666), 1); }) == 0);
  CHECK(slurp(d / "out") == "x,u\n");
}

TEST_CASE("a run that fails anywhere replaces none of its outputs") {
  TempDir d;
  const std::string keep = d / "keep.csv", field = d / "field.csv", full = d / "full";
  put(keep, "old\n");
  put(field, "old field\n");
  const auto two_outputs = [&](const std::string& second) {
    return [&, second] {
      ex::Output o(keep, "-o");
      o.line("new");
      o.commit();
      ex::Output f(second, "--field");
      for (int i = 0; i < 20000; ++i) f.row({double(i)});
      f.commit();
      std::printf("summary\n");
    };
  };
  if (::mknod(full.c_str(), S_IFCHR | 0666, makedev(1, 7)) == 0) {
    CHECK(run_in_child(two_outputs(full)) == 2);  // the second output's flush fails after the first's commit
    CHECK(slurp(keep) == "old\n");
    // the summary lost (standard output full): nothing replaced either
    CHECK(run_in_child(two_outputs(field), [&] { ::dup2(::open(full.c_str(), O_WRONLY), 1); }) == 2);
    CHECK(slurp(keep) == "old\n");
    CHECK(slurp(field) == "old field\n");
  } else {
    MESSAGE("mknod not permitted: the full-device cases are skipped");
  }
  CHECK(run_in_child([&] {
          ex::Output o(keep);
          o.line("new");
          o.commit();
          throw std::runtime_error("failed after the commit");
        }) == 2);
  CHECK(slurp(keep) == "old\n");
  CHECK(temporaries(d.path) == 0);
  CHECK(run_in_child(two_outputs(field), [&] { ::dup2(::open((d / "log").c_str(), O_WRONLY | O_CREAT, 0666), 1); }) == 0);
  CHECK(slurp(keep) == "new\n");  // a run that succeeds moves both into place
  CHECK(slurp(field).substr(0, 2) == "0\n");
}

TEST_CASE("a write-protected file is refused, and no set-user-ID bit is ever copied") {
  TempDir d;
  REQUIRE(::chmod(d.path.c_str(), 0777) == 0);
  const std::string ro = d / "ro.csv";
  put(ro, "mine\n");
  const std::string said = as_nobody([&] {
    put(d / "own.csv", "x\n");
    ::chmod((d / "own.csv").c_str(), 0444);
    return refusal(d / "own.csv");
  });
  if (said != "skip") {
    CHECK(contains(said, "it is write-protected (mode 444); a shell would refuse to overwrite it too"));
    CHECK(slurp(d / "own.csv") == "x\n");
  }
  REQUIRE(::chmod(ro.c_str(), 04755) == 0);
  {
    ex::Output out(ro);
    out.line("new");
    out.commit();
  }
  CHECK((info(ro).st_mode & 07777) == 0755);
  // root replacing another user's file keeps its owner, as a shell's > would
  if (::geteuid() == 0) {
    REQUIRE(::chown(ro.c_str(), 65534, 65534) == 0);
    {
      ex::Output out(ro);
      out.line("root's");
      out.commit();
    }
    CHECK(info(ro).st_uid == 65534);
    CHECK(info(ro).st_gid == 65534);
    CHECK(slurp(ro) == "root's\n");
  }
}

TEST_CASE("a file that cannot be replaced is found before the work") {
  TempDir d;
  REQUIRE(::chmod(d.path.c_str(), 0777) == 0);
  SUBCASE("another user's file in a sticky directory") {
    const std::string sticky = d / "sticky";
    REQUIRE(::mkdir(sticky.c_str(), 0777) == 0);
    REQUIRE(::chmod(sticky.c_str(), 01777) == 0);
    put(sticky + "/root.csv", "root's\n");
    REQUIRE(::chmod((sticky + "/root.csv").c_str(), 0666) == 0);
    // as a shell's > would: written over in place (it may not be replaced), the old contents
    // kept until the commit
    const std::string said = as_nobody([&] {
      return error_of([&] {
        ex::Output out(sticky + "/root.csv");
        if (!out.direct()) throw std::runtime_error("not in place");
        out.line("nobody's");
        if (slurp(sticky + "/root.csv") != "root's\n") throw std::runtime_error("written before commit");
        out.commit();
      });
    });
    if (said != "skip") {
      CHECK(said.empty());
      CHECK(slurp(sticky + "/root.csv") == "nobody's\n");
      CHECK(info(sticky + "/root.csv").st_uid == 0);  // still root's file
    }
    CHECK(refusal(sticky + "/root.csv").empty());  // its owner may replace it
  }
  SUBCASE("another user's file this user may not write") {
    put(d / "root.csv", "root's\n");
    REQUIRE(::chmod((d / "root.csv").c_str(), 0644) == 0);
    const std::string said = as_nobody([&] { return refusal(d / "root.csv"); });
    if (said != "skip") {
      CHECK(contains(said, "it belongs to another user (uid 0, mode 644) who has not let you write it"));
      CHECK_FALSE(contains(said, "chmod"));  // (not this user's to change)
    }
  }
  SUBCASE("a file with hard links: written over in place, so that every name sees the new contents") {
    put(d / "a.csv", "old\n");
    REQUIRE(::link((d / "a.csv").c_str(), (d / "b.csv").c_str()) == 0);
    {  // a second output refused (the same file by its other name): the run ends, and no note said
      Redirect notes(2, d / "refused.txt");
      ex::Output out(d / "a.csv");
      CHECK_THROWS(ex::Output(d / "b.csv", "--field"));
    }
    CHECK_FALSE(contains(slurp(d / "refused.txt"), "written in place"));
    CHECK(slurp(d / "a.csv") == "old\n");
    {
      Redirect notes(2, d / "notes.txt");
      ex::Output out(d / "a.csv");
      CHECK(out.direct());
      out.line("new");
      CHECK(slurp(d / "b.csv") == "old\n");  // nothing before the commit
      out.commit();
    }
    CHECK(slurp(d / "b.csv") == "new\n");
    CHECK(info(d / "a.csv").st_nlink == 2);
    CHECK(contains(slurp(d / "notes.txt"), "is written in place (it has 1 other name(s) (hard links)"));
    CHECK(temporaries(d.path) == 0);
  }
  SUBCASE("append-only and immutable files and directories") {
    const std::string dir = d / "append", file = d / "file.csv";
    REQUIRE(::mkdir(dir.c_str(), 0777) == 0);
    put(file, "x\n");
    if (!set_flag(dir, FS_APPEND_FL, true)) {
      MESSAGE("chattr not permitted here: the append-only cases are skipped");
      return;
    }
    const std::string in_dir = refusal(dir + "/x.csv");
    REQUIRE(set_flag(dir, FS_APPEND_FL, false));
    CHECK(contains(in_dir, "its directory '" + dir + "' is append-only (chattr +a): a file can be created there"));
    REQUIRE(set_flag(dir, FS_IMMUTABLE_FL, true));
    const std::string in_immutable = refusal(dir + "/x.csv");
    REQUIRE(set_flag(dir, FS_IMMUTABLE_FL, false));
    CHECK(contains(in_immutable, "its directory '" + dir + "' is immutable (chattr +i): no file can be created"));
    REQUIRE(set_flag(file, FS_IMMUTABLE_FL, true));
    const std::string immutable = refusal(file);
    REQUIRE(set_flag(file, FS_IMMUTABLE_FL, false));
    CHECK(contains(immutable, "it is immutable (chattr +i) and cannot be replaced"));
    REQUIRE(set_flag(file, FS_APPEND_FL, true));
    const std::string append = refusal(file);
    REQUIRE(set_flag(file, FS_APPEND_FL, false));
    CHECK(contains(append, "it is append-only (chattr +a) and cannot be replaced"));
    CHECK(temporaries(d.path) == 0);
  }
}

TEST_CASE("safe targets are written: a long name, a writable file in a read-only directory") {
  TempDir d;
  REQUIRE(::chmod(d.path.c_str(), 0777) == 0);
  const std::string name(250, 'n');  // with ".tmp.<pid>.<k>" over the 255 a name may have
  {
    ex::Output out(d / name);
    CHECK(out.temporary().rfind(d.path + "/.tmp.", 0) == 0);
    out.line("long");
    out.commit();
  }
  CHECK(slurp(d / name) == "long\n");
  const std::string ro = d / "ro";
  REQUIRE(::mkdir(ro.c_str(), 0777) == 0);
  put(ro + "/w.csv", "old\n");
  REQUIRE(::chmod((ro + "/w.csv").c_str(), 0666) == 0);
  REQUIRE(::chmod(ro.c_str(), 0555) == 0);
  const std::string said = as_nobody([&] {
    return error_of([&] {
      ex::Output out(ro + "/w.csv");
      if (!out.direct()) throw std::runtime_error("not in place");
      out.line("new");
      if (slurp(ro + "/w.csv") != "old\n") throw std::runtime_error("written before commit");
      out.commit();
    });
  });
  if (said != "skip") {
    CHECK(said.empty());
    CHECK(slurp(ro + "/w.csv") == "new\n");
  }
  REQUIRE(::chmod(ro.c_str(), 0777) == 0);
}

TEST_CASE("two runs making the same new directories at once: one that fails never makes the other fail") {
  // The first run abandons its output (a failure: it removes the directories it made, while
  // empty), the second commits into the same new directories at the same moment: the second must
  // succeed every time (it makes them again when they vanish under it).
  TempDir d;
  int failures = 0, missing = 0;
  for (int round = 0; round < 200; ++round) {
    const std::string base = d / ("r" + std::to_string(round));
    std::fflush(nullptr);
    pid_t pids[2];
    for (int k = 0; k < 2; ++k) {
      pids[k] = ::fork();
      REQUIRE(pids[k] >= 0);
      if (pids[k] == 0) {
        const std::string e = error_of([&] {
          ex::Output out(base + "/a/b/c/" + (k ? "y.csv" : "x.csv"));
          out.line("x");
          if (k) out.commit();
        });
        if (!e.empty()) std::fprintf(stderr, "round %d, run %d: %s\n", round, k, e.c_str());  // (said: a failure)
        ::_exit(e.empty() ? 0 : 1);
      }
    }
    for (pid_t pid : pids) {
      int status = 0;
      ::waitpid(pid, &status, 0);
      if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) ++failures;
    }
    if (!exists(base + "/a/b/c/y.csv") || exists(base + "/a/b/c/x.csv")) ++missing;
  }
  CHECK(failures == 0);
  CHECK(missing == 0);
}
