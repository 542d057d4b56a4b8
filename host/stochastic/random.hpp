// The host's side of kernels/rng.h: the same Philox4x32-10 stream (Random123), the same
// (seed, pixel) key and (sample, bounce, block) counter, the same conversion to [0, 1).
#pragma once

#include <array>
#include <cstdint>

#include <Random123/philox.h>

namespace clshade {

constexpr uint32_t block_bsdf = 0;   // CLS_BLOCK_BSDF
constexpr uint32_t block_light = 1;  // CLS_BLOCK_LIGHT

// The top 24 bits as k 2^-24: in [0, 1 - 2^-24], exactly the float the kernel gets.
inline double u01(uint32_t x) { return double(x >> 8) * 0x1.0p-24; }

inline std::array<double, 4> random4(uint32_t seed, uint32_t pixel, uint32_t sample, uint32_t bounce,
                                     uint32_t block) {
    r123::Philox4x32 philox;
    r123::Philox4x32::key_type key = {{seed, pixel}};
    r123::Philox4x32::ctr_type counter = {{sample, bounce, block, 0u}};
    auto r = philox(counter, key);
    return {u01(r[0]), u01(r[1]), u01(r[2]), u01(r[3])};
}

}  // namespace clshade
