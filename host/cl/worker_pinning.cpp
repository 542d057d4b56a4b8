#include "cl/worker_pinning.hpp"

#include <sched.h>
#include <unistd.h>

#include <cstdlib>

namespace clshade {

WorkerPinning choose_worker_pinning(bool affinity_already_set, const std::vector<int>& allowed_cpus,
                                    long online_cpus) {
    if (affinity_already_set) return WorkerPinning::LeftToTheUser;
    // One CPU leaves nothing to balance.
    if (online_cpus < 2 || allowed_cpus.size() != static_cast<size_t>(online_cpus))
        return WorkerPinning::NotPinned;
    for (size_t i = 0; i < allowed_cpus.size(); ++i)
        if (allowed_cpus[i] != static_cast<int>(i)) return WorkerPinning::NotPinned;
    return WorkerPinning::Pinned;
}

WorkerPinning pin_pocl_workers() {
    std::vector<int> allowed;
    cpu_set_t set;
    CPU_ZERO(&set);
    // A machine with more CPUs than a cpu_set_t holds (1024) fails here and is left alone.
    if (sched_getaffinity(0, sizeof set, &set) == 0)
        for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu)
            if (CPU_ISSET(cpu, &set)) allowed.push_back(cpu);
    const WorkerPinning pinning = choose_worker_pinning(std::getenv("POCL_AFFINITY") != nullptr, allowed,
                                                        sysconf(_SC_NPROCESSORS_ONLN));
    if (pinning == WorkerPinning::Pinned && setenv("POCL_AFFINITY", "1", 0) != 0)
        return WorkerPinning::NotPinned;
    return pinning;
}

const char* describe_worker_pinning(WorkerPinning pinning) {
    switch (pinning) {
        case WorkerPinning::LeftToTheUser:
            return "PoCL worker threads: as POCL_AFFINITY in the environment says";
        case WorkerPinning::Pinned:
            return "PoCL worker threads: pinned one to a CPU (clshade set POCL_AFFINITY=1; POCL_AFFINITY=0 "
                   "leaves them to the scheduler)";
        case WorkerPinning::NotPinned:
            break;
    }
    return "PoCL worker threads: not pinned (the process may not use every CPU, or there is one)";
}

}  // namespace clshade
