// busy_cpus (host/bench/lighting_bench.hpp): each timed copy's and pass's processor time over
// its wall time, over every case group of a lighting run; launches without a processor time
// (or with no wall time) are not counted.
#include <gtest/gtest.h>

#include "bench/lighting_bench.hpp"

namespace clshade {
namespace {

LightingCase case_with(std::vector<double> copy_wall, std::vector<double> copy_cpu,
                       std::vector<double> kernel_wall, std::vector<double> kernel_cpu) {
    LightingCase c;
    c.copy.samples_ms = std::move(copy_wall);
    c.copy.cpu_ms = std::move(copy_cpu);
    c.kernel.samples_ms = std::move(kernel_wall);
    c.kernel.cpu_ms = std::move(kernel_cpu);
    return c;
}

TEST(BusyCpus, CountsEveryGroupsLaunchesAndThoseUnderHalfTheComputeUnits) {
    LightingBenchResult r;
    r.compute_units = 4;
    // Busy: 4.0 and 3.0 (copy), 1.0 and 2.0 (kernel): 1.0 is under half of 4; 2.0 is not.
    r.cases.push_back(case_with({2, 4}, {8, 12}, {10, 5}, {10, 10}));
    // Busy 0.5 and 3.5, in another group.
    r.culling.push_back(case_with({4}, {2}, {2}, {7}));
    // Busy 1.5, in a third.
    r.lanes.push_back(case_with({}, {}, {2}, {3}));
    const BusyCpus b = busy_cpus(r);
    EXPECT_EQ(b.launches, 7u);
    EXPECT_EQ(b.below_half, 3u);  // 1.0, 0.5 and 1.5
    EXPECT_DOUBLE_EQ(b.lowest, 0.5);
    EXPECT_DOUBLE_EQ(b.median, 2.0);  // of 0.5, 1.0, 1.5, 2.0, 3.0, 3.5, 4.0
}

TEST(BusyCpus, LeavesOutLaunchesWithoutAProcessorTimeOrAWallTime) {
    LightingBenchResult r;
    r.compute_units = 2;
    r.cases.push_back(case_with({3, 3}, {}, {0, 4}, {1, 6}));  // copies unmeasured; a zero wall time
    const BusyCpus b = busy_cpus(r);
    EXPECT_EQ(b.launches, 1u);
    EXPECT_EQ(b.below_half, 0u);
    EXPECT_DOUBLE_EQ(b.median, 1.5);
    EXPECT_EQ(busy_cpus(LightingBenchResult{}).launches, 0u);
}

}  // namespace
}  // namespace clshade
