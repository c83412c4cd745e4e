// std::visit over a closed set with one lambda per alternative: a visit
// that misses an alternative fails to compile, where a chain of get_if or
// an `else` would quietly treat a new alternative as an old one.
#pragma once

namespace illum {

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

}  // namespace illum
