// wheelset/detail/format.hpp — the library's one way of writing numbers into messages and
// notes: locale-independent ("C" locale), millimetres at the user boundary (SI inside).
#pragma once

#include <charconv>
#include <iomanip>
#include <locale>
#include <sstream>
#include <string>

namespace wheelset {

namespace detail {

// Shortest text that reads back as exactly `v` (how a value of the file is quoted in messages).
inline std::string format_exact(double v) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

// A computed value (an extent), 6 significant digits.
inline std::string format_approx(double v) {
  std::ostringstream os;
  os.imbue(std::locale::classic());
  os << std::setprecision(6) << v;
  return os.str();
}

// A length in metres written in millimetres, 6 significant digits (messages and notes).
inline std::string format_mm(double metres) {
  return format_approx(metres * 1e3);
}

}  // namespace detail

}  // namespace wheelset
