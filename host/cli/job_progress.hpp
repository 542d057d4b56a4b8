// Progress of a path-traced frame shared by MPI ranks (docs/SCALING.md). Every rank but 0
// sends its samples done to rank 0 after each pass (non-blocking, at most one message in
// flight, newer counts replace unsent ones); rank 0 adds them up and prints the job's progress
// about once a second. Every rank ends with a final message, sent whether its render succeeded
// or not, and rank 0 receives until it has every rank's, so no message is left unmatched and
// no rank waits for one that will never come.
#pragma once

#include <chrono>
#include <cstdint>
#include <ostream>
#include <vector>

#include "cli/distributed.hpp"

#ifdef CLSHADE_HAVE_MPI
#include <mpi.h>
#endif

namespace clshade {

class JobProgress {
public:
    // `total`: the samples per pixel the job renders, all ranks together.
    JobProgress(const Distributed& job, uint64_t total, std::ostream& out);
    JobProgress(const JobProgress&) = delete;
    JobProgress& operator=(const JobProgress&) = delete;

    // This rank has done `samples` samples per pixel of its share (after each pass).
    void update(uint32_t samples);
    // The end of this rank's rendering, success or not: the final message (rank != 0), or
    // every other rank's final message received (rank 0). Call once, on every rank.
    void finish();

private:
    void receive_available(bool wait_for_finals);
    void print();

    const Distributed& job_;
    uint64_t total_;
    std::ostream& out_;
    std::vector<uint64_t> done_;  // rank 0: each rank's latest count
    uint32_t mine_ = 0;
    unsigned finals_ = 0;
    bool finished_ = false;
    std::chrono::steady_clock::time_point last_print_;
#ifdef CLSHADE_HAVE_MPI
    unsigned long long outgoing_[2] = {0, 0};  // samples, final flag (the message in flight)
    MPI_Request request_ = MPI_REQUEST_NULL;
#endif
};

}  // namespace clshade
