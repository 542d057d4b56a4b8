// The OpenCL runtime: device enumeration and choice, build options, program assembly
// with #line markers, and build errors that name the file and line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "cl/build_options.hpp"
#include "cl/cl_error.hpp"
#include "cl/compute_context.hpp"
#include "cl/device.hpp"
#include "cl/kernel_sources.hpp"
#include "common/error.hpp"
#include "support/devices.hpp"

namespace clshade {
namespace {

TEST(DevicesPresent, AtLeastOne) {
    // CI and scripts/test.sh run with PoCL's pthread and basic drivers; a machine with no
    // device would otherwise pass every kernel test by running none.
    EXPECT_FALSE(test::test_devices().empty()) << "no OpenCL device found";
}

TEST(ChooseDevice, ByIndexAndByNameSubstring) {
    auto devices = all_devices();
    ASSERT_FALSE(devices.empty());
    for (size_t i = 0; i < devices.size(); ++i) {
        DeviceInfo info = describe(devices[i]);
        EXPECT_EQ(describe(choose_device(std::to_string(i))).name, info.name);
        // The full device name, in another case, picks a device of that name.
        std::string upper = info.name;
        for (auto& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
        EXPECT_EQ(describe(choose_device(upper)).name, info.name);
    }
}

TEST(ChooseDevice, UnknownSelectorListsTheDevices) {
    try {
        choose_device("no-such-device-anywhere");
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("no OpenCL device matches 'no-such-device-anywhere'"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("0: "), std::string::npos) << e.what();
    }
    EXPECT_THROW(choose_device("999"), InputError);
}

TEST(ChooseDevice, EnvironmentVariableIsTheDefault) {
    auto devices = all_devices();
    ASSERT_FALSE(devices.empty());
    const std::string last = std::to_string(devices.size() - 1);
    setenv("CLSHADE_DEVICE", last.c_str(), 1);
    EXPECT_EQ(describe(choose_device()).name, describe(devices.back()).name);
    setenv("CLSHADE_DEVICE", "no-such-device-anywhere", 1);
    EXPECT_THROW(choose_device(), InputError);
    unsetenv("CLSHADE_DEVICE");
    // Without a choice: a GPU if any, else the device with the most compute units.
    DeviceInfo chosen = describe(choose_device());
    for (const auto& device : devices) {
        DeviceInfo other = describe(device);
        if (chosen.type != "GPU") {
            EXPECT_NE(other.type, "GPU");
            EXPECT_LE(other.compute_units, chosen.compute_units);
        }
    }
}

TEST(BuildOptions, ExactByDefaultAndEveryOptionFromTheConfig) {
    EXPECT_EQ(build_options({}), "-cl-std=CL1.2");
    BuildConfig config;
    config.accuracy = AccuracyMode::FastMath;
    config.denormals_are_zero = true;
    config.defines = {{"CLS_LIGHTS", 4}, {"CLS_NEG", -2}};
    EXPECT_EQ(build_options(config),
              "-cl-std=CL1.2 -cl-fast-relaxed-math -cl-denorms-are-zero -DCLS_LIGHTS=4 -DCLS_NEG=-2");
}

TEST(ClErrorNames, KnownAndUnknownCodes) {
    EXPECT_EQ(cl_error_name(CL_OUT_OF_RESOURCES), "CL_OUT_OF_RESOURCES");
    EXPECT_EQ(cl_error_name(CL_INVALID_KERNEL_NAME), "CL_INVALID_KERNEL_NAME");
    EXPECT_EQ(cl_error_name(-9999), "CL_UNKNOWN_ERROR(-9999)");
    ClError error("clEnqueueNDRangeKernel", CL_MEM_OBJECT_ALLOCATION_FAILURE);
    EXPECT_NE(std::string(error.what()).find("clEnqueueNDRangeKernel"), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("CL_MEM_OBJECT_ALLOCATION_FAILURE"), std::string::npos);
}

const std::vector<EmbeddedFile> fake_files = {
    {"kernels/main.cl", "// line 1\n#include \"shared.h\"\nkernel void k() {}\n#include \"shared.h\"\n"},
    {"kernels/shared.h", "#define SHARED 1\n"},
    {"kernels/cycle_a.h", "#include \"cycle_b.h\"\n"},
    {"kernels/cycle_b.h", "#include \"cycle_a.h\"\n"},
};

TEST(KernelSources, IncludesExpandInPlaceWithLineMarkers) {
    std::string text = assemble_kernel_source("kernels/main.cl", fake_files);
    // Like the preprocessor: each #include expands where it stands (guards are the header's
    // business), and a #line marker after it restores the includer's numbering.
    EXPECT_EQ(text,
              "#line 1 \"kernels/main.cl\"\n"
              "// line 1\n"
              "#line 1 \"kernels/shared.h\"\n"
              "#define SHARED 1\n"
              "#line 3 \"kernels/main.cl\"\n"
              "kernel void k() {}\n"
              "#line 1 \"kernels/shared.h\"\n"
              "#define SHARED 1\n"
              "#line 5 \"kernels/main.cl\"\n");
}

TEST(KernelSources, IncludesResolveRelativeToTheIncludingFile) {
    const std::vector<EmbeddedFile> files = {
        {"kernels/a.cl", "#include \"lib/b.h\"\n"},
        {"kernels/lib/b.h", "#include \"sub/c.h\"\n#include <stdint.h>\n"},
        {"kernels/lib/sub/c.h", "int c;\n"},
    };
    std::string text = assemble_kernel_source("kernels/a.cl", files);
    EXPECT_NE(text.find("#line 1 \"kernels/lib/sub/c.h\"\nint c;\n"), std::string::npos) << text;
    EXPECT_NE(text.find("#include <stdint.h>"), std::string::npos) << "angle includes stay for the compiler";
}

TEST(KernelSources, UnknownFileAndCyclesAreErrors) {
    EXPECT_THROW(assemble_kernel_source("kernels/missing.cl", fake_files), RuntimeError);
    EXPECT_THROW(assemble_kernel_source("kernels/cycle_a.h", fake_files), RuntimeError);
}

TEST(KernelSources, AnIncludeNotEmbeddedIsLeftForTheCompiler) {
    const std::vector<EmbeddedFile> files = {{"kernels/a.cl", "#if 0\n#include \"absent.h\"\n#endif\n"}};
    EXPECT_NE(assemble_kernel_source("kernels/a.cl", files).find("#include \"absent.h\""), std::string::npos);
}

TEST(KernelSources, EveryEmbeddedKernelIsPresent) {
    std::vector<std::string> names;
    for (const auto& f : embedded_kernel_files()) names.emplace_back(f.name);
    for (const char* expected : {"kernels/clshade_shared.h", "kernels/gbuffer_view.cl", "kernels/layout_probe.cl",
                                 "kernels/Random123/philox.h", "kernels/Random123/features/openclfeatures.h"})
        EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
}

class ClRuntime : public test::OnEachDevice {};

TEST_P(ClRuntime, EveryEmbeddedKernelBuilds) {
    for (const auto& f : embedded_kernel_files()) {
        std::string name = f.name;
        if (name.size() < 3 || name.substr(name.size() - 3) != ".cl") continue;
        EXPECT_NO_THROW(compute().program(name)) << name;
    }
}

TEST_P(ClRuntime, BrokenKernelReportsItsFileAndLine) {
    // The error sits on line 3 of the included file, which begins on line 1 of the program
    // after a #line marker: only correct markers make the compiler name broken.h:3.
    const std::vector<EmbeddedFile> files = {
        {"kernels/broken.cl", "#include \"broken.h\"\nkernel void k(global float* x) { x[0] = helper(); }\n"},
        {"kernels/broken.h", "// a helper\n\nfloat helper(void) { return undeclared_name; }\n"},
    };
    std::string text = assemble_kernel_source("kernels/broken.cl", files);
    try {
        compute().program_from_text("kernels/broken.cl", text);
        FAIL() << "the broken kernel built";
    } catch (const KernelBuildError& e) {
        std::string what = e.what();
        EXPECT_NE(what.find("kernels/broken.cl failed to build"), std::string::npos) << what;
        EXPECT_NE(e.log().find("kernels/broken.h:3"), std::string::npos) << e.log();
        EXPECT_NE(e.log().find("undeclared_name"), std::string::npos) << e.log();
        EXPECT_NE(what.find(e.log()), std::string::npos) << "the message carries the whole log";
    }
}

TEST_P(ClRuntime, ProgramsAreCachedPerOptions) {
    cl::Program a = compute().program("kernels/gbuffer_view.cl");
    cl::Program b = compute().program("kernels/gbuffer_view.cl");
    BuildConfig dazed;
    dazed.denormals_are_zero = true;
    cl::Program c = compute().program("kernels/gbuffer_view.cl", dazed);
    EXPECT_EQ(a(), b());
    EXPECT_NE(a(), c());
    // Found by name or by its assembled text, it is one program.
    cl::Program d =
        compute().program_from_text("gbuffer view", assemble_kernel_source("kernels/gbuffer_view.cl"));
    EXPECT_EQ(a(), d());
}

TEST_P(ClRuntime, OversizedBufferIsAnInputError) {
    EXPECT_THROW(compute().allocate(compute().info().max_allocation + 1), InputError);
}

// upload_padded_all: each buffer holds its array and then copies of the array's last element up
// to a multiple of the padding, for element sizes 4 and 12 bytes, an empty array (a buffer
// nobody reads), one already a multiple, on one thread and on several.
TEST_P(ClRuntime, PaddedUploadsHoldTheArraysAndCopiesOfTheirLastElement) {
    constexpr size_t kMultiple = 32;
    struct Twelve {
        float a, b, c;
    };
    std::vector<uint32_t> words(1000);
    for (size_t i = 0; i < words.size(); ++i) words[i] = uint32_t(i * 2654435761u);
    std::vector<Twelve> triples(70);
    for (size_t i = 0; i < triples.size(); ++i)
        triples[i] = {float(i), -float(i) * 0.5f, 1.0f / float(i + 1)};
    const std::vector<uint32_t> empty, exact(64, 7u);
    using Array = ComputeContext::HostArray;
    for (const unsigned threads : {1u, 3u}) {
        SCOPED_TRACE(std::to_string(threads) + " threads");
        const std::vector<cl::Buffer> buffers = compute().upload_padded_all(
            {Array{words.data(), words.size(), 4}, Array{triples.data(), triples.size(), sizeof(Twelve)},
             Array{empty.data(), 0, 4}, Array{exact.data(), exact.size(), 4}},
            kMultiple, threads);
        ASSERT_EQ(buffers.size(), 4u);
        const auto read = [&](const cl::Buffer& b, size_t bytes) {
            std::vector<uint8_t> out(bytes);
            compute().queue().enqueueReadBuffer(b, CL_TRUE, 0, bytes, out.data());
            return out;
        };
        std::vector<uint8_t> got = read(buffers[0], 1024 * 4);
        for (size_t i = 0; i < 1024; ++i) {
            uint32_t w;
            std::memcpy(&w, &got[i * 4], 4);
            ASSERT_EQ(w, words[std::min<size_t>(i, words.size() - 1)]) << i;
        }
        got = read(buffers[1], 96 * sizeof(Twelve));
        for (size_t i = 0; i < 96; ++i) {
            Twelve t;
            std::memcpy(&t, &got[i * sizeof(Twelve)], sizeof t);
            const Twelve& want = triples[std::min<size_t>(i, triples.size() - 1)];
            ASSERT_TRUE(t.a == want.a && t.b == want.b && t.c == want.c) << i;
        }
        EXPECT_EQ(buffers[2].getInfo<CL_MEM_SIZE>(), 4u);  // OpenCL has no empty buffers
        EXPECT_EQ(buffers[3].getInfo<CL_MEM_SIZE>(), 64u * 4);
        got = read(buffers[3], 64 * 4);
        EXPECT_TRUE(std::all_of(got.begin(), got.end(),
                                [k = 0](uint8_t v) mutable { return v == (k++ % 4 ? 0 : 7); }));
    }
}

// download: the buffer's first bytes, every block of the parallel copy (3.5 blocks of 1 MiB, so
// the last is short), on one thread and on several; nothing for 0 bytes.
TEST_P(ClRuntime, DownloadCopiesTheBuffersBytes) {
    std::vector<uint32_t> words((size_t(7) << 20) / 8);
    for (size_t i = 0; i < words.size(); ++i) words[i] = uint32_t(i * 2246822519u + 7u);
    const cl::Buffer buffer = compute().upload(words);
    for (const unsigned threads : {1u, 3u}) {
        SCOPED_TRACE(std::to_string(threads) + " threads");
        std::vector<uint32_t> out(words.size() + 1, 0xdeadbeefu);
        compute().download(buffer, out.data(), (words.size() - 3) * 4, threads);
        EXPECT_TRUE(std::equal(words.begin(), words.end() - 3, out.begin()));
        EXPECT_EQ(out[words.size() - 3], 0xdeadbeefu);  // past the bytes asked for: untouched
        EXPECT_EQ(out[words.size()], 0xdeadbeefu);
        std::fill(out.begin(), out.end(), 0xdeadbeefu);
        compute().download(buffer, out.data(), 0, threads);
        EXPECT_TRUE(std::all_of(out.begin(), out.end(), [](uint32_t v) { return v == 0xdeadbeefu; }));
    }
}

// fill: the first `count` float4s take the value, in every block of the parallel fill (2.5 blocks
// of 1 MiB, so the last is short) and on one thread and on several; the buffer past them and a
// fill of 0 values leave what was there.
TEST_P(ClRuntime, FillWritesTheFirstCountValues) {
    const size_t capacity = (size_t(5) << 20) / 2 / sizeof(cl_float4) + 3;
    std::vector<float> before(capacity * 4);
    for (size_t i = 0; i < before.size(); ++i) before[i] = float(i % 1013) - 17.25f;
    const cl_float4 value = {{1.5f, -0.0f, std::numeric_limits<float>::quiet_NaN(), 3.0e-39f}};
    for (const unsigned threads : {1u, 3u}) {
        SCOPED_TRACE(std::to_string(threads) + " threads");
        const cl::Buffer buffer = compute().upload(before);
        const size_t count = capacity - 3;
        compute().fill(buffer, value, count, threads);
        compute().fill(buffer, cl_float4{{9, 9, 9, 9}}, 0, threads);
        std::vector<float> after(before.size());
        compute().download(buffer, after.data(), after.size() * sizeof(float));
        size_t wrong = 0;
        for (size_t i = 0; i < count; ++i)
            wrong += std::memcmp(&after[i * 4], &value, sizeof(value)) != 0;  // NaN and -0 by their bits
        EXPECT_EQ(wrong, 0u);
        EXPECT_TRUE(std::equal(before.begin() + count * 4, before.end(), after.begin() + count * 4));
    }
}

INSTANTIATE_TEST_SUITE_P(AllDevices, ClRuntime, testing::ValuesIn(test::test_devices()),
                         test::device_test_name);

}  // namespace
}  // namespace clshade
