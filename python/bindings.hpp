// The Python module wheelset_kin._core (pybind11): what its two translation units share.
//
// bindings_geometry.cpp defines the module (profiles, track, centred contact, contact solver and
// functions, EN 15302) and calls bind_motion() of bindings_motion.cpp (linear kinematics, Taylor
// coefficients, CVODE orbits, analyse()). numpy arrays in and out; SI units (metres, radians)
// everywhere except the keys of analyse()'s dict, which are the CLI's JSON (with their units in
// their names). Heavy calls release the GIL; every call builds its own solver or integrator, so
// concurrent calls from threads share only read-only objects.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "wheelset/contact/geometry.hpp"
#include "wheelset/contact/jump.hpp"
#include "wheelset/side.hpp"

namespace wheelset::python {

namespace py = pybind11;

// A 1-D array of doubles, as numpy gives it (any shape is flattened; lists and scalars convert).
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The values of `a` in C order (flattened).
inline std::vector<double> values_of(const DoubleArray& a) {
  return std::vector<double>(a.data(), a.data() + a.size());
}

// A 1-D numpy array holding `v`.
template <typename T>
py::array_t<T> to_array(const std::vector<T>& v) {
  py::array_t<T> out(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}
inline py::array_t<bool> to_array(const std::vector<bool>& v) {
  py::array_t<bool> out(static_cast<py::ssize_t>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) out.mutable_data()[i] = v[i];
  return out;
}
// An (n, 2) numpy array of per-side values, left first (index(Side)).
template <typename T>
py::array_t<T> to_array(const std::vector<std::array<T, 2>>& v) {
  py::array_t<T> out({static_cast<py::ssize_t>(v.size()), py::ssize_t{2}});
  T* data = out.mutable_data();
  for (std::size_t i = 0; i < v.size(); ++i) {
    data[2 * i] = v[i][0];
    data[2 * i + 1] = v[i][1];
  }
  return out;
}

// An array of the shape of `like` (a 0-d array for a scalar input) holding `values`.
inline py::array_t<double> shaped_like(const DoubleArray& like, const std::vector<double>& values) {
  std::vector<py::ssize_t> shape(like.shape(), like.shape() + like.ndim());
  py::array_t<double> out(shape);
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

// "left" / "right" (a Side given from Python); throws ValueError otherwise.
inline Side side_of(const std::string& name) {
  if (name == "left") return Side::kLeft;
  if (name == "right") return Side::kRight;
  throw py::value_error("side must be \"left\" or \"right\", not \"" + name + "\"");
}

// A contact jump as a dict (positions in metres).
inline py::dict jump_dict(const ContactJump& j) {
  py::dict d;
  d["lateral"] = j.lateral;
  d["side"] = to_string(j.side);
  d["from_wheel_s"] = j.from_wheel_s;
  d["to_wheel_s"] = j.to_wheel_s;
  d["from_rail_y"] = j.from_rail_y;
  d["to_rail_y"] = j.to_rail_y;
  return d;
}
inline py::list jump_list(const std::vector<ContactJump>& jumps) {
  py::list out;
  for (const auto& j : jumps) out.append(jump_dict(j));
  return out;
}

// The second translation unit: linear kinematics, Taylor, orbits, backbone, analyse().
void bind_motion(py::module_& m);

}  // namespace wheelset::python
