// Blackbody color: the chromaticity of a Planck radiator, for temperature-driven color grids.
#pragma once

#include "field/color_ramp.h"

namespace vdbake::field {

/// Linear Rec.709 color of a blackbody at `kelvin`, scaled so the largest channel is 1 (hue,
/// not brightness: brightness is the renderer's emission strength). Planck's law integrated
/// against the CIE 1931 observer (Wyman, Sloan and Shirley's multi-lobe fit), 380-780 nm.
Rgb blackbodyColor(double kelvin);

/// A ramp from 500 K to 12000 K in 100 K stops of blackbodyColor: a color grid with
/// `ramp = "blackbody"` maps its field, in kelvin, through it.
ColorRamp blackbodyRamp();

}  // namespace vdbake::field
