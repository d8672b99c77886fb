// csv_field.hpp — one field of the CLI's CSV outputs (the batch summaries, the conicity map):
// as it is, or "quoted" with "" for a quote when it holds a comma, a quote or a line break (line
// breaks become blanks, so that a record stays one line). RFC 4180, which the batch manifest
// reader (batch_manifest.cpp) reads back.
#pragma once

#include <string>

namespace wheelset::cli {

inline std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) {
    if (c == '"') q += '"';
    q += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return q + "\"";
}

}  // namespace wheelset::cli
