// output_special.cpp — the targets Output (output.hpp) does not replace through a temporary:
// standard output, devices and fifos (written through), and files written over in place (hard
// links, a sticky or read-only directory: output.cpp's check_replaceable says which). A run that
// writes a new or ordinary file, as the programs' defaults do, takes none of it.
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <unistd.h>

#include "output.hpp"

namespace ex {

void Output::use_standard(Mode m) {
  mode_ = m;
  file_ = m == Mode::standard_output ? stdout : stderr;
  enlist();
}

// A device, a fifo, a socket: written through, never replaced. A fifo is opened without
// blocking: with no reader, opening it would wait for one forever before any work; it fails at
// once instead (ENXIO, said as such).
void Output::open_direct(const std::string& p, bool fifo) {
  mode_ = Mode::direct;
  enlist();
  const int fd = ::open(p.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC | (fifo ? O_NONBLOCK : 0));
  if (fd < 0 && fifo && errno == ENXIO) fail("it is a fifo that no process reads (start its reader first)");
  if (fd < 0) fail(errno);
  if (fifo) ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);  // then written as any file
  attach(fd);
}

// Writes size bytes over the file target (truncated first); 0, or the errno of the failure.
int Output::write_over(const std::string& target, const char* data, std::size_t size) {
  const int fd = ::open(target.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  if (fd < 0) return errno;
  for (std::size_t left = size; left > 0;) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : EIO;
      ::close(fd);
      return err;
    }
    data += n;
    left -= std::size_t(n);
  }
  if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS && errno != ENOTSUP) {
    const int err = errno;
    ::close(fd);
    return err;
  }
  return ::close(fd) == 0 ? 0 : errno;
}

// In place (a read-only or sticky directory, a hard-linked file): the CSV is kept in memory until
// commit(), which writes it over the file, so the old one stays whole until the work is done. The
// note says so at commit(), not here: an output refused after this one was opened ends the run
// before anything is written, and a note said first would mislead.
bool Output::write_in_place_because(const std::string& why) {
  in_place_ = why;
  mode_ = Mode::in_place;
  attach_memory();
  return true;
}
void Output::note_in_place() {
  if (noted_) return;
  noted_ = true;
  std::fprintf(stderr, "note: %s is written in place (%s): a run stopped while writing leaves it half written\n",
               quoted().c_str(), in_place_.c_str());
}
void Output::attach_memory() {
  if (!(file_ = ::open_memstream(&memory_, &memory_size_))) fail(errno);
}
void Output::write_in_place() {
  const int err = write_over(target_, memory_, memory_size_);
  std::free(memory_);
  memory_ = nullptr;
  if (err) fail(err);
}

}  // namespace ex
