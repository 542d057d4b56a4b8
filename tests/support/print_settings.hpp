// How GoogleTest prints settings enums when they are test parameters: by name, not as a
// byte dump ("4-byte object <01-00 00-00>"). Found by argument-dependent lookup, so every
// test file that parameterises over them includes this (tests/support/devices.hpp does).
#pragma once

#include <ostream>

#include "bvh/wide_bvh.hpp"
#include "passes/lighting_settings.hpp"
#include "stochastic/sampler.hpp"

namespace clshade {

inline void PrintTo(LightingModel v, std::ostream* out) { *out << to_string(v); }
inline void PrintTo(Normalization v, std::ostream* out) { *out << to_string(v); }
inline void PrintTo(Shading v, std::ostream* out) { *out << to_string(v); }
inline void PrintTo(PowerForm v, std::ostream* out) { *out << to_string(v); }
inline void PrintTo(SamplerKind v, std::ostream* out) { *out << to_string(v); }
inline void PrintTo(BvhLayout v, std::ostream* out) { *out << to_string(v); }

}  // namespace clshade
