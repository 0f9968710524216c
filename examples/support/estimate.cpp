// estimate.cpp — the bodies of estimate.hpp's functions: the machine's limits read (memory,
// address space, free space), the announcement, and the progress line.
#include "examples/support/estimate.hpp"

#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "examples/support/output.hpp"  // fmt, final_target

namespace ex {

std::string human_bytes(double b) {
  const char* unit[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
  std::size_t k = 0;
  while (std::abs(b) >= 999.5 && k + 1 < sizeof unit / sizeof unit[0]) {
    b /= 1000;
    ++k;
  }
  char buf[48];
  if (!std::isfinite(b)) std::snprintf(buf, sizeof buf, "%g B", b);
  else if (k == 0) std::snprintf(buf, sizeof buf, "%.0f B", b);
  else std::snprintf(buf, sizeof buf, "%.*f %s", std::abs(b) < 9.995 ? 2 : std::abs(b) < 99.95 ? 1 : 0, b, unit[k]);
  return buf;
}

std::string human_seconds(double s) {
  char buf[48];
  if (!std::isfinite(s)) std::snprintf(buf, sizeof buf, "%g s", s);
  else if (s < 0.01) std::snprintf(buf, sizeof buf, "0 s");
  else if (s < 9.95) std::snprintf(buf, sizeof buf, "%.2g s", s);
  else if (s < 90) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 5400) std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
  else if (s < 2 * 86400) std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  else if (s < 365.25 * 86400) std::snprintf(buf, sizeof buf, "%.1f days", s / 86400);
  else std::snprintf(buf, sizeof buf, "%.3g years", s / (365.25 * 86400));
  return buf;
}

std::string human_count(double n) {
  char buf[48];
  std::snprintf(buf, sizeof buf, n < 1e6 ? "%.0f" : "%.3g", n);
  return buf;
}

std::size_t step_count(double t_end, double dt, const std::string& flags) {
  const auto g = [](double v) { return fmt(v, 6); };
  const std::string first = flags.substr(0, flags.find(' '));  // the flag of t_end
  if (!(dt > 0) || !std::isfinite(dt) || !(t_end >= 0) || !std::isfinite(t_end))
    throw std::runtime_error(flags + ": no step count for t_end = " + g(t_end) + " with dt = " + g(dt));
  const double r = t_end / dt * (1 + 1e-12);
  if (!std::isfinite(r) || r > max_steps)
    throw std::runtime_error(flags + ": t_end / dt = " + g(t_end) + " / " + g(dt) + " = " + g(r) +
                             " steps, more than the " + g(max_steps) + " a run may take");
  if (r < 1)
    throw std::runtime_error(first + " " + g(t_end) + " is shorter than one step dt = " + g(dt) +
                             (first == flags ? "" : " (" + flags + ")"));
  return std::size_t(std::floor(r));
}

double address_space_left() {
  rlimit limit{};
  if (::getrlimit(RLIMIT_AS, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return -1;
  std::ifstream statm("/proc/self/statm");
  double pages = 0;
  statm >> pages;
  return std::max(0.0, double(limit.rlim_cur) - pages * double(::sysconf(_SC_PAGESIZE)));
}

double available_memory() {
  std::ifstream meminfo("/proc/meminfo");
  std::string key, rest;
  double kb = 0, avail = 0;
  while (meminfo >> key >> kb && key != "MemAvailable:") std::getline(meminfo, rest);  // rest: " kB"
  if (key == "MemAvailable:") avail = kb * 1024;
  if (avail <= 0) {
    const long pages = ::sysconf(_SC_AVPHYS_PAGES), size = ::sysconf(_SC_PAGESIZE);
    if (pages > 0 && size > 0) avail = double(pages) * double(size);
  }
  std::ifstream max_in("/sys/fs/cgroup/memory.max"), cur_in("/sys/fs/cgroup/memory.current");
  double max = 0, cur = 0;
  if (max_in >> max && cur_in >> cur && max > cur && (avail <= 0 || max - cur < avail)) avail = max - cur;
  // A run's address space is about 1.2 times its resident peak (the allocator's arenas, threads'
  // stacks, the mapped program: measured on fig4's sbp builds), so a limit on it holds 1/1.25 of
  // its bytes of what the estimates count.
  const double space = address_space_left() / 1.25;
  if (space >= 0 && (avail <= 0 || space < avail)) avail = std::max(space, 1.0);  // (0 would mean unknown)
  return avail;
}

double free_bytes(const std::string& path) {
  std::string p = path.empty() ? "." : path;
  for (;;) {
    struct statvfs vfs;
    if (::statvfs(p.c_str(), &vfs) == 0) return double(vfs.f_bavail) * double(vfs.f_frsize);
    const auto slash = p.find_last_of('/');
    if (p == "/" || p == ".") return -1;
    p = slash == std::string::npos ? "." : slash == 0 ? "/" : p.substr(0, slash);
  }
}

void Work::check(const std::string& program, const std::string& output_path) const {
  const double mem = available_memory();
  if (mem > 0 && memory > mem)
    throw std::runtime_error("this run needs about " + human_bytes(memory) + " of memory (estimate), more than the " +
                             human_bytes(mem) + " available; make it smaller");
  std::vector<std::pair<std::string, double>> outputs = other_outputs;
  outputs.insert(outputs.begin(), {output_path, bytes});
  for (const auto& [path, size] : outputs) {
    if (!(size > 0) || path.empty() || path == "-") continue;
    struct stat st;
    const bool special = ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
    const std::string target = final_target(path);
    const auto slash = target.find_last_of('/');
    const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : target.substr(0, slash);
    const double space = special ? -1 : free_bytes(dir), least = size / 12;
    if (space >= 0 && least > space)
      throw std::runtime_error("'" + path + "' would be at least " + human_bytes(least) + " (about " + human_bytes(size) +
                               " estimated), more than the " + human_bytes(space) +
                               " free on its file system; write fewer rows");
  }
  if (seconds() > 10) {  // (the parts that are there: a build alone has no steps and no rows)
    std::string parts = particle_steps > 0 || rows > 0
                            ? human_count(particle_steps) + " " + unit + ", " + human_count(rows) + " rows, " + human_bytes(bytes)
                            : "";
    if (!note.empty()) parts += (parts.empty() ? "" : "; ") + note;
    std::fprintf(stderr, "%s: about %s of work (%s)%s%s\n", program.c_str(), human_seconds(seconds()).c_str(),
                 parts.c_str(), progress_flag.empty() ? "" : "; ",
                 progress_flag.empty() ? "" : (progress_flag + " shows progress").c_str());
    std::fflush(stderr);
  }
}

void Progress::tick(double done) {
  const bool last = done >= total_;
  if (!on_ || ended_ || (++calls_ % 64 != 1 && !last)) return;
  const double elapsed = std::chrono::duration<double>(clock::now() - start_).count();
  if (last ? !shown_ && elapsed < quiet_for_ : elapsed < quiet_for_ || elapsed - printed_at_ < 0.5) return;
  const double f = total_ > 0 ? std::min(1.0, done / total_) : 1;
  std::string s = "  " + std::to_string(int(std::floor(f * 100))) + "% done, " + human_seconds(elapsed) + " elapsed";
  if (!last && f > 0) s += ", " + human_seconds(elapsed * (1 - f) / f) + " left";
  const std::size_t w = s.size();
  if (tty_ && w < width_) s.append(width_ - w, ' ');  // erase the longer line before
  width_ = w;
  std::fprintf(to_, tty_ ? "\r%s%s" : "%s%s", s.c_str(), last || !tty_ ? "\n" : "");  // a log: a line each
  std::fflush(to_);
  shown_ = true;
  printed_at_ = elapsed;
  ended_ = last;
}

}  // namespace ex
