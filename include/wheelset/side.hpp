// wheelset/side.hpp — the two sides of the wheelset: Side, the index of a per-side array, the
// other side, its name and the lateral sign σ of the paper's equations.
//
// The lateral sign convention, written down once (docs/conventions.md, with a picture):
//  - The library computes in the paper's frame (eq. 2): e1 forward, e2 toward the LEFT rail, e3
//    up. Side::kLeft (index 0) is the paper's "+" side at +e2, σ = +1; Side::kRight (index 1)
//    the "−" side at −e2, σ = −1. ContactState::lateral() and the integrator's y are along +e2.
//  - Tables, poses and the command line use the practitioner lateral position instead (EN 15302):
//    `lateral` > 0 moves the wheelset toward the RIGHT rail, i.e. −e2, the negative of the
//    paper's y; Δr = r_right − r_left.
// Per-side arrays (std::array<T, 2>) are indexed by index(side), left first. Standard library only.
#pragma once

#include <array>
#include <cstddef>

namespace wheelset {

enum class Side : int { kLeft = 0, kRight = 1 };

// Both sides in index order: `for (const Side side : kBothSides)`.
inline constexpr std::array<Side, 2> kBothSides{Side::kLeft, Side::kRight};

// The index of `side` in a per-side array: 0 left, 1 right.
constexpr std::size_t index(Side side) {
  return static_cast<std::size_t>(side);
}

// The other side.
constexpr Side opposite(Side side) {
  return side == Side::kLeft ? Side::kRight : Side::kLeft;
}

// σ of eqs. (1)–(3): +1 on the left ("+", +e2) side, −1 on the right.
constexpr double lateral_sign(Side side) {
  return side == Side::kLeft ? 1.0 : -1.0;
}

// "left" or "right" (reports, messages).
constexpr const char* to_string(Side side) {
  return side == Side::kLeft ? "left" : "right";
}

}  // namespace wheelset
