// wheelset/scalar.hpp — scalar-type helpers so that geometry code is generic over the scalar
// types the library is instantiated with (tests/unit/test_scalar_types.cpp): double,
// ceres::Jet<double, N> and motion/series.hpp's BivariateSeries<N>. Nested Jets
// (Jet<Jet<double, M>, N>) do not work: the library constructs scalars as T(double).
//
// value_of(x) returns the double value part; it is what piecewise code (spline segment choice,
// branch decisions) must look at, while the arithmetic itself stays in the scalar type. Only the
// forward declaration of ceres::Jet is needed here (<ceres/jet_fwd.h>); code that instantiates a
// Jet includes <ceres/jet.h> itself. Math functions inside the templates are called unqualified
// after `using std::cos;` (and the like) in that template, so that argument-dependent lookup
// finds the Jet and series overloads; nothing is added to the user's namespace.
#pragma once

#include <ceres/jet_fwd.h>

namespace wheelset {

inline double value_of(double x) {
  return x;
}

template <typename T, int N>
double value_of(const ceres::Jet<T, N>& x) {
  return value_of(x.a);
}

}  // namespace wheelset
