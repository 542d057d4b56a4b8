#include "bench/ray_bench_embree.hpp"

#include <chrono>

#if __has_include(<embree3/rtcore.h>) && __has_include(<dlfcn.h>)
#define CLSHADE_HAVE_EMBREE_HEADERS 1
#include <dlfcn.h>
#include <embree3/rtcore.h>
#endif

namespace clshade {

#ifdef CLSHADE_HAVE_EMBREE_HEADERS

// The entry points used, resolved by name; the types come from the header.
struct EmbreeTracer::Api {
    void* library = nullptr;
    decltype(&rtcNewDevice) new_device = nullptr;
    decltype(&rtcReleaseDevice) release_device = nullptr;
    decltype(&rtcGetDeviceProperty) device_property = nullptr;
    decltype(&rtcNewScene) new_scene = nullptr;
    decltype(&rtcReleaseScene) release_scene = nullptr;
    decltype(&rtcNewGeometry) new_geometry = nullptr;
    decltype(&rtcReleaseGeometry) release_geometry = nullptr;
    decltype(&rtcSetNewGeometryBuffer) new_buffer = nullptr;
    decltype(&rtcCommitGeometry) commit_geometry = nullptr;
    decltype(&rtcAttachGeometry) attach_geometry = nullptr;
    decltype(&rtcCommitScene) commit_scene = nullptr;
    decltype(&rtcIntersect1) intersect1 = nullptr;
    decltype(&rtcOccluded1) occluded1 = nullptr;

    template <class F>
    bool load(F& f, const char* name) {
        void* p = dlsym(library, name);
        if (!p) return false;
        f = reinterpret_cast<F>(p);
        return true;
    }
    // No dlclose: Embree's worker threads (TBB) outlive rtcReleaseDevice, and unmapping
    // their code under them crashes the process. The library stays loaded until exit.
};

std::unique_ptr<EmbreeTracer> EmbreeTracer::open(const Scene& scene, std::string& why_not) {
    auto api = std::make_unique<Api>();
    api->library = dlopen("libembree3.so.3", RTLD_NOW | RTLD_LOCAL);
    if (!api->library) {
        why_not = "Embree skipped: libembree3.so.3 not found (apt-get install libembree-dev)";
        return nullptr;
    }
    bool ok = api->load(api->new_device, "rtcNewDevice") && api->load(api->release_device, "rtcReleaseDevice") &&
              api->load(api->device_property, "rtcGetDeviceProperty") && api->load(api->new_scene, "rtcNewScene") &&
              api->load(api->release_scene, "rtcReleaseScene") && api->load(api->new_geometry, "rtcNewGeometry") &&
              api->load(api->release_geometry, "rtcReleaseGeometry") &&
              api->load(api->new_buffer, "rtcSetNewGeometryBuffer") &&
              api->load(api->commit_geometry, "rtcCommitGeometry") &&
              api->load(api->attach_geometry, "rtcAttachGeometry") && api->load(api->commit_scene, "rtcCommitScene") &&
              api->load(api->intersect1, "rtcIntersect1") && api->load(api->occluded1, "rtcOccluded1");
    if (!ok) {
        why_not = "Embree skipped: libembree3.so.3 lacks an entry point";
        return nullptr;
    }
    std::unique_ptr<EmbreeTracer> t(new EmbreeTracer);
    RTCDevice device = api->new_device(nullptr);
    if (!device) {
        why_not = "Embree skipped: rtcNewDevice failed";
        return nullptr;
    }
    t->device_ = device;
    t->version_ = "Embree " + std::to_string(api->device_property(device, RTC_DEVICE_PROPERTY_VERSION_MAJOR)) + "." +
                  std::to_string(api->device_property(device, RTC_DEVICE_PROPERTY_VERSION_MINOR)) + "." +
                  std::to_string(api->device_property(device, RTC_DEVICE_PROPERTY_VERSION_PATCH));
    const auto start = std::chrono::steady_clock::now();
    RTCScene rs = api->new_scene(device);
    t->scene_ = rs;
    RTCGeometry g = api->new_geometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(api->new_buffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                  scene.positions.size()));
    auto* idx = static_cast<unsigned*>(api->new_buffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                       3 * sizeof(unsigned), scene.triangles.size()));
    if (!v || !idx) {
        why_not = "Embree skipped: buffer allocation failed";
        api->release_geometry(g);
        t->api_ = std::move(api);
        return nullptr;
    }
    for (size_t i = 0; i < scene.positions.size(); ++i)
        for (int k = 0; k < 3; ++k) v[3 * i + size_t(k)] = scene.positions[i][k];
    for (size_t i = 0; i < scene.triangles.size(); ++i)
        for (int k = 0; k < 3; ++k) idx[3 * i + size_t(k)] = scene.triangles[i][k];
    api->commit_geometry(g);
    api->attach_geometry(rs, g);
    api->release_geometry(g);
    api->commit_scene(rs);
    t->build_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    t->api_ = std::move(api);
    return t;
}

EmbreeTracer::~EmbreeTracer() {
    if (api_) {
        if (scene_) api_->release_scene(static_cast<RTCScene>(scene_));
        if (device_) api_->release_device(static_cast<RTCDevice>(device_));
    }
}

namespace {

RTCRay embree_ray(const Ray& r) {
    RTCRay e{};
    e.org_x = r.origin.x, e.org_y = r.origin.y, e.org_z = r.origin.z;
    e.dir_x = r.direction.x, e.dir_y = r.direction.y, e.dir_z = r.direction.z;
    e.tnear = 0.0f;
    e.tfar = r.tmax;
    e.mask = 0xffffffffu;
    return e;
}

}  // namespace

void EmbreeTracer::closest(const std::vector<Ray>& rays, size_t begin, size_t end, std::vector<RayHit>& hits) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    for (size_t i = begin; i < end; ++i) {
        RTCRayHit rh{};
        rh.ray = embree_ray(rays[i]);
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        api_->intersect1(static_cast<RTCScene>(scene_), &context, &rh);
        RayHit& h = hits[i];
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
            h = RayHit{};
            continue;
        }
        h.t = rh.ray.tfar;
        h.triangle = rh.hit.primID;
        h.b1 = rh.hit.u;  // Embree: p = (1 - u - v) v0 + u v1 + v v2
        h.b2 = rh.hit.v;
    }
}

void EmbreeTracer::any(const std::vector<Ray>& rays, size_t begin, size_t end, std::vector<uint8_t>& occluded) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    for (size_t i = begin; i < end; ++i) {
        RTCRay r = embree_ray(rays[i]);
        api_->occluded1(static_cast<RTCScene>(scene_), &context, &r);
        occluded[i] = r.tfar < 0.0f;  // Embree marks an occluded ray with tfar = -inf
    }
}

#else  // no Embree headers at build time

struct EmbreeTracer::Api {};

std::unique_ptr<EmbreeTracer> EmbreeTracer::open(const Scene&, std::string& why_not) {
    why_not = "Embree skipped: built without <embree3/rtcore.h> (apt-get install libembree-dev)";
    return nullptr;
}
EmbreeTracer::~EmbreeTracer() = default;
void EmbreeTracer::closest(const std::vector<Ray>&, size_t, size_t, std::vector<RayHit>&) const {}
void EmbreeTracer::any(const std::vector<Ray>&, size_t, size_t, std::vector<uint8_t>&) const {}

#endif

}  // namespace clshade
