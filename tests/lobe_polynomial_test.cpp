// The polynomial power form of the specular lobe (kernels/lobe_polynomial.h) against double
// on every device, in float and in float8 lanes, over the whole domain the lobe gives it
// (d in [0, 1), n > 0) and its edges.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "support/devices.hpp"

namespace clshade {
namespace {

// x^n = exp(z), z = n log1p(-d). Any error in z is an absolute error in exp's argument and a
// relative error of the same size in x^n, so z's relative errors are amplified by |z|: fdlibm's
// log within 1 ulp, the product n log1p rounded (up to 2^-24 relative, 1 "ulp" in the units
// here) and the correction term's own rounding give log_ulps = 3 (measured: 2.06). exp_ulps = 2:
// Cephes' expf polynomial within 2 ulps, the product by 2^k exact or one rounding. The library's
// form is measured against the same bound and printed beside it.
constexpr double exp_ulps = 2.0, log_ulps = 3.0;
constexpr double ulp = 0x1.0p-24;
// Below the smallest normal float a result is a subnormal: absolute error up to one
// subnormal step, as the final multiplication rounds it.
constexpr double subnormal_step = 0x1.0p-149;

struct Case {
    float d, n;
};

std::vector<Case> cases() {
    std::vector<Case> out;
    const float ds[] = {
        0.0f, 0x1.0p-30f,        1e-8f, 0x1.0p-25f, 0x1.0p-24f,       3e-7f, 1e-4f, 0.01f, 0.25f, 0.3f,
        0.5f, 0.5f - 0x1.0p-26f, 0.75f, 0.99f,      1.0f - 0x1.0p-24f};
    const float ns[] = {1e-6f, 0.5f, 1.0f, 7.5f, 20.0f, 1e3f, 1e5f, 1e6f, 3e7f};
    for (float d : ds)
        for (float n : ns) out.push_back({d, n});
    std::mt19937 rng(21);
    std::uniform_real_distribution<float> log_d(-30.0f, 0.0f), log_n(-3.0f, 7.0f);
    for (int i = 0; i < 200000; ++i) {
        const float d = std::min(std::exp2(log_d(rng)), 1.0f - 0x1.0p-24f);
        out.push_back({d, std::pow(10.0f, log_n(rng))});
    }
    return out;
}

class LobePolynomial : public test::OnEachDevice {
protected:
    // kernels/lobe_probe.cl's probe_power_forms on the pairs (d[i], n[i]): three floats each
    // (the polynomial form in float, in float8 lanes, the library's form).
    std::vector<float> power_forms(const std::vector<float>& d, const std::vector<float>& n) {
        std::vector<float> out(d.size() * 3);
        cl::Buffer bd = compute().upload(d), bn = compute().upload(n);
        cl::Buffer bout = compute().allocate(out.size() * sizeof(float));
        with_cl_errors([&] {
            cl::Kernel k(compute().program("kernels/lobe_probe.cl"), "probe_power_forms");
            k.setArg(0, cl_uint(d.size()));
            k.setArg(1, bd);
            k.setArg(2, bn);
            k.setArg(3, bout);
            compute().launch_1d(k, d.size());
            compute().queue().enqueueReadBuffer(bout, CL_TRUE, 0, out.size() * sizeof(float), out.data());
        });
        return out;
    }
};

TEST_P(LobePolynomial, MatchesDoubleWithinTheAmplifiedBound) {
    const auto all = cases();
    std::vector<float> d, n;
    for (const Case& c : all) d.push_back(c.d), n.push_back(c.n);
    const std::vector<float> out = power_forms(d, n);
    double worst_polynomial = 0, worst_library = 0;  // in units of the bound
    for (size_t i = 0; i < all.size(); ++i) {
        const double z = double(all[i].n) * std::log1p(-double(all[i].d));
        const double want = std::exp(z);
        const double bound = std::max((exp_ulps + std::fabs(z) * log_ulps) * ulp * want, subnormal_step);
        for (int form = 0; form < 2; ++form) {
            const double got = out[3 * i + size_t(form)];
            ASSERT_LE(std::fabs(got - want), bound)
                << (form == 0 ? "float" : "float8") << ": d " << all[i].d << ", n " << all[i].n << ": " << got
                << " against " << want;
            worst_polynomial = std::max(worst_polynomial, std::fabs(got - want) / bound);
        }
        if (std::isfinite(out[3 * i + 2]))
            worst_library = std::max(worst_library, std::fabs(out[3 * i + 2] - want) / bound);
    }
    // For the record (docs/PERFORMANCE.md): how close each form comes to the bound.
    std::printf("largest error / bound: polynomial %.3f, library exp(n log1p(-d)) %.3f\n", worst_polynomial,
                worst_library);
}

TEST_P(LobePolynomial, EdgesGiveExactValues) {
    // d = 0 gives x^n = 1 exactly; beyond e^-104 the result is 0, never a NaN or garbage.
    std::vector<float> d = {0.0f, 0.0f, 0.5f, 1.0f - 0x1.0p-24f, 0.99f, 0.5f, 0.25f, 0.0f};
    std::vector<float> n = {1.0f, 1e6f, 1e3f, 1e3f, 1e6f, 150.0f, 3e7f, 3e7f};
    const double want[] = {1.0, 1.0, 0.0, 0.0, 0.0, std::exp(150.0 * std::log(0.5)), 0.0, 1.0};
    const std::vector<float> out = power_forms(d, n);
    for (size_t i = 0; i < d.size(); ++i)
        for (int form = 0; form < 2; ++form) {
            const double got = out[3 * i + size_t(form)];
            if (want[i] == 0.0 || want[i] == 1.0)
                EXPECT_EQ(got, want[i]) << "d " << d[i] << ", n " << n[i];
            else
                EXPECT_LE(std::fabs(got - want[i]), subnormal_step) << "d " << d[i] << ", n " << n[i];
        }
}

INSTANTIATE_TEST_SUITE_P(AllDevices, LobePolynomial, testing::ValuesIn(test::test_devices()),
                         test::device_test_name);

}  // namespace
}  // namespace clshade
