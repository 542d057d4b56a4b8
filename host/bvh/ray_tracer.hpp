// Runs kernels/trace_rays.cl: closest-hit and any-hit queries for arrays of rays on one
// device, over a BVH uploaded once.
#pragma once

#include <cstdint>
#include <vector>

#include "bvh/bvh.hpp"
#include "bvh/ray.hpp"
#include "bvh/wide_bvh.hpp"
#include "cl/compute_context.hpp"

namespace clshade {

// Rays in the layout the kernels read: (origin, tmax) and (direction, 0) as float4s.
struct DeviceRays {
    uint32_t count = 0;
    cl::Buffer origin_tmax, direction;
};

// How the kernels take the rays of a batch.
enum class RayGrouping {
    Single,   // one ray a work-item
    Packets,  // 8 consecutive rays a work-item, traced as a packet where they share an origin and
              // direction signs (kernels/bvh_traverse_packet.h; the wide BVH only): for coherent
              // rays, a camera's in pixel order
};

class RayTracer {
public:
    // Uploads `bvh` (collapsed to 8 wide first for BvhLayout::Wide) and builds the kernels.
    // Throws KernelBuildError, or InputError (too large for the device; packets over the
    // binary BVH).
    RayTracer(ComputeContext& compute, const Bvh& bvh, const BuildConfig& config = {},
              BvhLayout layout = BvhLayout::Wide, RayGrouping grouping = RayGrouping::Single);

    std::vector<RayHit> closest(const std::vector<Ray>& rays);
    std::vector<uint8_t> any(const std::vector<Ray>& rays);  // 1: something within (0, tmax)

    // For timing the kernels alone: rays uploaded once, launched many times, read back once.
    DeviceRays upload(const std::vector<Ray>& rays);
    void launch_closest(const DeviceRays& rays);  // enqueues; results stay on the device
    void launch_any(const DeviceRays& rays);
    std::vector<RayHit> read_closest(const DeviceRays& rays);
    std::vector<uint8_t> read_any(const DeviceRays& rays);

    // CLS_BVH_STACK_SIZE as the device compiled it.
    uint32_t device_stack_size();

private:
    void ensure_outputs(uint32_t count);
    size_t work_items(uint32_t rays) const;  // one a ray, or one a packet

    ComputeContext& compute_;
    RayGrouping grouping_;
    cl::Buffer nodes_, triangles_;
    cl::Kernel closest_, any_, stack_size_;
    uint32_t output_capacity_ = 0;
    cl::Buffer hits_, hit_triangles_, occluded_;
};

}  // namespace clshade
