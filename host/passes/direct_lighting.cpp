#include "passes/direct_lighting.hpp"

#include <algorithm>

#include "common/error.hpp"
#include "passes/scene_packing.hpp"

namespace clshade {

namespace {

ClsShadeParams shade_params(const DeviceScene& scene, const DeviceGBuffer& g, uint32_t count) {
    ClsShadeParams p{};
    p.count = count;
    p.directional_count = scene.directional;
    p.point_count = scene.point;
    p.spot_count = scene.spot;
    p.eye_x = scene.eye.x, p.eye_y = scene.eye.y, p.eye_z = scene.eye.z;
    p.ambient_r = scene.ambient.r, p.ambient_g = scene.ambient.g, p.ambient_b = scene.ambient.b;
    p.to_viewer_x = scene.to_viewer.x, p.to_viewer_y = scene.to_viewer.y, p.to_viewer_z = scene.to_viewer.z;
    const glm::vec3 step_x(g.rays.step_x), step_y(g.rays.step_y), forward(g.rays.forward);
    p.step_x_x = step_x.x, p.step_x_y = step_x.y, p.step_x_z = step_x.z;
    p.step_y_x = step_y.x, p.step_y_y = step_y.y, p.step_y_z = step_y.z;
    p.forward_x = forward.x, p.forward_y = forward.y, p.forward_z = forward.z;
    return p;
}

template <class T>
std::vector<float> flatten(const std::vector<T>& vectors) {
    std::vector<float> out;
    out.reserve(vectors.size() * T::length());
    for (const auto& v : vectors)
        for (int k = 0; k < T::length(); ++k) out.push_back(float(v[k]));
    return out;
}

// Binds kernels/direct_lighting.cl's CLS_TEXTURE_ARGS from index `first`: the G-buffer's
// triangle and barycentrics and the scene's textures. Returns the next index.
int set_texture_args(cl::Kernel& kernel, int first, const DeviceGBuffer& g, const DeviceScene& scene) {
    return set_buffer_args(kernel, first,
                           {&g.triangle, &g.b1, &g.b2, &scene.triangles, &scene.positions, &scene.texcoords,
                            &scene.textures, &scene.texels.source, &scene.tangents, &scene.vertex_colours});
}

}  // namespace

DeviceScene upload_scene(ComputeContext& compute, const Scene& scene, const Camera& camera, const Bvh* bvh,
                         TexelStorage texel_storage) {
    DeviceScene d;
    d.features = features_of(scene);
    PackedLights lights = pack_lights(scene.lights);
    d.directional = lights.directional, d.point = lights.point, d.spot = lights.spot;
    d.vertex_count = static_cast<uint32_t>(scene.positions.size());
    d.eye = camera.position;
    d.orthographic = camera.orthographic;
    d.to_viewer = to_viewer(camera);
    d.ambient = scene.ambient;
    const PackedMaterials packed = pack_materials(scene);
    d.materials = compute.upload(packed.materials);
    d.lights = compute.upload(lights.lights);
    d.positions = compute.upload(flatten(scene.positions));
    d.normals = compute.upload(flatten(scene.normals));
    std::vector<uint32_t> triangles;
    triangles.reserve(scene.triangles.size() * 3);
    for (const auto& t : scene.triangles) triangles.insert(triangles.end(), {t.x, t.y, t.z});
    d.triangles = compute.upload(triangles);
    d.vertex_material = compute.upload(vertex_materials(scene));
    d.textures = compute.upload(packed.textures);
    d.texels = upload_texels(compute, packed.texels, d.features.textures, texel_storage);
    d.texcoords = compute.upload(packed.texcoords);
    d.tangents = compute.upload(packed.tangents);
    d.vertex_colours = compute.upload(packed.vertex_colours);
    d.has_bvh = bvh != nullptr;
    // Shadow rays alone read the triangles' materials (their alpha test): no shadows, no upload.
    d.triangle_material = bvh ? compute.upload(scene.triangle_material) : compute.allocate(sizeof(cl_uint));
    if (bvh) {
        const WideBvh wide = collapse_bvh(*bvh);
        d.bvh_nodes = compute.upload(wide.nodes);
        d.bvh_triangles = compute.upload(wide.blocks);
    } else {
        d.bvh_nodes = compute.allocate(sizeof(ClsWideNode));
        d.bvh_triangles = compute.allocate(sizeof(ClsTriangleBlock));
    }
    return d;
}

unsigned fragment_lanes(const ComputeContext& compute, const LightingSettings& settings) {
    if (settings.fragment_lanes == 8 || settings.fragment_lanes == 16) return settings.fragment_lanes;
    if (settings.fragment_lanes != 0)
        throw InputError("fragment lanes must be 8 or 16 (or 0 for the device's choice), not " +
                         std::to_string(settings.fragment_lanes));
    const bool cpu = with_cl_errors(
        [&] { return (compute.device().getInfo<CL_DEVICE_TYPE>() & CL_DEVICE_TYPE_CPU) != 0; });
    return cpu ? 16 : 8;
}

cl::Program build_direct_lighting(ComputeContext& compute, const DeviceScene& scene,
                                  const LightingSettings& settings) {
    BuildConfig config = lighting_build_config(scene.features, settings);
    config.defines.emplace_back("CLS_LANES", int(fragment_lanes(compute, settings)));
    config.defines.emplace_back("CLS_ORTHOGRAPHIC", scene.orthographic);
    config.defines.emplace_back("CLS_TEXELS_IN_IMAGE", scene.texels.in_image);
    return compute.program("kernels/direct_lighting.cl", config);
}

bool culls_lights(const DeviceScene& scene, const LightingSettings& settings) {
    return settings.cull_lights && (!settings.specialize || scene.features.ranged_lights > 0);
}

LightMasks enqueue_light_culling(ComputeContext& compute, const cl::Program& program, const DeviceScene& scene,
                                 const DeviceGBuffer& g) {
    LightMasks out;
    out.words = (scene.features.light_count() + 31) / 32;
    out.tiles = (g.count + CLS_CULL_TILE - 1) / CLS_CULL_TILE;
    out.masks = compute.allocate(std::max<size_t>(size_t(out.tiles) * out.words, 1) * sizeof(cl_uint));
    if (out.tiles == 0 || out.words == 0) return out;
    // Each light's bounds once (light_bounds), then every tile tests them in lanes (cull_lights).
    const uint32_t count = scene.features.light_count();
    const uint32_t padded = (count + CLS_MAX_LANES - 1) / CLS_MAX_LANES * CLS_MAX_LANES;
    cl::Buffer bounds = compute.allocate(size_t(CLS_LIGHT_BOUND_FIELDS) * padded * sizeof(cl_float));
    with_cl_errors([&] {
        cl::Kernel write_bounds(program, "light_bounds");
        write_bounds.setArg(0, cl_uint(count));
        write_bounds.setArg(1, cl_uint(padded));
        set_buffer_args(write_bounds, 2, {&scene.lights, &bounds});
        compute.launch_1d(write_bounds, padded);
        cl::Kernel cull(program, "cull_lights");
        cull.setArg(0, shade_params(scene, g, g.count));
        const int next = set_buffer_args(cull, 1, {&g.px, &g.py, &g.pz, &bounds});
        cull.setArg(next, cl_uint(padded));
        cull.setArg(next + 1, cl_uint(out.words));
        cull.setArg(next + 2, out.masks);
        compute.launch_1d(cull, out.tiles);
    });
    return out;
}

namespace {

void check_shadow_occluders(const DeviceScene& scene, const LightingSettings& settings) {
    if (settings.shadows && !scene.has_bvh)
        throw RuntimeError("shadows need the scene uploaded with its BVH (upload_scene(..., &bvh))");
}

// The pass's kernels, writing `image` (allocate_pass_image's or reuse_pass_image's).
void enqueue_pass(ComputeContext& compute, const DeviceScene& scene, const DeviceGBuffer& g,
                  const LightingSettings& settings, const cl::Buffer& image) {
    cl::Program program = build_direct_lighting(compute, scene, settings);
    with_cl_errors([&] {
        if (settings.shading == Shading::Fragment) {
            // Groups of pixels in vector lanes, two groups a work-item (their shadow rays two
            // lanes at a time); the last groups read into the G-buffer's padding (DeviceGBuffer)
            // and shade its last pixel again where they have fewer.
            const size_t lanes = fragment_lanes(compute, settings);
            const size_t vector_groups = (g.count + lanes - 1) / lanes;
            const size_t groups_per_item = settings.pair_groups ? 2 : 1;
            if (vector_groups > 0) {
                const LightMasks masks = culls_lights(scene, settings)
                                             ? enqueue_light_culling(compute, program, scene, g)
                                             : LightMasks{compute.allocate(sizeof(cl_uint)), 0};
                cl::Kernel lanes_kernel(program, "shade_fragment_lanes");
                lanes_kernel.setArg(0, shade_params(scene, g, g.count));
                const int next =
                    set_buffer_args(lanes_kernel, 1,
                                    {&g.pixel, &g.px, &g.py, &g.pz, &g.nx, &g.ny, &g.nz, &g.gx, &g.gy, &g.gz,
                                     &g.material, &scene.materials, &scene.lights, &scene.bvh_nodes,
                                     &scene.bvh_triangles, &scene.triangle_material, &masks.masks});
                lanes_kernel.setArg(next, cl_uint(masks.words));
                lanes_kernel.setArg(set_texture_args(lanes_kernel, next + 1, g, scene), image);
                compute.launch_1d(lanes_kernel, (vector_groups + groups_per_item - 1) / groups_per_item);
            }
            return;
        }
        // Both sides of every vertex wherever the program has back sides (an unspecialised one
        // does, whatever the scene).
        const size_t sides = builds_double_sided(scene.features, settings) ? 2 : 1;
        // Textured scenes: the light per vertex (diffuse and specular, each side), the textured
        // material per pixel. Otherwise the colour per vertex.
        const bool split_light = scene.features.textures;
        cl::Buffer vertex_values =
            compute.allocate(size_t(scene.vertex_count) * sides * (split_light ? 2 : 1) * sizeof(cl_float4));
        cl::Kernel shade(program, "shade_vertices");
        shade.setArg(0, shade_params(scene, g, scene.vertex_count));
        const int next = set_buffer_args(
            shade, 1,
            {&scene.positions, &scene.normals, &scene.vertex_material, &scene.materials, &scene.lights,
             &scene.bvh_nodes, &scene.bvh_triangles, &scene.triangle_material, &scene.triangles,
             &scene.texcoords, &scene.textures, &scene.texels.source, &scene.vertex_colours});
        shade.setArg(next, cl_uint(split_light));
        shade.setArg(next + 1, vertex_values);
        compute.launch_1d(shade, scene.vertex_count);
        if (split_light) {
            cl::Kernel interpolate(program, "interpolate_vertex_light");
            interpolate.setArg(0, shade_params(scene, g, g.count));
            interpolate.setArg(1, cl_uint(scene.vertex_count));
            const int textures_index = set_buffer_args(
                interpolate, 2,
                {&g.pixel, &g.px, &g.py, &g.pz, &g.gx, &g.gy, &g.gz, &g.material, &scene.materials});
            const int light_index = set_texture_args(interpolate, textures_index, g, scene);
            set_buffer_args(interpolate, light_index, {&vertex_values, &image});
            compute.launch_1d(interpolate, g.count);
            return;
        }
        cl::Kernel interpolate(program, "interpolate_vertex_colours");
        interpolate.setArg(0, cl_uint(g.count));
        interpolate.setArg(1, cl_uint(scene.vertex_count));
        set_buffer_args(interpolate, 2,
                        {&g.pixel, &g.triangle, &g.b1, &g.b2, &g.gx, &g.gy, &g.gz, &scene.triangles,
                         &scene.positions, &vertex_values, &image});
        compute.launch_1d(interpolate, g.count);
    });
}

}  // namespace

cl::Buffer enqueue_direct_lighting(ComputeContext& compute, const DeviceScene& scene, const DeviceGBuffer& g,
                                   const LightingSettings& settings) {
    check_shadow_occluders(scene, settings);
    cl::Buffer image = allocate_pass_image(compute, g, settings.background);
    enqueue_pass(compute, scene, g, settings, image);
    return image;
}

void enqueue_direct_lighting_into(ComputeContext& compute, const DeviceScene& scene, const DeviceGBuffer& g,
                                  const LightingSettings& settings, const cl::Buffer& image) {
    check_shadow_occluders(scene, settings);
    reuse_pass_image(compute, image, g, settings.background);
    enqueue_pass(compute, scene, g, settings, image);
}

void warm_up_direct_lighting(ComputeContext& compute, const DeviceScene& scene, const DeviceGBuffer& gbuffer,
                             const LightingSettings& settings) {
    // The first covered pixels, one work-item's two groups of lanes, written into an image of
    // their own: no frame-sized image to allocate and fill. (Fewer would let the second group
    // shade the samples after them into the slots' padding.)
    DeviceGBuffer few = gbuffer;
    few.count = std::min(few.count, 2 * fragment_lanes(compute, settings));
    std::vector<cl_uint> slots(few.count);
    for (cl_uint i = 0; i < few.count; ++i) slots[i] = i;
    few.pixel = compute.upload_padded(slots, CLS_GBUFFER_PADDING);
    few.width = few.count;
    few.height = 1;
    enqueue_direct_lighting(compute, scene, few, settings);
    with_cl_errors([&] { compute.queue().finish(); });
}

Image render_direct_lighting(ComputeContext& compute, const DeviceScene& scene, const DeviceGBuffer& gbuffer,
                             const LightingSettings& settings) {
    cl::Buffer image = enqueue_direct_lighting(compute, scene, gbuffer, settings);
    return read_back_image(compute, image, gbuffer.width, gbuffer.height);
}

}  // namespace clshade
