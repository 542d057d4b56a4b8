#include "stochastic/pixel_filter.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/error.hpp"

namespace clshade {

namespace {

constexpr double gaussian_sigma = 0.5;       // pixels, pbrt-v4's default
constexpr size_t integration_steps = 1 << 16;  // trapezoids over the support for the CDF
constexpr double max_filter_width = 16.0;    // pixels; wider is a blur, not a pixel filter

double gaussian(double x) { return std::exp(-x * x / (2 * gaussian_sigma * gaussian_sigma)); }

}  // namespace

PixelFilterKind parse_filter(const std::string& name) {
    if (name == "box") return PixelFilterKind::Box;
    if (name == "gaussian") return PixelFilterKind::Gaussian;
    if (name == "blackman-harris") return PixelFilterKind::BlackmanHarris;
    throw InputError("unknown pixel filter '" + name + "' (use box, gaussian or blackman-harris)");
}

std::string to_string(PixelFilterKind kind) {
    switch (kind) {
        case PixelFilterKind::Box: return "box";
        case PixelFilterKind::Gaussian: return "gaussian";
        case PixelFilterKind::BlackmanHarris: return "blackman-harris";
    }
    return "?";
}

double default_filter_width(PixelFilterKind kind) {
    switch (kind) {
        case PixelFilterKind::Box: return 1.0;
        case PixelFilterKind::Gaussian: return 3.0;
        case PixelFilterKind::BlackmanHarris: return 1.5;
    }
    return 1.0;
}

void validate_filter(const PixelFilter& filter) {
    if (!(filter.width > 0) || !(filter.width <= max_filter_width))
        throw InputError("--filter-width must be in (0, " + std::to_string(int(max_filter_width)) + "] pixels");
}

double filter_value(const PixelFilter& filter, double x) {
    const double r = filter.width / 2;
    if (!(std::fabs(x) <= r)) return 0;
    switch (filter.kind) {
        case PixelFilterKind::Box: return 1;
        case PixelFilterKind::Gaussian: return std::max(0.0, gaussian(x) - gaussian(r));
        case PixelFilterKind::BlackmanHarris: {
            const double t = 2 * std::numbers::pi * (x / filter.width + 0.5);
            return std::max(0.0, 0.35875 - 0.48829 * std::cos(t) + 0.14128 * std::cos(2 * t) - 0.01168 * std::cos(3 * t));
        }
    }
    return 0;
}

std::vector<float> filter_inverse_cdf(const PixelFilter& filter, size_t knots) {
    validate_filter(filter);
    const double r = filter.width / 2, h = filter.width / double(integration_steps);
    std::vector<double> cdf(integration_steps + 1, 0.0);
    for (size_t k = 0; k < integration_steps; ++k) {
        const double a = -r + double(k) * h;
        cdf[k + 1] = cdf[k] + 0.5 * h * (filter_value(filter, a) + filter_value(filter, a + h));
    }
    const double total = cdf.back();
    std::vector<float> table(knots);
    for (size_t j = 0; j < knots; ++j) {
        const double p = total * double(j) / double(knots - 1);
        // The first step whose end reaches p, then linear within it (the CDF is smooth).
        const size_t k = size_t(std::lower_bound(cdf.begin() + 1, cdf.end(), p) - cdf.begin()) - 1;
        const size_t step = std::min(k, integration_steps - 1);
        const double width = cdf[step + 1] - cdf[step];
        const double f = width > 0 ? std::clamp((p - cdf[step]) / width, 0.0, 1.0) : 0.0;
        table[j] = float(-r + (double(step) + f) * h);
    }
    table.front() = float(-r);
    table.back() = float(r);
    return table;
}

double filter_table_offset(const std::vector<float>& table, double u) {
    const double x = u * double(table.size() - 1);
    const size_t k = std::min(size_t(x), table.size() - 2);
    return double(table[k]) + (double(table[k + 1]) - double(table[k])) * (x - double(k));
}

}  // namespace clshade
