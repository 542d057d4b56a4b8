// The stochastic pass's sampling routines (kernels/sampling.h) on every device: chi-square
// goodness of fit against their pdfs, each pdf integrating to 1, and the shading frame.
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include "cl/shared_layout.hpp"
#include "support/chi_square.hpp"
#include "stochastic/random.hpp"
#include "stochastic/sampler.hpp"
#include "support/devices.hpp"

namespace clshade {
namespace {

constexpr double pi = std::numbers::pi;
constexpr uint32_t sample_count = 400000;
// Unit vectors and barycentric sums from a few float roundings of unit-sized values.
constexpr double unit_rounding_tolerance = 1e-6;

std::vector<float> uniforms(uint32_t n, uint32_t seed) {
    std::mt19937 rng(seed);
    // [0, 1) with 24 bits, like the kernels' own conversion.
    std::vector<float> u(n);
    for (auto& x : u) x = float(rng() >> 8) * 0x1.0p-24f;
    return u;
}

// The same n uniforms from either sampler: independent (mt19937, as above), or one pixel's
// stream of a Sobol' decision (dimension `component` of its 2D points), so that every
// routine is also checked on the stratified values the path tracer now draws by default.
std::vector<float> uniforms(SamplerKind kind, uint32_t n, uint32_t seed, int component) {
    if (kind == SamplerKind::Independent) return uniforms(n, seed * 2 + uint32_t(component));
    std::vector<float> u(n);
    const uint32_t key = sobol::decision_key(seed, 17, 0, uint32_t(sobol::Decision::Bsdf));
    for (uint32_t i = 0; i < n; ++i) u[i] = float(u01(sobol::word_2d(key, i)[size_t(component)]));
    return u;
}
constexpr SamplerKind both_samplers[] = {SamplerKind::Independent, SamplerKind::Sobol};

class Sampling : public test::OnEachDevice {
protected:
    // Runs probe `name` over `count` items (default: one per element of u) of input u (and v
    // and the scalar n, if given) and returns `width` floats per item.
    std::vector<float> run(const char* name, const std::vector<float>& u, const std::vector<float>* v, int width,
                           const float* n = nullptr, size_t count = 0) {
        if (count == 0) count = u.size();
        std::vector<float> out(count * size_t(width));
        cl::Buffer bu = compute().upload(u), bout = compute().allocate(out.size() * sizeof(float));
        cl::Buffer bv = v ? compute().upload(*v) : bu;
        with_cl_errors([&] {
            cl::Kernel k(compute().program("kernels/sampling_probe.cl"), name);
            int a = 0;
            k.setArg(a++, cl_uint(count));
            if (n) k.setArg(a++, *n);
            k.setArg(a++, bu);
            if (v) k.setArg(a++, bv);
            k.setArg(a++, bout);
            compute().launch_1d(k, count);
            compute().queue().enqueueReadBuffer(bout, CL_TRUE, 0, out.size() * sizeof(float), out.data());
        });
        return out;
    }
};

// Counts directions in bands of d = 1 - cos(theta) (edges increasing from 0) x phi_bins,
// against the expected probability of each band (the pdfs are symmetric about z: phi is
// uniform). d is computed as (x^2 + y^2)/(1 + z), exact where z itself rounds to 1.
test::ChiSquareResult direction_chi_square(const std::vector<float>& dirs, const std::vector<double>& d_edges,
                                           const std::vector<double>& band_probability, int phi_bins) {
    const size_t bands = band_probability.size();
    std::vector<double> observed(bands * size_t(phi_bins), 0.0), expected(observed.size());
    const size_t n = dirs.size() / 3;
    for (size_t i = 0; i < n; ++i) {
        const double x = dirs[3 * i], y = dirs[3 * i + 1], z = dirs[3 * i + 2];
        const double d = (x * x + y * y) / (1 + z);
        size_t band = bands - 1;
        for (size_t b = 0; b + 1 < d_edges.size(); ++b)
            if (d >= d_edges[b] && d < d_edges[b + 1]) band = b;
        double phi = std::atan2(y, x);
        if (phi < 0) phi += 2 * pi;
        const auto p = std::min<size_t>(size_t(phi / (2 * pi) * phi_bins), size_t(phi_bins - 1));
        observed[band * size_t(phi_bins) + p] += 1;
    }
    for (size_t b = 0; b < bands; ++b)
        for (int p = 0; p < phi_bins; ++p) expected[b * size_t(phi_bins) + size_t(p)] = band_probability[b] * double(n) / phi_bins;
    return test::chi_square(observed, expected);
}

TEST_P(Sampling, CosineHemisphereFitsItsPdf) {
    for (SamplerKind kind : both_samplers) {
        SCOPED_TRACE(to_string(kind));
        auto u = uniforms(kind, sample_count, 1, 0), v = uniforms(kind, sample_count, 1, 1);
        auto dirs = run("probe_cosine", u, &v, 3);
        // d bands over [0, 1]; P(z in [z1, z0]) for pdf cos(theta)/pi is z0^2 - z1^2.
        std::vector<double> edges, probability;
        const int bands = 24;
        for (int b = 0; b <= bands; ++b) edges.push_back(double(b) / bands);
        for (int b = 0; b < bands; ++b) {
            const double z0 = 1 - edges[b], z1 = 1 - edges[b + 1];
            probability.push_back(z0 * z0 - z1 * z1);
        }
        auto r = direction_chi_square(dirs, edges, probability, 16);
        EXPECT_LT(r.z, test::chi_square_z_limit) << "chi2 " << r.statistic << " with " << r.degrees_of_freedom << " dof";
        for (size_t i = 0; i < sample_count; ++i) {
            const double len = std::sqrt(dirs[3 * i] * dirs[3 * i] + dirs[3 * i + 1] * dirs[3 * i + 1] +
                                         dirs[3 * i + 2] * dirs[3 * i + 2]);
            ASSERT_NEAR(len, 1.0, unit_rounding_tolerance) << i;
            ASSERT_GE(dirs[3 * i + 2], 0.0f);
        }
    }
}

// The kernels' sine and cosine for angles within pi/4 (no argument reduction), and for whole
// turns (reduced exactly by quarters), against double. Cephes' polynomials are documented at
// about 1 ulp; evaluating them in float adds a few roundings, so 2 ulps of the true value.
constexpr double sincos_ulps = 2.0;
double float_ulp(double y) { return std::ldexp(1.0, std::ilogb(std::max(std::fabs(y), 0x1.0p-126)) - 23); }

TEST_P(Sampling, SineAndCosineMatchDoubleWithinTwoUlps) {
    const float quarter = float(pi / 4);  // rounds up: the polynomials' edge is just inside
    std::vector<float> x = {0.0f, -0.0f, 1e-30f, -1e-30f, 0x1.0p-126f, 1e-4f, quarter, -quarter,
                            std::nextafter(quarter, 0.0f)};
    for (int i = 0; i <= 200000; ++i) x.push_back(-quarter + 2 * quarter * float(i) / 200000);
    auto sc = run("probe_sincos", x, nullptr, 2);
    for (size_t i = 0; i < x.size(); ++i) {
        const double s = std::sin(double(x[i])), c = std::cos(double(x[i]));
        ASSERT_LE(std::fabs(sc[2 * i] - s), sincos_ulps * float_ulp(s)) << "sin " << x[i];
        ASSERT_LE(std::fabs(sc[2 * i + 1] - c), sincos_ulps * float_ulp(c)) << "cos " << x[i];
    }
    // Whole turns: 2 pi v, near every quarter and eighth, and the largest v below 1. Absolute
    // error, as a cosine at a right angle is 0 and v's own rounding moves it by ~1e-7.
    std::vector<float> v = {0.0f, 0.125f, 0.25f, 0.375f, 0.5f, 0.625f, 0.75f, 0.875f, 1.0f - 0x1.0p-24f};
    for (float q : {0.125f, 0.25f, 0.5f, 0.75f}) v.insert(v.end(), {std::nextafter(q, 0.0f), std::nextafter(q, 1.0f)});
    for (float w : uniforms(100000, 12)) v.push_back(w);
    auto turn = run("probe_cossin_turn", v, nullptr, 2);
    for (size_t i = 0; i < v.size(); ++i) {
        const double phi = 2 * pi * double(v[i]);
        ASSERT_NEAR(turn[2 * i], std::cos(phi), sincos_ulps * 0x1.0p-24) << "cos of turn " << v[i];
        ASSERT_NEAR(turn[2 * i + 1], std::sin(phi), sincos_ulps * 0x1.0p-24) << "sin of turn " << v[i];
    }
}

// Directions against the same maps in double with the library's sin and cos: the concentric
// map's x and y (z follows from them by one formula in both) and the lobe's direction, on
// awkward uniforms: the disk's centre, its axes and diagonals, and u, v at 0 and 1 - 2^-24.
TEST_P(Sampling, DirectionsMatchTheirMapsInDouble) {
    std::vector<float> u, v;
    const float edges[] = {0.0f, 0.25f, 0.5f, 0.75f, 1.0f - 0x1.0p-24f, 0.5f + 0x1.0p-24f};
    for (float a : edges)
        for (float b : edges) u.push_back(a), v.push_back(b);
    auto ru = uniforms(100000, 13), rv = uniforms(100000, 14);
    u.insert(u.end(), ru.begin(), ru.end());
    v.insert(v.end(), rv.begin(), rv.end());
    auto dirs = run("probe_cosine", u, &v, 3);
    for (size_t i = 0; i < u.size(); ++i) {
        const double a = 2.0 * u[i] - 1, b = 2.0 * v[i] - 1;
        double r = 0, phi = 0;
        if (a != 0 || b != 0) {
            if (std::fabs(a) > std::fabs(b)) r = a, phi = pi / 4 * (b / a);
            else r = b, phi = pi / 2 - pi / 4 * (a / b);
        }
        ASSERT_NEAR(dirs[3 * i], r * std::cos(phi), unit_rounding_tolerance) << u[i] << ", " << v[i];
        ASSERT_NEAR(dirs[3 * i + 1], r * std::sin(phi), unit_rounding_tolerance) << u[i] << ", " << v[i];
    }
    for (float n : {0.0f, 20.0f, 1e6f}) {
        auto lobe = run("probe_lobe", u, &v, 3, &n);
        for (size_t i = 0; i < u.size(); ++i) {
            const double cos_a = std::pow(1.0 - u[i], 1.0 / (n + 1.0)), sin_a = std::sqrt(1 - cos_a * cos_a);
            const double phi = 2 * pi * v[i];
            const glm::dvec3 want(sin_a * std::cos(phi), sin_a * std::sin(phi), cos_a);
            for (int c = 0; c < 3; ++c)
                ASSERT_NEAR(lobe[3 * i + c], want[c], unit_rounding_tolerance) << "n " << n << ", " << u[i] << ", " << v[i];
        }
    }
}

TEST_P(Sampling, PowerCosineLobesFitTheirPdf) {
    for (SamplerKind kind : both_samplers) {
        SCOPED_TRACE(to_string(kind));
        for (float n : {0.0f, 1.0f, 20.0f, 1000.0f, 1e6f}) {
            SCOPED_TRACE("n = " + std::to_string(n));
            auto u = uniforms(kind, sample_count, 3, 0), v = uniforms(kind, sample_count, 3, 1);
            auto dirs = run("probe_lobe", u, &v, 3, &n);
            // Bands in d = 1 - z spaced quadratically over where the lobe lives (d < 12/(n+1)),
            // then one band for the rest. P(z > z0) = 1 - z0^(n+1).
            const double d_max = std::min(1.0, 12.0 / (n + 1.0));
            std::vector<double> edges, probability;
            const int bands = 24;
            for (int b = 0; b <= bands; ++b) edges.push_back(d_max * (double(b) / bands) * (double(b) / bands));
            if (d_max < 1.0) edges.push_back(1.0);
            // P(d < x) = 1 - (1 - x)^(n+1)
            auto cdf = [&](double x) { return 1.0 - std::exp((n + 1.0) * std::log1p(-x)); };
            for (size_t b = 0; b + 1 < edges.size(); ++b) probability.push_back(cdf(edges[b + 1]) - cdf(edges[b]));
            auto r = direction_chi_square(dirs, edges, probability, 8);
            EXPECT_LT(r.z, test::chi_square_z_limit) << "chi2 " << r.statistic << " with " << r.degrees_of_freedom << " dof";
        }
    }
}

TEST_P(Sampling, LobePdfIntegratesToOne) {
    // Over the hemisphere in d = 1 - cos(theta): dw = 2 pi dd. A log-spaced grid resolves the
    // n = 1e6 lobe (width 1e-6 in d); trapezoid error and float pdf values stay under 1e-4.
    constexpr double integral_tolerance = 1e-4;
    const int points = 6000;
    std::vector<float> d(points);
    for (int i = 0; i < points; ++i) d[i] = float(i == 0 ? 0.0 : std::pow(10.0, -12.0 + 12.0 * i / (points - 1)));
    for (float n : {0.0f, 1.0f, 20.0f, 1000.0f, 1e6f}) {
        auto pdf = run("probe_lobe_pdf", d, nullptr, 1, &n);
        double integral = 0;
        for (int i = 0; i + 1 < points; ++i) integral += 0.5 * (pdf[i] + pdf[i + 1]) * (double(d[i + 1]) - d[i]) * 2 * pi;
        EXPECT_NEAR(integral, 1.0, integral_tolerance) << "n = " << n;
    }
}

TEST_P(Sampling, TrianglePointsAreUniform) {
    for (SamplerKind kind : both_samplers) {
        SCOPED_TRACE(to_string(kind));
        auto u = uniforms(kind, sample_count, 5, 0), v = uniforms(kind, sample_count, 5, 1);
        auto b = run("probe_triangle", u, &v, 2);
        // (b1 + b2)^2 and b2 / (b1 + b2) are uniform on [0, 1)^2 for a uniform point.
        const int bins = 20;
        std::vector<double> observed(bins * bins, 0.0), expected(bins * bins, double(sample_count) / (bins * bins));
        for (size_t i = 0; i < sample_count; ++i) {
            const double s = double(b[2 * i]) + b[2 * i + 1];
            ASSERT_LE(s, 1.0 + unit_rounding_tolerance);
            ASSERT_GE(b[2 * i], 0.0f);
            ASSERT_GE(b[2 * i + 1], 0.0f);
            const double t = s > 0 ? b[2 * i + 1] / s : 0;
            observed[std::min(int(s * s * bins), bins - 1) * bins + std::min(int(t * bins), bins - 1)] += 1;
        }
        auto r = test::chi_square(observed, expected);
        EXPECT_LT(r.z, test::chi_square_z_limit) << "chi2 " << r.statistic;
    }
}

TEST_P(Sampling, EmittersArePickedInProportionToPower) {
    for (SamplerKind kind : both_samplers) {
        SCOPED_TRACE(to_string(kind));
        std::vector<ClsEmitter> emitters(7);
        const double power[7] = {1, 0.5, 8, 0.01, 3, 3, 0.2};
        double total = 0, running = 0;
        for (double p : power) total += p;
        for (size_t i = 0; i < 7; ++i) {
            emitters[i] = {};
            emitters[i].pick = float(power[i] / total);
            running += power[i] / total;
            emitters[i].cdf = float(running);
        }
        emitters.back().cdf = 1.0f;
        auto u = uniforms(kind, sample_count, 7, 0);
        std::vector<cl_uint> picked(sample_count);
        cl::Buffer be = compute().upload(emitters), bu = compute().upload(u), bout = compute().allocate(sample_count * 4);
        with_cl_errors([&] {
            cl::Kernel k(compute().program("kernels/sampling_probe.cl"), "probe_pick");
            k.setArg(0, cl_uint(sample_count));
            k.setArg(1, cl_uint(emitters.size()));
            k.setArg(2, be);
            k.setArg(3, bu);
            k.setArg(4, bout);
            compute().launch_1d(k, sample_count);
            compute().queue().enqueueReadBuffer(bout, CL_TRUE, 0, sample_count * 4, picked.data());
        });
        std::vector<double> observed(7, 0.0), expected(7);
        for (auto p : picked) {
            ASSERT_LT(p, 7u);
            observed[p] += 1;
        }
        for (size_t i = 0; i < 7; ++i) expected[i] = power[i] / total * sample_count;
        auto r = test::chi_square(observed, expected);
        EXPECT_LT(r.z, test::chi_square_z_limit) << "chi2 " << r.statistic;
    }
}

TEST_P(Sampling, ShadingFrameIsOrthonormal) {
    std::mt19937 rng(8);
    std::normal_distribution<float> g;
    std::vector<float> normals;
    for (int i = 0; i < 1000; ++i) {
        glm::vec3 n = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
        if (i == 0) n = {0, 0, 1};
        if (i == 1) n = {0, 0, -1};
        if (i == 2) n = {1, 0, 0};
        normals.insert(normals.end(), {n.x, n.y, n.z});
    }
    auto frame = run("probe_basis", normals, nullptr, 6, nullptr, 1000);  // t and b per normal
    constexpr double orthonormal_tolerance = 1e-6;  // a few roundings of unit-sized values
    for (int i = 0; i < 1000; ++i) {
        glm::dvec3 n(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]);
        glm::dvec3 t(frame[6 * i], frame[6 * i + 1], frame[6 * i + 2]), b(frame[6 * i + 3], frame[6 * i + 4], frame[6 * i + 5]);
        ASSERT_NEAR(glm::length(t), 1.0, orthonormal_tolerance) << i;
        ASSERT_NEAR(glm::length(b), 1.0, orthonormal_tolerance) << i;
        ASSERT_NEAR(glm::dot(t, b), 0.0, orthonormal_tolerance) << i;
        ASSERT_NEAR(glm::dot(t, n), 0.0, orthonormal_tolerance) << i;
        ASSERT_NEAR(glm::dot(b, n), 0.0, orthonormal_tolerance) << i;
    }
}

TEST_P(Sampling, KernelAndHostDrawTheSameRandomNumbers) {
    // Awkward counters: zero, the largest values, and ordinary ones.
    std::vector<cl_uint> keys;
    std::mt19937 rng(9);
    for (int i = 0; i < 2000; ++i) {
        auto next = [&](uint32_t modulo) { return cl_uint(modulo ? rng() % modulo : rng()); };
        cl_uint k[5] = {next(0), next(4096), next(100000), next(64), next(2)};
        if (i == 0) k[0] = k[1] = k[2] = k[3] = k[4] = 0;
        if (i == 1) k[0] = k[1] = k[2] = k[3] = k[4] = 0xffffffffu;
        keys.insert(keys.end(), k, k + 5);
    }
    const size_t n = keys.size() / 5;
    std::vector<float> device(n * 4);
    cl::Buffer bk = compute().upload(keys), bout = compute().allocate(device.size() * sizeof(float));
    with_cl_errors([&] {
        cl::Kernel k(compute().program("kernels/sampling_probe.cl"), "probe_random");
        k.setArg(0, cl_uint(n));
        k.setArg(1, bk);
        k.setArg(2, bout);
        compute().launch_1d(k, n);
        compute().queue().enqueueReadBuffer(bout, CL_TRUE, 0, device.size() * sizeof(float), device.data());
    });
    for (size_t i = 0; i < n; ++i) {
        auto host = random4(keys[5 * i], keys[5 * i + 1], keys[5 * i + 2], keys[5 * i + 3], keys[5 * i + 4]);
        for (int c = 0; c < 4; ++c) ASSERT_EQ(double(device[4 * i + c]), host[c]) << "item " << i << " number " << c;
    }
}

TEST_P(Sampling, UniformsNeverReachOne) {
    const std::vector<cl_uint> words = {0u, 1u, 0xffu, 0x100u, 0x7fffffffu, 0xfffffeffu, 0xffffff00u, 0xffffffffu};
    std::vector<float> device(words.size());
    cl::Buffer bw = compute().upload(words), bout = compute().allocate(device.size() * sizeof(float));
    with_cl_errors([&] {
        cl::Kernel k(compute().program("kernels/sampling_probe.cl"), "probe_u01");
        k.setArg(0, cl_uint(words.size()));
        k.setArg(1, bw);
        k.setArg(2, bout);
        compute().launch_1d(k, words.size());
        compute().queue().enqueueReadBuffer(bout, CL_TRUE, 0, device.size() * sizeof(float), device.data());
    });
    for (size_t i = 0; i < words.size(); ++i) {
        EXPECT_LT(device[i], 1.0f) << words[i];
        EXPECT_EQ(double(device[i]), u01(words[i])) << words[i];
    }
    EXPECT_EQ(u01(0xffffffffu), 1.0 - 0x1.0p-24);  // the largest, exactly
    EXPECT_EQ(u01(0u), 0.0);
}

INSTANTIATE_TEST_SUITE_P(AllDevices, Sampling, testing::ValuesIn(test::test_devices()), test::device_test_name);

}  // namespace
}  // namespace clshade
