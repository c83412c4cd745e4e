// The glTF loader's instance counting and the frame's memory estimate.
// The fuzzer's bytes are read as a small program that builds a glTF (nodes,
// their children, which may repeat and form cycles, one or two meshes, the
// scene's roots), so that mutations explore node hierarchies and mesh sizes
// instead of JSON syntax. The file is loaded as `illum render MODEL` loads
// it, under a small triangle limit and memory budget. A load that succeeds
// must keep to both (its meshes within what the budget admits, its
// instances' triangles within the limit), must not have come from a
// hierarchy with a cycle or a missing node (worked out here, apart from the
// loader), and its frame's memory estimate, the renderer's, must admit it or
// refuse it with an InputError. A load that fails must say why (InputError):
// any other exception, a crash or a hang (a cycle followed forever) is a
// finding. The seeds come from fuzz/make_instancing_seeds.py.
#include <fuzzer/FuzzedDataProvider.h>

#include <cstdint>
#include <cstdio>
#include <exception>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <typeinfo>
#include <vector>

#include "core/memory_budget.h"
#include "fuzz_support.h"
#include "illum/error.h"
#include "illum/scene_loader.h"
#include "render/memory_estimate.h"

namespace {

using nlohmann::json;

// Small enough that mutations reach them often.
constexpr std::size_t kMaxTriangles = std::size_t(1) << 14;
constexpr std::uint64_t kBudget = std::uint64_t(64) << 20;
constexpr int kMaxNodes = 64;
// The loader's own cap (gltf_loader.cpp): instances are nodes reached.
constexpr std::size_t kMaxInstances = std::size_t(1) << 20;

std::string base64(const std::string& bytes) {
  static const char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    unsigned v = unsigned(uint8_t(bytes[i])) << 16 | unsigned(uint8_t(bytes[i + 1])) << 8 |
                 unsigned(uint8_t(bytes[i + 2]));
    for (int s = 18; s >= 0; s -= 6) out += kDigits[(v >> s) & 63];
  }
  if (i < bytes.size()) {
    unsigned v = unsigned(uint8_t(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= unsigned(uint8_t(bytes[i + 1])) << 8;
    out += kDigits[(v >> 18) & 63];
    out += kDigits[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kDigits[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

template <typename T>
void append(std::string& bytes, T value) {
  bytes.append(reinterpret_cast<const char*>(&value), sizeof value);
}

// The hierarchy the program describes, kept beside its JSON so that what the
// loader must do with it can be worked out independently of the loader.
struct Plan {
  struct Node {
    std::vector<int> children;
    int mesh = -1;
  };
  std::vector<std::size_t> mesh_triangles;
  std::vector<Node> nodes;
  std::vector<int> roots;
};

// The glTF being built: its arrays, filled mesh by mesh.
struct Gltf {
  json buffers = json::array(), views = json::array(), accessors = json::array();
  json meshes = json::array(), nodes = json::array();
  Plan plan;

  int add_view(const std::string& bytes) {
    buffers.push_back({{"byteLength", bytes.size()},
                       {"uri", "data:application/octet-stream;base64," + base64(bytes)}});
    views.push_back({{"buffer", buffers.size() - 1}, {"byteLength", bytes.size()}});
    return int(views.size() - 1);
  }
  int add_accessor(json accessor) {
    accessors.push_back(std::move(accessor));
    return int(accessors.size() - 1);
  }
};

// One mesh of `triangles` triangles. Its vertices may outnumber what the
// triangles use (an indexed mesh), and may come from no buffer at all (all
// zeros, glTF 2.0, 3.6.2.4): what a mesh costs is not its triangles alone.
void add_mesh(FuzzedDataProvider& in, Gltf& g) {
  const uint32_t triangles = in.ConsumeIntegralInRange<uint32_t>(0, 1024);
  const bool indexed = in.ConsumeBool();
  const bool bufferless = in.ConsumeBool();
  uint32_t vertices = 3 * triangles;
  if (indexed)
    vertices = bufferless ? in.ConsumeIntegralInRange<uint32_t>(1, 1 << 22)
                          : in.ConsumeIntegralInRange<uint32_t>(1, 4096);
  json position = {{"componentType", 5126}, {"type", "VEC3"}, {"count", vertices}};
  if (!bufferless) {
    std::string bytes;
    for (uint32_t i = 0; i < vertices; ++i) {
      append(bytes, float(i % 7));
      append(bytes, float(i % 5));
      append(bytes, float(i % 3) + 0.5f * float(i % 2));
    }
    position["bufferView"] = g.add_view(bytes);
  }
  json primitive = {{"attributes", {{"POSITION", g.add_accessor(position)}}}};
  if (indexed) {
    std::string bytes;
    for (uint32_t i = 0; i < 3 * triangles; ++i) append(bytes, uint32_t(i % vertices));
    primitive["indices"] = g.add_accessor({{"bufferView", g.add_view(bytes)},
                                           {"componentType", 5125},
                                           {"type", "SCALAR"},
                                           {"count", 3 * triangles}});
  }
  g.meshes.push_back({{"primitives", json::array({primitive})}});
  g.plan.mesh_triangles.push_back(triangles);
}

// A node: its mesh, transform and children, which may name any node (itself,
// an ancestor, one past the last) any number of times.
json make_node(FuzzedDataProvider& in, int node_count, int mesh_count, Plan::Node& planned) {
  json node = json::object();
  const uint8_t flags = in.ConsumeIntegral<uint8_t>();
  if (flags & 1) node["mesh"] = planned.mesh = (flags >> 1 & 1) % mesh_count;
  // A zero scale makes an instance that draws nothing.
  if (flags & 4) {
    const float s = (flags & 8) ? 0.0f : 0.5f + float(flags >> 6);
    node["scale"] = {s, s, s};
  }
  if (flags & 16) node["translation"] = {1.0, -2.0, float(flags >> 5)};
  json children = json::array();
  const int child_count = in.ConsumeIntegralInRange(0, 4);
  for (int c = 0; c < child_count; ++c) {
    planned.children.push_back(in.ConsumeIntegralInRange(0, node_count));
    children.push_back(planned.children.back());
  }
  if (!children.empty()) node["children"] = children;
  return node;
}

std::string make_gltf(FuzzedDataProvider& in, Plan& plan) {
  Gltf g;
  const int node_count = in.ConsumeIntegralInRange(1, kMaxNodes);
  const int mesh_count = in.ConsumeBool() ? 2 : 1;
  for (int m = 0; m < mesh_count; ++m) add_mesh(in, g);
  g.plan.nodes.resize(std::size_t(node_count));
  for (int n = 0; n < node_count; ++n)
    g.nodes.push_back(make_node(in, node_count, mesh_count, g.plan.nodes[std::size_t(n)]));
  json doc = {{"asset", {{"version", "2.0"}}}, {"buffers", g.buffers}, {"bufferViews", g.views},
              {"accessors", g.accessors},      {"meshes", g.meshes},   {"nodes", g.nodes}};
  if (in.ConsumeBool()) {
    const int root_count = in.ConsumeIntegralInRange(0, 3);
    for (int r = 0; r < root_count; ++r)
      g.plan.roots.push_back(in.ConsumeIntegralInRange(0, node_count));
    doc["scenes"] = json::array({{{"nodes", g.plan.roots}}});
    doc["scene"] = 0;
  } else {
    // No scene: the loader takes every node that no node names as a child.
    std::set<int> named;
    for (const Plan::Node& node : g.plan.nodes)
      named.insert(node.children.begin(), node.children.end());
    for (int n = 0; n < node_count; ++n)
      if (!named.count(n)) g.plan.roots.push_back(n);
  }
  plan = std::move(g.plan);
  return doc.dump();
}

std::size_t saturating_add(std::size_t a, std::size_t b) {
  return b > std::size_t(-1) - a ? std::size_t(-1) : a + b;
}

// What the plan's hierarchy makes, worked out here by a walk of its own: a
// cycle or a missing node anywhere below a root must make the load fail.
struct Expected {
  bool invalid = false;  // a cycle, or a child or root that names no node
  std::size_t instances = 0, triangles = 0;
};

class Expectation {
 public:
  explicit Expectation(const Plan& plan) : plan_(plan), state_(plan.nodes.size()) {}

  Expected of_roots() {
    Expected total;
    for (int root : plan_.roots) add(total, walk(root));
    return total;
  }

 private:
  enum class State { unseen, on_path, done };
  struct Memo {
    State state = State::unseen;
    Expected subtree;
  };

  static void add(Expected& to, const Expected& e) {
    to.invalid = to.invalid || e.invalid;
    to.instances = saturating_add(to.instances, e.instances);
    to.triangles = saturating_add(to.triangles, e.triangles);
  }

  Expected walk(int index) {
    if (index < 0 || index >= int(plan_.nodes.size())) return {true, 0, 0};
    Memo& memo = state_[std::size_t(index)];
    if (memo.state == State::on_path) return {true, 0, 0};
    if (memo.state == State::done) return memo.subtree;
    memo.state = State::on_path;
    const Plan::Node& node = plan_.nodes[std::size_t(index)];
    Expected e{false, 1, node.mesh >= 0 ? plan_.mesh_triangles[std::size_t(node.mesh)] : 0};
    for (int child : node.children) add(e, walk(child));
    memo = {State::done, e};  // state_ is never resized: the reference holds
    return e;
  }

  const Plan& plan_;
  std::vector<Memo> state_;
};

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz_gltf_instancing: %s\n", what.c_str());
  __builtin_trap();
}

// What a loaded scene must keep to: the limits it was loaded under, and a
// frame whose estimate the budget admits or refuses with an InputError.
void check_scene(const illum::Scene& scene, const Expected& expected) {
  using namespace illum;
  if (expected.invalid) finding("a hierarchy with a cycle or a missing node was loaded");
  if (expected.instances > kMaxInstances)
    finding("a hierarchy of " + std::to_string(expected.instances) + " instances was loaded");
  if (expected.triangles > kMaxTriangles)
    finding("a hierarchy of " + std::to_string(expected.triangles) + " triangles was loaded");
  std::size_t triangles = 0;
  for (const Instance& instance : scene.instances) triangles += instance.mesh->triangle_count();
  // Instances with a zero scale draw nothing, so fewer is right; more is not.
  if (triangles > expected.triangles || triangles > kMaxTriangles)
    finding(std::to_string(triangles) + " triangles loaded, " + std::to_string(expected.triangles) +
            " instanced");
  // The meshes were charged to the budget before they were made.
  const FrameMemoryEstimate e = estimate_frame_memory(scene, scene.image.width, scene.image.height,
                                                      scene.image.samples, scene.shading);
  if (e.meshes + e.textures > kBudget)
    finding("the loaded meshes and textures take " + bytes_text(e.meshes + e.textures) +
            ", over the budget of " + bytes_text(kBudget));
  try {
    check_frame_memory(scene, scene.image.width, scene.image.height, scene.image.samples,
                       scene.shading, kBudget);
  } catch (const InputError&) {
    return;  // refused, as `illum render` would
  }
  if (e.total() > kBudget) finding("a frame over the budget was admitted: " + e.breakdown());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace illum;
  FuzzedDataProvider in(data, size);
  Plan plan;
  const std::string text = make_gltf(in, plan);
  const auto path = fuzz::write_input("instancing.gltf",
                                      reinterpret_cast<const uint8_t*>(text.data()), text.size());
  LoadLimits limits;
  limits.max_triangles = kMaxTriangles;
  limits.max_memory = kBudget;
  Scene scene;
  try {
    scene = load_scene_or_model(path, limits);
  } catch (const InputError&) {
    return 0;  // refused, saying why
  } catch (const std::exception& e) {
    finding(std::string("the load threw ") + typeid(e).name() + ": " + e.what());
  } catch (...) {
    finding("the load threw something that is not a std::exception");
  }
  check_scene(scene, Expectation(plan).of_roots());
  return 0;
}
