// The two roofs of docs/performance.md's roofline estimates, measured on
// the machine at hand: streaming memory bandwidth (one core, then every
// core) and the arithmetic peak of the baseline build's SIMD (SSE2: four
// lanes, separate multiply and add) on one core. And what bounds the
// threads' scaling: the latency of dependent loads from memory with one
// core loading, then with every core loading at once.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Reads and writes `data` once per pass (a scaled copy in place): 8 bytes a float.
double stream_bytes_per_second(std::vector<float>& data, int passes) {
  auto start = Clock::now();
  for (int p = 0; p < passes; ++p)
    for (float& x : data) x = x * 0.999f + 0.001f;
  return double(passes) * double(data.size()) * 8 / seconds_since(start);
}

// 16 independent multiply-add chains, which the compiler spreads over vector
// registers: 2 floating-point operations per element and step.
double flops_per_second() {
  constexpr int kLanes = 64;
  float acc[kLanes], mul[kLanes], add[kLanes];
  for (int i = 0; i < kLanes; ++i) {
    acc[i] = 1.0f + float(i) * 1e-3f;
    mul[i] = 0.99999f;
    add[i] = 1e-6f;
  }
  constexpr int kSteps = 20'000'000;
  auto start = Clock::now();
  for (int s = 0; s < kSteps; ++s)
    for (int i = 0; i < kLanes; ++i) acc[i] = acc[i] * mul[i] + add[i];
  double t = seconds_since(start);
  float sum = 0;
  for (float a : acc) sum += a;
  if (sum == 12345.0f) std::printf(" ");  // keeps the loop
  return 2.0 * kLanes * double(kSteps) / t;
}

// Nanoseconds per load of a chain of dependent loads through `next` (a
// single cycle over every element, in an order no prefetcher follows).
double load_latency_ns(const std::vector<uint32_t>& next, std::size_t loads) {
  auto start = Clock::now();
  uint32_t p = 0;
  for (std::size_t i = 0; i < loads; ++i) p = next[p];
  double t = seconds_since(start);
  if (p == 0xffffffffu) std::printf(" ");  // keeps the loop
  return t / double(loads) * 1e9;
}

// A random cyclic permutation (Sattolo's algorithm) of n elements.
std::vector<uint32_t> random_cycle(std::size_t n, uint32_t seed) {
  std::vector<uint32_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = uint32_t(i);
  uint64_t state = seed;
  for (std::size_t i = n - 1; i > 0; --i) {
    state = state * 6364136223846793005u + 1442695040888963407u;
    std::swap(order[i], order[std::size_t(state >> 33) % i]);
  }
  std::vector<uint32_t> next(n);
  for (std::size_t i = 0; i < n; ++i) next[order[i]] = order[(i + 1) % n];
  return next;
}

}  // namespace

int main() {
  const std::size_t n = std::size_t(256) << 20;  // 1 GiB of floats: far beyond every cache
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  std::vector<float> data(n, 1.0f);
  double one = 0;
  for (int round = 0; round < 3; ++round) one = std::max(one, stream_bytes_per_second(data, 2));
  double all = 0;
  for (int round = 0; round < 3; ++round) {
    std::vector<double> rates(cores);
    std::vector<std::thread> threads;
    const std::size_t part = n / cores;
    std::vector<std::vector<float>> parts(cores, std::vector<float>(part, 1.0f));
    for (unsigned c = 0; c < cores; ++c)
      threads.emplace_back([&, c] { rates[c] = stream_bytes_per_second(parts[c], 2); });
    for (auto& t : threads) t.join();
    double sum = 0;
    for (double r : rates) sum += r;
    all = std::max(all, sum);
  }
  double flops = 0;
  for (int round = 0; round < 3; ++round) flops = std::max(flops, flops_per_second());
  // 256 MiB per core: far beyond the caches, as a frame's triangles and
  // varyings are.
  const std::size_t chain = std::size_t(64) << 20, loads = std::size_t(20) << 20;
  std::vector<std::vector<uint32_t>> chains;
  for (unsigned c = 0; c < cores; ++c) chains.push_back(random_cycle(chain, 17 + c));
  double alone = 1e30, together = 1e30;
  for (int round = 0; round < 3; ++round) {
    alone = std::min(alone, load_latency_ns(chains[0], loads));
    std::vector<double> each(cores);
    std::vector<std::thread> threads;
    for (unsigned c = 0; c < cores; ++c)
      threads.emplace_back([&, c] { each[c] = load_latency_ns(chains[c], loads); });
    for (auto& t : threads) t.join();
    together = std::min(together, *std::max_element(each.begin(), each.end()));
  }
  std::printf("memory bandwidth  %.1f GB/s on one core, %.1f GB/s on %u\n", one / 1e9, all / 1e9,
              cores);
  std::printf("load latency      %.0f ns with one core loading, %.0f ns with %u at once\n", alone,
              together, cores);
  std::printf("SIMD arithmetic   %.1f GFLOP/s on one core (baseline build)\n", flops / 1e9);
  return 0;
}
