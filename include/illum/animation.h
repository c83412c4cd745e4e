// A scene that moves (spec, "Additions: animation"): the `animation`
// block's frame count, rate and tracks, evaluated into the scene of one
// frame. Meshes and textures are shared between the frames, never reloaded.
#pragma once

#include "illum/scene.h"

namespace illum {

// How many frames the scene has and at what rate: the `animation` block's,
// or one frame at 30 per second for a scene that does not move.
int frame_count(const Scene& scene);
float frames_per_second(const Scene& scene);

// `--fps R`: the scene played at R frames a second. A scene whose frames
// come from its glTF animations (no `animation` block) gets as many as
// they last at R; a block keeps its frame count. A still scene is as it was.
Scene with_frame_rate(const Scene& scene, float fps);

// The scene at frame f, time t = f / fps: the camera, lights, object
// transforms and material keys as its tracks say at t (before the first
// key the first value holds, after the last the last one). A scene without
// animation comes back as it is. Throws InputError naming the frame when a
// value at t cannot be (a camera on its target, a smooth track overshooting
// a key's range).
Scene scene_at_frame(const Scene& scene, int frame);

// `illum render MODEL --turntable N`: the framed camera goes once around
// the model's up axis in `frames` frames, frame f at azimuth
// framing.azimuth + 360 f / frames degrees. For a scene without a camera.
Scene turntable_frame(const Scene& scene, int frame, int frames);

}  // namespace illum
