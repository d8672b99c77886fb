// wheelset/contact/jump.hpp — a jump of the contact point (two-point contact), the event type
// shared by the contact-function tables (contact_functions.hpp, rigid rolling wheelset) and the
// EN 15302 Δr tables (rolling_radius_difference.hpp, independent wheels).
#pragma once

#include <numbers>

#include "wheelset/side.hpp"

namespace wheelset {

// Contact angles above this count as flange contact, in both tables (60°).
inline constexpr double kFlangeContactAngle = std::numbers::pi / 3.0;

// At lateral displacement `lateral` (toward the right rail, EN 15302) the contact point of one
// wheel moves discontinuously from one place of the profile to another: either another point
// comes into contact (two minima of the gap are equally low) or the local minimum the contact
// followed vanishes (a fold). Positions in metres.
struct ContactJump {
  double lateral = 0.0;                         // where the contact jumps [m]
  Side side = Side::kLeft;                      // the wheel whose contact jumps
  double from_wheel_s = 0.0, to_wheel_s = 0.0;  // on the wheel, s from the taping line [m]
  double from_rail_y = 0.0, to_rail_y = 0.0;    // on the rail head, rail coordinates [m]
};

}  // namespace wheelset
