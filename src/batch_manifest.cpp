#include "batch_manifest.hpp"

#include <fmt/format.h>
#include <glob.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "wheelset/error.hpp"

namespace wheelset::cli {
namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

// One CSV record: comma-separated fields, "quoted" fields with "" for a quote. Throws on an
// unterminated quote.
std::vector<std::string> split_record(const std::string& line, const std::string& file,
                                      int number) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false, was_quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"' && trim(field).empty()) {
      quoted = was_quoted = true;
      field.clear();
    } else if (c == ',') {
      fields.push_back(was_quoted ? field : trim(field));
      field.clear();
      was_quoted = false;
    } else {
      field += c;
    }
  }
  if (quoted) throw InputError(file, number, "a quoted field is not closed: add the closing '\"'");
  fields.push_back(was_quoted ? field : trim(field));
  return fields;
}

const std::vector<std::string>& known_columns() {
  static const std::vector<std::string> columns = {
      "wheel",  "rail",        "id",         "gauge",      "inclination", "flange_back",
      "radius", "wheel_right", "rail_right", "chainage_m", "mileage_km"};
  return columns;
}

double number_field(const std::string& text, const std::string& column, double lo, double hi,
                    const char* unit, const std::string& file, int line) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(v))
    throw InputError(file, line,
                     fmt::format("column {}: '{}' is not a number{}", column, text,
                                 *unit ? fmt::format(" (in {})", unit) : std::string()));
  if (v < lo || v > hi)
    throw InputError(file, line,
                     fmt::format("column {}: {} is outside {} … {}{}; check the units", column,
                                 text, lo, hi, *unit ? fmt::format(" {}", unit) : std::string()));
  return v;
}

std::string stem(const std::string& path) {
  return fs::path(path).stem().string();
}

// A manifest's relative path is taken from the manifest's folder.
std::string resolve_from(const fs::path& folder, const std::string& path) {
  if (path.empty()) return path;
  const fs::path p(path);
  return p.is_absolute() ? path : (folder / p).lexically_normal().string();
}

BatchPair defaults_pair(const PairDefaults& d) {
  BatchPair p;
  p.gauge_mm = d.gauge_mm;
  p.inclination = d.inclination;
  p.flange_back_mm = d.flange_back_mm;
  p.radius_mm = d.radius_mm;
  return p;
}

void check_unique_ids(const std::vector<BatchPair>& pairs, const std::string& source) {
  std::map<std::string, const BatchPair*> seen;
  for (const auto& p : pairs) {
    const auto [it, fresh] = seen.emplace(p.id, &p);
    if (fresh) continue;
    const BatchPair& first = *it->second;
    if (p.line > 0)
      throw InputError(source, p.line,
                       fmt::format("duplicate id '{}' (first at line {}): every pair needs its own "
                                   "id; give an id column with distinct values",
                                   p.id, first.line));
    throw InputError(
        fmt::format("{}: two pairs have the id '{}' ({} and {}): files of the same "
                    "name in different folders; use a manifest with an id column",
                    source, p.id, first.wheel + " + " + first.rail, p.wheel + " + " + p.rail));
  }
}

std::vector<std::string> glob_files(const std::string& pattern, const char* option) {
  glob_t g{};
  const int rc = ::glob(pattern.c_str(), 0, nullptr, &g);
  std::vector<std::string> files;
  if (rc == 0)
    for (std::size_t i = 0; i < g.gl_pathc; ++i)
      if (fs::is_regular_file(g.gl_pathv[i])) files.emplace_back(g.gl_pathv[i]);
  globfree(&g);
  if (files.empty())
    throw InputError(
        fmt::format("{} '{}': no file matches; check the pattern (quote it so that "
                    "the shell does not expand it)",
                    option, pattern));
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

std::vector<BatchPair> read_batch_manifest(const std::string& file, const PairDefaults& defaults) {
  std::ifstream in(file);
  if (!in) throw InputError(file + ": cannot open the manifest: check the path");
  const fs::path folder = fs::path(file).parent_path();
  std::vector<std::string> header;
  std::map<std::string, std::size_t> column;
  std::vector<BatchPair> pairs;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // UTF-8 BOM
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::vector<std::string> fields = split_record(line, file, number);
    if (header.empty()) {
      header = fields;
      for (std::size_t i = 0; i < header.size(); ++i) {
        const std::string name = lower(header[i]);
        if (std::find(known_columns().begin(), known_columns().end(), name) ==
            known_columns().end())
          throw InputError(
              file, number,
              fmt::format("unknown column '{}'; the columns are wheel, rail (required), "
                          "id, gauge, inclination, flange_back, radius, wheel_right, "
                          "rail_right, chainage_m, mileage_km",
                          header[i]));
        if (!column.emplace(name, i).second)
          throw InputError(file, number, fmt::format("column '{}' appears twice", name));
      }
      for (const char* required : {"wheel", "rail"})
        if (!column.count(required))
          throw InputError(file, number,
                           fmt::format("the header has no '{}' column; the first line must name "
                                       "the columns, e.g. id,wheel,rail,gauge",
                                       required));
      continue;
    }
    if (fields.size() != header.size())
      throw InputError(file, number,
                       fmt::format("{} fields, the header has {}: quote a field that contains a "
                                   "comma",
                                   fields.size(), header.size()));
    const auto value = [&](const char* name) -> std::string {
      const auto it = column.find(name);
      return it == column.end() ? std::string() : fields[it->second];
    };
    BatchPair p = defaults_pair(defaults);
    p.index = pairs.size();
    p.line = number;
    for (const char* required : {"wheel", "rail"})
      if (value(required).empty())
        throw InputError(file, number, fmt::format("no {} file given", required));
    p.wheel = resolve_from(folder, value("wheel"));
    p.rail = resolve_from(folder, value("rail"));
    p.wheel_right = resolve_from(folder, value("wheel_right"));
    p.rail_right = resolve_from(folder, value("rail_right"));
    p.id = value("id").empty() ? stem(p.wheel) + "@" + stem(p.rail) : value("id");
    if (const std::string v = value("gauge"); !v.empty())
      p.gauge_mm = number_field(v, "gauge", 1000, 1700, "mm", file, number);
    if (const std::string v = value("inclination"); !v.empty())
      p.inclination = number_field(v, "inclination", 0, 1000, "1:N, 0 for a rail already inclined",
                                   file, number);
    if (const std::string v = value("flange_back"); !v.empty())
      p.flange_back_mm = number_field(v, "flange_back", 900, 1700, "mm", file, number);
    if (const std::string v = value("radius"); !v.empty())
      p.radius_mm = number_field(v, "radius", 100, 1500, "mm", file, number);
    if (const std::string v = value("chainage_m"); !v.empty())
      p.chainage_m = number_field(v, "chainage_m", -1e9, 1e9, "m", file, number);
    if (const std::string v = value("mileage_km"); !v.empty())
      p.mileage_km = number_field(v, "mileage_km", 0, 1e8, "km", file, number);
    pairs.push_back(std::move(p));
  }
  if (header.empty()) throw InputError(file + ": the manifest is empty: it needs a header line");
  if (pairs.empty()) throw InputError(file + ": the manifest lists no pairs");
  check_unique_ids(pairs, file);
  return pairs;
}

std::vector<BatchPair> pair_files(const std::string& wheels_glob, const std::string& rails_glob,
                                  Pairing pairing, const PairDefaults& defaults) {
  const std::vector<std::string> wheels = glob_files(wheels_glob, "--wheels");
  const std::vector<std::string> rails = glob_files(rails_glob, "--rails");
  std::vector<BatchPair> pairs;
  const auto add = [&](const std::string& wheel, const std::string& rail, std::string id) {
    BatchPair p = defaults_pair(defaults);
    p.index = pairs.size();
    p.wheel = wheel;
    p.rail = rail;
    p.id = std::move(id);
    pairs.push_back(std::move(p));
  };
  if (pairing == Pairing::kZip) {
    if (wheels.size() != rails.size())
      throw InputError(
          fmt::format("--pairing zip: {} wheels ('{}') but {} rails ('{}'): zip pairs "
                      "the i-th wheel with the i-th rail, so the counts must match",
                      wheels.size(), wheels_glob, rails.size(), rails_glob));
    for (std::size_t i = 0; i < wheels.size(); ++i) add(wheels[i], rails[i], stem(wheels[i]));
  } else {
    for (const auto& w : wheels)
      for (const auto& r : rails) add(w, r, stem(w) + "@" + stem(r));
  }
  check_unique_ids(pairs, "--wheels/--rails");
  return pairs;
}

Shard parse_shard(const std::string& text) {
  Shard s;
  const auto slash = text.find('/');
  const auto whole_number = [](const std::string& part, std::size_t& out) {
    if (part.empty() || part.size() > 9 ||
        !std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; }))
      return false;
    out = std::stoul(part);
    return true;
  };
  if (slash == std::string::npos || !whole_number(text.substr(0, slash), s.index) ||
      !whole_number(text.substr(slash + 1), s.count) || s.count == 0 || s.index == 0 ||
      s.index > s.count)
    throw InputError(
        fmt::format("--shard '{}': expected K/N with 1 <= K <= N, e.g. 3/8 for the "
                    "third of eight tasks (a job array's task id from 1)",
                    text));
  return s;
}

std::vector<BatchPair> shard_pairs(const std::vector<BatchPair>& pairs, const Shard& shard) {
  std::vector<BatchPair> out;
  for (const auto& p : pairs)
    if (p.index % shard.count == shard.index - 1) out.push_back(p);
  return out;
}

std::optional<CrossGrid> cross_grid(const std::vector<BatchPair>& pairs) {
  CrossGrid g;
  std::set<std::pair<std::string, std::string>> seen;
  for (const auto& p : pairs) {
    if (!p.wheel_right.empty() || !p.rail_right.empty()) return std::nullopt;
    if (std::find(g.wheels.begin(), g.wheels.end(), p.wheel) == g.wheels.end())
      g.wheels.push_back(p.wheel);
    if (std::find(g.rails.begin(), g.rails.end(), p.rail) == g.rails.end())
      g.rails.push_back(p.rail);
    seen.emplace(p.wheel, p.rail);
  }
  if (g.wheels.size() < 2 || g.rails.size() < 2 || seen.size() != pairs.size() ||
      seen.size() != g.wheels.size() * g.rails.size())
    return std::nullopt;
  return g;
}

std::string pairs_hash(const std::vector<BatchPair>& pairs, const std::string& settings) {
  std::uint64_t h = 1469598103934665603ull;
  const auto mix = [&h](const std::string& s) {
    for (const unsigned char c : s) h = (h ^ c) * 1099511628211ull;
    h = (h ^ 0x1f) * 1099511628211ull;  // field separator
  };
  mix(settings);
  for (const auto& p : pairs) {
    mix(p.id);
    mix(p.wheel);
    mix(p.rail);
    mix(p.wheel_right);
    mix(p.rail_right);
    mix(fmt::format("{:.17g} {:.17g} {:.17g} {:.17g}", p.gauge_mm, p.inclination, p.flange_back_mm,
                    p.radius_mm));
    mix(p.chainage_m ? fmt::format("{:.17g}", *p.chainage_m) : "-");
    mix(p.mileage_km ? fmt::format("{:.17g}", *p.mileage_km) : "-");
  }
  return fmt::format("{:016x}", h);
}

}  // namespace wheelset::cli
