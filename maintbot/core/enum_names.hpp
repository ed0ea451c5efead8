// An enum's names as one table in the enum's order (the enumerators run 0, 1, ... without
// explicit values): to_string of a value is its entry, "?" outside the table. A table that falls
// short of its enum is caught by the tests that print every value.
#pragma once

#include <array>
#include <cstddef>
#include <string_view>

namespace maintbot {

template <typename Enum, std::size_t N>
[[nodiscard]] constexpr std::string_view name_of(Enum value,
                                                 const std::array<std::string_view, N>& names) {
  const auto i = static_cast<std::size_t>(value);
  return i < N ? names[i] : std::string_view("?");
}

}  // namespace maintbot
