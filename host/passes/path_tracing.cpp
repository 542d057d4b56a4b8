#include "passes/path_tracing.hpp"

#include "passes/scene_packing.hpp"

namespace clshade {

namespace {

template <class T>
std::vector<float> flatten3(const std::vector<T>& vectors) {
    std::vector<float> out;
    out.reserve(vectors.size() * 3);
    for (const auto& v : vectors) out.insert(out.end(), {float(v.x), float(v.y), float(v.z)});
    return out;
}

BuildConfig trace_build_config(const FeatureSet& features, const PathTraceSettings& settings) {
    LightingSettings lighting;
    lighting.model = settings.model;
    lighting.normalization = Normalization::Physical;  // the rendering equation's BRDFs
    lighting.accuracy = settings.accuracy;
    BuildConfig config = lighting_build_config(features, lighting);
    return config;
}

}  // namespace

TraceScene prepare_trace_scene(const Scene& scene) { return {build_bvh(scene), build_emitters(scene)}; }

PathTracer::PathTracer(ComputeContext& compute, const Scene& scene, const TraceScene& trace, const Camera& camera,
                       const DeviceGBuffer& gbuffer, const PathTraceSettings& settings)
    : compute_(compute), gbuffer_(gbuffer), settings_(settings), features_(features_of(scene)) {
    PackedLights lights = pack_lights(scene.lights);
    params_.count = gbuffer.count;
    params_.seed = settings.seed;
    params_.max_bounces = settings.bounces;
    params_.rr_depth = settings.russian_roulette_depth;
    params_.directional_count = lights.directional;
    params_.point_count = lights.point;
    params_.spot_count = lights.spot;
    params_.emitter_count = static_cast<uint32_t>(trace.emitters.emitters.size());
    params_.env_r = settings.environment.r, params_.env_g = settings.environment.g;
    params_.env_b = settings.environment.b;
    params_.eye_x = camera.position.x, params_.eye_y = camera.position.y, params_.eye_z = camera.position.z;
    // Emission compiles in whenever a material emits (first hits show it) or emitters exist.
    features_.emission = features_.emission || params_.emitter_count > 0;

    materials_ = compute.upload(pack_materials(scene.materials));
    lights_ = compute.upload(lights.lights);
    emitters_ = compute.upload(trace.emitters.emitters);
    triangle_emitter_ = compute.upload(trace.emitters.triangle_emitter);
    nodes_ = compute.upload(trace.bvh.nodes);
    triangles_bvh_ = compute.upload(trace.bvh.triangles);
    normals_ = compute.upload(flatten3(scene.normals));
    std::vector<uint32_t> indices;
    indices.reserve(scene.triangles.size() * 3);
    for (const auto& t : scene.triangles) indices.insert(indices.end(), {t.x, t.y, t.z});
    triangles_ = compute.upload(indices);
    triangle_material_ = compute.upload(scene.triangle_material);

    const size_t bytes = size_t(std::max<uint32_t>(gbuffer.count, 1)) * sizeof(cl_float4);
    for (cl::Buffer* b : {&sum_, &sum_compensation_, &squares_, &squares_compensation_}) {
        *b = compute.allocate(bytes);
        with_cl_errors([&] { compute.queue().enqueueFillBuffer(*b, cl_float4{{0, 0, 0, 0}}, 0, bytes); });
    }
}

void PathTracer::build() {
    if (kernel_()) return;
    cl::Program program = compute_.program("kernels/path_trace.cl", trace_build_config(features_, settings_));
    with_cl_errors([&] {
        kernel_ = cl::Kernel(program, "path_trace");
        set_buffer_args(kernel_, 1, {&gbuffer_.pixel, &gbuffer_.px, &gbuffer_.py, &gbuffer_.pz, &gbuffer_.nx,
                                    &gbuffer_.ny, &gbuffer_.nz, &gbuffer_.gx, &gbuffer_.gy, &gbuffer_.gz,
                                    &gbuffer_.material, &materials_, &lights_, &emitters_, &triangle_emitter_, &nodes_,
                                    &triangles_bvh_, &normals_, &triangles_, &triangle_material_, &sum_,
                                    &sum_compensation_, &squares_, &squares_compensation_});
    });
}

void PathTracer::add_samples(uint32_t samples) {
    build();
    params_.sample_begin = samples_done_;
    params_.sample_count = samples;
    with_cl_errors([&] { kernel_.setArg(0, params_); });
    compute_.launch_1d(kernel_, gbuffer_.count);
    samples_done_ += samples;
}

void PathTracer::finish() {
    with_cl_errors([&] { compute_.queue().finish(); });
}

void PathTracer::read_sums(std::vector<cl_float4>& sum, std::vector<cl_float4>& squares) const {
    sum.resize(gbuffer_.count);
    squares.resize(gbuffer_.count);
    if (gbuffer_.count == 0) return;
    with_cl_errors([&] {
        compute_.queue().enqueueReadBuffer(sum_, CL_TRUE, 0, sum.size() * sizeof(cl_float4), sum.data());
        compute_.queue().enqueueReadBuffer(squares_, CL_TRUE, 0, squares.size() * sizeof(cl_float4), squares.data());
    });
}

// The pixel list lives on the device (the host's G-buffer may be gone by now).
std::vector<uint32_t> PathTracer::read_pixels() const {
    std::vector<uint32_t> pixel(gbuffer_.count);
    if (gbuffer_.count)
        with_cl_errors([&] {
            compute_.queue().enqueueReadBuffer(gbuffer_.pixel, CL_TRUE, 0, pixel.size() * 4, pixel.data());
        });
    return pixel;
}

Image PathTracer::mean(const float background[4]) const {
    std::vector<cl_float4> sum, squares;
    read_sums(sum, squares);
    const std::vector<uint32_t> pixel = read_pixels();
    Image image(gbuffer_.width, gbuffer_.height);
    for (size_t p = 0; p < image.rgba.size(); ++p) image.rgba[p] = background[p % 4];
    const double n = samples_done_ ? double(samples_done_) : 1.0;
    for (size_t i = 0; i < pixel.size(); ++i) {
        float* out = &image.rgba[size_t(pixel[i]) * 4];
        for (int c = 0; c < 3; ++c) out[c] = float(double(sum[i].s[c]) / n);
        out[3] = 1.0f;
    }
    return image;
}

Image PathTracer::sample_variance() const {
    std::vector<cl_float4> sum, squares;
    read_sums(sum, squares);
    const std::vector<uint32_t> pixel = read_pixels();
    Image image(gbuffer_.width, gbuffer_.height);
    const double n = samples_done_;
    for (size_t i = 0; i < pixel.size() && n > 1; ++i) {
        float* out = &image.rgba[size_t(pixel[i]) * 4];
        for (int c = 0; c < 3; ++c) {
            const double mean = sum[i].s[c] / n;
            out[c] = float(std::max(0.0, (squares[i].s[c] / n - mean * mean) * n / (n - 1)));
        }
    }
    return image;
}

}  // namespace clshade
