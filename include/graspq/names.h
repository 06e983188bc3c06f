/// @file
/// @brief Name tables: one place where an enum's values get the names that the command line,
/// Python and the JSON records use, both ways.
///
/// Every user-facing enum of graspq (methods, metrics, statuses, cone conventions, ...) has one
/// table of {value, name} pairs; parse and print go through it, so a name cannot be spelt two
/// ways. An unknown name is an InputError that lists the known ones.
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "graspq/types.h"

namespace graspq {

/// One row of a name table.
template <class Enum>
struct NamedValue {
  Enum value;
  std::string_view name;
};

/// "a, b, c": the names of a table, in table order.
template <class Enum>
std::string joinNames(std::span<const NamedValue<Enum>> table, std::string_view separator = ", ") {
  std::string out;
  for (const NamedValue<Enum>& row : table) {
    if (!out.empty()) out += separator;
    out += row.name;
  }
  return out;
}

/// The value named `name`.
/// @throws InputError "unknown <what> '<name>' (available: ...)".
template <class Enum>
Enum parseName(std::span<const NamedValue<Enum>> table, std::string_view name, std::string_view what) {
  for (const NamedValue<Enum>& row : table) {
    if (row.name == name) return row.value;
  }
  throw InputError("unknown " + std::string(what) + " '" + std::string(name) + "' (available: " + joinNames(table) +
                   ")");
}

/// The name of `value` ("unknown" if the table lacks it, which a complete table never does).
template <class Enum>
std::string_view nameOf(std::span<const NamedValue<Enum>> table, Enum value) {
  for (const NamedValue<Enum>& row : table) {
    if (row.value == value) return row.name;
  }
  return "unknown";
}

}  // namespace graspq
