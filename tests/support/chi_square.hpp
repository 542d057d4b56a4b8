// Pearson's chi-square goodness-of-fit test over binned counts, with bins of small expected
// count merged (the approximation needs about 5 per bin), as pbrt-v4's sampling tests do.
#pragma once

#include <vector>

namespace clshade::test {

struct ChiSquareResult {
    double statistic = 0;
    int degrees_of_freedom = 0;
    double z = 0;  // Wilson-Hilferty normal approximation of the statistic: large is bad
};

ChiSquareResult chi_square(const std::vector<double>& observed, const std::vector<double>& expected);

// A significance of 1e-5 per test (z = 4.26): a correct sampler fails about once in 100 000
// runs, while a wrong pdf with the sample counts used here fails with z in the hundreds.
constexpr double chi_square_z_limit = 4.26;

}  // namespace clshade::test
