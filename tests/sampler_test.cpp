// The samplers of the stochastic pass (kernels/sampler.h, host/stochastic/sampler.hpp): the
// kernel and the host draw identical numbers on every device, for both samplers; the
// Sobol' points are stratified as a (0,2)-sequence should be, in every aligned power-of-two
// block of every pixel's shuffled stream; and decisions and pixels are decorrelated.
#include "stochastic/sampler.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <tuple>

#include "cl/shared_layout.hpp"
#include "support/devices.hpp"

namespace clshade {
namespace {

using namespace sobol;

class SamplerOnDevice : public test::OnEachDevice {};

TEST_P(SamplerOnDevice, KernelAndHostDrawTheSameSamples) {
    std::vector<cl_uint> keys;
    std::mt19937 rng(21);
    for (int i = 0; i < 3000; ++i) {
        cl_uint k[5] = {cl_uint(rng()), cl_uint(rng() % 65536), cl_uint(rng() % (1u << 20)), cl_uint(rng() % 64),
                        cl_uint(i % 3)};
        if (i < 3) k[0] = k[1] = k[2] = k[3] = 0, k[4] = cl_uint(i);  // all zero
        if (i >= 3 && i < 6) k[0] = k[1] = k[2] = k[3] = 0xffffffffu, k[4] = cl_uint(i - 3);  // all ones
        keys.insert(keys.end(), k, k + 5);
    }
    const size_t n = keys.size() / 5;
    for (SamplerKind kind : {SamplerKind::Independent, SamplerKind::Sobol}) {
        SCOPED_TRACE(to_string(kind));
        BuildConfig config;
        config.defines.emplace_back("CLS_SAMPLER", kind == SamplerKind::Sobol ? 1 : 0);
        // probe_sample4 gives each key's block; probe_sample_bounce, what the path kernels draw,
        // both blocks of the key's bounce at once.
        std::vector<float> one_block(n * 4), both_blocks(n * 8);
        cl::Buffer bk = compute().upload(keys);
        cl::Buffer b4 = compute().allocate(one_block.size() * sizeof(float));
        cl::Buffer b8 = compute().allocate(both_blocks.size() * sizeof(float));
        with_cl_errors([&] {
            const cl::Program program = compute().program("kernels/sampling_probe.cl", config);
            for (auto [name, out, values] : {std::tuple{"probe_sample4", &b4, &one_block},
                                             std::tuple{"probe_sample_bounce", &b8, &both_blocks}}) {
                cl::Kernel k(program, name);
                k.setArg(0, cl_uint(n));
                k.setArg(1, bk);
                k.setArg(2, *out);
                compute().launch_1d(k, n);
                compute().queue().enqueueReadBuffer(*out, CL_TRUE, 0, values->size() * sizeof(float),
                                                    values->data());
            }
        });
        for (size_t i = 0; i < n; ++i) {
            const cl_uint* k = &keys[5 * i];
            auto host = sample4(kind, k[0], k[1], k[2], k[3], k[4]);
            for (int c = 0; c < 4; ++c)
                ASSERT_EQ(double(one_block[4 * i + c]), host[c]) << "item " << i << " number " << c;
            auto bsdf = sample4(kind, k[0], k[1], k[2], k[3], block_bsdf);
            auto light = sample4(kind, k[0], k[1], k[2], k[3], block_light);
            for (int c = 0; c < 4; ++c) {
                ASSERT_EQ(double(both_blocks[8 * i + c]), bsdf[c]) << "item " << i << " BSDF number " << c;
                ASSERT_EQ(double(both_blocks[8 * i + 4 + c]), light[c])
                    << "item " << i << " light number " << c;
            }
        }
    }
}

INSTANTIATE_TEST_SUITE_P(AllDevices, SamplerOnDevice, testing::ValuesIn(test::test_devices()), test::device_test_name);

// Every elementary interval of area 2^-m (2^a x 2^(m-a) cells, all a) holds exactly one of
// the 2^m points: the (0,m,2)-net property.
bool is_zero_net(const std::vector<std::array<uint32_t, 2>>& points, int m) {
    for (int a = 0; a <= m; ++a) {
        std::set<uint64_t> cells;
        for (const auto& p : points) {
            const uint64_t cx = a ? p[0] >> (32 - a) : 0, cy = m - a ? p[1] >> (32 - (m - a)) : 0;
            if (!cells.insert(cx << 32 | cy).second) return false;
        }
    }
    return true;
}

TEST(SobolSampler, EveryAlignedPowerOfTwoBlockOfAPixelIsAZeroNet) {
    for (uint32_t pixel : {0u, 1u, 12345u, 0xffffffffu})
        for (uint32_t decision : {uint32_t(Decision::Camera), uint32_t(Decision::Bsdf), uint32_t(Decision::Light)})
            for (uint32_t bounce : {0u, 7u}) {
                const uint32_t key = decision_key(3, pixel, bounce, decision);
                for (int m = 0; m <= 10; ++m)
                    for (uint32_t block : {0u, 1u, 5u}) {
                        std::vector<std::array<uint32_t, 2>> points;
                        for (uint32_t s = block << m; s < (block + 1) << m; ++s) points.push_back(word_2d(key, s));
                        ASSERT_TRUE(is_zero_net(points, m))
                            << "pixel " << pixel << " decision " << decision << " m " << m << " block " << block;
                    }
            }
}

TEST(SobolSampler, OneDimensionalDecisionsAreStratified) {
    for (uint32_t decision : {uint32_t(Decision::Lobe), uint32_t(Decision::Roulette), uint32_t(Decision::Emitter)}) {
        const uint32_t key = decision_key(11, 77, 2, decision);
        for (int m = 0; m <= 12; ++m) {
            std::set<uint32_t> strata;
            for (uint32_t s = 0; s < (1u << m); ++s) strata.insert(m ? word_1d(key, s) >> (32 - m) : 0);
            ASSERT_EQ(strata.size(), size_t(1) << m) << "decision " << decision << " m " << m;
        }
    }
}

TEST(SobolSampler, ScramblingReordersBitsLikeOwen) {
    // An Owen scramble is a bijection in which bit b (from the top) depends only on the bits
    // above it: values that share their top k bits still share them after scrambling.
    std::mt19937 engine(4);
    auto rng = [&] { return uint32_t(engine()); };
    for (int i = 0; i < 10000; ++i) {
        const uint32_t x = rng(), seed = rng(), k = rng() % 32;
        const uint32_t y = (x & ~(0xffffffffu >> k)) | (rng() & (0xffffffffu >> k));  // same top k bits
        const uint32_t mask = k ? ~(0xffffffffu >> k) : 0u;
        ASSERT_EQ(owen_scramble(x, seed) & mask, owen_scramble(y, seed) & mask);
    }
    // A bijection: no two of 2^16 consecutive values collide.
    std::set<uint32_t> seen;
    for (uint32_t x = 0; x < 65536; ++x) seen.insert(owen_scramble(x * 65537u, 99));
    EXPECT_EQ(seen.size(), 65536u);
}

TEST(SobolSampler, SecondDimensionMatchesItsDirectionNumbers) {
    // The generator matrix built from Pascal's triangle against the direction numbers of
    // x + 1 (v_1 = 2^31, v_(k+1) = v_k ^ v_k >> 1), the kernel's construction.
    std::mt19937 engine(8);
    auto rng = [&] { return uint32_t(engine()); };
    for (int i = 0; i < 5000; ++i) {
        uint32_t index = i < 64 ? uint32_t(i) : rng(), v = 0x80000000u, r = 0;
        for (uint32_t j = index; j; j >>= 1, v ^= v >> 1)
            if (j & 1u) r ^= v;
        ASSERT_EQ(second_dimension(index), r) << index;
    }
}

// Pearson correlation of two sequences of uniforms.
double correlation(const std::vector<double>& a, const std::vector<double>& b) {
    double ma = 0, mb = 0;
    for (size_t i = 0; i < a.size(); ++i) ma += a[i], mb += b[i];
    ma /= double(a.size()), mb /= double(b.size());
    double ab = 0, aa = 0, bb = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        ab += (a[i] - ma) * (b[i] - mb);
        aa += (a[i] - ma) * (a[i] - ma);
        bb += (b[i] - mb) * (b[i] - mb);
    }
    return ab / std::sqrt(aa * bb);
}

TEST(SobolSampler, DecisionsAndPixelsAreDecorrelated) {
    // Reusing one stream for two decisions (or two pixels) would correlate them perfectly;
    // the per-decision, per-pixel keys must leave them as unrelated as independent numbers:
    // |r| below 5 standard errors (1/sqrt(n)) of the correlation of independent uniforms.
    constexpr uint32_t n = 4096;
    const double limit = 5.0 / std::sqrt(double(n));
    auto stream = [&](uint32_t pixel, uint32_t bounce, SamplerKind kind, uint32_t block, int component) {
        std::vector<double> u(n);
        for (uint32_t s = 0; s < n; ++s) u[s] = sample4(kind, 5, pixel, s, bounce, block)[size_t(component)];
        return u;
    };
    const auto base = stream(10, 0, SamplerKind::Sobol, block_bsdf, 1);
    EXPECT_LT(std::fabs(correlation(base, stream(10, 0, SamplerKind::Sobol, block_light, 1))), limit);  // decision
    EXPECT_LT(std::fabs(correlation(base, stream(10, 1, SamplerKind::Sobol, block_bsdf, 1))), limit);   // bounce
    EXPECT_LT(std::fabs(correlation(base, stream(11, 0, SamplerKind::Sobol, block_bsdf, 1))), limit);   // pixel
    EXPECT_LT(std::fabs(correlation(base, stream(10, 0, SamplerKind::Sobol, block_bsdf, 0))), limit);   // lobe vs direction
    EXPECT_LT(std::fabs(correlation(base, stream(10, 0, SamplerKind::Sobol, block_bsdf, 2))), limit);   // the pair
}

}  // namespace
}  // namespace clshade
