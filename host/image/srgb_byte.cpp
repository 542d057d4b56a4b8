#include "image/srgb_byte.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <vector>

#include "image/srgb.hpp"

namespace clshade {

namespace {

// Buckets: a float's exponent and top kMantissaBits bits of mantissa, from the float below
// which every byte is 0 (kFirst, under the first threshold, 1.5e-4) up to 1.
constexpr int kMantissaBits = 8;
constexpr int kShift = 23 - kMantissaBits;
constexpr float kFirst = 0x1.0p-14f;
constexpr float kNoThreshold = std::numeric_limits<float>::infinity();

uint32_t bucket_of(float v) {
    return (std::bit_cast<uint32_t>(v) >> kShift) - (std::bit_cast<uint32_t>(kFirst) >> kShift);
}

// The smallest float in [0, 1] whose byte is at least k (1 <= k <= 255), by bisection over
// float bit patterns, which order non-negative floats.
float threshold(int k) {
    uint32_t lo = 0, hi = std::bit_cast<uint32_t>(1.0f);  // byte(lo) < k <= byte(hi)
    while (hi - lo > 1) {
        const uint32_t mid = lo + (hi - lo) / 2;
        (srgb_byte_direct(std::bit_cast<float>(mid)) >= k ? hi : lo) = mid;
    }
    return std::bit_cast<float>(hi);
}

struct Table {
    std::vector<uint8_t> low;     // the byte of the bucket's first float
    std::vector<float> step;      // where in the bucket the byte goes up by one (kNoThreshold: nowhere)
    std::vector<uint8_t> direct;  // 1: more than one threshold in the bucket, computed directly

    Table() {
        const size_t buckets = bucket_of(1.0f) + 1;
        low.resize(buckets);
        step.assign(buckets, kNoThreshold);
        direct.assign(buckets, 0);
        for (size_t b = 0; b < buckets; ++b)
            low[b] = srgb_byte_direct(
                std::bit_cast<float>(uint32_t(b + (std::bit_cast<uint32_t>(kFirst) >> kShift)) << kShift));
        for (int k = 1; k <= 255; ++k) {
            const float t = threshold(k);
            const uint32_t b = t < kFirst ? 0 : bucket_of(t);
            if (t < kFirst || step[b] != kNoThreshold) {
                direct[b] = 1;
            } else if (low[b] != k) {  // (a threshold on a bucket's first float is in low[b] already)
                step[b] = t;
            }
        }
    }
};

const Table& table() {
    static const Table t;
    return t;
}

}  // namespace

uint8_t srgb_byte_direct(float linear) {
    if (!(linear > 0.0f)) return 0;  // also NaN
    const float encoded = srgb_encode(std::min(linear, 1.0f));
    if (!(encoded > 0.0f)) return 0;
    if (encoded >= 1.0f) return 255;
    return uint8_t(std::lround(encoded * 255.0f));
}

namespace {

uint8_t srgb_byte_from(const Table& t, float linear) {
    if (!(linear >= kFirst)) return srgb_byte_direct(linear);  // 0 there; also NaN
    if (linear >= 1.0f) return 255;
    const uint32_t b = bucket_of(linear);
    if (t.direct[b]) return srgb_byte_direct(linear);
    return uint8_t(t.low[b] + (linear >= t.step[b]));
}

}  // namespace

uint8_t srgb_byte(float linear) {
    return srgb_byte_from(table(), linear);
}

void srgb_bytes(const float* linear, size_t stride, size_t count, float scale, uint8_t* out,
                size_t out_stride) {
    const Table& t = table();
    for (size_t i = 0; i < count; ++i) out[i * out_stride] = srgb_byte_from(t, linear[i * stride] * scale);
}

}  // namespace clshade
