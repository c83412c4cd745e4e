#include <stb_image.h>
#include <stb_image_write.h>

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "illum/error.h"
#include "illum/image.h"
#include "resolve/stb_write.h"

namespace illum {

std::vector<uint8_t> png_bytes(const Image8& image) {
  std::vector<uint8_t> bytes;
  if (!stbi_write_png_to_func(append_to_byte_vector, &bytes, image.width, image.height, 3,
                              image.rgb.data(), image.width * 3))
    throw std::runtime_error("PNG encoding failed");
  return bytes;
}

namespace {

// Holds SIGINT, SIGTERM, SIGHUP and SIGQUIT off while it lives, so that a
// render stopped by one leaves either no new file or the whole file, and no
// temporary (a held signal takes effect when it is let go). SIGKILL cannot be
// held: it may leave the hidden temporary behind, never a partial image.
class TerminationSignalsHeld {
 public:
  TerminationSignalsHeld() {
    sigset_t set;
    sigemptyset(&set);
    for (int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) sigaddset(&set, s);
    pthread_sigmask(SIG_BLOCK, &set, &previous_);
  }
  ~TerminationSignalsHeld() { pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }
  TerminationSignalsHeld(const TerminationSignalsHeld&) = delete;
  TerminationSignalsHeld& operator=(const TerminationSignalsHeld&) = delete;

 private:
  sigset_t previous_;
};

}  // namespace

void write_file_atomically(const std::filesystem::path& path, const std::vector<uint8_t>& bytes) {
  TerminationSignalsHeld held;
  std::filesystem::path folder = path.parent_path().empty() ? "." : path.parent_path();
  // A hidden name in the same folder, so that rename() stays on one file system.
  std::string temporary_name = path.filename().string();
  temporary_name.insert(0, 1, '.');
  temporary_name.append(".XXXXXX");
  std::string pattern = (folder / temporary_name).string();
  auto fail = [&](const std::string& what) {
    return OutputError(path.string() + ": " + what + ": " + std::strerror(errno));
  };
  int fd = mkstemp(pattern.data());
  if (fd < 0) throw fail("cannot create a temporary file");
  std::size_t written = 0;
  while (written < bytes.size()) {
    ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      auto error = fail("write failed");
      ::close(fd);
      ::unlink(pattern.c_str());
      throw error;
    }
    written += std::size_t(n);
  }
  // mkstemp makes the file 0600; an image is for everyone to read, as open() would make it.
  mode_t mask = umask(0);
  umask(mask);
  fchmod(fd, 0666 & ~mask);
  if (::close(fd) != 0) {
    auto error = fail("write failed");
    ::unlink(pattern.c_str());
    throw error;
  }
  if (std::rename(pattern.c_str(), path.c_str()) != 0) {
    auto error = fail("cannot rename the temporary file into place");
    ::unlink(pattern.c_str());
    throw error;
  }
}

void write_png(const std::filesystem::path& path, const Image8& image) {
  write_file_atomically(path, png_bytes(image));
}

Image8 read_png(const std::filesystem::path& path) {
  int w = 0, h = 0, channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &channels, 3);
  if (!data)
    throw InputError(path.string(), "", std::string("cannot read image: ") + stbi_failure_reason());
  Image8 out;
  out.width = w;
  out.height = h;
  out.rgb.assign(data, data + std::size_t(w) * std::size_t(h) * 3);
  stbi_image_free(data);
  return out;
}

}  // namespace illum
