#include "passes/path_tracing.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <string>

#include "cl/shared_layout.hpp"
#include "common/error.hpp"
#include "common/parallel.hpp"
#include "passes/scene_packing.hpp"
#include "raster/gbuffer.hpp"

namespace clshade {

namespace {

template <class T>
std::vector<float> flatten3(const std::vector<T>& vectors) {
    std::vector<float> out;
    out.reserve(vectors.size() * 3);
    for (const auto& v : vectors) out.insert(out.end(), {float(v.x), float(v.y), float(v.z)});
    return out;
}

BuildConfig trace_build_config(const FeatureSet& features, const PathTraceSettings& settings,
                               bool orthographic) {
    LightingSettings lighting;
    lighting.model = settings.model;
    lighting.normalization = Normalization::Physical;  // the rendering equation's BRDFs
    lighting.accuracy = settings.accuracy;
    BuildConfig config = lighting_build_config(features, lighting);
    config.defines.emplace_back("CLS_SAMPLER", settings.sampler == SamplerKind::Sobol ? 1 : 0);
    config.defines.emplace_back("CLS_CAMERA_RAYS", settings.filter ? 1 : 0);
    config.defines.emplace_back("CLS_BVH_WIDE", settings.bvh == BvhLayout::Wide ? 1 : 0);
    config.defines.emplace_back("CLS_ORTHOGRAPHIC", orthographic ? 1 : 0);
    return config;
}

// The camera-ray fields of ClsTraceParams: the rasterizer's pixel rays (pixel_rays).
void set_camera_rays(ClsTraceParams& p, const Camera& camera, uint32_t width, uint32_t height) {
    const auto [corner, step_x, step_y, orthographic, forward] = pixel_rays(camera, width, height);
    p.width = width;
    p.corner_x = float(corner.x), p.corner_y = float(corner.y), p.corner_z = float(corner.z);
    p.step_x_x = float(step_x.x), p.step_x_y = float(step_x.y), p.step_x_z = float(step_x.z);
    p.step_y_x = float(step_y.x), p.step_y_y = float(step_y.y), p.step_y_z = float(step_y.z);
    p.znear = camera.znear;
    p.zfar = camera.zfar;
    p.forward_x = float(forward.x), p.forward_y = float(forward.y), p.forward_z = float(forward.z);
}

}  // namespace

PathTracer::PathTracer(ComputeContext& compute, const Scene& scene, const TraceScene& trace, const Camera& camera,
                       const DeviceGBuffer& gbuffer, const PathTraceSettings& settings)
    : compute_(compute), gbuffer_(gbuffer), settings_(settings), features_(features_of(scene)),
      orthographic_(camera.orthographic) {
    PackedLights lights = pack_lights(scene.lights);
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
    set_camera_rays(params_, camera, gbuffer.width, gbuffer.height);
    // Emission compiles in whenever a material emits (first hits show it) or emitters exist.
    features_.emission = features_.emission || params_.emitter_count > 0;

    statistics_.sum_scale = CLS_SUM_SCALE;
    statistics_.width = gbuffer.width;
    statistics_.height = gbuffer.height;
    if (settings.filter) {
        validate_filter(*settings.filter);
        std::vector<float> table = filter_inverse_cdf(*settings.filter);
        params_.filter_knots = static_cast<uint32_t>(table.size());
        buffers_.filter = compute.upload(table);
        statistics_.pixel.resize(size_t(gbuffer.width) * gbuffer.height);
        std::iota(statistics_.pixel.begin(), statistics_.pixel.end(), 0u);
        buffers_.pixel = compute.upload(statistics_.pixel);
    } else {
        buffers_.filter = compute.allocate(4);
        // The pixel list lives on the device (the host's G-buffer may be gone by now).
        statistics_.pixel.resize(gbuffer.count);
        if (gbuffer.count)
            with_cl_errors([&] {
                compute.queue().enqueueReadBuffer(gbuffer.pixel, CL_TRUE, 0, gbuffer.count * 4u,
                                                  statistics_.pixel.data());
            });
        buffers_.pixel = gbuffer.pixel;
    }
    const size_t slots = statistics_.pixel.size();
    statistics_.samples.assign(slots, 0);

    const PackedMaterials packed = pack_materials(scene);
    buffers_.materials = compute.upload(packed.materials);
    buffers_.lights = compute.upload(lights.lights);
    buffers_.emitters = compute.upload(trace.emitters.emitters);
    buffers_.triangle_emitter = compute.upload(trace.emitters.triangle_emitter);
    if (settings.bvh == BvhLayout::Wide) {
        buffers_.nodes = compute.upload(trace.wide.nodes);
        buffers_.triangles_bvh = compute.upload(trace.wide.blocks);
    } else {
        buffers_.nodes = compute.upload(trace.bvh.nodes);
        buffers_.triangles_bvh = compute.upload(trace.bvh.triangles);
    }
    buffers_.normals = compute.upload(flatten3(scene.normals));
    std::vector<uint32_t> indices;
    indices.reserve(scene.triangles.size() * 3);
    for (const auto& t : scene.triangles) indices.insert(indices.end(), {t.x, t.y, t.z});
    buffers_.triangles = compute.upload(indices);
    buffers_.triangle_material = compute.upload(scene.triangle_material);
    buffers_.textures = compute.upload(packed.textures);
    buffers_.texels = upload_texels(compute, packed.texels, features_.textures, settings.texels);
    buffers_.texcoords = compute.upload(packed.texcoords);
    buffers_.tangents = compute.upload(packed.tangents);
    buffers_.vertex_colours = compute.upload(packed.vertex_colours);
    // Normal textures need the vertex positions (which side of a triangle a vertex sees); the
    // BVH's triangles hold them otherwise.
    buffers_.positions = scene.tangents.empty() ? compute.allocate(3 * sizeof(cl_float))
                                                : compute.upload(flatten3(scene.positions));

    const size_t bytes = std::max<size_t>(slots, 1) * sizeof(cl_float4);
    for (cl::Buffer* b :
         {&buffers_.sum, &buffers_.sum_compensation, &buffers_.squares, &buffers_.squares_compensation}) {
        *b = compute.allocate(bytes);
        compute.fill(*b, cl_float4{{0, 0, 0, 0}}, bytes / sizeof(cl_float4));
    }
    buffers_.live = compute.allocate(std::max<size_t>(slots, 1) * sizeof(uint32_t));
    std::vector<uint32_t> every(slots);
    std::iota(every.begin(), every.end(), 0u);
    set_live(every);
}

void PathTracer::build() {
    if (kernel_() || wavefront_) return;
    BuildConfig config = trace_build_config(features_, settings_, orthographic_);
    config.defines.emplace_back("CLS_TEXELS_IN_IMAGE", buffers_.texels.in_image);
    if (settings_.kernel == PathKernel::Wavefront) {
        cl::Program program = compute_.program("kernels/path_wavefront.cl", config);
        // Shadow rays per vertex: one per punctual light, one emitter sample.
        const uint32_t shadow_rays = params_.directional_count + params_.point_count + params_.spot_count +
                                     (params_.emitter_count > 0 ? 1u : 0u);
        wavefront_ = std::make_unique<WavefrontPaths>(compute_, program, buffers_, gbuffer_,
                                                      settings_.filter.has_value(), shadow_rays,
                                                      statistics_.pixel.size(), settings_.wave_paths);
        return;
    }
    cl::Program program = compute_.program("kernels/path_trace.cl", config);
    with_cl_errors([&] {
        kernel_ = cl::Kernel(program, "path_trace");
        set_buffer_args(kernel_, 1,
                        {&buffers_.live,
                         &buffers_.pixel,
                         &gbuffer_.px,
                         &gbuffer_.py,
                         &gbuffer_.pz,
                         &gbuffer_.nx,
                         &gbuffer_.ny,
                         &gbuffer_.nz,
                         &gbuffer_.gx,
                         &gbuffer_.gy,
                         &gbuffer_.gz,
                         &gbuffer_.material,
                         &buffers_.filter,
                         &buffers_.materials,
                         &buffers_.lights,
                         &buffers_.emitters,
                         &buffers_.triangle_emitter,
                         &buffers_.nodes,
                         &buffers_.triangles_bvh,
                         &buffers_.normals,
                         &buffers_.triangles,
                         &buffers_.triangle_material,
                         &gbuffer_.triangle,
                         &gbuffer_.b1,
                         &gbuffer_.b2,
                         &buffers_.texcoords,
                         &buffers_.textures,
                         &buffers_.texels.source,
                         &buffers_.positions,
                         &buffers_.tangents,
                         &buffers_.vertex_colours,
                         &buffers_.sum,
                         &buffers_.sum_compensation,
                         &buffers_.squares,
                         &buffers_.squares_compensation});
    });
}

void PathTracer::set_live(const std::vector<uint32_t>& slots) {
    live_slots_ = slots;
    live_count_ = slots.size();
    if (!slots.empty())
        with_cl_errors([&] {
            compute_.queue().enqueueWriteBuffer(buffers_.live, CL_TRUE, 0, slots.size() * sizeof(uint32_t),
                                                slots.data());
        });
}

void PathTracer::warm_up() {
    build();
    ClsTraceParams none = params_;
    none.count = 0;
    none.sample_count = 0;
    if (wavefront_) {
        wavefront_->warm_up(none);
    } else {
        with_cl_errors([&] { kernel_.setArg(0, none); });
        compute_.launch_1d(kernel_, 1);
    }
    finish();
}

void PathTracer::add_samples(uint32_t samples) {
    build();
    if (live_count_ == 0 || samples == 0) return;
    if (samples > CLS_MAX_SAMPLES - samples_done_)
        throw InputError("at most " + std::to_string(CLS_MAX_SAMPLES) +
                         " samples per pixel (the per-pixel sums are sized for that many)");
    params_.count = static_cast<uint32_t>(live_count_);
    if (samples > CLS_MAX_SAMPLES - next_sample_)
        throw InputError("sample indices past " + std::to_string(CLS_MAX_SAMPLES) + " (the most a frame has)");
    params_.sample_begin = next_sample_;
    params_.sample_count = samples;
    if (wavefront_) {
        wavefront_->add_samples(params_);
    } else {
        with_cl_errors([&] { kernel_.setArg(0, params_); });
        compute_.launch_1d(kernel_, live_count_);
    }
    // Every live pixel has had the same samples so far: those stopped earlier stay behind.
    for (uint32_t slot : live_slots_) statistics_.samples[slot] += samples;
    sums_current_ = false;
    samples_done_ += samples;
    next_sample_ += samples;
}

void PathTracer::start_at_sample(uint32_t first) {
    if (samples_done_ > 0) throw std::logic_error("start_at_sample after samples were added");
    next_sample_ = first;
}

void PathTracer::finish() {
    with_cl_errors([&] { compute_.queue().finish(); });
}

const PixelStatistics& PathTracer::statistics() {
    if (sums_current_) return statistics_;
    const size_t slots = statistics_.size();
    statistics_.sum.resize(slots);
    statistics_.squares.resize(slots);
    statistics_.sum_compensation.resize(slots);
    statistics_.squares_compensation.resize(slots);
    const size_t bytes = slots * sizeof(cl_float4);
    // Through the mapped buffers on the host threads (ComputeContext::download), after the
    // passes enqueued before (the queue is in order).
    if (slots) {
        compute_.download(buffers_.sum, statistics_.sum.data(), bytes);
        compute_.download(buffers_.sum_compensation, statistics_.sum_compensation.data(), bytes);
        compute_.download(buffers_.squares, statistics_.squares.data(), bytes);
        compute_.download(buffers_.squares_compensation, statistics_.squares_compensation.data(), bytes);
    }
    sums_current_ = true;
    return statistics_;
}

Image PathTracer::mean(const float background[4]) {
    const PixelStatistics& s = statistics();
    Image image(s.width, s.height, Image::Uninitialised{});  // every value written below
    // On every hardware thread, in blocks: the background, then each sampled slot's mean over
    // it (slots have pixels of their own, so no two blocks write the same pixel).
    constexpr size_t kBlock = 16384;
    const size_t pixels = size_t(s.width) * s.height;
    parallel_for((pixels + kBlock - 1) / kBlock, thread_count(0), [&](size_t block) {
        const size_t end = std::min(pixels, (block + 1) * kBlock);
        for (size_t p = block * kBlock; p < end; ++p)
            std::memcpy(&image.rgba[p * 4], background, 4 * sizeof(float));
    });
    parallel_for((s.size() + kBlock - 1) / kBlock, thread_count(0), [&](size_t block) {
        const size_t end = std::min(s.size(), (block + 1) * kBlock);
        for (size_t i = block * kBlock; i < end; ++i) {
            if (s.samples[i] == 0) continue;
            float* out = &image.rgba[size_t(s.pixel[i]) * 4];
            for (int c = 0; c < 4; ++c) out[c] = float(s.mean(i, c));
        }
    });
    return image;
}

Image PathTracer::sample_variance() {
    const PixelStatistics& s = statistics();
    Image image(s.width, s.height);
    for (size_t i = 0; i < s.size(); ++i) {
        float* out = &image.rgba[size_t(s.pixel[i]) * 4];
        for (int c = 0; c < 3; ++c) out[c] = float(s.variance(i, c));
    }
    return image;
}

Image PathTracer::sample_counts() {
    Image image(statistics_.width, statistics_.height);
    for (size_t i = 0; i < statistics_.size(); ++i)
        for (int c = 0; c < 4; ++c) image.rgba[size_t(statistics_.pixel[i]) * 4 + c] = float(statistics_.samples[i]);
    return image;
}

}  // namespace clshade
