#include "passes/multi_device_path.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>

#include "cl/compute_context.hpp"
#include "common/error.hpp"
#include "passes/device_gbuffer.hpp"
#include "passes/path_tracing.hpp"

namespace clshade {

namespace {

// The first chunks: a power of two samples (a whole block of the Sobol' sequence), about 8 per
// device; ChunkQueue shortens them towards the end.
uint32_t default_chunk(SampleRange range, size_t devices) {
    const uint64_t total = range.end - range.first;
    const uint64_t target = std::max<uint64_t>(1, total / (8 * std::max<size_t>(devices, 1)));
    uint32_t chunk = 1;
    while (uint64_t(chunk) * 2 <= target && chunk < (1u << 20)) chunk *= 2;
    return chunk;
}

// Hands out chunks of the range until it is done or a stop is asked for: `chunk` samples at
// first, halved while two rounds of chunks (one per device each) would overrun what is left, so
// the last chunks are short and no device is left finishing a long one alone (guided
// scheduling). Sizes are powers of two and only fall, and each chunk ends on a multiple of its
// size (the first may be shorter), so every chunk is a whole, aligned block of samples.
class ChunkQueue {
public:
    ChunkQueue(SampleRange range, uint32_t chunk, size_t devices)
        : next_(range.first), end_(range.end), chunk_(chunk), devices_(std::max<size_t>(devices, 1)) {}

    bool take(SampleRange& out) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (closed_ || next_ >= end_) return false;
        const uint64_t left = end_ - next_;
        while (chunk_ > 1 && uint64_t(chunk_) * 2 * devices_ > left) chunk_ /= 2;
        const uint64_t boundary = (uint64_t(next_) / chunk_ + 1) * chunk_;
        out = {next_, uint32_t(std::min<uint64_t>(boundary, end_))};
        next_ = out.end;
        return true;
    }
    void close() {
        std::lock_guard<std::mutex> lock(mutex_);
        closed_ = true;
    }
    uint32_t handed_out() {
        std::lock_guard<std::mutex> lock(mutex_);
        return next_;
    }

private:
    std::mutex mutex_;
    uint32_t next_, end_, chunk_;
    size_t devices_;
    bool closed_ = false;
};

}  // namespace

MultiDeviceFrame render_on_devices(const std::vector<cl::Device>& devices, const Scene& scene, const TraceScene& trace,
                                   const GBuffer& gbuffer, const PathTraceSettings& settings,
                                   const MultiDeviceOptions& options, const std::atomic<bool>& stop) {
    if (devices.empty()) throw InputError("no device to render on");
    if (options.range.end <= options.range.first) throw InputError("no samples to render");
    const uint32_t chunk = options.chunk > 0 ? options.chunk : default_chunk(options.range, devices.size());
    ChunkQueue queue(options.range, chunk, devices.size());
    std::vector<PartialFrame> parts(devices.size());
    MultiDeviceFrame result;
    result.shares.resize(devices.size());
    std::vector<std::exception_ptr> failures(devices.size());
    std::atomic<uint64_t> done{0};
    std::atomic<size_t> running{devices.size()};

    auto work = [&](size_t d) {
        try {
            ComputeContext compute(devices[d]);
            DeviceShare& share = result.shares[d];
            share.device = compute.info().name;
            const DeviceGBuffer device_gbuffer = upload_gbuffer(compute, gbuffer);
            PathTracer tracer(compute, scene, trace, scene.camera, device_gbuffer, settings);
            tracer.build();
            const auto start = std::chrono::steady_clock::now();
            SampleRange next;
            while (!stop && queue.take(next)) {
                tracer.continue_at_sample(next.first);
                tracer.add_samples(next.end - next.first);
                tracer.finish();
                share.chunks.push_back(next);
                share.samples += next.end - next.first;
                done += next.end - next.first;
            }
            share.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            parts[d] = partial_frame_of(tracer.statistics(), {0, 0}, options.settings);
            parts[d].ranges = share.chunks;
        } catch (...) {
            failures[d] = std::current_exception();
            queue.close();  // the others stop after their chunk in flight
        }
        --running;
    };
    std::vector<std::thread> threads;
    for (size_t d = 0; d < devices.size(); ++d) threads.emplace_back(work, d);
    const uint64_t total = options.range.end - options.range.first;
    auto last = std::chrono::steady_clock::now();
    while (running > 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        if (options.progress && std::chrono::steady_clock::now() - last > std::chrono::seconds(1)) {
            last = std::chrono::steady_clock::now();
            *options.progress << "path: " << done << " of " << total << " samples per pixel on " << devices.size()
                              << " devices" << std::endl;
        }
    }
    for (auto& t : threads) t.join();
    for (const auto& failure : failures)
        if (failure) std::rethrow_exception(failure);
    result.stopped = queue.handed_out() < options.range.end;
    std::vector<std::string> names;
    for (size_t d = 0; d < devices.size(); ++d) names.push_back("device " + std::to_string(d));
    result.frame = merge_partial_frames(parts, names);
    // The chunks, in order and joined where they meet: "0:64", not 16 pieces of it.
    std::vector<SampleRange> ranges = result.frame.ranges;
    std::sort(ranges.begin(), ranges.end(), [](SampleRange a, SampleRange b) { return a.first < b.first; });
    result.frame.ranges.clear();
    for (const SampleRange& r : ranges) {
        if (!result.frame.ranges.empty() && result.frame.ranges.back().end == r.first)
            result.frame.ranges.back().end = r.end;
        else
            result.frame.ranges.push_back(r);
    }
    return result;
}

}  // namespace clshade
