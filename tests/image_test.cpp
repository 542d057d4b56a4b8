// Tests of host/image: EXR and PNG files, sRGB encoding, atomic writes, error metrics and
// the error heatmap.
#include "image/image.hpp"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "image/srgb.hpp"
#include "image/srgb_byte.hpp"
#include "image/temp_file.hpp"
#include "support/temp_dir.hpp"

namespace clshade {
namespace {

using test::TempDir;

// An 8-bit sRGB code is off by at most half a step (0.5 / 255) in encoded space; the
// steepest slope of the sRGB decoding curve is at 1, d/dv ((v + 0.055) / 1.055)^2.4 =
// 2.4 / 1.055 = 2.275, so the linear error is at most 0.5 / 255 * 2.275 = 0.00446.
constexpr float kPngRoundTripTolerance = 0.5f / 255.0f * 2.275f + 1e-6f;

// A non-trivial image: negative, fractional and > 1 values in every channel.
Image test_pattern(uint32_t w, uint32_t h) {
    Image image(w, h);
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x)
            for (int c = 0; c < 4; ++c)
                image.at(x, y)[c] = std::sin(0.37f * float(x) + 1.3f * float(y) + float(c)) *
                                        (1.0f + 3.0f * float(c)) +
                                    0.125f * float(x);
    return image;
}

std::vector<std::string> file_names(const std::filesystem::path& folder) {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(folder))
        names.push_back(entry.path().filename().string());
    return names;
}

std::string file_text(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Raw 8-bit values of a PNG, as stored.
std::vector<uint8_t> png_bytes(const std::filesystem::path& path, int& channels) {
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path.string(), &config);
    EXPECT_TRUE(in) << OIIO::geterror();
    if (!in) return {};
    channels = in->spec().nchannels;
    std::vector<uint8_t> bytes(size_t(in->spec().width) * in->spec().height * size_t(channels));
    EXPECT_TRUE(in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, bytes.data()));
    return bytes;
}

// srgb_byte is srgb_byte_direct through a table of its steps: checked on every float within
// kAround of each step (where a table could go wrong: a step in the wrong place, two in one
// bucket), the steps found here by a scan of every kStride-th float from below the first code's
// step to 1, and on every float that scan visits.
TEST(SrgbByte, TheTableGivesTheDirectByteForEveryFloatNearEachStep) {
    constexpr uint32_t kStride = 61;    // floats between scanned ones: far less than any step's width
    constexpr uint32_t kAround = 4096;  // floats checked on either side of each step
    const auto as_float = [](uint32_t u) { return std::bit_cast<float>(u); };
    const uint32_t first = std::bit_cast<uint32_t>(0x1.0p-16f), last = std::bit_cast<uint32_t>(1.0f);
    unsigned steps = 0;
    uint8_t previous = srgb_byte_direct(as_float(first));
    ASSERT_EQ(previous, 0);
    for (uint32_t u = first; u <= last; u += kStride) {
        const uint8_t want = srgb_byte_direct(as_float(u));
        ASSERT_EQ(srgb_byte(as_float(u)), want) << as_float(u);
        if (want == previous) continue;
        ASSERT_EQ(want, previous + 1) << "a code skipped at " << as_float(u);
        ++steps;
        for (uint32_t w = u - kStride - kAround; w <= u + kAround; ++w)
            ASSERT_EQ(srgb_byte(as_float(w)), srgb_byte_direct(as_float(w))) << as_float(w);
        previous = want;
    }
    EXPECT_EQ(steps, 255u);
    for (float v :
         {0.0f, -0.0f, -1.0f, 1e-30f, 0x1.0p-17f, 1.0f, 1.5f, std::numeric_limits<float>::infinity(),
          -std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN()})
        EXPECT_EQ(srgb_byte(v), srgb_byte_direct(v)) << v;
    EXPECT_EQ(srgb_byte(std::numeric_limits<float>::quiet_NaN()), 0);
    EXPECT_EQ(srgb_byte(2.0f), 255);
    EXPECT_EQ(srgb_byte(0.5f), 188);
}

// srgb_bytes is srgb_byte of each scaled value, at the strides given, touching nothing else.
TEST(SrgbByte, TheBatchGivesEachScaledValuesByte) {
    std::vector<float> inputs = {0.0f,
                                 -0.0f,
                                 -2.0f,
                                 1.0f,
                                 7.0f,
                                 std::numeric_limits<float>::infinity(),
                                 std::numeric_limits<float>::quiet_NaN()};
    for (int i = 0; i < 3000; ++i) inputs.push_back(std::ldexp(float(i % 97) / 97.0f, -(i % 23)) * 1.3f);
    constexpr size_t kStride = 3, kOutStride = 2;
    std::vector<float> strided(inputs.size() * kStride, 0.5f);  // filler between the inputs
    for (size_t i = 0; i < inputs.size(); ++i) strided[i * kStride] = inputs[i];
    for (const float scale : {1.0f, 0.25f, 4.0f}) {
        std::vector<uint8_t> out(inputs.size() * kOutStride, 0xab);
        srgb_bytes(strided.data(), kStride, inputs.size(), scale, out.data(), kOutStride);
        for (size_t i = 0; i < inputs.size(); ++i) {
            ASSERT_EQ(out[i * kOutStride], srgb_byte(inputs[i] * scale)) << inputs[i] << " " << scale;
            ASSERT_EQ(out[i * kOutStride + 1], 0xab);  // between the outputs: untouched
        }
    }
}

TEST(Srgb, KnownValues) {
    EXPECT_FLOAT_EQ(srgb_encode(0.0f), 0.0f);
    EXPECT_FLOAT_EQ(srgb_encode(1.0f), 1.0f);
    // Linear segment up to 0.0031308, where both pieces meet at 0.04045.
    EXPECT_NEAR(srgb_encode(0.002f), 12.92f * 0.002f, 1e-7f);
    EXPECT_NEAR(srgb_encode(0.0031308f), 0.04045f, 2e-6f);
    EXPECT_NEAR(srgb_encode(0.0031309f), 0.04045f, 2e-6f);
    // 0.5 is 0.7354 encoded, i.e. code 188 (a 2.2 gamma would give 186).
    EXPECT_NEAR(srgb_encode(0.5f), 0.735357f, 1e-5f);
    EXPECT_EQ(std::lround(srgb_encode(0.5f) * 255.0f), 188);
    EXPECT_NEAR(srgb_encode(0.18f), 0.461356f, 1e-5f);
    for (float v : {0.0f, 0.001f, 0.0031308f, 0.01f, 0.2f, 0.5f, 0.9f, 1.0f})
        EXPECT_NEAR(srgb_decode(srgb_encode(v)), v, 1e-6f) << v;
}

TEST(ImageFiles, ExrRoundTripIsExactWithNamedChannels) {
    TempDir dir;
    Image image = test_pattern(37, 21);
    WriteOptions options;
    const size_t pixels = size_t(37) * 21;
    for (const char* name : {"N.X", "N.Y", "N.Z", "Z"}) {
        NamedChannel channel{name, std::vector<float>(pixels)};
        for (size_t p = 0; p < pixels; ++p)
            channel.values[p] = float(p) * 0.01f - float(name[2 % std::strlen(name)]) * 0.5f;
        options.extra_channels.push_back(channel);
    }
    auto path = dir / "out.exr";
    write_image(path, image, options);

    Image back = read_image(path);
    ASSERT_EQ(back.width, image.width);
    ASSERT_EQ(back.height, image.height);
    EXPECT_EQ(back.rgba, image.rgba);  // bit for bit, negatives and > 1 included
    bool has_negative = false, has_large = false;
    for (float v : image.rgba) has_negative |= v<0.0f, has_large |= v> 1.0f;
    EXPECT_TRUE(has_negative && has_large);

    // The extra channels are there by name, with their values.
    auto in = OIIO::ImageInput::open(path.string());
    ASSERT_TRUE(in) << OIIO::geterror();
    const OIIO::ImageSpec& spec = in->spec();
    ASSERT_EQ(spec.nchannels, 8);
    std::vector<float> all(pixels * 8);
    ASSERT_TRUE(in->read_image(0, 0, 0, 8, OIIO::TypeDesc::FLOAT, all.data()));
    for (const NamedChannel& channel : options.extra_channels) {
        int index = -1;
        for (int c = 0; c < spec.nchannels; ++c)
            if (spec.channelnames[size_t(c)] == channel.name) index = c;
        ASSERT_GE(index, 0) << channel.name;
        for (size_t p = 0; p < pixels; ++p)
            ASSERT_EQ(all[p * 8 + size_t(index)], channel.values[p]) << channel.name << " " << p;
    }
    EXPECT_EQ(file_names(dir.path()), std::vector<std::string>{"out.exr"});  // no temp left
}

TEST(ImageFiles, PngRoundTripWithinQuantisation) {
    TempDir dir;
    Image image(64, 4);
    for (uint32_t y = 0; y < 4; ++y)
        for (uint32_t x = 0; x < 64; ++x) {
            float* p = image.at(x, y);
            p[0] = float(x) / 63.0f;
            p[1] = float(x * x) / (63.0f * 63.0f);
            p[2] = 0.001f * float(x);
            p[3] = float(y) / 3.0f;
        }
    auto path = dir / "out.PNG";  // the extension is case-insensitive
    write_image(path, image);
    Image back = read_image(path);
    ASSERT_EQ(back.width, 64u);
    ASSERT_EQ(back.height, 4u);
    float worst = 0;
    for (size_t i = 0; i < image.rgba.size(); ++i) {
        float tolerance = i % 4 == 3 ? 0.5f / 255.0f + 1e-6f : kPngRoundTripTolerance;
        EXPECT_NEAR(back.rgba[i], image.rgba[i], tolerance) << i;
        worst = std::max(worst, std::fabs(back.rgba[i] - image.rgba[i]));
    }
    EXPECT_GT(worst, 0.0f);  // it really went through 8 bits
}

TEST(ImageFiles, PngIsSrgbEncodedClampedAndExposed) {
    TempDir dir;
    Image image(6, 1);
    const float values[6] = {0.5f, 0.0031308f, 2.0f, -1.0f, std::nanf(""), 0.25f};
    for (uint32_t x = 0; x < 6; ++x) {
        image.at(x, 0)[0] = image.at(x, 0)[1] = image.at(x, 0)[2] = values[x];
        image.at(x, 0)[3] = x == 2 ? 1.5f : 0.5f;  // alpha: as-is, clamped
    }
    auto path = dir / "codes.png";
    write_image(path, image);
    int channels = 0;
    std::vector<uint8_t> bytes = png_bytes(path, channels);
    ASSERT_EQ(channels, 4);
    ASSERT_EQ(bytes.size(), 24u);
    const int expected[6] = {188, 10, 255, 0, 0, 137};  // 0.04045 * 255 = 10.3
    for (int x = 0; x < 6; ++x) {
        for (int c = 0; c < 3; ++c) EXPECT_EQ(int(bytes[size_t(x * 4 + c)]), expected[x]) << x;
        EXPECT_EQ(int(bytes[size_t(x * 4 + 3)]), x == 2 ? 255 : 128) << x;  // 0.5 -> 127.5
    }

    // Exposure +1 doubles the linear value: 0.25 is written like 0.5.
    WriteOptions brighter;
    brighter.exposure = 1.0f;
    write_image(path, image, brighter);
    bytes = png_bytes(path, channels);
    ASSERT_EQ(bytes.size(), 24u);
    EXPECT_EQ(int(bytes[5 * 4]), 188);
    EXPECT_EQ(int(bytes[0]), 255);          // 0.5 * 2 = 1
    EXPECT_EQ(int(bytes[5 * 4 + 3]), 128);  // alpha is not exposed
}

TEST(ImageFiles, ReadsGreyAndRgbFiles) {
    TempDir dir;
    auto grey = dir / "grey.exr";
    {
        OIIO::ImageSpec spec(2, 1, 1, OIIO::TypeDesc::FLOAT);
        auto out = OIIO::ImageOutput::create(grey.string());
        ASSERT_TRUE(out);
        const float data[2] = {0.25f, 3.0f};
        ASSERT_TRUE(out->open(grey.string(), spec) &&
                    out->write_image(OIIO::TypeDesc::FLOAT, data));
        out->close();
    }
    Image g = read_image(grey);
    ASSERT_EQ(g.width, 2u);
    EXPECT_EQ((std::vector<float>(g.rgba.begin(), g.rgba.end())),
              (std::vector<float>{0.25f, 0.25f, 0.25f, 1.0f, 3.0f, 3.0f, 3.0f, 1.0f}));

    auto rgb = dir / "rgb.png";
    {
        OIIO::ImageSpec spec(1, 1, 3, OIIO::TypeDesc::UINT8);
        auto out = OIIO::ImageOutput::create(rgb.string());
        ASSERT_TRUE(out);
        const uint8_t data[3] = {188, 0, 255};
        ASSERT_TRUE(out->open(rgb.string(), spec) && out->write_image(OIIO::TypeDesc::UINT8, data));
        out->close();
    }
    Image c = read_image(rgb);
    ASSERT_EQ(c.rgba.size(), 4u);
    EXPECT_NEAR(c.rgba[0], srgb_decode(188.0f / 255.0f), 1e-6f);  // decoded, not 188/255
    EXPECT_NEAR(c.rgba[0], 0.5f, kPngRoundTripTolerance);         // 188 is the code nearest 0.5
    EXPECT_EQ(c.rgba[1], 0.0f);
    EXPECT_EQ(c.rgba[2], 1.0f);
    EXPECT_EQ(c.rgba[3], 1.0f);
}

TEST(ImageFiles, ReadErrorsNameTheFile) {
    TempDir dir;
    auto missing = dir / "missing.exr";
    try {
        read_image(missing);
        FAIL() << "no exception";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("missing.exr"), std::string::npos) << e.what();
    }
    auto junk = dir.write("junk.png", "this is not a PNG file");
    EXPECT_THROW(read_image(junk), InputError);
}

TEST(ImageFiles, UnsupportedExtensionListsTheSupportedOnes) {
    TempDir dir;
    auto old_file = dir.write("picture.bmp", "older contents");
    try {
        write_image(old_file, test_pattern(4, 4));
        FAIL() << "no exception";
    } catch (const InputError& e) {
        std::string message = e.what();
        EXPECT_NE(message.find(".exr"), std::string::npos) << message;
        EXPECT_NE(message.find(".png"), std::string::npos) << message;
    }
    EXPECT_EQ(file_text(old_file), "older contents");
    EXPECT_EQ(file_names(dir.path()), std::vector<std::string>{"picture.bmp"});
    EXPECT_THROW(write_image(dir / "noextension", test_pattern(4, 4)), InputError);
}

TEST(ImageFiles, FailedWritesLeaveOlderFileAndNoTemporaries) {
    TempDir dir;
    Image image = test_pattern(8, 8);

    // Missing folder: a clear error, nothing created.
    auto nowhere = dir / "no-such-folder" / "out.exr";
    try {
        write_image(nowhere, image);
        FAIL() << "no exception";
    } catch (const RuntimeError& e) {
        EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(file_names(dir.path()).empty());

    // An older file survives a write that fails after the temporary file was written: the
    // destination is a non-empty folder, so the final rename cannot replace it.
    auto blocked = dir / "blocked.png";
    std::filesystem::create_directory(blocked);
    dir.write("blocked.png/older.txt", "older contents");
    EXPECT_THROW(write_image(blocked, image), RuntimeError);
    EXPECT_EQ(file_text(blocked / "older.txt"), "older contents");
    EXPECT_EQ(file_names(dir.path()), std::vector<std::string>{"blocked.png"});

    // An older file survives a write rejected for bad input.
    auto older = dir / "older.exr";
    write_image(older, image);
    std::string before = file_text(older);
    Image broken = image;
    broken.rgba.resize(7);
    EXPECT_THROW(write_image(older, broken), InputError);
    WriteOptions bad_channel;
    bad_channel.extra_channels.push_back({"Z", std::vector<float>(3)});  // wrong length
    EXPECT_THROW(write_image(older, image, bad_channel), InputError);
    EXPECT_EQ(file_text(older), before);

    // A successful write replaces it.
    write_image(older, test_pattern(3, 3));
    EXPECT_NE(file_text(older), before);
    EXPECT_EQ(read_image(older).width, 3u);
    auto names = file_names(dir.path());
    std::sort(names.begin(), names.end());
    EXPECT_EQ(names, (std::vector<std::string>{"blocked.png", "older.exr"}));
}

// Text outputs (the benchmarks' JSON) go through a temporary file too: a complete new file,
// or the older one untouched and no temporary left.
TEST(ImageFiles, TextFilesAreWrittenWholeOrNotAtAll) {
    TempDir dir;
    auto file = dir / "bench.json";
    write_file_atomically(file, "first\n");
    EXPECT_EQ(file_text(file), "first\n");
    write_file_atomically(file, "second, longer\n");
    EXPECT_EQ(file_text(file), "second, longer\n");
    EXPECT_EQ(file_names(dir.path()), std::vector<std::string>{"bench.json"});

    EXPECT_THROW(write_file_atomically(dir / "no-such-folder" / "x.json", "x"), RuntimeError);
    auto blocked = dir / "blocked.json";  // a non-empty folder: the final rename must fail
    std::filesystem::create_directory(blocked);
    dir.write("blocked.json/older.txt", "older contents");
    EXPECT_THROW(write_file_atomically(blocked, "new"), RuntimeError);
    EXPECT_EQ(file_text(blocked / "older.txt"), "older contents");
    auto names = file_names(dir.path());
    std::sort(names.begin(), names.end());
    EXPECT_EQ(names, (std::vector<std::string>{"bench.json", "blocked.json"}));
}

// Several outputs are written all or nothing, and reserved (their temporaries created)
// before the work, so an unwritable one fails first.
TEST(ImageFiles, OutputFilesAreAllOrNothing) {
    TempDir dir;
    const Image image = test_pattern(8, 8);
    const auto png = dir / "a.png", exr = dir / "b.exr";
    dir.write("a.png", "older a");
    {
        OutputFiles outputs({png, exr});
        EXPECT_EQ(file_names(dir.path()).size(), 3u);  // a.png and the two temporaries
        WriteOptions bad_channel;
        bad_channel.extra_channels.push_back({"Z", std::vector<float>(3)});  // fails for the EXR only
        EXPECT_THROW(outputs.write(image, bad_channel), InputError);
    }
    EXPECT_EQ(file_text(png), "older a");  // its temporary was written, never committed
    EXPECT_EQ(file_names(dir.path()), std::vector<std::string>{"a.png"});
    {
        OutputFiles unused({exr});  // reserved and abandoned: no trace
    }
    EXPECT_EQ(file_names(dir.path()), std::vector<std::string>{"a.png"});
    EXPECT_THROW(OutputFiles({png, dir / "missing" / "c.exr"}), InputError);
    EXPECT_THROW(OutputFiles({png, dir.path()}), InputError);  // a folder
    EXPECT_THROW(OutputFiles({png, exr, dir.path() / "." / png.filename()}), InputError);  // png named twice
    EXPECT_EQ(file_names(dir.path()), std::vector<std::string>{"a.png"});
    OutputFiles outputs({png, exr});
    outputs.write(image);
    EXPECT_EQ(read_image(png).width, 8u);
    EXPECT_EQ(read_image(exr).width, 8u);
    auto names = file_names(dir.path());
    std::sort(names.begin(), names.end());
    EXPECT_EQ(names, (std::vector<std::string>{"a.png", "b.exr"}));
}

Image filled(uint32_t w, uint32_t h, float r, float g, float b, float a) {
    Image image(w, h);
    for (size_t p = 0; p < size_t(w) * h; ++p) {
        image.rgba[p * 4 + 0] = r;
        image.rgba[p * 4 + 1] = g;
        image.rgba[p * 4 + 2] = b;
        image.rgba[p * 4 + 3] = a;
    }
    return image;
}

TEST(CompareImages, HandComputedMetrics) {
    // Reference b: red 0.5 everywhere, green 0, blue 2, alpha 1 (2 x 2 pixels).
    Image b = filled(2, 2, 0.5f, 0.0f, 2.0f, 1.0f);
    Image a = b;
    a.at(1, 0)[0] = 0.75f;  // red off by 0.25 at one pixel
    a.at(0, 1)[1] = -0.1f;  // green off by 0.1 at one pixel
    a.at(1, 1)[2] = 1.0f;   // blue off by 1.0 at one pixel: the worst
    ImageComparison c = compare_images(a, b);

    EXPECT_DOUBLE_EQ(c.channel[0].max_abs, 0.25);
    EXPECT_DOUBLE_EQ(c.channel[0].rmse, std::sqrt(0.25 * 0.25 / 4));  // 0.125
    EXPECT_NEAR(c.channel[0].rel_rmse, std::sqrt(std::pow(0.25 / 0.51, 2) / 4), 1e-7);
    EXPECT_NEAR(c.channel[0].psnr, 20 * std::log10(0.5 / 0.125), 1e-6);  // peak = max |b|

    EXPECT_NEAR(c.channel[1].max_abs, 0.1, 1e-7);
    EXPECT_NEAR(c.channel[1].rmse, 0.05, 1e-7);
    EXPECT_NEAR(c.channel[1].rel_rmse, std::sqrt(std::pow(0.1 / 0.01, 2) / 4), 1e-4);
    EXPECT_NEAR(c.channel[1].psnr, 20 * std::log10(1.0 / 0.05), 1e-5);  // b all 0: peak 1

    EXPECT_DOUBLE_EQ(c.channel[2].max_abs, 1.0);
    EXPECT_DOUBLE_EQ(c.channel[2].rmse, 0.5);
    EXPECT_NEAR(c.channel[2].psnr, 20 * std::log10(2.0 / 0.5), 1e-9);

    EXPECT_EQ(c.channel[3].max_abs, 0.0);
    EXPECT_EQ(c.channel[3].rmse, 0.0);
    EXPECT_TRUE(std::isinf(c.channel[3].psnr));

    EXPECT_EQ(c.worst_x, 1u);
    EXPECT_EQ(c.worst_y, 1u);

    // Alpha differences do not choose the worst pixel.
    Image alpha_only = b;
    alpha_only.at(1, 0)[3] = 0.0f;
    alpha_only.at(0, 1)[0] = 0.51f;
    ImageComparison d = compare_images(alpha_only, b);
    EXPECT_EQ(d.worst_x, 0u);
    EXPECT_EQ(d.worst_y, 1u);
    EXPECT_DOUBLE_EQ(d.channel[3].max_abs, 1.0);
}

TEST(CompareImages, NanCountsAsInfiniteErrorAndSizesMustMatch) {
    Image b = filled(3, 1, 0.2f, 0.2f, 0.2f, 1.0f);
    Image a = b;
    a.at(2, 0)[1] = std::nanf("");
    ImageComparison c = compare_images(a, b);
    EXPECT_TRUE(std::isinf(c.channel[1].max_abs));
    EXPECT_EQ(c.worst_x, 2u);
    Image both = b;
    both.at(2, 0)[1] = std::nanf("");
    EXPECT_EQ(compare_images(both, both).channel[1].max_abs, 0.0);

    EXPECT_THROW(compare_images(filled(3, 1, 0, 0, 0, 1), filled(1, 3, 0, 0, 0, 1)), InputError);
    EXPECT_THROW(error_heatmap(filled(3, 1, 0, 0, 0, 1), filled(3, 2, 0, 0, 0, 1)), InputError);
}

TEST(ErrorHeatmap, BrightestAtTheWorstPixelAndBlackWhenEqual) {
    Image b = test_pattern(9, 7);
    Image a = b;
    a.at(6, 2)[1] += 0.8f;  // worst
    a.at(1, 5)[0] += 0.4f;  // half as bad
    a.at(3, 3)[2] += 0.1f;
    a.at(4, 4)[3] += 5.0f;  // alpha does not count
    Image heat = error_heatmap(a, b);
    ASSERT_EQ(heat.width, 9u);
    ASSERT_EQ(heat.height, 7u);
    auto brightness = [&](uint32_t x, uint32_t y) {
        const float* p = heat.at(x, y);
        return p[0] + p[1] + p[2];
    };
    EXPECT_FLOAT_EQ(brightness(6, 2), 3.0f);  // white
    EXPECT_GT(brightness(1, 5), brightness(3, 3));
    EXPECT_GT(brightness(3, 3), 0.0f);
    EXPECT_EQ(brightness(4, 4), 0.0f);
    EXPECT_EQ(brightness(0, 0), 0.0f);
    // Half of the maximum is red going yellow: t = 0.5 -> (1, 0.5, 0).
    EXPECT_NEAR(heat.at(1, 5)[0], 1.0f, 1e-6f);
    EXPECT_NEAR(heat.at(1, 5)[1], 0.5f, 1e-6f);
    EXPECT_NEAR(heat.at(1, 5)[2], 0.0f, 1e-6f);
    for (uint32_t y = 0; y < 7; ++y)
        for (uint32_t x = 0; x < 9; ++x) {
            if (x == 6 && y == 2) continue;
            EXPECT_LT(brightness(x, y), 3.0f);
        }

    Image same = error_heatmap(b, b);
    for (size_t p = 0; p < size_t(9) * 7; ++p) {
        EXPECT_EQ(same.rgba[p * 4 + 0], 0.0f);
        EXPECT_EQ(same.rgba[p * 4 + 1], 0.0f);
        EXPECT_EQ(same.rgba[p * 4 + 2], 0.0f);
    }
}

}  // namespace
}  // namespace clshade
