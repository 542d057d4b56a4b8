// The 8-bit sRGB code of a linear value, as the PNG writer stores it: exactly
// srgb_byte_direct's (round(255 srgb_encode(v)) of v clamped to [0, 1]), found by a table lookup
// instead of a pow() per channel, which cost about 30 ms of a 1280x720 PNG write.
#pragma once

#include <cstddef>
#include <cstdint>

namespace clshade {

// round(255 srgb_encode(v)) for v clamped to [0, 1], the definition (NaN gives 0).
uint8_t srgb_byte_direct(float linear);

// The same byte, from a table: the byte of the bucket of 2^-8 relative width that v falls in,
// plus one where v reaches the single code threshold inside that bucket. The thresholds are
// where srgb_byte_direct steps up, found by bisection over the floats; a bucket that held
// more than one (none does) would be computed directly. tests/image_test.cpp checks the
// two functions agree on every float near each threshold and on a sample of all the rest.
uint8_t srgb_byte(float linear);

// srgb_byte(linear[i * stride] * scale) into out[i * out_stride] for i < count: the same bytes,
// with the table looked up once (a pixel loop calling srgb_byte spent half its time on the
// calls).
void srgb_bytes(const float* linear, size_t stride, size_t count, float scale, uint8_t* out,
                size_t out_stride);

}  // namespace clshade
