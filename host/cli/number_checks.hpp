// CLI11 checks for floating-point options. CLI11's own NonNegativeNumber and Range let NaN
// through (every comparison with NaN is false) and accept infinities and values that overflow
// float; these refuse all three, so a float option is always a finite number that fits the
// type it is stored in.
#pragma once

#include <CLI/CLI.hpp>

namespace clshade {

// A finite decimal number in [lo, hi] whose magnitude fits a float (<= FLT_MAX).
CLI::Validator finite_in(double lo, double hi);

// A finite number in [0, FLT_MAX].
CLI::Validator finite_non_negative();

}  // namespace clshade
