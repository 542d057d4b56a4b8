#include "bvh/ray_tracer.hpp"

#include <limits>

#include "cl/cl_error.hpp"

namespace clshade {

namespace {

constexpr const char* kSource = "kernels/trace_rays.cl";

}  // namespace

RayTracer::RayTracer(ComputeContext& compute, const Bvh& bvh, const BuildConfig& config, BvhLayout layout,
                     RayGrouping grouping)
    : compute_(compute), grouping_(grouping) {
    if (grouping == RayGrouping::Packets && layout != BvhLayout::Wide)
        throw InputError("ray packets need the wide BVH (BvhLayout::Wide)");
    if (layout == BvhLayout::Wide) {
        const WideBvh wide = collapse_bvh(bvh);
        nodes_ = compute.upload(wide.nodes);
        triangles_ = compute.upload(wide.blocks);
    } else {
        nodes_ = compute.upload(bvh.nodes);
        triangles_ = compute.upload(bvh.triangles);
    }
    BuildConfig with_layout = config;
    with_layout.defines.emplace_back("CLS_BVH_WIDE", layout == BvhLayout::Wide ? 1 : 0);
    cl::Program program = compute.program(kSource, with_layout);
    with_cl_errors([&] {
        const bool packets = grouping == RayGrouping::Packets;
        closest_ = cl::Kernel(program, packets ? "trace_closest_packets" : "trace_closest_rays");
        any_ = cl::Kernel(program, packets ? "trace_any_packets" : "trace_any_rays");
        stack_size_ = cl::Kernel(program, "bvh_stack_size");
    });
}

DeviceRays RayTracer::upload(const std::vector<Ray>& rays) {
    if (rays.size() > std::numeric_limits<uint32_t>::max()) throw InputError("more than 2^32 - 1 rays in one batch");
    std::vector<cl_float4> origin_tmax(rays.size()), direction(rays.size());
    for (size_t i = 0; i < rays.size(); ++i) {
        const Ray& r = rays[i];
        origin_tmax[i] = {{r.origin.x, r.origin.y, r.origin.z, r.tmax}};
        direction[i] = {{r.direction.x, r.direction.y, r.direction.z, 0.0f}};
    }
    DeviceRays d;
    d.count = static_cast<uint32_t>(rays.size());
    d.origin_tmax = compute_.upload(origin_tmax);
    d.direction = compute_.upload(direction);
    return d;
}

void RayTracer::ensure_outputs(uint32_t count) {
    if (count <= output_capacity_ && output_capacity_ > 0) return;
    output_capacity_ = std::max(count, 1u);
    hits_ = compute_.allocate(size_t(output_capacity_) * sizeof(cl_float4), CL_MEM_WRITE_ONLY);
    hit_triangles_ = compute_.allocate(size_t(output_capacity_) * sizeof(cl_uint), CL_MEM_WRITE_ONLY);
    occluded_ = compute_.allocate(size_t(output_capacity_), CL_MEM_WRITE_ONLY);
}

size_t RayTracer::work_items(uint32_t rays) const {
    constexpr size_t kPacketRays = CLS_PACKET_RAYS;
    return grouping_ == RayGrouping::Packets ? (size_t(rays) + kPacketRays - 1) / kPacketRays : rays;
}

void RayTracer::launch_closest(const DeviceRays& rays) {
    ensure_outputs(rays.count);
    with_cl_errors([&] {
        closest_.setArg(0, cl_uint(rays.count));
        closest_.setArg(1, rays.origin_tmax);
        closest_.setArg(2, rays.direction);
        closest_.setArg(3, nodes_);
        closest_.setArg(4, triangles_);
        closest_.setArg(5, hits_);
        closest_.setArg(6, hit_triangles_);
    });
    compute_.launch_1d(closest_, work_items(rays.count));
}

void RayTracer::launch_any(const DeviceRays& rays) {
    ensure_outputs(rays.count);
    with_cl_errors([&] {
        any_.setArg(0, cl_uint(rays.count));
        any_.setArg(1, rays.origin_tmax);
        any_.setArg(2, rays.direction);
        any_.setArg(3, nodes_);
        any_.setArg(4, triangles_);
        any_.setArg(5, occluded_);
    });
    compute_.launch_1d(any_, work_items(rays.count));
}

std::vector<RayHit> RayTracer::read_closest(const DeviceRays& rays) {
    std::vector<cl_float4> hits(rays.count);
    std::vector<cl_uint> triangles(rays.count);
    with_cl_errors([&] {
        if (rays.count == 0) return;
        compute_.queue().enqueueReadBuffer(hits_, CL_FALSE, 0, hits.size() * sizeof(cl_float4), hits.data());
        compute_.queue().enqueueReadBuffer(hit_triangles_, CL_TRUE, 0, triangles.size() * sizeof(cl_uint),
                                           triangles.data());
    });
    std::vector<RayHit> out(rays.count);
    for (size_t i = 0; i < out.size(); ++i) {
        out[i].triangle = triangles[i];
        if (out[i].hit()) {
            out[i].t = hits[i].s[0];
            out[i].b1 = hits[i].s[1];
            out[i].b2 = hits[i].s[2];
        }
    }
    return out;
}

std::vector<uint8_t> RayTracer::read_any(const DeviceRays& rays) {
    std::vector<uint8_t> out(rays.count);
    with_cl_errors([&] {
        if (rays.count > 0) compute_.queue().enqueueReadBuffer(occluded_, CL_TRUE, 0, out.size(), out.data());
    });
    return out;
}

std::vector<RayHit> RayTracer::closest(const std::vector<Ray>& rays) {
    const DeviceRays d = upload(rays);
    launch_closest(d);
    return read_closest(d);
}

std::vector<uint8_t> RayTracer::any(const std::vector<Ray>& rays) {
    const DeviceRays d = upload(rays);
    launch_any(d);
    return read_any(d);
}

uint32_t RayTracer::device_stack_size() {
    cl::Buffer out = compute_.allocate(sizeof(cl_uint), CL_MEM_WRITE_ONLY);
    cl_uint value = 0;
    with_cl_errors([&] {
        stack_size_.setArg(0, out);
        compute_.launch_1d(stack_size_, 1);
        compute_.queue().enqueueReadBuffer(out, CL_TRUE, 0, sizeof(cl_uint), &value);
    });
    return value;
}

}  // namespace clshade
