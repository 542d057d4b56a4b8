// Tests of host/image/png_image_data: the PNG image data compressed in parts on threads is one
// valid zlib stream (zlib's own decoder checks its header, blocks and Adler-32) whose rows,
// unfiltered here independently of the encoder, are the image's bytes, for any number of parts;
// and a PNG file written with it reads back (through OpenImageIO) as the bytes the sRGB encoding
// gives.
#include "image/png_image_data.hpp"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <png.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <ostream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "common/error.hpp"
#include "image/image.hpp"
#include "image/srgb_byte.hpp"
#include "support/temp_dir.hpp"

namespace clshade {
namespace {

constexpr size_t kBytesPerPixel = 4;

int paeth(int a, int b, int c) {
    const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
    return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}

// RGBA rows in a cycle of seven, each made for one filter type to win (its residuals all 0 or
// nearly, the others' not): noise (any type), each byte the Paeth predictor of its left, upper and upper
// left neighbours give or take 1 (Paeth; exactly the predictor would copy the row above, a tie
// that Up wins, since the first byte's predictor is the upper one), noise, the average of its left and upper
// neighbours (Average), a copy of the row above (Up), zeros (None: every type's residuals are 0, and ties go
// to the lowest type), one colour a row (Sub).
std::vector<uint8_t> test_rows(uint32_t width, uint32_t height, unsigned seed) {
    std::mt19937 rng(seed);
    const size_t row_bytes = size_t(width) * kBytesPerPixel;
    std::vector<uint8_t> rows(height * row_bytes);
    for (uint32_t y = 0; y < height; ++y) {
        uint8_t* out = &rows[y * row_bytes];
        for (size_t i = 0; i < row_bytes; ++i) {
            const int a = i >= kBytesPerPixel ? out[i - kBytesPerPixel] : 0;
            const int b = y > 0 ? out[i - row_bytes] : 0;
            const int c = y > 0 && i >= kBytesPerPixel ? out[i - row_bytes - kBytesPerPixel] : 0;
            switch (y % 7) {
                case 0:
                case 2:
                    out[i] = uint8_t(rng());
                    break;
                case 1:
                    out[i] = uint8_t(paeth(a, b, c) + int(rng() % 3) - 1);
                    break;
                case 3:
                    out[i] = uint8_t((a + b) / 2);
                    break;
                case 4:
                    out[i] = uint8_t(b);
                    break;
                case 5:
                    out[i] = 0;
                    break;
                default:
                    out[i] = uint8_t(60 + 7 * (y % 11) + 40 * (i % kBytesPerPixel));
                    break;
            }
        }
    }
    return rows;
}

// The PNG decoder's half: zlib's uncompress (which checks the Adler-32), then each row's
// filter undone (PNG specification, section 9). Records which filter types occurred.
std::vector<uint8_t> decode(const std::vector<uint8_t>& data, uint32_t width, uint32_t height,
                            std::array<int, 5>& types_seen) {
    const size_t row_bytes = size_t(width) * kBytesPerPixel;
    std::vector<uint8_t> filtered(height * (row_bytes + 1) + 1);  // one spare byte: too long shows
    uLongf length = uLongf(filtered.size());
    EXPECT_EQ(uncompress(filtered.data(), &length, data.data(), uLong(data.size())), Z_OK);
    EXPECT_EQ(length, height * (row_bytes + 1));
    std::vector<uint8_t> rows(height * row_bytes);
    for (uint32_t y = 0; y < height; ++y) {
        const uint8_t* in = &filtered[y * (row_bytes + 1)];
        const int type = in[0];
        EXPECT_LE(type, 4) << "row " << y;
        if (type > 4) return rows;
        ++types_seen[size_t(type)];
        uint8_t* out = &rows[y * row_bytes];
        for (size_t i = 0; i < row_bytes; ++i) {
            const int a = i >= kBytesPerPixel ? out[i - kBytesPerPixel] : 0;
            const int b = y > 0 ? out[i - row_bytes] : 0;
            const int c = y > 0 && i >= kBytesPerPixel ? out[i - row_bytes - kBytesPerPixel] : 0;
            const int predictor[5] = {0, a, b, (a + b) / 2, paeth(a, b, c)};
            out[i] = uint8_t(in[1 + i] + predictor[type]);
        }
    }
    return rows;
}

struct Size {
    uint32_t width, height;
};

void PrintTo(const Size& size, std::ostream* out) {
    *out << size.width << "x" << size.height;
}

class PngImageData : public ::testing::TestWithParam<Size> {};

TEST_P(PngImageData, AnyNumberOfPartsDecodesToTheRows) {
    const auto [width, height] = GetParam();
    const std::vector<uint8_t> rows = test_rows(width, height, width * 31 + height);
    std::array<int, 5> types_seen{};
    // 1 part: one stream as libpng writes it; more than the rows: clamped to one row a part.
    for (const unsigned parts : {1u, 2u, 3u, 7u, height + 5u}) {
        SCOPED_TRACE(std::to_string(parts) + " parts");
        const std::vector<uint8_t> data = png_image_data(rows.data(), width, height, parts);
        EXPECT_EQ(decode(data, width, height, types_seen), rows);
    }
    if (height >= 7 && width >= 2) {  // every row kind of test_rows, and a left neighbour
        for (size_t type = 0; type < 5; ++type) EXPECT_GT(types_seen[type], 0) << "filter type " << type;
    }
}

std::string size_name(const ::testing::TestParamInfo<Size>& info) {
    return std::to_string(info.param.width) + "x" + std::to_string(info.param.height);
}

INSTANTIATE_TEST_SUITE_P(Sizes, PngImageData,
                         ::testing::Values(Size{1, 1}, Size{3, 1}, Size{1, 9}, Size{37, 29}, Size{200, 130},
                                           Size{517, 301}),
                         size_name);

// The image data libpng itself writes for these rows (its defaults: every filter type, chosen
// per row by the least sum of magnitudes; zlib level 6, Z_FILTERED), the IDAT chunks' contents
// joined, from a PNG written to memory.
std::vector<uint8_t> libpng_image_data(const std::vector<uint8_t>& rows, uint32_t width, uint32_t height) {
    std::vector<uint8_t> file;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(png);
    if (setjmp(png_jmpbuf(png))) {
        ADD_FAILURE() << "libpng failed";
        png_destroy_write_struct(&png, &info);
        return {};
    }
    png_set_write_fn(
        png, &file,
        [](png_structp p, png_bytep data, size_t length) {
            auto* out = static_cast<std::vector<uint8_t>*>(png_get_io_ptr(p));
            out->insert(out->end(), data, data + length);
        },
        [](png_structp) {});
    png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (uint32_t y = 0; y < height; ++y) png_write_row(png, &rows[size_t(y) * width * kBytesPerPixel]);
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    std::vector<uint8_t> data;
    for (size_t at = 8; at + 12 <= file.size();) {  // chunks after the signature
        const size_t length = size_t(file[at]) << 24 | size_t(file[at + 1]) << 16 |
                              size_t(file[at + 2]) << 8 | size_t(file[at + 3]);
        if (std::string(file.begin() + long(at) + 4, file.begin() + long(at) + 8) == "IDAT")
            data.insert(data.end(), file.begin() + long(at) + 8, file.begin() + long(at + 8 + length));
        at += 12 + length;
    }
    return data;
}

TEST_P(PngImageData, OnePartIsTheStreamLibpngWrites) {
    const auto [width, height] = GetParam();
    const std::vector<uint8_t> rows = test_rows(width, height, width * 17 + height);
    const std::vector<uint8_t> ours = png_image_data(rows.data(), width, height, 1);
    const std::vector<uint8_t> libpngs = libpng_image_data(rows, width, height);
    ASSERT_GE(ours.size(), 2u);
    ASSERT_EQ(ours.size(), libpngs.size());
    // The zlib header: libpng declares a smaller window for data shorter than 16 KiB (any
    // window at least the data's length decodes it alike); ours always declares 32 KiB.
    EXPECT_EQ(ours[0], 0x78);
    EXPECT_EQ((ours[0] << 8 | ours[1]) % 31, 0);                                 // the header's check bits
    EXPECT_TRUE(std::equal(ours.begin() + 2, ours.end(), libpngs.begin() + 2));  // blocks and Adler-32
}

TEST(PngImageDataParts, OnePartForShortImagesAndNoMoreThanTheThreads) {
    EXPECT_EQ(png_image_data_parts(1, 0), 1u);
    EXPECT_EQ(png_image_data_parts(63, 8), 1u);
    EXPECT_EQ(png_image_data_parts(64 * 3 + 10, 8), 3u);  // no part under 64 rows
    EXPECT_EQ(png_image_data_parts(100000, 5), 5u);
    EXPECT_EQ(png_image_data_parts(100000, 1), 1u);
    EXPECT_GE(png_image_data_parts(100000, 0), 1u);
    EXPECT_LE(png_image_data_parts(100000, 0), std::max(1u, std::thread::hardware_concurrency()));
}

TEST(PngImageDataSize, AnImageOverTheLimitIsRefusedBeforeItsBytesAreRead) {
    // No pixels behind the pointer: the size alone must be refused (a part of an image this large
    // would pass zlib's 32-bit counts), as must an empty image.
    try {
        png_image_data(nullptr, 1u << 15, 1u << 14, 2);
        FAIL() << "a 32768x16384 image was accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("32768x16384"), std::string::npos) << e.what();
    }
    EXPECT_THROW(png_image_data(nullptr, 0, 5, 1), InputError);
}

TEST(PngImageDataFile, ATallImageReadsBackAsItsSrgbBytes) {
    // Tall enough for every hardware thread's part (png_image_data_parts).
    test::TempDir dir;
    const uint32_t width = 45, height = 611;
    Image image(width, height);
    std::mt19937 rng(77);
    std::uniform_real_distribution<float> value(-0.2f, 1.3f);
    for (float& v : image.rgba) v = value(rng);
    for (uint32_t y = 0; y < height; y += 3)  // smooth rows between the noisy ones
        for (uint32_t x = 0; x < width; ++x)
            for (int c = 0; c < 4; ++c) image.at(x, y)[c] = float(x + c) / float(width + 4);
    const auto path = dir / "tall.png";
    write_image(path, image);

    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path.string(), &config);
    ASSERT_TRUE(in) << OIIO::geterror();
    ASSERT_EQ(in->spec().width, int(width));
    ASSERT_EQ(in->spec().height, int(height));
    ASSERT_EQ(in->spec().nchannels, 4);
    std::vector<uint8_t> bytes(size_t(width) * height * 4);
    ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, bytes.data()));
    size_t wrong = 0;
    for (size_t i = 0; i < bytes.size(); ++i) {
        const float v = image.rgba[i];
        // Colour is sRGB-encoded; alpha is linear coverage, clamped and rounded (png_file.cpp).
        const uint8_t expected = i % 4 == 3 ? uint8_t(v <= 0.0f   ? 0
                                                      : v >= 1.0f ? 255
                                                                  : std::lround(v * 255.0f))
                                            : srgb_byte(v);
        wrong += bytes[i] != expected;
    }
    EXPECT_EQ(wrong, 0u);
}

}  // namespace
}  // namespace clshade
