// Issue 7's scaling target: how much faster 2 threads render than 1.
//
// On this virtual machine one core at a time is often slowed, by a third for
// seconds, by whatever else its host runs (docs/performance.md). A 1-thread
// run then measures whichever core it lands on, and runs minutes apart see
// different machines. So the three ways to render a frame alternate in one
// process: 1 thread pinned to the first core, 1 thread pinned to the second,
// 2 threads, each timed frame after an untimed one on the same cores. A
// round of the three sees nearly the same machine, and its speed-up is 2
// threads' throughput over the mean of the two cores' own,
// 2 / (t2 (1/t0 + 1/t1)): t1 / t2 when the cores are equal, and 2 exactly
// when the second thread adds a whole core's work.
#include <pthread.h>
#include <sched.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "illum/error.h"
#include "illum/render.h"
#include "illum/scene_loader.h"

namespace {

using illum::RenderStats;

void pin_to(const cpu_set_t& cpus) {
  if (pthread_setaffinity_np(pthread_self(), sizeof cpus, &cpus) != 0) {
    std::fprintf(stderr, "bench_scaling: cannot pin the thread to its cores\n");
    std::exit(1);
  }
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::size_t(q * double(v.size() - 1) + 0.5)];
}

// One frame's times: the whole frame, then the stages (RenderStats).
struct FrameTimes {
  double frame, shadows, vertex, setup, tiles;
};

FrameTimes render_once(illum::Renderer& renderer, const illum::Scene& scene,
                       illum::LinearImage& image) {
  RenderStats stats;
  illum::RenderOptions options;
  options.reuse_unchanged = false;  // every stage's work is part of every frame measured
  renderer.render(scene, options, image, &stats);
  return {stats.frame_ms, stats.shadow_pass_ms, stats.vertex_ms, stats.setup_ms, stats.tiles_ms};
}

void measure(const std::string& path, int rounds, int core0, int core1, const cpu_set_t& all) {
  const illum::Scene scene = illum::load_scene_file(path);
  cpu_set_t only0, only1;
  CPU_ZERO(&only0);
  CPU_ZERO(&only1);
  CPU_SET(core0, &only0);
  CPU_SET(core1, &only1);
  // The 2-thread renderer's worker is made unpinned, as the caller is then.
  illum::Renderer one(1), two(2);
  illum::LinearImage image;
  // Each timed frame follows an untimed one on the same cores, as frames
  // follow each other in `illum bench`: its caches are warm and a worker
  // that slept through the other frames is awake.
  auto timed = [&](illum::Renderer& renderer, const cpu_set_t& cpus) {
    pin_to(cpus);
    render_once(renderer, scene, image);
    return render_once(renderer, scene, image);
  };
  std::vector<FrameTimes> t0, t1, t2;
  for (int r = 0; r < rounds; ++r) {
    t0.push_back(timed(one, only0));
    t1.push_back(timed(one, only1));
    t2.push_back(timed(two, all));
  }

  // Per round: the speed-up over the cores' mean throughput, and over the
  // faster core alone (the stricter reading).
  auto speedups = [&](double FrameTimes::*part) {
    std::vector<double> mean_core, faster_core;
    for (int r = 0; r < rounds; ++r) {
      const double a = t0[r].*part, b = t1[r].*part, c = t2[r].*part;
      mean_core.push_back(2 / (c * (1 / a + 1 / b)));
      faster_core.push_back(std::min(a, b) / c);
    }
    return std::pair{mean_core, faster_core};
  };
  auto column = [&](const std::vector<FrameTimes>& t, double FrameTimes::*part) {
    std::vector<double> v;
    for (const FrameTimes& f : t) v.push_back(f.*part);
    return median(v);
  };
  std::printf("%s: %d rounds of a frame on core %d, on core %d, on both (each after one untimed)\n",
              path.c_str(), rounds, core0, core1);
  std::printf("  %-7s %9s %9s %9s   %-28s %s\n", "", "core 0 ms", "core 1 ms", "2T ms",
              "speed-up, median (quartiles)", "over the faster core");
  const std::pair<const char*, double FrameTimes::*> parts[] = {{"frame", &FrameTimes::frame},
                                                                {"shadows", &FrameTimes::shadows},
                                                                {"vertex", &FrameTimes::vertex},
                                                                {"setup", &FrameTimes::setup},
                                                                {"tiles", &FrameTimes::tiles}};
  for (const auto& [name, part] : parts) {
    if (column(t0, part) < 0.05) continue;  // a stage the scene has not
    const auto [mean_core, faster_core] = speedups(part);
    std::printf("  %-7s %9.2f %9.2f %9.2f   %.2f (%.2f-%.2f)%13s %.2f\n", name, column(t0, part),
                column(t1, part), column(t2, part), median(mean_core), quantile(mean_core, 0.25),
                quantile(mean_core, 0.75), "", median(faster_core));
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"2 threads against 1, frame by frame (issue 7's scaling target)"};
  std::vector<std::string> scenes{"bench/gouraud.json", "bench/phong.json", "bench/shadow.json",
                                  "bench/textured.json"};
  int rounds = 30;
  app.add_option("scenes", scenes, "Scene files");
  app.add_option("--rounds", rounds, "Rounds of three frames per scene")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  cpu_set_t all;
  if (sched_getaffinity(0, sizeof all, &all) != 0 || CPU_COUNT(&all) < 2) {
    std::fprintf(stderr, "bench_scaling: needs at least 2 cores to run on\n");
    return 1;
  }
  int cores[2], found = 0;
  for (int c = 0; c < CPU_SETSIZE && found < 2; ++c)
    if (CPU_ISSET(c, &all)) cores[found++] = c;
  try {
    for (const std::string& scene : scenes) measure(scene, rounds, cores[0], cores[1], all);
  } catch (const illum::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
