#include "sequence/frame_sequence.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "illum/animation.h"
#include "illum/error.h"
#include "illum/output.h"

namespace illum::sequence {

namespace fs = std::filesystem;

std::string FramePattern::file(int frame) const {
  std::string digits = std::to_string(frame);
  if (int(digits.size()) < width) digits.insert(0, std::size_t(width) - digits.size(), '0');
  return before + digits + after;
}

std::optional<FramePattern> parse_frame_pattern(const std::string& text, std::string& problem) {
  FramePattern p;
  p.text = text;
  bool found = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    std::string& part = found ? p.after : p.before;
    if (text[i] != '%') {
      part += text[i];
      continue;
    }
    if (i + 1 < text.size() && text[i + 1] == '%') {
      part += '%';
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    bool zero = j < text.size() && text[j] == '0';
    if (zero) ++j;
    int width = 0;
    while (j < text.size() && text[j] >= '1' && text[j] <= '9' && width == 0)
      width = text[j++] - '0';
    if (j >= text.size() || text[j] != 'd' || (zero && width == 0) || (width > 0 && !zero)) {
      problem = "\"" + text + "\": a frame number is %d or %0Nd (N from 1 to 9); write %% for a %";
      return std::nullopt;
    }
    if (found) {
      problem = "\"" + text + "\" has two frame numbers; give one";
      return std::nullopt;
    }
    found = true;
    p.width = width;
    i = j;
  }
  if (!found) return std::nullopt;
  return p;
}

namespace {

bool parse_count(const std::string& text, int& out) {
  if (text.empty() || text.size() > 9) return false;
  out = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
    out = out * 10 + (c - '0');
  }
  return true;
}

}  // namespace

bool parse_frame_range(const std::string& text, int& first, int& last) {
  std::size_t dash = text.find('-');
  if (dash == std::string::npos) return parse_count(text, first) && parse_count(text, last);
  return parse_count(text.substr(0, dash), first) && parse_count(text.substr(dash + 1), last) &&
         first <= last;
}

bool parse_shard(const std::string& text, int& index, int& count) {
  std::size_t slash = text.find('/');
  return slash != std::string::npos && parse_count(text.substr(0, slash), index) &&
         parse_count(text.substr(slash + 1), count) && count > 0 && index < count;
}

std::vector<int> frames_of_shard(int first, int last, int shard_index, int shard_count) {
  std::vector<int> frames;
  for (int f = first; f <= last; ++f)
    if (f % shard_count == shard_index) frames.push_back(f);
  return frames;
}

Scene frame_scene(const SequenceJob& job, int frame) {
  if (job.turntable_frames > 0) return turntable_frame(job.scene, frame, job.turntable_frames);
  return scene_at_frame(job.scene, frame);
}

namespace {

// Frames done, their rate and the time left, on stderr.
class Progress {
 public:
  explicit Progress(int total) : total_(total), bar_(isatty(STDERR_FILENO) != 0) {}

  void frame(int frame, const std::string& file, bool skipped) {
    ++done_;
    if (!skipped) ++rendered_;
    double seconds = std::chrono::duration<double>(Clock::now() - start_).count();
    double rate = rendered_ > 0 && seconds > 0 ? rendered_ / seconds : 0;
    double left = rate > 0 ? (total_ - done_) / rate : 0;
    if (bar_) {
      constexpr int kWidth = 30;
      int filled = done_ * kWidth / total_;
      std::fprintf(stderr, "\rframes [%s%s] %d/%d, %.2f frames/s, %d:%02d left ",
                   std::string(std::size_t(filled), '#').c_str(),
                   std::string(std::size_t(kWidth - filled), '.').c_str(), done_, total_, rate,
                   int(left) / 60, int(left) % 60);
      if (done_ == total_) std::fprintf(stderr, "\n");
    } else {
      std::fprintf(stderr, "illum: frame %d %s %s (%d/%d, %.2f frames/s, %.0f s left)\n", frame,
                   skipped ? "exists, skipped:" : "written:", file.c_str(), done_, total_, rate,
                   left);
    }
    std::fflush(stderr);
  }

 private:
  using Clock = std::chrono::steady_clock;
  int total_, done_ = 0, rendered_ = 0;
  bool bar_;
  Clock::time_point start_ = Clock::now();
};

}  // namespace

void render_sequence(const SequenceJob& job) {
  Renderer renderer(job.threads);
  Progress progress(int(job.frames.size()));
  LinearImage image;
  for (int f : job.frames) {
    std::string file = job.output.file(f);
    std::error_code ec;
    if (job.skip_existing && fs::is_regular_file(file, ec) && fs::file_size(file, ec) > 0) {
      progress.frame(f, file, true);
      continue;
    }
    Scene scene = frame_scene(job, f);
    renderer.render(scene, job.options, image);
    write_file_atomically(file, image_file_bytes(file, image, scene.image.encoding, job.write),
                          job.write.output);
    progress.frame(f, file, false);
  }
}

}  // namespace illum::sequence
