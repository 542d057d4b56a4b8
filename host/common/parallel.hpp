// A minimal fork-join loop (the rasterizer's passes, PNG compression): work items are claimed from an
// atomic counter, so which thread runs an item never affects what the item computes.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace clshade {

// 0 means "as many as the hardware has".
inline unsigned thread_count(unsigned requested) {
    if (requested != 0) return requested;
    unsigned hw = std::thread::hardware_concurrency();
    return hw == 0 ? 1 : hw;
}

// Calls body(i) once for every i in [0, count) on up to `threads` threads. The first
// exception thrown by any call is rethrown here after all threads have stopped.
template <class Body>
void parallel_for(size_t count, unsigned threads, Body&& body) {
    if (count == 0) return;
    size_t workers = std::min<size_t>(threads == 0 ? 1 : threads, count);
    if (workers <= 1) {
        for (size_t i = 0; i < count; ++i) body(i);
        return;
    }
    std::atomic<size_t> next{0};
    std::exception_ptr error;
    std::mutex error_mutex;
    auto work = [&] {
        try {
            for (size_t i; (i = next.fetch_add(1, std::memory_order_relaxed)) < count;) body(i);
        } catch (...) {
            std::lock_guard<std::mutex> lock(error_mutex);
            if (!error) error = std::current_exception();
            next.store(count, std::memory_order_relaxed);  // others stop at their next item
        }
    };
    std::vector<std::thread> pool;
    pool.reserve(workers - 1);
    for (size_t t = 1; t < workers; ++t) {
        try {
            pool.emplace_back(work);
        } catch (const std::system_error&) {
            break;  // fewer threads than asked for still finish the loop
        }
    }
    work();
    for (auto& thread : pool) thread.join();
    if (error) std::rethrow_exception(error);
}

}  // namespace clshade
