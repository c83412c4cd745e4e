// Output files that keep their nature: each is replaced whole or not at
// all, through symbolic links onto their target, with its permissions and
// owner; what is not a regular file is never replaced. Several files given
// together are all replaced, or none is.
#pragma once

#include <cstdint>
#include <filesystem>
#include <utility>
#include <vector>

namespace illum {

struct OutputOptions {
  // fsync each file before it is renamed into place, and its folder after:
  // what was written survives a crash of the machine. Off is faster and
  // still never leaves a partial file while the machine stays up.
  bool sync = true;
};

// Files to be written together. add() only keeps the bytes; commit() checks
// every target (a symbolic link is followed to the file it names; a FIFO,
// device, socket, folder or a file with more than one hard link is refused),
// writes each as a hidden temporary beside its target, and only when all are
// written renames them into place. A failure before the renames leaves every
// target as it was, and no temporary. Throws OutputError naming the path.
class OutputSet {
 public:
  explicit OutputSet(OutputOptions options = {}) : options_(options) {}
  void add(std::filesystem::path path, std::vector<uint8_t> bytes);
  void commit();

 private:
  OutputOptions options_;
  std::vector<std::pair<std::filesystem::path, std::vector<uint8_t>>> files_;
};

// An OutputSet of one file.
void write_file_atomically(const std::filesystem::path& path, const std::vector<uint8_t>& bytes,
                           OutputOptions options = {});

// Writes `bytes` to standard output (`-o -`): a stream, so not atomic. A
// terminal is refused (an image is not for reading there) and a closed pipe
// is an OutputError, not a SIGPIPE.
void write_to_standard_output(const std::vector<uint8_t>& bytes);

}  // namespace illum
