// Several devices path-tracing one frame (passes/multi_device_path): the chunks the devices
// take cover the samples asked for exactly once, and the merged frame is the one-device frame
// within merge's bound. Runs on every pair of devices present (PoCL's pthread and basic under
// scripts/test.sh) and on one device twice (two contexts, two threads).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "common/error.hpp"
#include "passes/device_gbuffer.hpp"
#include "passes/multi_device_path.hpp"
#include "passes/path_tracing.hpp"
#include "raster/gbuffer.hpp"
#include "support/devices.hpp"

namespace clshade {
namespace {

// One device sums each pixel's samples in float with Kahan compensation (error <= 2 eps of the
// sum); each device of several does the same over its chunks, and the parts are added in
// double: with the final float roundings, 8 eps of each value (eps = 2^-24) bounds the
// difference when the devices compute each sample alike (PoCL's two drivers do, bit for bit).
constexpr double kMergeRelativeTolerance = 8.0 / (1 << 24);

struct Frame {
    Scene scene;
    GBuffer gbuffer;
    TraceScene trace;
    PathTraceSettings settings;
};

Frame cornell() {
    Frame f;
    f.scene = load_scene(std::filesystem::path(CLSHADE_SOURCE_DIR) / "scenes/cornell.gltf");
    f.gbuffer = rasterize(f.scene, f.scene.camera, 40, 30);
    f.trace = prepare_trace_scene(f.scene);
    f.settings.seed = 9;
    f.settings.bounces = 4;
    f.settings.filter = PixelFilter{PixelFilterKind::Gaussian, 2.0};
    return f;
}

// The frame of samples [range) on one device, in one pass.
Image one_device(const Frame& f, const cl::Device& device, SampleRange range) {
    ComputeContext compute(device);
    const DeviceGBuffer g = upload_gbuffer(compute, f.gbuffer);
    PathTracer tracer(compute, f.scene, f.trace, f.scene.camera, g, f.settings);
    tracer.start_at_sample(range.first);
    tracer.add_samples(range.end - range.first);
    const float background[4] = {0, 0, 0, 0};
    return tracer.mean(background);
}

void expect_chunks_cover(const MultiDeviceFrame& m, SampleRange range) {
    std::vector<uint32_t> drawn(range.end, 0);
    uint32_t total = 0;
    for (const DeviceShare& share : m.shares) {
        uint32_t samples = 0;
        for (const SampleRange& c : share.chunks) {
            ASSERT_LT(c.first, c.end);
            ASSERT_GE(c.first, range.first);
            ASSERT_LE(c.end, range.end);
            for (uint32_t s = c.first; s < c.end; ++s) ++drawn[s];
            samples += c.end - c.first;
        }
        EXPECT_EQ(share.samples, samples);
        total += samples;
    }
    EXPECT_EQ(total, range.end - range.first);
    for (uint32_t s = range.first; s < range.end; ++s) EXPECT_EQ(drawn[s], 1u) << "sample " << s;
}

void expect_same_frame(const Image& merged, const Image& single) {
    ASSERT_EQ(merged.rgba.size(), single.rgba.size());
    size_t lit = 0;
    for (size_t i = 0; i < single.rgba.size(); ++i) {
        ASSERT_LE(std::abs(double(merged.rgba[i]) - single.rgba[i]),
                  kMergeRelativeTolerance * std::abs(single.rgba[i]))
            << "value " << i << ": several devices " << merged.rgba[i] << ", one " << single.rgba[i];
        lit += single.rgba[i] > 0;
    }
    EXPECT_GT(lit, single.rgba.size() / 2);  // compared on lit pixels, not on black
}

TEST(MultiDevice, EveryDeviceTogetherGivesTheOneDeviceFrame) {
    const Frame f = cornell();
    std::vector<cl::Device> devices = all_devices();
    ASSERT_FALSE(devices.empty());
    // A range that starts off a chunk boundary, with chunks of 4: the first is 5:8.
    const SampleRange range{5, 43};
    MultiDeviceOptions options;
    options.range = range;
    options.chunk = 4;
    const std::atomic<bool> no_stop{false};
    const MultiDeviceFrame m =
        render_on_devices(devices, f.scene, f.trace, f.gbuffer, f.settings, options, no_stop);
    EXPECT_FALSE(m.stopped);
    ASSERT_EQ(m.shares.size(), devices.size());
    expect_chunks_cover(m, range);
    for (const DeviceShare& share : m.shares)
        std::printf("    %s: %u samples in %zu chunks\n", share.device.c_str(), share.samples,
                    share.chunks.size());
    // Chunks of at most 4, each ending on a multiple of a power of two at least its length (or
    // at the range's end): whole, aligned blocks of samples.
    for (const DeviceShare& share : m.shares)
        for (const SampleRange& c : share.chunks) {
            EXPECT_LE(c.end - c.first, 4u);
            uint32_t size = 1;
            while (size < c.end - c.first) size *= 2;
            EXPECT_TRUE(c.end % size == 0 || c.end == range.end) << c.first << ":" << c.end;
        }
    const float background[4] = {0, 0, 0, 0};
    expect_same_frame(m.frame.mean(background), one_device(f, devices[0], range));
    // The merged frame is a partial frame of exactly the samples asked for, its chunks joined.
    ASSERT_EQ(m.frame.ranges.size(), 1u);
    EXPECT_EQ(m.frame.ranges[0].first, range.first);
    EXPECT_EQ(m.frame.ranges[0].end, range.end);
}

TEST(MultiDevice, OneDeviceTwiceAndTheDefaultChunk) {
    const Frame f = cornell();
    const cl::Device device = all_devices().at(0);
    const SampleRange range{0, 24};
    MultiDeviceOptions options;
    options.range = range;  // chunk 0: a power of two near 24 / 16
    const std::atomic<bool> no_stop{false};
    const MultiDeviceFrame m =
        render_on_devices({device, device}, f.scene, f.trace, f.gbuffer, f.settings, options, no_stop);
    expect_chunks_cover(m, range);
    for (const DeviceShare& share : m.shares)
        for (const SampleRange& c : share.chunks) EXPECT_EQ(c.end - c.first, 1u);
    const float background[4] = {0, 0, 0, 0};
    expect_same_frame(m.frame.mean(background), one_device(f, device, range));
}

TEST(MultiDevice, AStopBeforeTheStartRendersNothingAndSaysSo) {
    const Frame f = cornell();
    MultiDeviceOptions options;
    options.range = {0, 16};
    const std::atomic<bool> stop{true};
    const MultiDeviceFrame m =
        render_on_devices(all_devices(), f.scene, f.trace, f.gbuffer, f.settings, options, stop);
    EXPECT_TRUE(m.stopped);
    EXPECT_TRUE(m.frame.ranges.empty());
    for (const DeviceShare& share : m.shares) EXPECT_EQ(share.samples, 0u);
}

// A limit shorter than any chunk still gives a frame: while the frame has no sample, a device
// takes its first chunk (1 sample) whatever the clock says; after one is done, none starts.
TEST(MultiDevice, AShortTimeLimitStillRendersTheFirstChunk) {
    const Frame f = cornell();
    const std::vector<cl::Device> devices = all_devices();
    MultiDeviceOptions options;
    options.range = {0, 1u << 20};
    options.time_limit = 1e-9;
    const std::atomic<bool> no_stop{false};
    const MultiDeviceFrame m =
        render_on_devices(devices, f.scene, f.trace, f.gbuffer, f.settings, options, no_stop);
    EXPECT_TRUE(m.out_of_time);
    EXPECT_FALSE(m.stopped);
    uint32_t total = 0;
    for (const DeviceShare& share : m.shares) {
        EXPECT_LE(share.chunks.size(), 1u) << share.device;
        total += share.samples;
    }
    EXPECT_GE(total, 1u);
    EXPECT_LE(total, devices.size());  // at most each device's first chunk of 1
    ASSERT_EQ(m.frame.ranges.size(), 1u);
    EXPECT_EQ(m.frame.ranges[0].first, 0u);
    EXPECT_EQ(m.frame.ranges[0].end, total);
}

TEST(MultiDevice, NoDeviceOrNoSamplesIsAnInputError) {
    const Frame f = cornell();
    MultiDeviceOptions options;
    const std::atomic<bool> no_stop{false};
    EXPECT_THROW(render_on_devices({}, f.scene, f.trace, f.gbuffer, f.settings, options, no_stop),
                 InputError);
    options.range = {4, 4};
    EXPECT_THROW(render_on_devices(all_devices(), f.scene, f.trace, f.gbuffer, f.settings, options, no_stop),
                 InputError);
}

}  // namespace
}  // namespace clshade
