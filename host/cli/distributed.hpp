// Several processes rendering one path-traced frame (mpirun -np N clshade render ...;
// docs/SCALING.md). Each rank renders its own contiguous range of the frame's samples as a
// partial frame; rank 0 gathers the parts, merges them in rank order (so the same N gives
// the same image, bit for bit) and writes the outputs. Built with MPI where CMake finds it
// (CLSHADE_MPI); without it, clshade refuses to run as several ranks rather than have
// every rank render the whole frame.
#pragma once

#include <cstdint>

#include "stochastic/partial_frame.hpp"

namespace clshade {

class Distributed {
public:
    // Joins the MPI job when the process was started by mpirun with more than one rank
    // (Open MPI's OMPI_COMM_WORLD_SIZE, or PMI_SIZE); otherwise a job of one. RuntimeError
    // when started as several ranks by a clshade built without MPI.
    Distributed(int& argc, char**& argv);
    Distributed() = default;  // a job of one
    ~Distributed();  // MPI_Finalize
    Distributed(const Distributed&) = delete;
    Distributed& operator=(const Distributed&) = delete;

    int rank() const { return rank_; }
    int size() const { return size_; }
    bool several() const { return size_ > 1; }

    // This rank's share of samples [0, total): contiguous ranges, the first (total mod size)
    // ranks one sample more. Empty (first == end) when there are more ranks than samples.
    SampleRange share(uint32_t total) const;

    // Every rank says whether it succeeded; true on every rank only if all did. A failing
    // rank calls this too (after printing its error), so no rank waits for it forever.
    bool all_succeeded(bool succeeded) const;

    // Rank 0 receives the merge of every rank's part (in rank order); other ranks an empty frame.
    PartialFrame gather(const PartialFrame& mine) const;

private:
    int rank_ = 0, size_ = 1;
    bool initialised_ = false;
};

// The job this process belongs to (set by run_cli; a job of one until then).
const Distributed* current_job();
void set_current_job(const Distributed* job);

}  // namespace clshade
