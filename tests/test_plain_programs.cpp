// The plain programs (examples/figures/fig4_plain.cpp, fig5_plain.cpp: the paper's Figs. 4 and 5
// on sph.hpp alone) against the full ones at their defaults: the same CSV to round-off and the
// same summary numbers, so that the short file a student reads cannot drift from what the full
// program computes. The programs are run as built (./examples/, or $EXAMPLES: make sanitize).
#include <doctest/doctest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::string program(const std::string& name) {
  const char* dir = std::getenv("EXAMPLES");
  return std::string(dir ? dir : "./examples") + "/" + name;
}

struct Ran {
  int status;
  std::string out;  // standard output
};
Ran run(const std::string& command) {
  std::FILE* p = popen(command.c_str(), "r");
  REQUIRE_MESSAGE(p, "cannot run " << command);
  std::string out;
  char buf[4096];
  for (std::size_t got; (got = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, got);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::vector<std::vector<std::string>> csv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> row;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) row.push_back(cell);
    rows.push_back(row);
  }
  return rows;
}

// The line of a summary that contains `needle`.
std::string line_with(const std::string& text, const std::string& needle) {
  const auto at = text.find(needle);
  REQUIRE_MESSAGE(at != std::string::npos, "no line with '" << needle << "' in:\n" << text);
  const auto start = text.rfind('\n', at) == std::string::npos ? 0 : text.rfind('\n', at) + 1;
  return text.substr(start, text.find('\n', at) - start);
}
// The numbers of a line, in order.
std::vector<double> numbers(const std::string& line) {
  std::vector<double> v;
  for (const char* c = line.c_str(); *c;) {
    char* end;
    const double x = std::strtod(c, &end);
    if (end != c && (std::isdigit(static_cast<unsigned char>(*c)) || *c == '.')) {
      v.push_back(x);
      c = end;
    } else {
      ++c;
    }
  }
  return v;
}

std::string temporary_folder() {
  char name[] = "/tmp/test_plain.XXXXXX";
  REQUIRE(mkdtemp(name) != nullptr);
  return name;
}

// Every numeric cell of a against b: the same shape and header, the text columns equal, the
// numbers within tol; returns the largest difference.
double largest_difference(const std::vector<std::vector<std::string>>& a, const std::vector<std::vector<std::string>>& b) {
  REQUIRE(a.size() == b.size());
  REQUIRE(a.size() > 2);
  CHECK(a[0] == b[0]);
  double most = 0;
  for (std::size_t r = 1; r < a.size(); ++r) {
    REQUIRE(a[r].size() == b[r].size());
    for (std::size_t k = 0; k < a[r].size(); ++k) {
      char* end;
      const double x = std::strtod(a[r][k].c_str(), &end);
      if (*end) {
        CHECK(a[r][k] == b[r][k]);  // a text column (the case)
        continue;
      }
      most = std::max(most, std::abs(x - std::strtod(b[r][k].c_str(), nullptr)));
    }
  }
  return most;
}

}  // namespace

TEST_CASE("fig4_plain computes what fig4_stress_wave computes at the paper's parameters") {
  const std::string d = temporary_folder();
  const Ran plain = run(program("fig4_plain") + " -o " + d + "/plain.csv");
  const Ran full = run(program("fig4_stress_wave") + " -o " + d + "/full.csv");
  REQUIRE(plain.status == 0);
  REQUIRE(full.status == 0);
  // The history in GPa against a pulse of 1 GPa: round-off only (measured 7e-14).
  const double most = largest_difference(csv(d + "/plain.csv"), csv(d + "/full.csv"));
  INFO("largest difference of the histories: " << most << " GPa");
  CHECK(most <= 1e-10);
  for (const char* needle : {"steps to t =", "    cspm ", "    modal ", "largest |sigma| at the probe:"})
    CHECK(numbers(line_with(plain.out, needle)) == numbers(line_with(full.out, needle)));
  std::system(("rm -rf " + d).c_str());
}

TEST_CASE("fig5_plain computes what fig5_heat computes at the paper's parameters") {
  const std::string d = temporary_folder();
  const Ran plain = run(program("fig5_plain") + " -o " + d + "/plain.csv");
  const Ran full = run(program("fig5_heat") + " -o " + d + "/full.csv");
  REQUIRE(plain.status == 0);
  REQUIRE(full.status == 0);
  // The profiles and the exact solution, of a temperature of 1: round-off and the last terms of
  // the exact series (measured 1e-14).
  const double most = largest_difference(csv(d + "/plain.csv"), csv(d + "/full.csv"));
  INFO("largest difference of the profiles: " << most);
  CHECK(most <= 1e-12);
  for (const char* needle : {"  both-hot: dt =", "  insulated: dt ="})
    CHECK(numbers(line_with(plain.out, needle)) == numbers(line_with(full.out, needle)));
  // The largest errors at each output time (printed to 5 digits, so compared as numbers: the
  // last is 1.7e-11, where the exact series' last terms show).
  const auto errors = [](const std::string& text) {
    std::vector<double> e;
    std::stringstream s(text);
    for (std::string line; std::getline(s, line);)
      if (line.size() > 4 && line.rfind("    ", 0) == 0 && line.find("t [s]") == std::string::npos) {
        const std::vector<double> v = numbers(line);
        if (v.size() == 2) e.push_back(v[1]);
      }
    return e;
  };
  const std::vector<double> a = errors(plain.out), b = errors(full.out);
  REQUIRE(a.size() == 14);
  REQUIRE(b.size() == 14);
  for (std::size_t k = 0; k < a.size(); ++k) CHECK(std::abs(a[k] - b[k]) <= 1e-12);
  std::system(("rm -rf " + d).c_str());
}

TEST_CASE("plate_plain computes what plate_heat --case both computes at its defaults") {
  const std::string d = temporary_folder();
  const Ran plain = run(program("plate_plain") + " -o " + d + "/plain.csv");
  const Ran full = run(program("plate_heat") + " --case both -o " + d + "/full.csv");
  REQUIRE(plain.status == 0);
  REQUIRE(full.status == 0);
  // The fields are the same operations in the same order (the same bits); the exact product
  // differs by the last terms of the two series (measured 3e-15).
  const double most = largest_difference(csv(d + "/plain.csv"), csv(d + "/full.csv"));
  INFO("largest difference of the fields: " << most);
  CHECK(most <= 1e-12);
  // The step and the largest error at each time: plain's "all-hot: dt = …" line and table rows
  // against the full program's table (n, N, dt, 2/rho, steps; t, n, error).
  for (const char* c : {"all-hot", "insulated"}) {
    const std::vector<double> p = numbers(line_with(plain.out, std::string("  ") + c + ": dt ="));
    const std::vector<double> f = numbers(line_with(full.out.substr(full.out.find(std::string("  ") + c + ":")), "  1681 "));
    REQUIRE(p.size() == 5);  // dt, the factor, the 2 of 2/rho, 2/rho, steps
    REQUIRE(f.size() == 5);
    CHECK(std::abs(p[0] - f[2]) <= 1e-3 * f[2]);  // printed to 4 and 5 digits
    CHECK(std::abs(p[3] - f[3]) <= 1e-3 * f[3]);
    CHECK(p[4] == f[4]);
  }
  const auto errors = [](const std::string& text) {
    std::vector<double> e;
    std::stringstream s(text);
    for (std::string line; std::getline(s, line);) {
      const std::vector<double> v = numbers(line);
      if (line.find("e-") != std::string::npos && (v.size() == 2 || v.size() == 3) && line.find("dt") == std::string::npos)
        e.push_back(v.back());  // the error, last on the line
    }
    return e;
  };
  const std::vector<double> a = errors(plain.out), b = errors(full.out);
  REQUIRE(a.size() == 10);
  REQUIRE(b.size() == 10);
  for (std::size_t k = 0; k < a.size(); ++k) CHECK(std::abs(a[k] - b[k]) <= 1e-4 * b[k]);
  std::system(("rm -rf " + d).c_str());
}

TEST_CASE("the plain programs replace only a new file or a regular one the user may write, and fail on a lost summary") {
  // (the full programs write devices and fifos through; the plain ones refuse them rather than
  // replace them with a regular file). Fake devices and a fifo, made in a temporary folder.
  const std::string d = temporary_folder();
  REQUIRE(std::system(("cd " + d + " && mknod nul c 1 3 && mknod full c 1 7 && mkfifo fifo && echo mine > "
                       "p.csv.tmp && echo old > ro.csv && chmod 444 ro.csv && chmod 777 .").c_str()) == 0);
  const auto kind = [&](const std::string& f) { return run("stat -c %F " + d + "/" + f).out; };
  const auto cat = [&](const std::string& f) { return run("cat " + d + "/" + f).out; };
  for (const char* name : {"fig4_plain", "fig5_plain", "plate_plain"}) {
    CAPTURE(name);
    const std::string p = program(name);
    CHECK(run(p + " -o " + d + "/nul 2>" + d + "/nul").status == 2);
    CHECK(kind("nul") == "character special file\n");
    CHECK(run(p + " -o " + d + "/fifo 2>" + d + "/nul").status == 2);
    CHECK(kind("fifo") == "fifo\n");
    CHECK(run(p + " -o " + d + "/p.csv 2>" + d + "/nul").status == 2);  // its temporary's name is taken
    CHECK(cat("p.csv.tmp") == "mine\n");
    CHECK(run("test -e " + d + "/p.csv").status == 1);
    CHECK(run("echo linked > " + d + "/h1.csv && ln -f " + d + "/h1.csv " + d + "/h2.csv").status == 0);
    CHECK(run(p + " -o " + d + "/h1.csv 2>" + d + "/nul").status == 2);  // a replacement would split the two names
    CHECK(cat("h2.csv") == "linked\n");
    CHECK(run(p + " -o " + d + "/k.csv > " + d + "/full 2>" + d + "/nul").status == 2);  // the summary lost
    CHECK(run("test -e " + d + "/k.csv").status == 1);
    if (run("id -u").out == "0\n") {  // as an unprivileged user, a write-protected file
      CHECK(run("setpriv --reuid=65534 --regid=65534 --clear-groups " + p + " -o " + d + "/ro.csv > " + d + "/nul 2>&1").status == 2);
      CHECK(cat("ro.csv") == "old\n");
    }
    CHECK(run(p + " -o " + d + "/new.csv > " + d + "/nul").status == 0);
    CHECK(run("ls " + d + " | grep -c tmp").out == "1\n");  // p.csv.tmp alone
  }
  std::system(("rm -rf " + d).c_str());
}
