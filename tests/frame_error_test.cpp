// frame_error: the error figures `bench lighting` and `clshade render --reference` report.
// Hand-made frames whose every figure is known: a relative error is counted only where the
// reference is bright enough to make it mean something, absolute errors and RMSE everywhere
// covered, nothing outside the covered pixels.
#include "bench/frame_error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace clshade {
namespace {

// Two images of 4 x 1 pixels: the reference's channels r, the kernel's r + d (same for the
// three colour channels).
struct Frames {
    Image kernel{4, 1}, reference{4, 1};
    void set(uint32_t x, double r, double d) {
        for (int c = 0; c < 3; ++c) {
            reference.at(x, 0)[c] = float(r);
            kernel.at(x, 0)[c] = float(r + d);
        }
    }
};

TEST(FrameError, NearBlackPixelsCountInRmseAndWorstPixelButNotInTheRelativeError) {
    Frames f;
    f.set(0, 1.0, 0.0);     // the brightest: sets the floor at relative_floor
    f.set(1, 0.5, 0.25);    // relative error 0.5, the largest absolute error
    f.set(2, 1e-6, 1e-6);   // below the floor: relative error 1, not counted as relative
    f.set(3, 0.25, 1.0e3);  // not covered: ignored entirely
    const std::vector<uint32_t> covered{0, 1, 2};
    const FrameError e = frame_error(f.kernel, f.reference, covered);
    // The kernel's values are floats: compare with the errors those floats make.
    const double err1 = double(float(0.75)) - 0.5, err2 = double(float(2e-6)) - double(float(1e-6));
    EXPECT_DOUBLE_EQ(e.max_relative, err1 / 0.5);
    EXPECT_DOUBLE_EQ(e.rmse, std::sqrt((3 * err1 * err1 + 3 * err2 * err2) / 9.0));
    EXPECT_DOUBLE_EQ(e.max_absolute, err1);
    EXPECT_EQ(e.worst_pixel, 1u);
}

TEST(FrameError, APixelAtTheFloorCountsAsRelative) {
    Frames f;
    f.set(0, 1.0, 0.0);
    const double at_floor = double(float(relative_floor));  // the floor is relative_floor x 1.0
    f.set(1, at_floor, at_floor);                           // relative error 1, at the floor: counted
    const FrameError e = frame_error(f.kernel, f.reference, std::vector<uint32_t>{0, 1});
    const double err = double(float(2 * at_floor)) - double(float(at_floor));
    EXPECT_DOUBLE_EQ(e.max_relative, err / double(float(at_floor)));
}

TEST(FrameError, NonFiniteKernelValuesAreInfiniteErrors) {
    Frames f;
    f.set(0, 1.0, 0.0);
    f.set(1, 0.5, 0.0);
    f.kernel.at(1, 0)[2] = std::numeric_limits<float>::quiet_NaN();
    const FrameError e = frame_error(f.kernel, f.reference, std::vector<uint32_t>{0, 1});
    EXPECT_TRUE(std::isinf(e.max_relative));
    EXPECT_TRUE(std::isinf(e.rmse));
    EXPECT_TRUE(std::isinf(e.max_absolute));
    EXPECT_EQ(e.worst_pixel, 1u);
}

TEST(FrameError, NoCoveredPixelsGiveZeros) {
    Frames f;
    f.set(0, 1.0, 0.5);
    const FrameError e = frame_error(f.kernel, f.reference, {});
    EXPECT_EQ(e.max_relative, 0.0);
    EXPECT_EQ(e.rmse, 0.0);
    EXPECT_EQ(e.max_absolute, 0.0);
    EXPECT_EQ(e.worst_pixel, 0u);
}

}  // namespace
}  // namespace clshade
