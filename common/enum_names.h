// Enum names: one table of (value, name) per enum, read both ways and listed in error messages, so
// the names a file may use, the names written back and the names a message offers cannot drift apart.
//
//   inline constexpr auto kFooNames = std::to_array<common::EnumName<Foo>>({{Foo::kA, "a"}, {Foo::kB, "b"}});
//   NameOf(kFooNames, Foo::kB) == "b";  FromName(kFooNames, "a") == Foo::kA;
//   "must be " + AllowedNames(kFooNames) == "must be a or b";  ListedNames(kFooNames) == "a, b"
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace alight::common {

template <class E>
struct EnumName {
  E value;
  std::string_view name;
  std::string_view note = {};  ///< shown after the name by AllowedNames: "enu_flu (alight's)"
  bool alias = false;          ///< read by FromName, but neither NameOf's answer nor listed
};

/// The (first, non-alias) name of `value`; "?" when the table lacks it.
template <class E, std::size_t N>
constexpr std::string_view NameOf(const std::array<EnumName<E>, N>& table, E value) {
  for (const EnumName<E>& e : table)
    if (e.value == value && !e.alias) return e.name;
  return "?";
}

/// The value named `name` (exactly, aliases included); nullopt for any other text.
template <class E, std::size_t N>
constexpr std::optional<E> FromName(const std::array<EnumName<E>, N>& table, std::string_view name) {
  for (const EnumName<E>& e : table)
    if (e.name == name) return e.value;
  return std::nullopt;
}

namespace enum_names_detail {

// The listed names (with their notes) joined by ", ", the last two by `last`.
template <class E, std::size_t N>
std::string Join(const std::array<EnumName<E>, N>& table, std::string_view last) {
  std::size_t listed = 0;
  for (const EnumName<E>& e : table) listed += e.alias ? 0 : 1;
  std::string out;
  std::size_t i = 0;
  for (const EnumName<E>& e : table) {
    if (e.alias) continue;
    if (i > 0) out += i + 1 == listed ? last : std::string_view(", ");
    out += e.name;
    if (!e.note.empty()) {
      out += " (";
      out += e.note;
      out += ')';
    }
    ++i;
  }
  return out;
}

template <std::size_t N>
std::string Join(const std::array<std::string_view, N>& names, std::string_view last) {
  std::string out;
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0) out += i + 1 == N ? last : std::string_view(", ");
    out += names[i];
  }
  return out;
}

}  // namespace enum_names_detail

/// "a, b or c" (with notes: "a (note) or b"): for "must be a, b or c". `table` is an EnumName table or,
/// for a choice of strings that is no enum, an array of string_view.
template <class Table>
std::string AllowedNames(const Table& table) {
  return enum_names_detail::Join(table, " or ");
}

/// "a, b, c": for "must be one of a, b, c" and "(known: a, b, c)".
template <class Table>
std::string ListedNames(const Table& table) {
  return enum_names_detail::Join(table, ", ");
}

}  // namespace alight::common
