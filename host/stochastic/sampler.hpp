// The host's side of kernels/sampler.h: the same samplers, written again in C++ so that the
// double-precision reference draws the very numbers the kernel draws (tests/sampler_test.cpp
// checks the two against each other on every device, and the Sobol' points' stratification).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "stochastic/random.hpp"

namespace clshade {

enum class SamplerKind { Independent, Sobol };

SamplerKind parse_sampler(const std::string& name);  // "independent", "sobol"; InputError otherwise
std::string to_string(SamplerKind kind);

constexpr uint32_t block_camera = 2;  // CLS_BLOCK_CAMERA: pixel position (bounce 0)

namespace sobol {

// CLS_DECISION_*: each decision of a bounce is a dimension (or pair) of its own.
enum class Decision : uint32_t { Camera = 0, Lobe = 1, Bsdf = 2, Roulette = 3, Emitter = 4, Light = 5 };
constexpr uint32_t decisions_per_bounce = 8;

constexpr uint32_t reverse_bits(uint32_t x) {
    uint32_t r = 0;
    for (int b = 0; b < 32; ++b, x >>= 1) r = (r << 1) | (x & 1u);
    return r;
}

constexpr uint32_t hash(uint32_t x) {  // lowbias32
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    return x ^ (x >> 16);
}

// Bit b depends on bits 0..b only (Laine-Karras, Vegdahl's constants).
constexpr uint32_t laine_karras(uint32_t x, uint32_t seed) {
    x ^= x * 0x3d20adeau;
    x += seed;
    x *= (seed >> 16) | 1u;
    x ^= x * 0x05526c56u;
    x ^= x * 0x53a22864u;
    return x;
}

constexpr uint32_t owen_scramble(uint32_t x, uint32_t seed) { return reverse_bits(laine_karras(reverse_bits(x), seed)); }

// Sobol' dimension 1 as the generator matrix times the index bits: column k of the matrix
// is binomial(k, j) mod 2 in row j (Pascal's triangle), the direction numbers of x + 1.
constexpr uint32_t second_dimension(uint32_t index) {
    uint32_t r = 0;
    for (uint32_t k = 0; k < 32; ++k)
        if (index >> k & 1u)
            for (uint32_t j = 0; j <= k; ++j)
                if ((k & j) == j) r ^= 0x80000000u >> j;  // Lucas: binomial(k, j) odd iff j's bits lie in k's
    return r;
}

constexpr uint32_t decision_key(uint32_t seed, uint32_t pixel, uint32_t bounce, uint32_t decision) {
    return hash(hash(hash(seed) ^ pixel) ^ (bounce * decisions_per_bounce + decision));
}

// The 32-bit words before conversion to [0, 1), for the stratification tests.
constexpr uint32_t word_1d(uint32_t key, uint32_t sample) {
    return owen_scramble(reverse_bits(owen_scramble(sample, key)), hash(key ^ 0x9e3779b9u));
}
constexpr std::array<uint32_t, 2> word_2d(uint32_t key, uint32_t sample) {
    const uint32_t index = owen_scramble(sample, key);
    return {owen_scramble(reverse_bits(index), hash(key ^ 0x9e3779b9u)),
            owen_scramble(second_dimension(index), hash(key ^ 0x7f4a7c15u))};
}

}  // namespace sobol

// The four numbers of one block (kernels/sampler.h lists what each block holds).
inline std::array<double, 4> sample4(SamplerKind kind, uint32_t seed, uint32_t pixel, uint32_t sample, uint32_t bounce,
                                     uint32_t block) {
    if (kind == SamplerKind::Independent) return random4(seed, pixel, sample, bounce, block);
    using namespace sobol;
    auto key = [&](Decision d) { return decision_key(seed, pixel, bounce, uint32_t(d)); };
    if (block == block_bsdf) {
        const auto d = word_2d(key(Decision::Bsdf), sample);
        return {u01(word_1d(key(Decision::Lobe), sample)), u01(d[0]), u01(d[1]), u01(word_1d(key(Decision::Roulette), sample))};
    }
    if (block == block_light) {
        const auto q = word_2d(key(Decision::Light), sample);
        return {u01(word_1d(key(Decision::Emitter), sample)), u01(q[0]), u01(q[1]), 0.0};
    }
    const auto c = word_2d(key(Decision::Camera), sample);
    return {u01(c[0]), u01(c[1]), 0.0, 0.0};
}

}  // namespace clshade
