// The names of an enum's values, both ways, from one table: every `foo_name` / `parse_foo` pair
// of the public API is a NameTable lookup.
//
//   constexpr NameTable<FillMethod, 2> kFillNames{{{{FillMethod::kMean, "mean"},
//                                                   {FillMethod::kNeighbour, "neighbour"}}}};
//   kFillNames.name(FillMethod::kMean)          // "mean"
//   kFillNames.parse("mean", "fill method")     // FillMethod::kMean, or an error naming the choices
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>

#include "cspz/status.h"

namespace cspz::detail {

template <typename E, size_t N>
struct NameTable {
  struct Entry {
    E value;
    const char* name;
  };
  std::array<Entry, N> entries;

  // The value's name, or "?" for a value not in the table.
  constexpr const char* name(E value) const {
    for (const Entry& e : entries) {
      if (e.value == value) return e.name;
    }
    return "?";
  }

  // "a, b or c".
  std::string choices() const {
    std::string s;
    for (size_t i = 0; i < N; ++i) {
      if (i > 0) s += i + 1 == N ? " or " : ", ";
      s += entries[i].name;
    }
    return s;
  }

  // The value named `name`; otherwise "unknown <what> '<name>' (choose a, b or c)".
  Result<E> parse(std::string_view name, std::string_view what) const {
    for (const Entry& e : entries) {
      if (name == e.name) return e.value;
    }
    return Status::invalid_argument("unknown " + std::string(what) + " '" + std::string(name) + "' (choose " +
                                    choices() + ")");
  }
};

}  // namespace cspz::detail
