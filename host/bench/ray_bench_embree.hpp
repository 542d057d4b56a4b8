// Embree 3 as the ray benchmark's production baseline, loaded at run time with dlopen so that
// clshade builds and runs without it: compiled only where <embree3/rtcore.h> exists
// (Debian libembree-dev), used only where libembree3.so.3 loads.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "bvh/ray.hpp"
#include "scene/scene.hpp"

namespace clshade {

class EmbreeTracer {
public:
    // The scene committed to Embree (default build quality, not RTC_SCENE_FLAG_ROBUST: its
    // fast mode, as a renderer would use it), or null with `why_not` set.
    static std::unique_ptr<EmbreeTracer> open(const Scene& scene, std::string& why_not);
    ~EmbreeTracer();

    // rtcIntersect1 / rtcOccluded1 for rays[begin, end) (thread-safe: one call per thread).
    void closest(const std::vector<Ray>& rays, size_t begin, size_t end, std::vector<RayHit>& hits) const;
    void any(const std::vector<Ray>& rays, size_t begin, size_t end, std::vector<uint8_t>& occluded) const;

    double build_ms() const { return build_ms_; }
    const std::string& version() const { return version_; }

    struct Api;

private:
    EmbreeTracer() = default;
    std::unique_ptr<Api> api_;
    void* device_ = nullptr;
    void* scene_ = nullptr;
    double build_ms_ = 0;
    std::string version_;
};

}  // namespace clshade
