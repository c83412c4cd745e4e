// The robustness suite's hostile file systems: outputs that keep their
// nature. A symbolic link is written through and stays a link, a hard link
// is never split, a FIFO, device, socket or folder is never replaced, a
// replaced file keeps its permissions and owner, `ulimit -f` and names of
// 255 bytes are handled, files are synced, and several outputs are replaced
// together or not at all. Each failure is one line naming the path, exit 3,
// every old file intact and no temporary left.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>

#include "illum/error.h"
#include "illum/image.h"
#include "illum/output.h"
#include "test_support.h"

namespace illum {
namespace {

namespace fs = std::filesystem;

using CliResult = test::CommandResult;  // status -1: killed (a crash or the timeout)

// The command line under `timeout`, stdout and stderr together;
// `shell_prefix` goes before it all.
CliResult run_cli(const std::string& args, const std::string& shell_prefix = "", int seconds = 20) {
  return test::run_command(shell_prefix + "timeout " + std::to_string(seconds) + " " +
                           std::string(ILLUM_BINARY) + " " + args + " 2>&1");
}

// An empty folder of its own for each test.
fs::path fresh_dir(const std::string& name) {
  fs::path d = test::output_dir() / "outputs" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// What the folder holds that is not in `expected`: left-behind temporaries.
std::vector<std::string> extra_entries(const fs::path& d,
                                       const std::vector<std::string>& expected) {
  std::vector<std::string> extra;
  for (const auto& e : fs::directory_iterator(d)) {
    std::string name = e.path().filename().string();
    if (std::find(expected.begin(), expected.end(), name) == expected.end()) extra.push_back(name);
  }
  return extra;
}

std::size_t lines_of(const std::string& s) {
  return std::size_t(std::count(s.begin(), s.end(), '\n'));
}

const std::string kSmall = "render --width 16 --height 8 --samples 1 --threads 1";

TEST(Outputs, ASymbolicLinkIsWrittenThroughOntoItsTarget) {
  fs::path d = fresh_dir("symlink");
  fs::create_directories(d / "real");
  write_text(d / "real" / "target.png", "old");
  fs::create_symlink("real/target.png", d / "link.png");  // relative, from the link's folder
  fs::create_symlink(d / "link.png", d / "chain.png");    // a link to a link
  CliResult r = run_cli(kSmall + " -o " + (d / "chain.png").string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(fs::is_symlink(d / "chain.png"));
  EXPECT_TRUE(fs::is_symlink(d / "link.png"));
  EXPECT_EQ(read_png(d / "real" / "target.png").width, 16);
  EXPECT_EQ(extra_entries(d, {"real", "link.png", "chain.png"}), std::vector<std::string>{});
  EXPECT_EQ(extra_entries(d / "real", {"target.png"}), std::vector<std::string>{});
  // A dangling link makes the file it names, as the shell's `>` would.
  fs::create_symlink("real/new.png", d / "dangling.png");
  r = run_cli(kSmall + " -o " + (d / "dangling.png").string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(fs::is_symlink(d / "dangling.png"));
  EXPECT_EQ(read_png(d / "real" / "new.png").width, 16);
  // A loop of links is an error, not a hang.
  fs::create_symlink("loop-b.png", d / "loop-a.png");
  fs::create_symlink("loop-a.png", d / "loop-b.png");
  r = run_cli(kSmall + " -o " + (d / "loop-a.png").string());
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_EQ(r.out,
            "illum: " + (d / "loop-a.png").string() + ": too many levels of symbolic links\n");
}

TEST(Outputs, AHardLinkedFileIsRefusedRatherThanSplit) {
  // Replacing a file by rename() gives the name a new file and leaves the
  // other links with the old one; writing into the file in place instead
  // would not be atomic. Neither keeps the promise, so illum refuses.
  fs::path d = fresh_dir("hardlink");
  write_text(d / "a.png", "old");
  fs::create_hard_link(d / "a.png", d / "b.png");
  CliResult r = run_cli(kSmall + " -o " + (d / "a.png").string());
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_EQ(r.out, "illum: " + (d / "a.png").string() +
                       ": has 2 hard links: not replaced (a new file would split them)\n");
  EXPECT_EQ(fs::hard_link_count(d / "a.png"), 2u);
  EXPECT_EQ(read_text(d / "b.png"), "old");
  EXPECT_EQ(extra_entries(d, {"a.png", "b.png"}), std::vector<std::string>{});
}

// `-o PATH` for a node that is not a regular file: refused, left as it is.
void expect_refused(const fs::path& d, const fs::path& node, const std::string& kind) {
  fs::file_type before = fs::symlink_status(node).type();
  CliResult r = run_cli(kSmall + " -o " + node.string());
  EXPECT_EQ(r.status, 3) << node << ": " << r.out;
  EXPECT_NE(r.out.find(node.string() + ": not a regular file (" + kind + "): not replaced\n"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(lines_of(r.out), 1u) << r.out;
  EXPECT_EQ(fs::symlink_status(node).type(), before) << node;
  for (const std::string& e : extra_entries(d, {}))
    EXPECT_EQ(e.rfind(".illum-", 0), std::string::npos) << "left behind: " << e;
}

TEST(Outputs, AFifoSocketOrFolderIsNeverReplaced) {
  fs::path d = fresh_dir("nodes");
  ASSERT_EQ(mkfifo((d / "fifo.png").c_str(), 0600), 0);
  expect_refused(d, d / "fifo.png", "a FIFO");
  fs::create_symlink("fifo.png", d / "to-fifo.png");  // the kind behind the link is what counts
  expect_refused(d, d / "to-fifo.png", "a FIFO");
  fs::create_directories(d / "folder.png");
  expect_refused(d, d / "folder.png", "a folder");
  int s = socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(s, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::string socket_path = (d / "socket.png").string();
  ASSERT_LT(socket_path.size(), sizeof(address.sun_path)) << "socket path too long for the test";
  socket_path.copy(address.sun_path, socket_path.size());
  ASSERT_EQ(bind(s, reinterpret_cast<sockaddr*>(&address), sizeof(address)), 0);
  expect_refused(d, d / "socket.png", "a socket");
  close(s);
  // As root, the old writer replaced the system's /dev/stdout link with a
  // PNG; here through a link with an image's name (under popen, stdout is a
  // pipe): what stat() finds at the end of the links is what counts.
  fs::create_symlink("/dev/stdout", d / "stdout.png");
  expect_refused(d, d / "stdout.png", "a FIFO");
  EXPECT_TRUE(fs::is_symlink("/dev/stdout"));
}

TEST(Outputs, ADeviceIsNeverReplaced) {
  fs::path d = fresh_dir("device");
  // The same device as /dev/null (character 1, 3), made in the test's folder.
  if (mknod((d / "null.png").c_str(), S_IFCHR | 0600, makedev(1, 3)) != 0)
    GTEST_SKIP() << "mknod is not allowed here (" << std::strerror(errno)
                 << "): needs root or CAP_MKNOD";
  expect_refused(d, d / "null.png", "a device");
}

TEST(Outputs, DashWritesThePngToStandardOutput) {
  fs::path d = fresh_dir("stdout");
  CliResult r = test::run_command("timeout 20 " + std::string(ILLUM_BINARY) + " " + kSmall +
                                  " -o - > " + (d / "piped.png").string() + " 2>&1");
  ASSERT_EQ(r.status, 0) << read_text(d / "piped.png");
  Image8 image = read_png(d / "piped.png");
  EXPECT_EQ(image.width, 16);
  EXPECT_EQ(image.height, 8);
  // AOVs go beside a file: with `-o -` there is none.
  r = test::run_command("timeout 20 " + std::string(ILLUM_BINARY) + " " + kSmall +
                        " --aov shadowmap -o - 2>&1 > /dev/null");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_EQ(r.out, "illum: --aov writes files beside -o's: give -o a file name, not -\n");
}

TEST(Outputs, AClosedPipeOnStandardOutputIsAWriteError) {
  // The pipe's reading end is closed before illum starts, so its write
  // fails for certain: exit 3 and a message, not death by SIGPIPE.
  int ends[2];
  ASSERT_EQ(pipe(ends), 0);
  fs::path errors = fresh_dir("closed-pipe") / "stderr.txt";
  pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    close(ends[0]);
    dup2(ends[1], STDOUT_FILENO);
    int err = open(errors.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(err, STDERR_FILENO);
    execl(ILLUM_BINARY, ILLUM_BINARY, "render", "--width", "16", "--height", "8", "--samples", "1",
          "--threads", "1", "-o", "-", static_cast<char*>(nullptr));
    _exit(127);
  }
  close(ends[0]);
  close(ends[1]);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 3);
  EXPECT_EQ(read_text(errors), "illum: standard output: write failed: Broken pipe\n");
}

TEST(Outputs, AReplacedFileKeepsItsPermissionsAndOwner) {
  fs::path d = fresh_dir("nature");
  fs::path out = d / "private.png";
  write_text(out, "old");
  ASSERT_EQ(chmod(out.c_str(), 0600), 0);
  bool may_chown = chown(out.c_str(), 4321, 4321) == 0;  // root may give it away
  struct stat before {};
  ASSERT_EQ(stat(out.c_str(), &before), 0);
  CliResult r = run_cli(kSmall + " -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(read_png(out).width, 16);
  struct stat after {};
  ASSERT_EQ(stat(out.c_str(), &after), 0);
  EXPECT_EQ(after.st_mode & 07777, 0600u);
  EXPECT_EQ(after.st_uid, before.st_uid);
  EXPECT_EQ(after.st_gid, before.st_gid);
  if (!may_chown) std::printf("(not root: the owner check saw the test's own user)\n");
  // A new file gets what open() gives it: 0666 less the umask.
  r = run_cli(kSmall + " -o " + (d / "new.png").string(), "umask 027; ");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(fs::status(d / "new.png").permissions(),
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
}

TEST(Outputs, AFileSizeLimitExitsThreeAndKeepsTheOldFile) {
  // `ulimit -f 1`: 1024 bytes. The default SIGXFSZ would kill illum with a
  // partial temporary behind.
  fs::path d = fresh_dir("ulimit");
  fs::path out = d / "out.png";
  write_text(out, "old");
  CliResult r = test::run_command(
      "bash -c 'ulimit -f 1; exec timeout 20 " + std::string(ILLUM_BINARY) +
      " render --width 128 --height 128 --samples 1 --threads 1 -o " + out.string() + "' 2>&1");
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_EQ(r.out, "illum: " + out.string() + ": write failed: File too large\n");
  EXPECT_EQ(read_text(out), "old");
  EXPECT_EQ(extra_entries(d, {"out.png"}), std::vector<std::string>{});
}

TEST(Outputs, NamesOf248To255BytesCanBeWritten) {
  fs::path d = fresh_dir("long-names");
  for (std::size_t length : {248u, 251u, 255u}) {
    fs::path out = d / (std::string(length - 4, 'n') + ".png");
    write_text(out, "old");
    CliResult r = run_cli(kSmall + " -o " + out.string());
    ASSERT_EQ(r.status, 0) << length << ": " << r.out;
    EXPECT_EQ(read_png(out).width, 16) << length;
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 3);
}

// The system calls that make an output durable, in order, as strace -y shows
// them: "fsync(3</x/.illum-AbC123>) = 0", "rename(...) = 0", ...
std::vector<std::string> durability_calls(const fs::path& d, const std::string& flags) {
  fs::path log = d / "strace.log";
  // LeakSanitizer cannot run under ptrace: off for the traced run alone
  // (ASan's other checks stay on).
  CliResult r = test::run_command(
      "ASAN_OPTIONS=\"${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0\" "
      "strace -f -y -qq -e trace=fsync,fdatasync,rename,renameat,"
      "renameat2 -o " +
      log.string() + " " + std::string(ILLUM_BINARY) + " " + kSmall + flags + " -o " +
      (d / "out.png").string() + " 2>&1");
  EXPECT_EQ(r.status, 0) << r.out;
  std::vector<std::string> calls;
  std::ifstream in(log);
  for (std::string line; std::getline(in, line);) {
    // After strace's pid, padded to five columns: "7708  fsync(...".
    std::string call =
        line.substr(std::min(line.find_first_not_of(' ', line.find(' ')), line.size()));
    if (call.rfind("fsync(", 0) == 0 || call.rfind("rename", 0) == 0)
      calls.push_back(call.substr(0, call.find('(')) +
                      (call.find(".illum-") != std::string::npos ? " temporary" : " folder"));
  }
  fs::remove(log);
  return calls;
}

TEST(Outputs, TheFileIsSyncedBeforeItsRenameAndTheFolderAfter) {
  if (test::run_command("strace -o /dev/null true 2>&1").status != 0)
    GTEST_SKIP() << "strace cannot trace here (not installed, or ptrace is not allowed)";
  fs::path d = fresh_dir("fsync");
  EXPECT_EQ(durability_calls(d, ""),
            (std::vector<std::string>{"fsync temporary", "rename temporary", "fsync folder"}));
  EXPECT_EQ(durability_calls(d, " --no-fsync"), std::vector<std::string>{"rename temporary"});
  EXPECT_EQ(read_png(d / "out.png").width, 16);
}

TEST(Outputs, AFailedAovLeavesTheImageAsItWas) {
  // The shadow map's name is a folder: refused, and the image written
  // before it must not have been replaced either.
  fs::path d = fresh_dir("aov");
  write_text(d / "scene.json", R"({"image": {"width": 16, "height": 8},
    "lights": [{"type": "directional", "direction": [-1, -1, -1], "shadow": {"resolution": 32}}],
    "objects": [{"primitive": "plane", "size": 4}]})");
  write_text(d / "out.png", "old");
  fs::create_directories(d / "out.shadowmap.0.png");
  CliResult r = run_cli("render " + (d / "scene.json").string() + " --aov shadowmap -o " +
                        (d / "out.png").string());
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_EQ(r.out, "illum: " + (d / "out.shadowmap.0.png").string() +
                       ": not a regular file (a folder): not replaced\n");
  EXPECT_EQ(read_text(d / "out.png"), "old");
  EXPECT_EQ(extra_entries(d, {"scene.json", "out.png", "out.shadowmap.0.png"}),
            std::vector<std::string>{});
}

TEST(Outputs, AGalleryThatCannotWriteItsIndexWritesNoPlate) {
  fs::path d = fresh_dir("gallery");
  fs::create_directories(d / "index.html");
  CliResult r = run_cli("gallery --no-fsync -o " + d.string(), "", 300);
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_EQ(r.out, "illum: " + (d / "index.html").string() +
                       ": not a regular file (a folder): not replaced\n");
  EXPECT_EQ(extra_entries(d, {"index.html"}), std::vector<std::string>{});
}

// An OutputSet of two whose second file cannot be written: `block` makes it so.
void expect_none_replaced(const std::string& name, const std::function<fs::path(fs::path)>& block) {
  fs::path d = fresh_dir("set-" + name);
  write_text(d / "first.png", "old first");
  fs::path second = block(d);
  OutputSet files({.sync = false});
  files.add(d / "first.png", {'n', 'e', 'w'});
  files.add(second, {'n', 'e', 'w'});
  try {
    files.commit();
    ADD_FAILURE() << name << ": the commit succeeded";
  } catch (const OutputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(second.string(), 0), 0u) << e.what();
  }
  EXPECT_EQ(read_text(d / "first.png"), "old first") << name;
  for (const auto& e : fs::recursive_directory_iterator(d))
    EXPECT_EQ(e.path().filename().string().rfind(".illum-", 0), std::string::npos)
        << name << ": left behind: " << e.path();
}

TEST(Outputs, ASetIsReplacedWholeOrNotAtAll) {
  expect_none_replaced("fifo", [](const fs::path& d) {
    EXPECT_EQ(mkfifo((d / "second.png").c_str(), 0600), 0);
    return d / "second.png";
  });
  // The first's temporary is written when the second's cannot be made.
  expect_none_replaced("missing-folder",
                       [](const fs::path& d) { return d / "none" / "second.png"; });
  expect_none_replaced("hard-link", [](const fs::path& d) {
    write_text(d / "second.png", "old second");
    fs::create_hard_link(d / "second.png", d / "other-name.png");
    return d / "second.png";
  });
  // A file where the second's folder should be (a read-only folder would not
  // stop root).
  expect_none_replaced("folder-is-a-file", [](const fs::path& d) {
    write_text(d / "not-a-folder", "");
    return d / "not-a-folder" / "second.png";
  });
  fs::path d = fresh_dir("set-ok");
  write_text(d / "a.png", "old a");
  OutputSet files;
  files.add(d / "a.png", {'A'});
  files.add(d / "b.png", {'B'});
  files.commit();
  EXPECT_EQ(read_text(d / "a.png"), "A");
  EXPECT_EQ(read_text(d / "b.png"), "B");
  EXPECT_EQ(extra_entries(d, {"a.png", "b.png"}), std::vector<std::string>{});
}

}  // namespace
}  // namespace illum
