#include "support/chi_square.hpp"

#include <cmath>

namespace clshade::test {

ChiSquareResult chi_square(const std::vector<double>& observed, const std::vector<double>& expected) {
    constexpr double min_expected = 5.0;
    ChiSquareResult r;
    double pooled_observed = 0, pooled_expected = 0;
    int bins = 0;
    for (size_t i = 0; i < observed.size(); ++i) {
        if (expected[i] < min_expected) {
            pooled_observed += observed[i];
            pooled_expected += expected[i];
            continue;
        }
        const double d = observed[i] - expected[i];
        r.statistic += d * d / expected[i];
        ++bins;
    }
    if (pooled_expected >= min_expected) {
        const double d = pooled_observed - pooled_expected;
        r.statistic += d * d / pooled_expected;
        ++bins;
    } else if (pooled_observed > 10 * min_expected) {
        r.statistic += 1e9;  // many samples where the pdf says there should be almost none
    }
    r.degrees_of_freedom = bins - 1;
    const double k = r.degrees_of_freedom;
    r.z = k > 0 ? (std::cbrt(r.statistic / k) - (1 - 2 / (9 * k))) / std::sqrt(2 / (9 * k)) : 0;
    return r;
}

}  // namespace clshade::test
