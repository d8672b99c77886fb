// wheelset/contact/geometry.hpp — the paper's local contact geometry (eq. 1): nominal r, d and
// the local profile functions c_w(χ), c_r(γ) of each side, and the layout of the unknowns X.
//
// Unknowns X = (y, z, χ+, χ−, δ+, δ−, ξ+, ξ−, γ+, γ−) (the paper's order) for given yaw ψ and
// roll ϑ; x and the spin φ are absorbed into ξ and δ (R2(φ) turns δ into δ + φ). The "+" side is
// Side::kLeft, the "−" side Side::kRight (the sign convention: wheelset/side.hpp). Names: the
// paper's ϑ ("pitch") is the railway roll angle, ψ the yaw; the API calls them roll and yaw.
// Units: SI.
// A geometry from real profiles placed on a track: symmetric_geometry() in
// track/centred_contact.hpp.
#pragma once

#include <Eigen/Core>
#include <array>

#include "wheelset/profile/curve.hpp"
#include "wheelset/side.hpp"

namespace wheelset {

template <typename T>
using Vector10 = Eigen::Matrix<T, 10, 1>;

// Index of each unknown in X (paper's order).
enum ContactIndex : int {
  kLateral = 0,
  kVertical = 1,
  kChi = 2,    // + the index of the side (slot())
  kDelta = 4,  // ...
  kXi = 6,
  kGamma = 8
};

// The slot in X of the per-side unknown `first` (kChi, kDelta, kXi or kGamma) of `side`.
constexpr int slot(ContactIndex first, Side side) {
  return first + static_cast<int>(side);
}

// The first of the five residual rows of `side` in contact_residual() (eqs. 3–4): three of
// position, two of tangency.
constexpr int residual_row(Side side) {
  return 5 * static_cast<int>(side);
}

// The paper's local geometry: nominal r, d and the local profile functions of each side.
struct ContactGeometry {
  double r = 0.46;  // nominal rolling radius [m]
  double d = 0.75;  // nominal semi-gauge (lateral position of the centred contact) [m]
  std::array<LocalProfile, 2> wheel;  // c_w(χ) per side, by index(Side)
  std::array<LocalProfile, 2> rail;   // c_r(γ) per side

  // The paper's own setting: local functions given directly (c(0) = 0, c'(0) = h on both).
  static ContactGeometry local(double r, double d, const ProfileCurve& wheel_c,
                               const ProfileCurve& rail_c) {
    const LocalProfile w(wheel_c, 0.0, 1.0), rl(rail_c, 0.0, 1.0);
    return {r, d, {w, w}, {rl, rl}};
  }
};

// Whether both sides have the same local profiles (a pair symmetric about the track centre, as
// symmetric_geometry() and local() make): the same domains, and the same c and c' at 65
// points of each (bit for bit).
inline bool mirror_symmetric(const ContactGeometry& g) {
  const auto alike = [](const LocalProfile& a, const LocalProfile& b) {
    if (a.lower() != b.lower() || a.upper() != b.upper()) return false;
    for (int k = 0; k <= 64; ++k) {
      const double chi = a.lower() + (a.upper() - a.lower()) * k / 64.0;
      for (int order = 0; order < 2; ++order)
        if (a.derivative(chi, order) != b.derivative(chi, order)) return false;
    }
    return true;
  };
  return alike(g.wheel[0], g.wheel[1]) && alike(g.rail[0], g.rail[1]);
}

}  // namespace wheelset
