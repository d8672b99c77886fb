// wheelset/profile/points.hpp — ProfilePoints, a sampled profile curve (lateral → vertical) in
// metres, as the readers of io/ return it and the splines of profile/ take it.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace wheelset {

// A sampled profile: lateral coordinate → vertical coordinate, both in metres.
struct ProfilePoints {
  std::vector<double> lateral;   // [m]
  std::vector<double> vertical;  // [m]
  std::string source;            // file name or a description, used in messages
  std::vector<int> lines;        // source line of each point in `source` (empty if not from a file)
  // [m] lateral positions of points where the curve is only C1 (a jump of curvature, as where
  // an arc meets a line in a standard profile) or C0 (a kink): the spline is split there
  // (QuinticSpline). Each is one of `lateral`. Empty: the curve is smooth.
  std::vector<double> breaks;

  std::size_t size() const { return lateral.size(); }
};

}  // namespace wheelset
