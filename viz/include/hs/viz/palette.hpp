// The studio's visual language (thesis colours), one place for the renderer, the plots and the
// headset overlay: what a colour means must not change between the window and a report.
#pragma once

#include <algorithm>
#include <cstdint>

namespace hs::viz {

struct Colour {
  float r = 1, g = 1, b = 1, a = 1;
  constexpr Colour with_alpha(float alpha) const { return {r, g, b, alpha}; }
};

namespace colours {
inline constexpr Colour kHandInit{0.95f, 0.15f, 0.15f, 1.0f};      ///< tracker's initial hand position: red
inline constexpr Colour kHandCurrent{0.15f, 0.95f, 0.25f, 1.0f};   ///< current hand: green
inline constexpr Colour kHandPath{0.55f, 0.95f, 0.55f, 0.9f};
inline constexpr Colour kOtpStatic{0.95f, 0.1f, 0.95f, 1.0f};      ///< magenta
inline constexpr Colour kOtpDynamic{1.0f, 0.5f, 0.5f, 1.0f};       ///< light red
inline constexpr Colour kOtpIntegrated{0.2f, 0.4f, 1.0f, 1.0f};    ///< blue
inline constexpr Colour kBaseTrajectory{1.0f, 0.6f, 0.1f, 1.0f};
inline constexpr Colour kAdaptiveTrajectory{0.1f, 0.9f, 0.9f, 1.0f};
inline constexpr Colour kForce{1.0f, 0.88f, 0.1f, 1.0f};           ///< yellow
inline constexpr Colour kTorque{0.95f, 0.2f, 0.2f, 1.0f};          ///< red
inline constexpr Colour kRobotGaze{0.2f, 0.9f, 1.0f, 0.8f};
}  // namespace colours

}  // namespace hs::viz
