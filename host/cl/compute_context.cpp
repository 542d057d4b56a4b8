#include "cl/compute_context.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <utility>

#include "cl/kernel_sources.hpp"
#include "common/error.hpp"
#include "common/parallel.hpp"

namespace clshade {

namespace {

// The local size every 1-D launch uses, when the device and kernel allow it. Fixed so that
// PoCL compiles one work-group function per kernel (each new local size costs ~0.2 s).
constexpr size_t preferred_local_size = 64;

std::string megabytes(uint64_t bytes) { return std::to_string(bytes >> 20) + " MiB"; }

}  // namespace

ComputeContext::ComputeContext(const cl::Device& device)
    : ComputeContext(device, ProgramBinaryCache::from_environment()) {}

ComputeContext::ComputeContext(const cl::Device& device, ProgramBinaryCache cache)
    : device_(device), info_(describe(device)), cache_(std::move(cache)) {
    with_cl_errors([&] {
        context_ = cl::Context(device_);
        queue_ = cl::CommandQueue(context_, device_);
        const cl::Platform platform(device_.getInfo<CL_DEVICE_PLATFORM>());
        // Everything besides options and source that decides a binary.
        cache_identity_ = "clshade program cache 1\ndevice: " + info_.name + "\ndevice version: " + info_.version +
                          "\ndriver: " + device_.getInfo<CL_DRIVER_VERSION>() +
                          "\nplatform: " + platform.getInfo<CL_PLATFORM_NAME>() + " " +
                          platform.getInfo<CL_PLATFORM_VERSION>() + "\n";
    });
}

cl::Program ComputeContext::program_from_binary_cache(const std::string& key, const std::string& options) {
    const std::optional<std::vector<unsigned char>> binary = cache_.load(key);
    if (!binary) return {};
    try {
        cl::Program program(context_, std::vector<cl::Device>{device_}, cl::Program::Binaries{*binary});
        program.build(std::vector<cl::Device>{device_}, options.c_str());
        ++build_counts_.from_binary_cache;
        return program;
    } catch (const cl::Error&) {
        return {};  // a binary the driver no longer accepts: build from source and replace it
    }
}

void ComputeContext::store_in_binary_cache(const std::string& key, const cl::Program& program) {
    try {
        const auto binaries = program.getInfo<CL_PROGRAM_BINARIES>();
        if (binaries.size() == 1) cache_.store(key, binaries[0]);
    } catch (const cl::Error&) {
        // a driver without binaries: nothing to keep
    }
}

cl::Program ComputeContext::program(std::string_view name, const BuildConfig& config) {
    // An embedded file's text is fixed for the life of the process, so its name and the options
    // say which program it is: found by them, a program already built costs neither assembling
    // its source again nor comparing it as a key (together about 0.5 ms, paid on every pass).
    std::string key = std::string(name) + '\n' + build_options(config);
    if (auto found = embedded_programs_.find(key); found != embedded_programs_.end()) return found->second;
    cl::Program program = program_from_text(std::string(name), assemble_kernel_source(name), config);
    embedded_programs_.emplace(std::move(key), program);
    return program;
}

cl::Program ComputeContext::program_from_text(const std::string& name, const std::string& text,
                                              const BuildConfig& config) {
    const std::string options = build_options(config);
    const std::string key = options + '\n' + text;
    if (auto found = programs_.find(key); found != programs_.end()) return found->second;

    const std::string cache_key = cache_identity_ + "options: " + options + "\n" + text;
    if (cache_.enabled()) {
        if (cl::Program cached = program_from_binary_cache(cache_key, options); cached()) {
            programs_.emplace(key, cached);
            return cached;
        }
    }
    cl::Program program = with_cl_errors([&] { return cl::Program(context_, text); });
    try {
        program.build(std::vector<cl::Device>{device_}, options.c_str());
    } catch (const cl::Error& e) {
        std::string log;
        try {
            log = program.getBuildInfo<CL_PROGRAM_BUILD_LOG>(device_);
        } catch (const cl::Error&) {
            log = "(the driver returned no build log)";
        }
        if (e.err() == CL_BUILD_PROGRAM_FAILURE || e.err() == CL_INVALID_BUILD_OPTIONS)
            throw KernelBuildError(name, info_.name, options, log);
        throw ClError(e.what(), e.err());
    }
    ++build_counts_.from_source;
    if (cache_.enabled()) store_in_binary_cache(cache_key, program);
    programs_.emplace(key, program);
    return program;
}

cl::Buffer ComputeContext::upload_bytes(const void* data, size_t bytes, cl_mem_flags flags) {
    if (bytes > info_.max_allocation) {
        throw InputError("a buffer of " + megabytes(bytes) + " exceeds the " + megabytes(info_.max_allocation) +
                         " that " + info_.name + " can allocate at once; use a smaller image");
    }
    // OpenCL has no empty buffers; an empty input gets a one-word buffer nobody reads.
    const size_t size = std::max<size_t>(bytes, 4);
    return with_cl_errors([&] {
        if (data && bytes > 0)
            return cl::Buffer(context_, flags | CL_MEM_COPY_HOST_PTR, size, const_cast<void*>(data));
        return cl::Buffer(context_, flags, size);
    });
}

namespace {

// `buffer` mapped into host memory (blocking) until unmapped, or until destroyed: then any error
// is dropped, since it only happens while another error is on its way out.
class Mapping {
public:
    Mapping(cl::CommandQueue& queue, const cl::Buffer& buffer, cl_map_flags flags, size_t bytes)
        : queue_(queue),
          buffer_(buffer),
          pointer_(with_cl_errors([&] { return queue.enqueueMapBuffer(buffer, CL_TRUE, flags, 0, bytes); })) {
    }
    Mapping(const Mapping&) = delete;
    Mapping& operator=(const Mapping&) = delete;
    ~Mapping() {
        try {
            unmap();
        } catch (...) {
        }
    }
    uint8_t* bytes() const { return static_cast<uint8_t*>(pointer_); }
    void unmap() {
        if (pointer_)
            with_cl_errors([&] { queue_.enqueueUnmapMemObject(buffer_, std::exchange(pointer_, nullptr)); });
    }

private:
    cl::CommandQueue& queue_;
    cl::Buffer buffer_;
    void* pointer_;
};

}  // namespace

std::vector<cl::Buffer> ComputeContext::upload_padded_all(const std::vector<HostArray>& arrays,
                                                          size_t multiple, unsigned threads) {
    std::vector<cl::Buffer> buffers;
    std::vector<size_t> padded;
    std::vector<std::unique_ptr<Mapping>> maps;
    for (const HostArray& a : arrays) {
        padded.push_back((a.count + multiple - 1) / multiple * multiple);
        buffers.push_back(upload_bytes(nullptr, padded.back() * a.element_size, CL_MEM_READ_ONLY));
        maps.push_back(a.count == 0
                           ? nullptr
                           : std::make_unique<Mapping>(queue_, buffers.back(), CL_MAP_WRITE_INVALIDATE_REGION,
                                                       padded.back() * a.element_size));
    }
    parallel_for(arrays.size(), thread_count(threads), [&](size_t i) {
        const HostArray& a = arrays[i];
        if (a.count == 0) return;
        uint8_t* out = maps[i]->bytes();
        std::memcpy(out, a.data, a.count * a.element_size);
        const auto* last = static_cast<const uint8_t*>(a.data) + (a.count - 1) * a.element_size;
        for (size_t k = a.count; k < padded[i]; ++k)
            std::memcpy(out + k * a.element_size, last, a.element_size);
    });
    for (auto& map : maps)
        if (map) map->unmap();
    with_cl_errors([&] { queue_.finish(); });
    return buffers;
}

void ComputeContext::download(const cl::Buffer& buffer, void* out, size_t bytes, unsigned threads) {
    if (bytes == 0) return;
    Mapping map(queue_, buffer, CL_MAP_READ, bytes);
    constexpr size_t kBlockBytes = size_t(1) << 20;
    parallel_for((bytes + kBlockBytes - 1) / kBlockBytes, thread_count(threads), [&](size_t block) {
        const size_t at = block * kBlockBytes;
        std::memcpy(static_cast<uint8_t*>(out) + at, map.bytes() + at, std::min(kBlockBytes, bytes - at));
    });
    map.unmap();
    with_cl_errors([&] { queue_.finish(); });
}

void ComputeContext::fill(const cl::Buffer& buffer, const cl_float4& value, size_t count, unsigned threads) {
    if (count == 0) return;
    const size_t bytes = count * sizeof(cl_float4);
    if (info_.type != "CPU") {
        with_cl_errors([&] {
            queue_.enqueueFillBuffer(buffer, value, 0, bytes);
            queue_.finish();
        });
        return;
    }
    Mapping map(queue_, buffer, CL_MAP_WRITE_INVALIDATE_REGION, bytes);
    constexpr size_t kBlockValues = (size_t(1) << 20) / sizeof(cl_float4);
    uint8_t* const out = map.bytes();  // as aligned as the device says, which may be less than a float4's
    parallel_for((count + kBlockValues - 1) / kBlockValues, thread_count(threads), [&](size_t block) {
        const size_t end = std::min(count, (block + 1) * kBlockValues);
        for (size_t i = block * kBlockValues; i < end; ++i)
            std::memcpy(out + i * sizeof(value), &value, sizeof(value));
    });
    map.unmap();
    with_cl_errors([&] { queue_.finish(); });
}

void ComputeContext::launch_1d(cl::Kernel& kernel, size_t count) { launch_1d(kernel, count, 0); }

void ComputeContext::launch_1d(cl::Kernel& kernel, size_t count, size_t first) {
    if (count == 0) return;
    with_cl_errors([&] {
        size_t local = std::min({preferred_local_size, info_.max_work_group_size,
                                 kernel.getWorkGroupInfo<CL_KERNEL_WORK_GROUP_SIZE>(device_)});
        local = std::max<size_t>(local, 1);
        size_t global = (count + local - 1) / local * local;
        queue_.enqueueNDRangeKernel(kernel, first ? cl::NDRange(first) : cl::NullRange, cl::NDRange(global),
                                    cl::NDRange(local));
    });
}

int set_buffer_args(cl::Kernel& kernel, int first, std::initializer_list<const cl::Memory*> buffers) {
    with_cl_errors([&] {
        for (const cl::Memory* b : buffers) kernel.setArg(first++, *b);
    });
    return first;
}

}  // namespace clshade
