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
#include "passes/progressive.hpp"

namespace clshade {

namespace {

// The largest chunk: a power of two samples (a whole block of the Sobol' sequence), about 8
// per device; ChunkQueue shortens chunks towards the end, each device asks for less while its
// chunks are slow.
uint32_t default_chunk(SampleRange range, size_t devices) {
    const uint64_t total = range.end - range.first;
    const uint64_t target = std::max<uint64_t>(1, total / (8 * std::max<size_t>(devices, 1)));
    uint32_t chunk = 1;
    while (uint64_t(chunk) * 2 <= target && chunk < (1u << 20)) chunk *= 2;
    return chunk;
}

// Hands out chunks of the range until it is done or a stop is asked for. A device asks for
// the chunk size its last chunk's time suggests (a power of two); it gets that, capped at
// `chunk` and halved while two rounds of chunks (one per device each) would overrun what is
// left, so the last chunks are short and no device is left finishing a long one alone
// (guided scheduling). Each chunk ends on a multiple of its size (the first may be shorter):
// a whole, aligned block of samples.
class ChunkQueue {
public:
    ChunkQueue(SampleRange range, uint32_t chunk, size_t devices)
        : next_(range.first), end_(range.end), chunk_(chunk), devices_(std::max<size_t>(devices, 1)) {}

    bool take(uint32_t want, SampleRange& out) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (closed_ || next_ >= end_) return false;
        const uint64_t left = end_ - next_;
        while (chunk_ > 1 && uint64_t(chunk_) * 2 * devices_ > left) chunk_ /= 2;
        uint32_t size = 1;
        while (size * 2 <= std::min(want, chunk_)) size *= 2;
        const uint64_t boundary = (uint64_t(next_) / size + 1) * size;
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

MultiDeviceFrame render_on_devices(const std::vector<cl::Device>& devices, const Scene& scene,
                                   const TraceScene& trace, const GBuffer& gbuffer,
                                   const PathTraceSettings& settings, const MultiDeviceOptions& options,
                                   const std::atomic<bool>& stop) {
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
    std::atomic<bool> out_of_time{false};
    // The time limit counts from the first device ready to sample, as one device's does
    // (render_progressive): contexts, uploads and builds are not sampling.
    std::once_flag clock_started;
    std::chrono::steady_clock::time_point began;
    auto seconds_left = [&] {
        return options.time_limit -
               std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    };

    auto work = [&](size_t d) {
        try {
            ComputeContext compute(devices[d]);
            DeviceShare& share = result.shares[d];
            share.device = compute.info().name;
            const DeviceGBuffer device_gbuffer = upload_gbuffer(compute, gbuffer);
            PathTracer tracer(compute, scene, trace, scene.camera, device_gbuffer, settings);
            tracer.build();
            std::call_once(clock_started, [&] { began = std::chrono::steady_clock::now(); });
            const auto start = std::chrono::steady_clock::now();
            SampleRange next;
            // Chunks sized as render_progressive sizes its passes: from 1 sample, doubled while a
            // chunk takes under half the target time, halved when it takes over twice that, so
            // a stop is honoured within a fraction of a second. Under a time limit a device's
            // chunk is cut to what the time left holds at its last chunk's seconds per sample
            // (samples_within), or not taken; while the frame has no sample yet, a device's
            // first chunk is taken whatever the clock says, so a short limit still gives an image.
            uint32_t want = 1;
            double seconds_per_sample = 0;  // of this device's last chunk; 0 before its first
            while (!stop) {
                uint32_t ask = want;
                if (options.time_limit > 0 && done > 0) {
                    ask = samples_within(want, seconds_per_sample, seconds_left());
                    if (ask == 0) {
                        out_of_time = true;
                        break;
                    }
                }
                if (!queue.take(ask, next)) break;
                const auto chunk_start = std::chrono::steady_clock::now();
                tracer.continue_at_sample(next.first);
                tracer.add_samples(next.end - next.first);
                tracer.finish();
                share.chunks.push_back(next);
                share.samples += next.end - next.first;
                done += next.end - next.first;
                const double seconds =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - chunk_start).count();
                seconds_per_sample = seconds / (next.end - next.first);
                if (seconds < kTargetPassSeconds / 2 && next.end - next.first == want)
                    want = std::min(want * 2, kMaxPassSamples);
                if (seconds > kTargetPassSeconds * 2 && want > 1) want /= 2;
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
            *options.progress << "path: " << done << " of " << total << " samples per pixel on "
                              << devices.size() << " devices" << std::endl;
        }
    }
    for (auto& t : threads) t.join();
    for (const auto& failure : failures)
        if (failure) std::rethrow_exception(failure);
    const bool unfinished = queue.handed_out() < options.range.end;
    result.out_of_time = unfinished && out_of_time && !stop;
    result.stopped = unfinished && !result.out_of_time;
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
