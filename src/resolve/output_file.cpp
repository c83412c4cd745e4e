// OutputSet: temporaries beside each target, then the renames, so that a
// failure leaves every target as it was.
#include "illum/output.h"

#include <fcntl.h>
#include <limits.h>
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <system_error>

#include "illum/error.h"

namespace illum {

namespace fs = std::filesystem;

namespace {

// Holds SIGINT, SIGTERM, SIGHUP and SIGQUIT off while it lives, so that a
// render stopped by one leaves either no new file or the whole file, and no
// temporary (a held signal takes effect when it is let go). SIGKILL cannot be
// held: it may leave a hidden temporary behind, never a partial image.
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

// Ignores a signal while any instance lives (counted, since the disposition
// is the process's): SIGXFSZ, so that a write past `ulimit -f` fails with
// EFBIG and is reported, its temporary removed, instead of killing the
// process with a partial temporary behind; SIGPIPE, so that a closed pipe on
// standard output is an error message. Blocking would not do: a blocked
// signal stays pending and kills when it is let go.
class SignalIgnored {
 public:
  explicit SignalIgnored(int signal) : signal_(signal) {
    std::lock_guard lock(mutex());
    Ignored& state = states()[signal_];
    if (state.users++ > 0) return;
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    sigaction(signal_, &ignore, &state.previous);
  }
  ~SignalIgnored() {
    std::lock_guard lock(mutex());
    Ignored& state = states()[signal_];
    if (--state.users == 0) sigaction(signal_, &state.previous, nullptr);
  }
  SignalIgnored(const SignalIgnored&) = delete;
  SignalIgnored& operator=(const SignalIgnored&) = delete;

 private:
  struct Ignored {
    int users = 0;
    struct sigaction previous {};
  };
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static std::map<int, Ignored>& states() {
    static std::map<int, Ignored> s;
    return s;
  }
  int signal_;
};

const char* kind_of(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISDIR(mode)) return "a folder";
  return "of an unknown kind";
}

std::string system_reason() {
  return std::strerror(errno);
}

// Follows `path` through symbolic links (relative ones from their own
// folder) to the name that is to be replaced: the temporary goes beside it,
// so that the rename replaces the target and the link stays a link. A
// dangling link yields the name it points to, which is then created.
fs::path final_target(const fs::path& path) {
  constexpr int kMaxLinks = 40;  // Linux's own limit on a path's links
  fs::path name = path;
  for (int links = 0; links <= kMaxLinks; ++links) {
    struct stat st;
    if (lstat(name.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return name;
    std::vector<char> buffer(PATH_MAX);
    ssize_t n = readlink(name.c_str(), buffer.data(), buffer.size());
    if (n < 0 || std::size_t(n) == buffer.size())
      throw OutputError(path.string() + ": cannot read the symbolic link " + name.string() + ": " +
                        system_reason());
    fs::path next(std::string(buffer.data(), std::size_t(n)));
    name = next.is_absolute() ? next : name.parent_path() / next;
  }
  throw OutputError(path.string() + ": too many levels of symbolic links");
}

// One file on its way: its target, and the temporary holding its bytes.
struct Staged {
  std::string shown;  // for messages: the path given, and its target if a link
  fs::path target;
  fs::path temporary;
  bool exists = false;
  struct stat old {};
};

// Where `path` is to be written, refusing what must not be replaced: what is
// not a regular file (a FIFO or device would be replaced by a regular file,
// which is never what was meant), and a file with other hard links (a rename
// splits them; writing into it in place is not atomic). stat() follows
// links to the end, even through /proc's (`-o /dev/stdout` is a pipe's).
Staged checked_target(const fs::path& path) {
  Staged s;
  if (stat(path.c_str(), &s.old) == 0) {
    s.exists = true;
    if (!S_ISREG(s.old.st_mode))
      throw OutputError(path.string() + ": not a regular file (" + kind_of(s.old.st_mode) +
                        "): not replaced");
    if (s.old.st_nlink > 1)
      throw OutputError(path.string() + ": has " + std::to_string(s.old.st_nlink) +
                        " hard links: not replaced (a new file would split them)");
  } else if (errno == ELOOP) {
    throw OutputError(path.string() + ": too many levels of symbolic links");
  } else if (errno != ENOENT) {
    throw OutputError(path.string() + ": " + system_reason());
  }
  s.target = final_target(path);
  s.shown = path.string();
  if (s.target != path) s.shown += " -> " + s.target.string();
  return s;
}

fs::path folder_of(const fs::path& file) {
  return file.parent_path().empty() ? fs::path(".") : file.parent_path();
}

void write_all(int fd, const std::vector<uint8_t>& bytes) {
  std::size_t written = 0;
  while (written < bytes.size()) {
    ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n == 0) errno = EIO;
    if (n <= 0) throw std::system_error(errno, std::generic_category());
    written += std::size_t(n);
  }
}

// A replaced file keeps its owner (where the process may give it: EPERM is
// ignored) and its permissions, set after the owner since chown clears the
// set-user-ID bits; a new file gets what open() would give it (mkstemp makes
// it 0600).
void give_old_nature(int fd, const Staged& s) {
  if (s.exists) {
    if (fchown(fd, s.old.st_uid, s.old.st_gid) != 0 && errno != EPERM)
      throw std::system_error(errno, std::generic_category());
    if (fchmod(fd, s.old.st_mode & 07777) != 0)
      throw std::system_error(errno, std::generic_category());
    return;
  }
  mode_t mask = umask(0);
  umask(mask);
  if (fchmod(fd, 0666 & ~mask) != 0) throw std::system_error(errno, std::generic_category());
}

// Writes the temporary: a short random name in the target's folder (so that
// rename() stays on one file system, and a 255-byte name still has room).
void write_temporary(Staged& s, const std::vector<uint8_t>& bytes, const OutputOptions& options) {
  std::string pattern = (folder_of(s.target) / ".illum-XXXXXX").string();
  int fd = mkstemp(pattern.data());
  if (fd < 0)
    throw OutputError(s.shown + ": cannot create a temporary file in " +
                      folder_of(s.target).string() + ": " + system_reason());
  s.temporary = pattern;
  const char* step = "write failed";
  try {
    write_all(fd, bytes);
    step = "cannot give it the old file's owner and permissions";
    give_old_nature(fd, s);
    step = "fsync failed";
    if (options.sync && fsync(fd) != 0) throw std::system_error(errno, std::generic_category());
  } catch (const std::system_error& e) {
    ::close(fd);
    throw OutputError(s.shown + ": " + step + ": " + std::strerror(e.code().value()));
  }
  if (::close(fd) != 0) throw OutputError(s.shown + ": write failed: " + system_reason());
}

void sync_folder(const fs::path& folder) {
  int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  bool synced = fd >= 0 && fsync(fd) == 0;
  std::string reason = synced ? "" : system_reason();
  if (fd >= 0) ::close(fd);
  if (!synced)
    throw OutputError(folder.string() +
                      ": files replaced, but fsync of the folder failed: " + reason);
}

// Removes the temporaries not yet renamed, however commit() ends.
struct TemporariesRemoved {
  std::vector<Staged>& staged;
  std::size_t renamed = 0;
  ~TemporariesRemoved() {
    for (std::size_t i = renamed; i < staged.size(); ++i)
      if (!staged[i].temporary.empty()) ::unlink(staged[i].temporary.c_str());
  }
};

}  // namespace

void OutputSet::add(fs::path path, std::vector<uint8_t> bytes) {
  files_.emplace_back(std::move(path), std::move(bytes));
}

void OutputSet::commit() {
  TerminationSignalsHeld held;
  SignalIgnored file_size(SIGXFSZ);
  std::vector<Staged> staged;
  staged.reserve(files_.size());
  TemporariesRemoved cleanup{staged};
  for (const auto& [path, bytes] : files_) staged.push_back(checked_target(path));
  for (std::size_t i = 0; i < staged.size(); ++i)
    write_temporary(staged[i], files_[i].second, options_);
  for (Staged& s : staged) {
    if (std::rename(s.temporary.c_str(), s.target.c_str()) != 0)
      throw OutputError(s.shown +
                        ": cannot rename the temporary file into place: " + system_reason());
    ++cleanup.renamed;
  }
  files_.clear();
  if (!options_.sync) return;
  std::set<fs::path> folders;
  for (const Staged& s : staged) folders.insert(folder_of(s.target));
  for (const fs::path& folder : folders) sync_folder(folder);
}

void write_file_atomically(const fs::path& path, const std::vector<uint8_t>& bytes,
                           OutputOptions options) {
  OutputSet set(options);
  set.add(path, bytes);
  set.commit();
}

void write_to_standard_output(const std::vector<uint8_t>& bytes) {
  if (isatty(STDOUT_FILENO))
    throw OutputError("standard output: a terminal: not written (redirect it to a file or pipe)");
  SignalIgnored closed_pipe(SIGPIPE);
  try {
    write_all(STDOUT_FILENO, bytes);
  } catch (const std::system_error& e) {
    throw OutputError(std::string("standard output: write failed: ") +
                      std::strerror(e.code().value()));
  }
}

}  // namespace illum
