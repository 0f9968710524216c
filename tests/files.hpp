// files.hpp — what the tests of the examples' outputs share: a fresh temporary directory
// (removed afterwards), reading and writing small files, stat, the message an exception carries,
// and a descriptor sent to a file for a while (Redirect). Nothing here touches the real /dev.
#pragma once
#include <doctest/doctest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

namespace files {
namespace fs = std::filesystem;
struct TempDir {
  std::string path;
  TempDir() {
    char tmpl[] = "/tmp/test_output.XXXXXX";
    const char* p = ::mkdtemp(tmpl);
    REQUIRE(p != nullptr);
    path = p;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string operator/(const std::string& name) const { return path + "/" + name; }
};
inline std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
inline void put(const std::string& p, const std::string& s) { std::ofstream(p) << s; }
inline int temporaries(const std::string& dir) {  // files named *.tmp.* anywhere below dir
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) ++n;
  return n;
}
inline struct stat info(const std::string& p, bool follow = true) {
  struct stat st{};
  REQUIRE((follow ? ::stat(p.c_str(), &st) : ::lstat(p.c_str(), &st)) == 0);
  return st;
}
inline bool exists(const std::string& p) {
  struct stat st;
  return ::lstat(p.c_str(), &st) == 0;
}
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}
inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }
// Descriptor fd (1 or 2) sent to the file path until destroyed (created if missing, appended to).
struct Redirect {
  int fd, saved;
  Redirect(int which, const std::string& path) : fd(which) {
    std::fflush(nullptr);
    saved = ::dup(fd);
    const int f = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0666);
    REQUIRE(saved >= 0);
    REQUIRE(f >= 0);
    ::dup2(f, fd);
    ::close(f);
  }
  ~Redirect() {
    std::fflush(nullptr);
    ::dup2(saved, fd);
    ::close(saved);
  }
};
}  // namespace files
