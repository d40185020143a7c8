// Bounded reads of regular files (bounded_read.h).
#include "uav_relay_planner/io/bounded_read.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "uav_relay_planner/model/input_error.h"

namespace uav_relay_planner {
namespace {

std::string file_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string mib(std::size_t bytes) { return std::to_string(bytes >> 20) + " MiB"; }

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

}  // namespace

std::string read_regular_file(const std::string& path, const std::string& what, std::size_t max_bytes) {
  const std::string rule = "the " + what + " must be a regular file of at most " + mib(max_bytes);
  // O_NONBLOCK: opening a FIFO with no writer would otherwise wait forever; the fstat below
  // refuses it anyway. O_NOCTTY: a terminal device never becomes our controlling terminal.
  const Fd fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC));
  if (fd.get() < 0) throw InputError(path + ": cannot open the " + what + " (" + std::strerror(errno) + ")");
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) throw InputError(path + ": cannot stat the " + what + " (" + std::strerror(errno) + ")");
  if (!S_ISREG(st.st_mode)) throw InputError(path + ": is " + file_kind(st.st_mode) + "; " + rule);
  if (static_cast<unsigned long long>(st.st_size) > max_bytes)
    throw InputError(path + ": holds " + std::to_string(st.st_size) + " bytes; " + rule);
  // Read to EOF but never past the limit: the file may grow while it is read.
  std::string text;
  text.reserve(static_cast<std::size_t>(st.st_size));
  char buf[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fd.get(), buf, sizeof buf);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw InputError(path + ": cannot read the " + what + " (" + std::strerror(errno) + ")");
    }
    if (got == 0) break;
    if (text.size() + static_cast<std::size_t>(got) > max_bytes)
      throw InputError(path + ": grew past " + mib(max_bytes) + " while being read; " + rule);
    text.append(buf, static_cast<std::size_t>(got));
  }
  return text;
}

}  // namespace uav_relay_planner
