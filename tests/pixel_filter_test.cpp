// Pixel filters (host/stochastic/pixel_filter.hpp): the inverse-CDF tables that the kernel
// and the reference interpolate, against the exact filters.
#include <cmath>

#include <gtest/gtest.h>

#include "common/error.hpp"
#include "stochastic/pixel_filter.hpp"

namespace clshade {
namespace {

// Table entries are floats of offsets below 8 px: a few ulps of that.
constexpr double table_rounding_tolerance = 1e-5;
// The density sampled through the 513-knot table is the filter made piecewise constant with
// equal weight per step; its L1 distance from the exact normalised filter is O(1/knots)
// where the filter is steep and in the tails. Measured (deterministic): box 2e-12, Gaussian
// 4.3e-3 to 5.9e-3, Blackman-Harris 7.2e-3 for the widths below; 1e-2 keeps a wrong table
// out (a table of the wrong filter, box for Gaussian, is off by > 0.3).
constexpr double density_l1_tolerance = 1e-2;

const PixelFilter filters[] = {{PixelFilterKind::Box, 1.0},          {PixelFilterKind::Box, 2.5},
                               {PixelFilterKind::Gaussian, 3.0},     {PixelFilterKind::Gaussian, 1.0},
                               {PixelFilterKind::BlackmanHarris, 1.5}, {PixelFilterKind::BlackmanHarris, 4.0}};

// L1 distance between the table's density and the exact filter normalised to unit area.
double density_l1(const PixelFilter& f, const std::vector<float>& table) {
    constexpr int steps = 200000;
    const double r = f.width / 2, h = f.width / steps;
    double area = 0;
    for (int k = 0; k < steps; ++k) area += filter_value(f, -r + (k + 0.5) * h) * h;
    double l1 = 0;
    size_t j = 0;
    for (int k = 0; k < steps; ++k) {
        const double x = -r + (k + 0.5) * h;
        while (j + 2 < table.size() && x >= table[j + 1]) ++j;
        const double step = double(table[j + 1]) - table[j];
        const double density = step > 0 ? 1.0 / (double(table.size() - 1) * step) : 0.0;
        l1 += std::fabs(density - filter_value(f, x) / area) * h;
    }
    return l1;
}

TEST(PixelFilter, TablesSpanTheSupportSymmetricallyAndIncrease) {
    for (const auto& f : filters) {
        SCOPED_TRACE(to_string(f.kind) + " width " + std::to_string(f.width));
        const auto table = filter_inverse_cdf(f);
        ASSERT_EQ(table.size(), filter_table_knots);
        EXPECT_EQ(table.front(), float(-f.width / 2));
        EXPECT_EQ(table.back(), float(f.width / 2));
        for (size_t j = 0; j + 1 < table.size(); ++j) ASSERT_LT(table[j], table[j + 1]) << j;
        for (size_t j = 0; j < table.size(); ++j)
            ASSERT_NEAR(table[j], -table[table.size() - 1 - j], table_rounding_tolerance) << j;
        EXPECT_NEAR(table[table.size() / 2], 0.0, table_rounding_tolerance);  // the median is the centre
    }
}

TEST(PixelFilter, BoxTableIsUniform) {
    const PixelFilter box{PixelFilterKind::Box, 1.0};
    const auto table = filter_inverse_cdf(box);
    for (size_t j = 0; j < table.size(); ++j)
        ASSERT_NEAR(table[j], -0.5 + double(j) / double(table.size() - 1), table_rounding_tolerance) << j;
}

TEST(PixelFilter, SampledDensityIsTheFilter) {
    for (const auto& f : filters) {
        SCOPED_TRACE(to_string(f.kind) + " width " + std::to_string(f.width));
        const double l1 = density_l1(f, filter_inverse_cdf(f));
        std::printf("    %s width %.1f: L1 %.2e\n", to_string(f.kind).c_str(), f.width, l1);
        EXPECT_LT(l1, density_l1_tolerance);
    }
    // And the check can fail: a box table judged as a Gaussian.
    EXPECT_GT(density_l1({PixelFilterKind::Gaussian, 3.0}, filter_inverse_cdf({PixelFilterKind::Box, 3.0})), 0.3);
}

TEST(PixelFilter, FilterValuesFollowTheirDefinitions) {
    // Gaussian (pbrt-v4): g(x) - g(r), zero at the edge; Blackman-Harris: 1 at the centre.
    const PixelFilter gaussian{PixelFilterKind::Gaussian, 3.0}, bh{PixelFilterKind::BlackmanHarris, 1.5};
    EXPECT_NEAR(filter_value(gaussian, 0.0), 1.0 - std::exp(-1.5 * 1.5 / 0.5), 1e-12);
    EXPECT_EQ(filter_value(gaussian, 1.5), 0.0);
    EXPECT_EQ(filter_value(gaussian, 1.6), 0.0);
    EXPECT_NEAR(filter_value(bh, 0.0), 1.0, 1e-12);
    EXPECT_NEAR(filter_value(bh, 0.75), 0.0, 1e-4);  // 6e-5 at the ends: Blackman-Harris' own
}

TEST(PixelFilter, BadWidthsAreClearErrors) {
    for (double w : {0.0, -1.0, 17.0, std::nan(""), double(INFINITY)})
        EXPECT_THROW(filter_inverse_cdf({PixelFilterKind::Gaussian, w}), InputError) << w;
    EXPECT_THROW(parse_filter("mitchell"), InputError);
}

}  // namespace
}  // namespace clshade
