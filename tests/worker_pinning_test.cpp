// Pinning PoCL's worker threads (host/cl/worker_pinning.hpp): asked for only where the process
// may run on every online CPU, numbered 0..n-1, and never over a POCL_AFFINITY the user set.
#include "cl/worker_pinning.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace clshade {
namespace {

TEST(WorkerPinning, PinsWhereTheProcessMayUseEveryCpu) {
    EXPECT_EQ(choose_worker_pinning(false, {0, 1}, 2), WorkerPinning::Pinned);
    EXPECT_EQ(choose_worker_pinning(false, {0, 1, 2, 3, 4, 5, 6, 7}, 8), WorkerPinning::Pinned);
}

TEST(WorkerPinning, LeavesAUsersSettingAlone) {
    EXPECT_EQ(choose_worker_pinning(true, {0, 1}, 2), WorkerPinning::LeftToTheUser);
    EXPECT_EQ(choose_worker_pinning(true, {1}, 2), WorkerPinning::LeftToTheUser);
}

TEST(WorkerPinning, DoesNotPinARestrictedOrSingleCpuProcess) {
    // taskset -c 1, or an MPI rank bound to its core: worker 0 would be pinned to CPU 0.
    EXPECT_EQ(choose_worker_pinning(false, {1}, 2), WorkerPinning::NotPinned);
    EXPECT_EQ(choose_worker_pinning(false, {0}, 2), WorkerPinning::NotPinned);
    // A cpuset of CPUs 2 and 3 of four.
    EXPECT_EQ(choose_worker_pinning(false, {2, 3}, 4), WorkerPinning::NotPinned);
    // CPU 1 of four taken offline: three online, but not numbered 0..2.
    EXPECT_EQ(choose_worker_pinning(false, {0, 2, 3}, 3), WorkerPinning::NotPinned);
    // One CPU: nothing to balance.
    EXPECT_EQ(choose_worker_pinning(false, {0}, 1), WorkerPinning::NotPinned);
    // The mask could not be read.
    EXPECT_EQ(choose_worker_pinning(false, {}, 2), WorkerPinning::NotPinned);
}

}  // namespace
}  // namespace clshade
