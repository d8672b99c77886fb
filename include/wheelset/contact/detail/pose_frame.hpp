// wheelset/contact/detail/pose_frame.hpp — the pose map of eq. (2) without the spin, written once:
// p ↦ u(p) = R1(ϑ) R3(ψ) p + (0, y, z), with the cosines and sines of yaw ψ and roll ϑ computed
// once per pose. R3(ψ) turns about e3 (up), R1(ϑ) about e1 (forward), with the sign patterns of
// eq. (2). x and the spin φ are absorbed into the contact coordinates (contact/geometry.hpp).
// Any scalar type. The operation order is part of the contract: the contact residual, the
// solver, the gap check and the tracker evaluate the same expressions to the last bit.
#pragma once

#include <array>
#include <cmath>

namespace wheelset::detail {

template <typename T>
struct PoseFrame {
  T cp, sp, ct, st;  // cos ψ, sin ψ, cos ϑ, sin ϑ
  T y, z;            // the translation (0, y, z) of the wheelset centre

  PoseFrame(const T& yaw, const T& roll, const T& lateral, const T& vertical)
      : y(lateral), z(vertical) {
    using std::cos;
    using std::sin;
    cp = cos(yaw);
    sp = sin(yaw);
    ct = cos(roll);
    st = sin(roll);
  }

  // From the cosines and sines at hand (the same values: cos and sin are deterministic).
  PoseFrame(const T& cos_yaw, const T& sin_yaw, const T& cos_roll, const T& sin_roll,
            const T& lateral, const T& vertical)
      : cp(cos_yaw), sp(sin_yaw), ct(cos_roll), st(sin_roll), y(lateral), z(vertical) {}

  // R1(ϑ) R3(ψ) v: a vector of the wheel frame (a normal, a tangent), not translated.
  std::array<T, 3> rotate(const T& vx, const T& vy, const T& vz) const {
    const T qx = cp * vx - sp * vy, qy = sp * vx + cp * vy;
    return {qx, ct * qy - st * vz, st * qy + ct * vz};
  }
  // u(p) = R1(ϑ) R3(ψ) p + (0, y, z): a wheel point in the track frame.
  std::array<T, 3> map(const T& px, const T& py, const T& pz) const {
    std::array<T, 3> w = rotate(px, py, pz);
    w[1] = w[1] + y;
    w[2] = w[2] + z;
    return w;
  }
};

}  // namespace wheelset::detail
