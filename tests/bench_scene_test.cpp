// The benchmark's lamp grid (host/bench/bench_scene.cpp, the light-culling measurement) is
// what it says it is: every point of the floor within range of at least one lamp, two or three
// on average, so that culling is measured on a frame that is lit everywhere.
#include "bench/bench_scene.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace clshade {
namespace {

TEST(BenchLamps, EveryFloorPointIsWithinRangeOfALampAndTwoOrThreeOnAverage) {
    const BenchScene bench = bench_scene();
    const Scene& s = bench.scene;
    for (unsigned count : {64u, 256u}) {
        SCOPED_TRACE(count);
        const std::vector<Light> lamps = bench_lamps(count, s.bounds_min, s.bounds_max);
        ASSERT_EQ(lamps.size(), count);
        size_t points = 0, reached = 0, lowest = count;
        for (int i = 0; i <= 100; ++i)
            for (int j = 0; j <= 100; ++j) {
                const glm::vec3 p(s.bounds_min.x + (s.bounds_max.x - s.bounds_min.x) * float(i) / 100.0f,
                                  s.bounds_min.y,
                                  s.bounds_min.z + (s.bounds_max.z - s.bounds_min.z) * float(j) / 100.0f);
                size_t here = 0;
                for (const Light& l : lamps) {
                    EXPECT_GT(l.range, 0.0f);
                    EXPECT_GT(l.position.y, s.bounds_max.y);
                    here += glm::length(l.position - p) < l.range;
                }
                ++points;
                reached += here;
                lowest = std::min(lowest, here);
            }
        const double mean = double(reached) / double(points);
        std::printf("    %u lamps: each floor point within range of at least %zu, %.2f on average\n", count,
                    lowest, mean);
        EXPECT_GE(lowest, 1u);
        EXPECT_GT(mean, 1.5);
        EXPECT_LT(mean, 3.0);
    }
}

}  // namespace
}  // namespace clshade
