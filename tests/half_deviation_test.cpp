// The half vector's deviation d = 1 - N.H (kernels/lighting.h's cls_half_deviation and
// kernels/lighting_lanes.h's clsl_half_deviation, at 8 and 16 lanes) against double, computed
// from the same float inputs, on every device: highlights from d = 1e-14 to grazing d near 1,
// normals an ulp or two off unit length, and light and view directions almost opposite, where
// L + V is so short that the kernel scales it before squaring it.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <glm/glm.hpp>
#include <random>

#include "support/devices.hpp"

namespace clshade {
namespace {

using dvec3 = glm::dvec3;

constexpr double u = 0x1.0p-24;  // float's unit roundoff
// The error bound |d - d*| <= kDirection u sqrt(2 d*) + kRelative u d* + kFloor u^2:
// - kDirection: rounding L + V moves h's direction by at most u, which moves d by at most
//   sin(angle) u <= sqrt(2 d) u; the cross product N x h has an absolute error of at most
//   sqrt(2) u |h| (plus u of itself), which moves |N x h|^2 / (|h| (|h| + N.h)) by at most
//   2 sqrt(2) u sqrt(2 d). 1 + 2 sqrt(2) = 3.83, doubled for margin: 8.
// - kRelative: the roundings that are relative to d itself: the cross product's own (2 u), the
//   squared lengths (3 u each), the square root, N.h (3 u of |h|, which the denominator
//   exceeds), the sum, product and quotient (1 u each): 15 u; and N off unit length by up to
//   4 u (each component rounded to float, the test's nudge of 2 u, and that product rounded),
//   which scales |N x h|^2 by up to (1 + 4 u)^2 and N.h by 1 + 4 u, so d by at most 8 u: 23 u in
//   all. 40 leaves a margin of 1.7 (the largest error measured is under a fifth of the bound).
// - kFloor: at d* = 0 the cross product's rounding alone leaves up to u^2; 4 for margin.
constexpr double kDirection = 8.0, kRelative = 40.0, kFloor = 4.0;

struct Case {
    glm::vec3 N, L, V;
};

// 1 - N^.h^ in double from the float inputs, N normalised exactly (to double precision): the
// same identity as the kernel's, which has no cancellation, so it is accurate to a few 1e-16.
double exact_deviation(const Case& c) {
    const dvec3 N = glm::normalize(dvec3(c.N)), h = dvec3(c.L) + dvec3(c.V);
    const dvec3 x = glm::cross(N, h);
    const double length = glm::length(h);
    return glm::dot(x, x) / (length * (length + glm::dot(N, h)));
}

glm::vec3 to_float_unit(dvec3 v) {
    return glm::vec3(glm::normalize(v));
}

// Highlights: H at an angle from N with d log-uniform over [1e-14, 1), V anywhere in the
// hemisphere around H and L its mirror image, some normals nudged an ulp or two off unit.
std::vector<Case> highlight_cases() {
    std::mt19937 rng(37);
    std::normal_distribution<double> gauss;
    std::uniform_real_distribution<double> log_d(-14.0, 0.0), unit(0.0, 1.0);
    const auto random_direction = [&] { return glm::normalize(dvec3(gauss(rng), gauss(rng), gauss(rng))); };
    std::vector<Case> out;
    while (out.size() < 100000) {
        const dvec3 N = random_direction();
        const double d = std::min(std::pow(10.0, log_d(rng)), 0.999);
        dvec3 t = random_direction();
        t = glm::normalize(t - glm::dot(t, N) * N);
        const double cos_a = 1.0 - d, sin_a = std::sqrt(d * (2.0 - d));
        const dvec3 H = cos_a * N + sin_a * t;
        dvec3 V = random_direction();
        if (glm::dot(V, H) < 0) V = -V;
        const dvec3 L = 2.0 * glm::dot(V, H) * H - V;
        Case c{to_float_unit(N), to_float_unit(L), to_float_unit(V)};
        const double nudge = unit(rng);
        if (nudge < 0.2)
            c.N *= 1.0f + 0x1.0p-23f;
        else if (nudge < 0.4)
            c.N *= 1.0f - 0x1.0p-24f;
        // Only where the kernel evaluates a lobe: N.L > 0 and N.V > 0, by a margin its float
        // dot products cannot cross.
        if (glm::dot(dvec3(c.N), dvec3(c.L)) > 1e-5 && glm::dot(dvec3(c.N), dvec3(c.V)) > 1e-5)
            out.push_back(c);
    }
    return out;
}

// L and V almost opposite and both almost in the surface: L = (1, 0, a), V = (-1, 0, b), so
// that h = L + V = (0, 0, a + b) exactly and N.L, N.V > 0 for N = (0, sin, cos) with cos > 0,
// where d* = 1 - cos. Each case also with its axes permuted and mirrored.
std::vector<Case> opposite_cases() {
    const float smalls[] = {1e-3f, 0x1.0p-29f, 0x1.0p-31f, 1e-20f, 1e-30f, 1e-38f, 1e-40f, 1e-44f};
    const float sines[] = {0.0f, 0.28f, 0.6f, 0.96f, 0.9999f};
    std::vector<Case> out;
    for (float a : smalls)
        for (float b : smalls)
            for (float s : sines) {
                const float c = std::sqrt(1.0f - s * s);
                const glm::vec3 L(1.0f, 0.0f, a), V(-1.0f, 0.0f, b), N(0.0f, s, c);
                for (int axes = 0; axes < 3; ++axes)
                    for (float mirror : {1.0f, -1.0f}) {
                        const auto place = [&](glm::vec3 v) {
                            v.x *= mirror;
                            return axes == 0   ? v
                                   : axes == 1 ? glm::vec3(v.y, v.z, v.x)
                                               : glm::vec3(v.z, v.x, v.y);
                        };
                        out.push_back({place(N), place(L), place(V)});
                    }
            }
    return out;
}

class HalfDeviation : public test::OnEachDevice {
protected:
    // kernels/half_vector_probe.cl at `lanes` lanes: two floats a case (scalar, lanes).
    std::vector<float> probe(const std::vector<Case>& cases, unsigned lanes) {
        const size_t n = cases.size();
        std::vector<float> planes(9 * n);
        for (size_t i = 0; i < n; ++i) {
            const std::array<glm::vec3, 3> v = {cases[i].N, cases[i].L, cases[i].V};
            for (size_t which = 0; which < 3; ++which)
                for (int k = 0; k < 3; ++k) planes[(3 * which + size_t(k)) * n + i] = v[which][k];
        }
        std::vector<float> out(2 * n);
        cl::Buffer in = compute().upload(planes);
        cl::Buffer result = compute().allocate(out.size() * sizeof(float));
        BuildConfig config;
        config.defines = {{"CLS_LANES", lanes}};
        with_cl_errors([&] {
            cl::Kernel k(compute().program("kernels/half_vector_probe.cl", config), "probe_half_deviation");
            k.setArg(0, cl_uint(n));
            k.setArg(1, in);
            k.setArg(2, result);
            compute().launch_1d(k, n);
            compute().queue().enqueueReadBuffer(result, CL_TRUE, 0, out.size() * sizeof(float), out.data());
        });
        return out;
    }

    void expect_within_bound(const std::vector<Case>& cases) {
        for (unsigned lanes : {8u, 16u}) {
            const std::vector<float> out = probe(cases, lanes);
            double worst = 0;  // in units of the bound
            for (size_t i = 0; i < cases.size(); ++i) {
                const double want = exact_deviation(cases[i]);
                const double bound =
                    kDirection * u * std::sqrt(2.0 * want) + kRelative * u * want + kFloor * u * u;
                for (int form = 0; form < 2; ++form) {
                    const double got = out[2 * i + size_t(form)];
                    const Case& c = cases[i];
                    ASSERT_LE(std::fabs(got - want), bound)
                        << (form == 0 ? "scalar" : "lanes") << " (" << lanes << "): N (" << c.N.x << ", "
                        << c.N.y << ", " << c.N.z << "), L (" << c.L.x << ", " << c.L.y << ", " << c.L.z
                        << "), V (" << c.V.x << ", " << c.V.y << ", " << c.V.z << "): " << got << " against "
                        << want;
                    worst = std::max(worst, std::fabs(got - want) / bound);
                }
            }
            std::printf("%u lanes: largest error / bound %.3f over %zu cases\n", lanes, worst, cases.size());
        }
    }
};

TEST_P(HalfDeviation, HighlightsMatchDoubleWithinTheBound) {
    expect_within_bound(highlight_cases());
}

TEST_P(HalfDeviation, AlmostOppositeLightAndViewMatchDoubleWithinTheBound) {
    expect_within_bound(opposite_cases());
}

INSTANTIATE_TEST_SUITE_P(AllDevices, HalfDeviation, testing::ValuesIn(test::test_devices()),
                         test::device_test_name);

}  // namespace
}  // namespace clshade
