#include "core/read_file.h"

#include <fcntl.h>
#include <linux/magic.h>
#include <sys/stat.h>
#include <sys/vfs.h>
#include <unistd.h>

#include <cerrno>

#include "illum/error.h"

namespace illum {

namespace {

std::string size_text(std::uintmax_t bytes) {
  if (bytes % (std::uintmax_t(1) << 30) == 0) return std::to_string(bytes >> 30) + " GiB";
  if (bytes % (std::uintmax_t(1) << 20) == 0) return std::to_string(bytes >> 20) + " MiB";
  return std::to_string(bytes) + " bytes";
}

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  return "not a file";
}

// A pipe made by pipe(2) (a shell's | or <(...)) lives in pipefs and has
// its writer already; a named FIFO lives in a real file system and may not.
bool is_anonymous_pipe(int fd) {
  struct statfs fs;
  return fstatfs(fd, &fs) == 0 && fs.f_type == PIPEFS_MAGIC;
}

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

}  // namespace

std::string read_regular_file(const std::filesystem::path& path, const std::string& name,
                              std::uintmax_t max_bytes, Pipes pipes) {
  // O_NONBLOCK: opening a FIFO without a writer returns at once instead of
  // waiting for one; regular files ignore it.
  Fd fd(open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC));
  struct stat st;
  if (fd.get() < 0 || fstat(fd.get(), &st) != 0) throw InputError(name, "", "cannot open file");
  bool pipe = S_ISFIFO(st.st_mode) && pipes == Pipes::allow && is_anonymous_pipe(fd.get());
  if (!S_ISREG(st.st_mode) && !pipe)
    throw InputError(name, "", std::string("not a regular file (") + kind_of(st.st_mode) + ")");
  const std::string too_large = "larger than " + size_text(max_bytes);
  if (S_ISREG(st.st_mode) && std::uintmax_t(st.st_size) > max_bytes)
    throw InputError(name, "", too_large);
  if (pipe) fcntl(fd.get(), F_SETFL, fcntl(fd.get(), F_GETFL) & ~O_NONBLOCK);
  // Counted while reading: a file may grow, and a pipe has no size.
  std::string bytes;
  char buffer[1 << 16];
  for (;;) {
    ssize_t n = read(fd.get(), buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(name, "", "cannot read file");
    if (n == 0) return bytes;
    if (std::uintmax_t(n) > max_bytes - bytes.size()) throw InputError(name, "", too_large);
    bytes.append(buffer, std::size_t(n));
  }
}

bool path_exists(const std::filesystem::path& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0;
}

}  // namespace illum
