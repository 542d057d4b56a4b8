// The image data of an 8-bit RGBA PNG (the zlib stream its IDAT chunks hold), compressed in
// parts on several threads: libpng filters and deflates on one thread, which made the PNG
// the largest stage of a default render (docs/PERFORMANCE.md, "PNG writes on two threads").
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace clshade {

// Rows of `width` RGBA pixels (4 bytes each, `height` rows, top first), each filtered as PNG's
// filter type 0-4 that gives the least sum of absolute byte values (libpng's default choice,
// among the types libpng tries for the image's size), and deflated as one zlib stream: `parts` runs of
// consecutive rows, each compressed by its own thread, the runs but the last closed by a sync flush, so their
// concatenation is one valid deflate stream; the Adler-32 of the whole filtered data is combined from the
// parts'. Any number of parts decodes to the same rows; parts is clamped to [1, height]. With one part the
// stream is libpng's for the same rows, but for the header's window size.
std::vector<uint8_t> png_image_data(const uint8_t* rgba, uint32_t width, uint32_t height, unsigned parts);

// The parts png_image_data is given for an image of `height` rows on `threads` threads (0: one
// per hardware thread): one a thread, but no part shorter than 64 rows (a thread costs more than
// a few rows save).
unsigned png_image_data_parts(uint32_t height, unsigned threads);

}  // namespace clshade
