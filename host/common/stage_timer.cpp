#include "common/stage_timer.hpp"

#include <cstdio>

namespace clshade {

void StageTimer::print(std::ostream& out) const {
    double total = 0;
    char buffer[64];
    for (const auto& [name, ms] : stages_) {
        std::snprintf(buffer, sizeof buffer, "%.1f ms", ms);
        out << name << ' ' << buffer << ", ";
        total += ms;
    }
    std::snprintf(buffer, sizeof buffer, "%.1f ms", total);
    out << "total " << buffer << '\n';
}

}  // namespace clshade
