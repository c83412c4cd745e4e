// `illum encode`: numbered frames to a movie through Debian's ffmpeg.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "illum/error.h"
#include "sequence/frame_sequence.h"

extern char** environ;

namespace illum::sequence {

namespace {

namespace fs = std::filesystem;

// The first executable `name` on PATH, or "".
std::string find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    std::size_t end = dirs.find(':', start);
    if (end == std::string::npos) end = dirs.size();
    std::string dir = dirs.substr(start, end - start);
    std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + name;
    if (access(candidate.c_str(), X_OK) == 0 && !fs::is_directory(candidate)) return candidate;
    start = end + 1;
  }
  return "";
}

// The frame numbers present: files of the pattern's folder whose names are
// its prefix, digits (as many as its width, at least) and its suffix.
std::set<int> frames_present(const FramePattern& pattern) {
  fs::path dir = pattern.before.find('/') == std::string::npos
                     ? fs::path(".")
                     : fs::path(pattern.before).parent_path();
  std::string prefix = pattern.before.find('/') == std::string::npos
                           ? pattern.before
                           : pattern.before.substr(pattern.before.rfind('/') + 1);
  std::set<int> frames;
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    std::string name = entry.path().filename().string();
    if (name.size() <= prefix.size() + pattern.after.size() || name.rfind(prefix, 0) != 0 ||
        name.compare(name.size() - pattern.after.size(), pattern.after.size(), pattern.after) != 0)
      continue;
    std::string digits =
        name.substr(prefix.size(), name.size() - prefix.size() - pattern.after.size());
    if (digits.size() > 9 || int(digits.size()) < std::max(pattern.width, 1) ||
        !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
      continue;
    int frame = std::stoi(digits);
    if (pattern.file(frame) == (dir / name).string() || pattern.file(frame) == name)
      frames.insert(frame);
  }
  return frames;
}

// H.264 in 4:2:0 for the containers players expect it in; even sizes, which
// 4:2:0 needs, by a padding row or column.
std::vector<std::string> codec_arguments(const std::string& movie) {
  std::string ext = fs::path(movie).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".mp4" || ext == ".mov" || ext == ".mkv")
    return {"-c:v", "libx264", "-pix_fmt", "yuv420p", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2"};
  return {};
}

int run_program(const std::string& program, const std::vector<std::string>& args) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(program.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, program.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
    throw OutputError("cannot run " + program);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw OutputError("lost ffmpeg's process");
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

void encode_movie(const FramePattern& pattern, const std::string& movie, double fps) {
  std::set<int> frames = frames_present(pattern);
  if (frames.empty()) throw InputError(pattern.text, "", "no frame file matches");
  int first = *frames.begin(), last = *frames.rbegin();
  for (int f = first; f <= last; ++f)
    if (!frames.count(f))
      throw InputError(pattern.file(f), "",
                       "frame " + std::to_string(f) + " is missing (frames " +
                           std::to_string(first) + " to " + std::to_string(last) +
                           " are asked for)");
  std::string ffmpeg = find_on_path("ffmpeg");
  if (ffmpeg.empty())
    throw OutputError(movie +
                      ": encoding needs ffmpeg on PATH, and there is none (Debian: apt-get "
                      "install ffmpeg)");
  // Written beside the movie under a hidden name with its extension (which
  // tells ffmpeg the container), renamed into place only when complete.
  fs::path target(movie);
  fs::path temporary = target.parent_path() /
                       (".illum-encode-" + std::to_string(getpid()) + target.extension().string());
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.9g", fps);
  std::vector<std::string> args = {"-hide_banner",
                                   "-loglevel",
                                   "error",
                                   "-nostdin",
                                   "-y",
                                   "-framerate",
                                   rate,
                                   "-start_number",
                                   std::to_string(first),
                                   "-i",
                                   pattern.text,
                                   "-frames:v",
                                   std::to_string(last - first + 1)};
  for (const std::string& a : codec_arguments(movie)) args.push_back(a);
  args.push_back(temporary.string());
  int status = run_program(ffmpeg, args);
  std::error_code ec;
  if (status != 0) {
    fs::remove(temporary, ec);
    throw OutputError(movie + ": ffmpeg failed (exit status " + std::to_string(status) + ")");
  }
  fs::rename(temporary, target, ec);
  if (ec) {
    fs::remove(temporary, ec);
    throw OutputError(movie + ": cannot be written: " + ec.message());
  }
}

}  // namespace illum::sequence
