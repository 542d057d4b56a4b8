// One device with its context, in-order queue and the programs built for it.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cl/build_options.hpp"
#include "cl/cl_error.hpp"
#include "cl/device.hpp"
#include "cl/opencl.hpp"
#include "cl/program_cache.hpp"

namespace clshade {

class ComputeContext {
public:
    // Built programs are kept in `cache` between runs (default: the one the environment
    // names, ProgramBinaryCache::from_environment).
    explicit ComputeContext(const cl::Device& device);
    ComputeContext(const cl::Device& device, ProgramBinaryCache cache);

    const cl::Device& device() const { return device_; }
    const DeviceInfo& info() const { return info_; }
    cl::Context& context() { return context_; }
    cl::CommandQueue& queue() { return queue_; }
    const ProgramBinaryCache& binary_cache() const { return cache_; }
    // How this context's programs were obtained so far (for stage timings and tests).
    struct BuildCounts {
        unsigned from_source = 0, from_binary_cache = 0;
    };
    const BuildCounts& build_counts() const { return build_counts_; }

    // Builds (or returns from this context's programs, or from the binary cache) the embedded kernel file `name`, e.g.
    // "kernels/gbuffer_view.cl". Throws KernelBuildError with the log on failure.
    cl::Program program(std::string_view name, const BuildConfig& config = {});

    // Same, for source text that is not embedded (tests). `name` only labels errors.
    cl::Program program_from_text(const std::string& name, const std::string& text,
                                  const BuildConfig& config = {});

    // A read-only device buffer holding `data`. Throws InputError if it exceeds what the
    // device can allocate in one buffer, rather than letting the driver fail obscurely.
    template <class T>
    cl::Buffer upload(const std::vector<T>& data) {
        return upload_bytes(data.data(), data.size() * sizeof(T), CL_MEM_READ_ONLY);
    }
    // upload(data) with its last element repeated up to a multiple of `multiple` elements, for
    // kernels that read whole groups of `multiple` past the end (an empty `data` stays empty).
    template <class T>
    cl::Buffer upload_padded(const std::vector<T>& data, size_t multiple) {
        return std::move(
            upload_padded_all({HostArray{data.data(), data.size(), sizeof(T)}}, multiple, 1).front());
    }
    // A host array for upload_padded_all: `count` elements of `element_size` bytes at `data`.
    struct HostArray {
        const void* data;
        size_t count, element_size;
    };
    // upload_padded of each array, the copies into the new buffers made by up to `threads` host
    // threads (0: one per hardware thread) through the buffers mapped for writing: on a CPU
    // device that is the device's memory itself, so one copy instead of the driver's, and the
    // new buffers' pages are touched by several threads at once (docs/PERFORMANCE.md, "The
    // G-buffer upload"). The arrays must stay unchanged until it returns.
    std::vector<cl::Buffer> upload_padded_all(const std::vector<HostArray>& arrays, size_t multiple,
                                              unsigned threads = 0);
    // Copies the first `bytes` of `buffer` to `out` (blocking) through the buffer mapped for
    // reading, in blocks on up to `threads` host threads (0: one per hardware thread): on a CPU
    // device one copy, on every core, and fresh pages of `out` faulted in by all of them.
    void download(const cl::Buffer& buffer, void* out, size_t bytes, unsigned threads = 0);
    // Writes `value` to each of the first `count` float4s of `buffer`. On a CPU device through the
    // buffer mapped for writing, in blocks on up to `threads` host threads (0: one per hardware
    // thread), since the driver's own fill runs on one thread and faults a new buffer's pages in
    // there; elsewhere the driver's fill, which stays on the device (docs/PERFORMANCE.md, "Buffers
    // sized without being written"). Blocking.
    void fill(const cl::Buffer& buffer, const cl_float4& value, size_t count, unsigned threads = 0);
    cl::Buffer allocate(size_t bytes, cl_mem_flags flags = CL_MEM_READ_WRITE) {
        return upload_bytes(nullptr, bytes, flags);
    }

    // Enqueues `kernel` over `count` work-items in one dimension with a fixed local size
    // (so the driver compiles one work-group variant), rounding the global size up; the
    // kernel must ignore ids >= count.
    void launch_1d(cl::Kernel& kernel, size_t count);
    // Same over ids [first, first + count) (a global offset; OpenCL 1.1+).
    void launch_1d(cl::Kernel& kernel, size_t count, size_t first);

private:
    cl::Program program_from_binary_cache(const std::string& key, const std::string& options);
    void store_in_binary_cache(const std::string& key, const cl::Program& program);
    cl::Buffer upload_bytes(const void* data, size_t bytes, cl_mem_flags flags);

    cl::Device device_;
    DeviceInfo info_;
    cl::Context context_;
    cl::CommandQueue queue_;
    std::map<std::string, cl::Program> programs_;  // key: options + '\n' + source
    std::map<std::string, cl::Program> embedded_programs_;  // key: file name + '\n' + options
    ProgramBinaryCache cache_;
    BuildCounts build_counts_;
    std::string cache_identity_;  // device, driver and platform: the binary cache key's prefix
};

// Sets consecutive memory-object arguments (buffers, or an image such as DeviceTexels::source)
// of `kernel` from index `first` on; returns the next index.
int set_buffer_args(cl::Kernel& kernel, int first, std::initializer_list<const cl::Memory*> buffers);

}  // namespace clshade
