// One name table per option enum (alignment mode, cage kind, coordinate kind,
// fit mode, regulariser, interpolation method): the command line, project
// files, metrics.json and the window's choice boxes all spell an enum value
// through these tables, and only enum_from_name compares strings.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "cagex/mesh/error.h"

namespace cagex {

template <class E, std::size_t N>
using EnumNames = std::array<std::pair<E, const char*>, N>;

template <class E, std::size_t N>
const char* enum_name(const EnumNames<E, N>& names, E value) {
  for (const auto& [v, name] : names)
    if (v == value) return name;
  return "unknown";
}

// "a, b or c"
template <class E, std::size_t N>
std::string enum_name_list(const EnumNames<E, N>& names) {
  std::string out;
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0) out += i + 1 == N ? " or " : ", ";
    out += names[i].second;
  }
  return out;
}

template <class E, std::size_t N>
std::vector<std::string> enum_choices(const EnumNames<E, N>& names) {
  std::vector<std::string> out;
  for (const auto& entry : names) out.emplace_back(entry.second);
  return out;
}

// Throws Error(InvalidArgument): "<what> 'x': expected a, b or c".
template <class E, std::size_t N>
E enum_from_name(const EnumNames<E, N>& names, const std::string& s, const char* what) {
  for (const auto& [v, name] : names)
    if (s == name) return v;
  throw Error(ErrorKind::InvalidArgument,
              std::string(what) + " '" + s + "': expected " + enum_name_list(names));
}

}  // namespace cagex
