#include "image/png_image_data.hpp"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <string>

#include "common/error.hpp"
#include "common/image_limits.hpp"
#include "common/parallel.hpp"

namespace clshade {

namespace {

constexpr size_t kBytesPerPixel = 4;  // 8-bit RGBA
// A part this short would cost a thread's start for a few kilobytes of deflate.
constexpr uint32_t kMinRowsPerPart = 64;

// The filter types libpng tries (bit t: type t): all five, but those that only repeat another
// where there is no left neighbour (one pixel a row: Sub, Average and Paeth) or no row above
// (one row: Up, Average and Paeth).
unsigned candidate_filters(uint32_t width, uint32_t height) {
    unsigned types = 0x1f;
    if (width == 1) types &= ~(1u << 1 | 1u << 3 | 1u << 4);
    if (height == 1) types &= ~(1u << 2 | 1u << 3 | 1u << 4);
    return types;
}

// PNG's Paeth predictor: of a (left), b (above) and c (above left), the nearest to a + b - c,
// ties to a, then b. Its distances |b - c|, |a - c| and |a + b - 2c| fit 16 bits, so the row's
// loop runs eight bytes a vector where int arithmetic would give four.
inline uint8_t paeth(int16_t a, int16_t b, int16_t c) {
    const int16_t pa = int16_t(std::abs(b - c)), pb = int16_t(std::abs(a - c)),
                  pc = int16_t(std::abs(a + b - 2 * c));
    return uint8_t(pa <= pb && pa <= pc ? a : pb <= pc ? b : c);
}

// The magnitude of a filtered byte read as signed, as libpng's heuristic sums it.
inline uint32_t magnitude(uint8_t v) {
    return v < 128 ? v : 256u - v;
}

// The filtered bytes of one row for each of PNG's five filter types (without the type byte),
// given the row above (zeros for the first row).
struct FilteredRow {
    std::array<std::vector<uint8_t>, 5> by_type;

    explicit FilteredRow(size_t bytes) {
        for (auto& row : by_type) row.resize(bytes);
    }

    // The filter type among `allowed` (bit t: type t) whose bytes, read as signed, have the
    // least sum of magnitudes (ties: the lower type), as libpng chooses.
    int filter(const uint8_t* row, const uint8_t* above, unsigned allowed) {
        const size_t n = by_type[0].size();
        uint8_t *__restrict none = by_type[0].data(), *__restrict sub = by_type[1].data(),
                            *__restrict up = by_type[2].data(), *__restrict average = by_type[3].data(),
                            *__restrict paeth_row = by_type[4].data();
        // One filtered byte at i from its neighbours: a left, b above, c above left.
        auto put = [&](size_t i, int x, int a, int b, int c) {
            none[i] = uint8_t(x);
            sub[i] = uint8_t(x - a);
            up[i] = uint8_t(x - b);
            average[i] = uint8_t(x - ((a + b) >> 1));
            paeth_row[i] = uint8_t(x - paeth(int16_t(a), int16_t(b), int16_t(c)));
        };
        // The first pixel apart (no left neighbour), so that the rest is one loop without tests.
        const size_t first_pixel = std::min(n, kBytesPerPixel);
        for (size_t i = 0; i < first_pixel; ++i) put(i, row[i], 0, above[i], 0);
        for (size_t i = first_pixel; i < n; ++i)
            put(i, row[i], row[i - kBytesPerPixel], above[i], above[i - kBytesPerPixel]);
        int best = 0;
        uint64_t best_sum = UINT64_MAX;
        for (int t = 0; t < 5; ++t) {
            if (!(allowed >> t & 1u)) continue;
            uint64_t sum = 0;
            for (const uint8_t v : by_type[size_t(t)]) sum += magnitude(v);
            if (sum < best_sum) best = t, best_sum = sum;
        }
        return best;
    }
};

// One part's raw deflate data and the Adler-32 of what it compressed.
struct Part {
    std::vector<uint8_t> deflated;
    uLong adler = 0;
    size_t length = 0;  // filtered bytes compressed
};

// Feeds `in` to the stream, growing part.deflated as the output needs; flush as deflate takes it.
void deflate_into(z_stream& z, Part& part, const uint8_t* in, size_t bytes, int flush) {
    z.next_in = const_cast<Bytef*>(in);
    z.avail_in = uInt(bytes);
    for (;;) {
        if (z.avail_out == 0) {
            const size_t used = part.deflated.size();
            part.deflated.resize(used + std::max<size_t>(used, 1u << 16));
            z.next_out = part.deflated.data() + used;
            z.avail_out = uInt(part.deflated.size() - used);
        }
        const int status = deflate(&z, flush);
        if (status == Z_STREAM_ERROR) throw RuntimeError("PNG compression failed (zlib stream error)");
        if (z.avail_in == 0 && (flush == Z_NO_FLUSH || z.avail_out > 0)) {
            if (flush != Z_FINISH || status == Z_STREAM_END) return;
        }
    }
}

Part compress_rows(const uint8_t* rgba, uint32_t width, uint32_t height, uint32_t first, uint32_t end,
                   bool last) {
    const size_t row_bytes = size_t(width) * kBytesPerPixel;
    Part part;
    z_stream z{};
    // Raw deflate (no zlib header: the parts are joined under one), libpng's settings for
    // filtered rows: level 6, a 32 KiB window, memory level 8, Z_FILTERED.
    if (deflateInit2(&z, Z_DEFAULT_COMPRESSION, Z_DEFLATED, -15, 8, Z_FILTERED) != Z_OK)
        throw RuntimeError("PNG compression failed: zlib could not start (out of memory?)");
    part.deflated.resize(deflateBound(&z, uLong((row_bytes + 1) * (end - first))) + 64);
    z.next_out = part.deflated.data();
    z.avail_out = uInt(part.deflated.size());
    part.adler = adler32(0L, Z_NULL, 0);
    try {
        const std::vector<uint8_t> zeros(row_bytes, 0);
        FilteredRow filtered(row_bytes);
        const unsigned allowed = candidate_filters(width, height);
        for (uint32_t y = first; y < end; ++y) {
            const uint8_t* row = rgba + size_t(y) * row_bytes;
            const int type = filtered.filter(row, y == 0 ? zeros.data() : row - row_bytes, allowed);
            const uint8_t type_byte = uint8_t(type);
            const auto& bytes = filtered.by_type[size_t(type)];
            part.adler = adler32(part.adler, &type_byte, 1);
            part.adler = adler32(part.adler, bytes.data(), uInt(bytes.size()));
            deflate_into(z, part, &type_byte, 1, Z_NO_FLUSH);
            deflate_into(z, part, bytes.data(), bytes.size(), Z_NO_FLUSH);
        }
        // The last part ends the stream; the others end on a byte boundary with an empty
        // stored block, where the next part's blocks can follow.
        deflate_into(z, part, nullptr, 0, last ? Z_FINISH : Z_SYNC_FLUSH);
    } catch (...) {
        deflateEnd(&z);
        throw;
    }
    part.deflated.resize(part.deflated.size() - z.avail_out);
    part.length = (row_bytes + 1) * (end - first);
    deflateEnd(&z);
    return part;
}

}  // namespace

unsigned png_image_data_parts(uint32_t height, unsigned threads) {
    return unsigned(std::clamp<uint32_t>(height / kMinRowsPerPart, 1u, thread_count(threads)));
}

std::vector<uint8_t> png_image_data(const uint8_t* rgba, uint32_t width, uint32_t height, unsigned parts) {
    if (width == 0 || height == 0) throw InputError("a PNG needs at least one pixel");
    if (uint64_t(width) * height > kMaxImagePixels)
        throw InputError("image too large for PNG: " + std::to_string(width) + "x" + std::to_string(height) +
                         " (at most " + std::to_string(kMaxImagePixels) + " pixels)");
    // deflate takes its input and output in uInt pieces: a part (at most the whole image's
    // filtered bytes) and its deflate bound fit one.
    static_assert(kMaxImagePixels * (kBytesPerPixel + 1) < (uint64_t(1) << 31));
    const uint32_t count = std::clamp<uint32_t>(parts, 1u, height);
    std::vector<Part> done(count);
    parallel_for(count, count, [&](size_t k) {
        const uint32_t first = uint32_t(uint64_t(height) * k / count);
        const uint32_t end = uint32_t(uint64_t(height) * (k + 1) / count);
        done[k] = compress_rows(rgba, width, height, first, end, k + 1 == count);
    });

    size_t total = 2 + 4;
    for (const Part& p : done) total += p.deflated.size();
    std::vector<uint8_t> out;
    out.reserve(total);
    // zlib header: deflate with a 32 KiB window (0x78), the default level, check bits (0x9c).
    out.push_back(0x78);
    out.push_back(0x9c);
    uLong adler = adler32(0L, Z_NULL, 0);
    for (const Part& p : done) {
        out.insert(out.end(), p.deflated.begin(), p.deflated.end());
        adler = adler32_combine(adler, p.adler, z_off_t(p.length));
    }
    for (int shift = 24; shift >= 0; shift -= 8) out.push_back(uint8_t(adler >> shift));
    return out;
}

}  // namespace clshade
