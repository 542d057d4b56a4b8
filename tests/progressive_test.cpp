// Progressive rendering's stopping rules (host/passes/progressive.hpp): how a time limit cuts
// a pass, on made-up paces; on every device, that the first sample is taken however short the
// limit, that a stop before the start takes none, and that every pass a limit cuts is still a
// whole, aligned power-of-two block of samples.
#include "passes/progressive.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <vector>

#include "bench/convergence_scenes.hpp"
#include "passes/device_gbuffer.hpp"
#include "passes/path_tracing.hpp"
#include "raster/gbuffer.hpp"
#include "support/devices.hpp"

namespace clshade {
namespace {

// ---- samples_within, on made-up paces -------------------------------------------------------

TEST(SamplesWithin, KeepsAPassThatFits) {
    EXPECT_EQ(samples_within(8, 0.01, 0.08), 8u);  // exactly the time left
    EXPECT_EQ(samples_within(64, 0.001, 1.0), 64u);
    EXPECT_EQ(samples_within(1, 0.5, 0.5), 1u);
}

TEST(SamplesWithin, HalvesAPassUntilItFits) {
    EXPECT_EQ(samples_within(64, 0.01, 0.2), 16u);    // 32 would take 0.32 s
    EXPECT_EQ(samples_within(256, 0.01, 0.015), 1u);  // one sample, 0.01 s, is all that fits
    EXPECT_EQ(samples_within(16, 0.01, 0.079), 4u);
}

TEST(SamplesWithin, StartsNothingThatWouldEndPastTheLimit) {
    EXPECT_EQ(samples_within(8, 0.2, 0.1), 0u);  // one sample would end 0.1 s late
    EXPECT_EQ(samples_within(8, 0.001, 0.0), 0u);
    EXPECT_EQ(samples_within(8, 0.001, -1.0), 0u);
    EXPECT_EQ(samples_within(8, 0.0, 0.0), 0u);  // no time left, however fast
    EXPECT_EQ(samples_within(8, 0.001, std::numeric_limits<double>::quiet_NaN()), 0u);
}

TEST(SamplesWithin, AnUnmeasuredPaceKeepsThePass) {
    EXPECT_EQ(samples_within(32, 0.0, 0.5), 32u);  // a device's first chunk (no pace of its own yet)
}

// ---- on every device --------------------------------------------------------------------------

class Progressive : public test::OnEachDevice {
protected:
    void SetUp() override {
        scene_ = convergence_scene("cornell");
        gbuffer_ = upload_gbuffer(compute(), rasterize(scene_, scene_.camera, 16, 16));
        trace_ = prepare_trace_scene(scene_);
        settings_.seed = 3;
        settings_.bounces = 3;
    }
    PathTracer tracer() { return PathTracer(compute(), scene_, trace_, scene_.camera, gbuffer_, settings_); }

    Scene scene_;
    DeviceGBuffer gbuffer_;
    TraceScene trace_;
    PathTraceSettings settings_;
};

// A limit shorter than any pass still gives an image: the first sample is taken, and nothing
// after it.
TEST_P(Progressive, AShortTimeLimitStillTakesTheFirstSample) {
    PathTracer t = tracer();
    ProgressiveOptions options;
    options.samples = 1u << 20;
    options.time_limit = 1e-9;
    options.show_progress = false;
    const std::atomic<bool> never{false};
    const ProgressiveResult result = render_progressive(t, options, never);
    EXPECT_TRUE(result.out_of_time);
    EXPECT_EQ(result.samples, 1u);
    const PixelStatistics& s = t.statistics();
    ASSERT_GT(s.size(), 0u);
    for (size_t i = 0; i < s.size(); ++i) EXPECT_EQ(s.samples[i], 1u) << "pixel " << s.pixel[i];
}

// A stop asked for before the start takes no sample (the command line then writes nothing:
// StoppedBeforeAnySample).
TEST_P(Progressive, AStopBeforeTheStartTakesNoSample) {
    PathTracer t = tracer();
    ProgressiveOptions options;
    options.show_progress = false;
    const std::atomic<bool> stop{true};
    const ProgressiveResult result = render_progressive(t, options, stop);
    EXPECT_TRUE(result.stopped);
    EXPECT_EQ(result.samples, 0u);
}

// Under a limit that ends the render, every pass (cut or not) is a power of two dividing the
// samples done before it: the counts reached stay whole, aligned blocks of the Sobol' sequence.
// Which passes the limit cuts depends on the machine's pace; the rule holds for all of them.
TEST_P(Progressive, PassesCutByATimeLimitStayAlignedBlocks) {
    PathTracer t = tracer();
    ProgressiveOptions options;
    options.samples = 1u << 24;
    options.time_limit = 0.4;
    options.show_progress = false;
    std::vector<uint32_t> counts{0};
    options.after_pass = [&](PathTracer& p, double) { counts.push_back(p.samples_done()); };
    const std::atomic<bool> never{false};
    const ProgressiveResult result = render_progressive(t, options, never);
    EXPECT_TRUE(result.out_of_time);
    ASSERT_GE(counts.size(), 2u);
    EXPECT_EQ(counts[1], 1u);
    for (size_t k = 1; k < counts.size(); ++k) {
        const uint32_t pass = counts[k] - counts[k - 1];
        ASSERT_GT(pass, 0u);
        EXPECT_EQ(pass & (pass - 1), 0u) << "pass " << k << " of " << pass << " samples";
        EXPECT_EQ(counts[k - 1] % pass, 0u)
            << "pass " << k << ": " << pass << " samples after " << counts[k - 1];
    }
    EXPECT_EQ(result.samples, counts.back());
}

INSTANTIATE_TEST_SUITE_P(AllDevices, Progressive, testing::ValuesIn(test::test_devices()),
                         test::device_test_name);

}  // namespace
}  // namespace clshade
