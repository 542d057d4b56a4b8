#include "cli/number_checks.hpp"

#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace clshade {

CLI::Validator finite_in(double lo, double hi) {
    std::ostringstream range;
    range << "[" << lo << ", " << hi << "]";
    return CLI::Validator(
        [lo, hi, bounds = range.str()](std::string& text) -> std::string {
            const char* begin = text.c_str();
            char* end = nullptr;
            const double v = std::strtod(begin, &end);
            if (end == begin || *end != '\0') return "'" + text + "' is not a number";
            if (!std::isfinite(v) || std::fabs(v) > double(FLT_MAX))
                return "'" + text + "' is not a finite single-precision number";
            if (v < lo || v > hi) return "'" + text + "' is outside " + bounds;
            return {};
        },
        "FINITE in " + range.str());
}

CLI::Validator finite_non_negative() { return finite_in(0.0, double(FLT_MAX)); }

}  // namespace clshade
