// The registries of light types and reflection models are std::variants whose
// alternatives carry their scene-file name (kType for lights, kModel for
// models): these find an alternative by name and list the names.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace illum {

template <class T>
constexpr std::string_view registered_name() {
  if constexpr (requires { T::kType; })
    return T::kType;
  else
    return T::kModel;
}

// Calls f.template operator()<T>() for the alternative T of Variant named
// `name`; false when none is.
template <class Variant, class F>
bool for_alternative_named(std::string_view name, F&& f) {
  return [&]<std::size_t... I>(std::index_sequence<I...>) {
    return ((registered_name<std::variant_alternative_t<I, Variant>>() == name
                 ? (f.template operator()<std::variant_alternative_t<I, Variant>>(), true)
                 : false) ||
            ...);
  }
  (std::make_index_sequence<std::variant_size_v<Variant>>());
}

// "a, b, c": the alternatives' names, for messages.
template <class Variant>
std::string alternative_names() {
  return [&]<std::size_t... I>(std::index_sequence<I...>) {
    std::string s;
    ((s +=
      (I ? ", " : "") + std::string(registered_name<std::variant_alternative_t<I, Variant>>())),
     ...);
    return s;
  }
  (std::make_index_sequence<std::variant_size_v<Variant>>());
}

}  // namespace illum
