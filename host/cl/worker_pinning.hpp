// PoCL's CPU device ("pthread") runs a kernel's work-groups on one worker thread per CPU, woken
// together when the kernel is queued. Linux often wakes them onto one CPU, the waker's, and
// for milliseconds one CPU does the work of all while the other idles: in `clshade bench
// lighting` on this project's 2-core machine, about one timed launch in ten ran on one CPU's
// worth of processor time (docs/PERFORMANCE.md, "Worker threads pinned to CPUs"). PoCL pins
// worker i to CPU i when POCL_AFFINITY=1, which ends that; clshade asks for it before the first
// OpenCL call, unless the user has set POCL_AFFINITY or the process may not run on every CPU.
// Other OpenCL drivers ignore the variable.
#pragma once

#include <vector>

namespace clshade {

enum class WorkerPinning {
    LeftToTheUser,  // POCL_AFFINITY was already set: untouched
    Pinned,         // POCL_AFFINITY=1 set for this process
    // The process may run only on some CPUs (taskset, a cgroup cpuset, an MPI rank's binding) or
    // the online CPUs are not numbered 0..n-1: PoCL would pin worker i to CPU i regardless, onto
    // CPUs the process cannot use, so the scheduler keeps placing the workers.
    NotPinned,
};

// The decision alone: whether POCL_AFFINITY is already set, the CPUs the process may run on
// (sorted) and the number of online CPUs.
WorkerPinning choose_worker_pinning(bool affinity_already_set, const std::vector<int>& allowed_cpus,
                                    long online_cpus);

// Decides from this process's environment and CPU mask and sets POCL_AFFINITY=1 where the
// decision is to pin. Call it at the start of main(), before any OpenCL call and before any
// other thread exists (it changes the environment).
WorkerPinning pin_pocl_workers();

// One line for `clshade devices`: what the environment asks of PoCL's worker threads now.
const char* describe_worker_pinning(WorkerPinning pinning);

}  // namespace clshade
