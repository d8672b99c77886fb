// wheelset/io/detail/orientation.hpp — the readers' test of a rail's vertical sense from the
// shape of its head (MiniProf, Vampire).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "wheelset/io/detail/text.hpp"

namespace wheelset::detail::formats {

// Whether the vertical axis of the rail points `p` (at least two) points down: the top of the
// head is the vertical extreme next to the middle of the lateral range, so the axis points down
// when the point nearest the middle lies nearer the lowest value than the highest. Where it lies
// exactly halfway (a straight or flat profile: the shape does not tell), `if_even` decides: the
// format's own sense, the one its writer (io/write.hpp) uses, so that a file written by the
// project reads back unchanged (MiniProf writes Y up: false; Vampire writes z down: true).
inline bool rail_axis_points_down(const std::vector<RawPoint>& p, bool if_even) {
  const auto [lo_it, hi_it] = std::minmax_element(
      p.begin(), p.end(), [](const auto& a, const auto& b) { return a.x < b.x; });
  const double mid = 0.5 * (lo_it->x + hi_it->x);
  const auto near_mid = std::min_element(p.begin(), p.end(), [&](const auto& a, const auto& b) {
    return std::abs(a.x - mid) < std::abs(b.x - mid);
  });
  const auto [zlo, zhi] = std::minmax_element(
      p.begin(), p.end(), [](const auto& a, const auto& b) { return a.z < b.z; });
  const double to_lowest = near_mid->z - zlo->z, to_highest = zhi->z - near_mid->z;
  return if_even ? to_lowest <= to_highest : to_lowest < to_highest;
}

}  // namespace wheelset::detail::formats
