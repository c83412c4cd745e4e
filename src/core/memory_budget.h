// The memory budget (`illum render --max-memory`): what a scene will need is
// added up before it is allocated, and a load or frame that would go over
// is refused with a message that says what needs how much.
#pragma once

#include <cstdint>
#include <string>

namespace illum {

constexpr std::uint64_t kNoMemoryLimit = std::uint64_t(-1);

// "3.1 GiB", "512 MiB", "286 bytes".
std::string bytes_text(std::uint64_t bytes);

// a * b, or kNoMemoryLimit when the product does not fit.
std::uint64_t saturating_product(std::uint64_t a, std::uint64_t b);

struct Mesh;
// The bytes of a mesh's arrays.
std::uint64_t mesh_bytes(const Mesh& mesh);
// What a mesh will take before it is made: positions, normals and uvs per
// vertex, three indices per triangle.
std::uint64_t mesh_bytes_estimate(std::uint64_t vertices, std::uint64_t triangles);

// What a load has charged so far against the budget.
class MemoryLedger {
 public:
  explicit MemoryLedger(std::uint64_t budget) : budget_(budget) {}

  // Adds `bytes` for `what` ("a 16384 x 16384 texture"), or throws
  // InputError naming `file` and `where` when the total would exceed the
  // budget.
  void charge(std::uint64_t bytes, const std::string& what, const std::string& file,
              const std::string& where = "");

  std::uint64_t used() const { return used_; }
  std::uint64_t budget() const { return budget_; }

 private:
  std::uint64_t budget_;
  std::uint64_t used_ = 0;
};

// The message of a refusal: "WHAT needs N, over the memory budget of M (see
// --max-memory)", with what was charged before when there was some.
std::string over_budget(const std::string& what, std::uint64_t bytes, std::uint64_t before,
                        std::uint64_t budget);

}  // namespace illum
