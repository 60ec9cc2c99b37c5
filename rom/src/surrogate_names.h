// The names and constants the surrogate's fit and its load model share (rom/src only).
#pragma once

#include "panto/core/aero.h"
#include "panto/rom/surrogate.h"

namespace panto::rom::detail {

inline constexpr const char* kLiftNames[kSurrogateBodies] = {"lift_strip_support_n",
                                                             "lift_bracket_n"};
inline constexpr const char* kVelocityNames[kSurrogateInputs] = {"w_strip_support_mps",
                                                                 "w_bracket_mps"};
// Their positions, whose difference is the gap between the strips and the bracket.
inline constexpr const char* kPositionNames[kSurrogateInputs] = {"z_strip_support_m",
                                                                 "z_bracket_m"};
// The inputs a record must hold to be fitted or replayed.
inline constexpr const char* kRequiredInputs[] = {"u_rel_mps",           "rho_kgm3",
                                                  "w_strip_support_mps", "w_bracket_mps",
                                                  "z_strip_support_m",   "z_bracket_m"};
inline constexpr AeroBody kBodies[kSurrogateBodies] = {AeroBody::kStripSupport, AeroBody::kBracket};
// Below this air speed the surrogate gives no load (a train at rest: no coefficient means much).
inline constexpr double kSlowestAirMps = 1.0;

}  // namespace panto::rom::detail
