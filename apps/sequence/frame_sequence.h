// `illum render --frames/--frame/--shard/--turntable` and `illum encode`:
// the frames of a moving scene to numbered files, and those files to a
// movie through ffmpeg (spec, "Additions: animation").
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "illum/image.h"
#include "illum/render.h"
#include "illum/scene.h"

namespace illum::sequence {

// An output name with one frame number in it, printf's way: "out_%04d.png"
// (`%d` or `%0Nd`, N <= 9; `%%` is a percent sign).
struct FramePattern {
  std::string before, after;  // with `%%` already one `%`
  int width = 0;              // digits, zero-padded; 0: as many as needed
  std::string text;           // as given
  std::string file(int frame) const;
};
// The pattern in `text`, or none when it has no frame number; `problem` is
// set when it has a malformed or second one.
std::optional<FramePattern> parse_frame_pattern(const std::string& text, std::string& problem);

// `--frames A-B` (or "A" alone): inclusive; false when malformed.
bool parse_frame_range(const std::string& text, int& first, int& last);
// `--shard K/N`: 0 <= K < N; false when malformed.
bool parse_shard(const std::string& text, int& index, int& count);

// The frames f in [first, last] with f mod shard_count = shard_index.
std::vector<int> frames_of_shard(int first, int last, int shard_index, int shard_count);

struct SequenceJob {
  Scene scene;               // as loaded: each frame is evaluated from it
  int turntable_frames = 0;  // > 0: --turntable N instead of the scene's tracks
  std::vector<int> frames;
  FramePattern output;
  RenderOptions options;
  WriteOptions write;
  int threads = 0;
  bool skip_existing = false;
};

// Renders each frame of `job` to its file, each written whole or not at
// all, with progress on stderr: a bar redrawn in place when stderr is a
// terminal, else a line a frame. Throws as Renderer and OutputSet do.
void render_sequence(const SequenceJob& job);

// The scene of frame f of `job`.
Scene frame_scene(const SequenceJob& job, int frame);

// `illum encode PATTERN -o MOVIE --fps R`: the numbered files, which must
// run without a gap from the lowest number present, through ffmpeg (found
// on PATH) into MOVIE, written beside it and renamed into place. Throws
// InputError (no frames, a gap), OutputError (no ffmpeg, ffmpeg failed).
void encode_movie(const FramePattern& frames, const std::string& movie, double fps);

}  // namespace illum::sequence
