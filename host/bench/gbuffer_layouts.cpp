#include "bench/gbuffer_layouts.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.hpp"
#include "passes/device_gbuffer.hpp"

namespace clshade {

namespace {

const GBufferLayout layouts[] = {{false, false, false},
                                 {true, false, false},
                                 {false, true, false},
                                 {false, false, true},
                                 {true, true, true}};

std::string layout_name(const GBufferLayout& l) {
    if (!l.material16 && !l.octahedral_normals && !l.position_from_depth) return "float (as now)";
    if (l.material16 && l.octahedral_normals && l.position_from_depth) return "all three";
    if (l.material16) return "16-bit material ids";
    if (l.octahedral_normals) return "octahedral normals";
    return "position from depth";
}

float from_snorm16(uint32_t bits) {
    return std::max(float(int16_t(uint16_t(bits))) / 32767.0f, -1.0f);
}
uint32_t pack_snorm16(double x, double y) {
    auto code = [](double v) { return uint32_t(uint16_t(int16_t(std::clamp(v, -32767.0, 32767.0)))); };
    return code(x) | code(y) << 16;
}

// The layout's device buffers: the float G-buffer's where the layout keeps them.
struct LayoutBuffers {
    cl::Buffer n_oct, g_oct, material16;
};

void enqueue_layout_copy(ComputeContext& compute, const cl::Program& program, const GBufferLayout& l,
                         const DeviceGBuffer& g, const LayoutBuffers& packed, const cl::Buffer& image) {
    with_cl_errors([&] {
        cl::Kernel k(program, "copy_gbuffer_packed");
        int a = 0;
        k.setArg(a++, cl_uint(g.count));
        k.setArg(a++, g.pixel);
        if (l.position_from_depth)
            a = set_buffer_args(k, a, {&g.depth});
        else
            a = set_buffer_args(k, a, {&g.px, &g.py, &g.pz});
        if (l.octahedral_normals)
            a = set_buffer_args(k, a, {&packed.n_oct, &packed.g_oct});
        else
            a = set_buffer_args(k, a, {&g.nx, &g.ny, &g.nz, &g.gx, &g.gy, &g.gz});
        a = set_buffer_args(k, a, {l.material16 ? &packed.material16 : &g.material});
        k.setArg(a, image);
        compute.launch_1d(k, g.count);
    });
}

}  // namespace

size_t gbuffer_layout_bytes(const GBufferLayout& l) {
    return 4 /* pixel */ + (l.position_from_depth ? 4 : 12) + (l.octahedral_normals ? 8 : 24) +
           (l.material16 ? 2 : 4);
}

uint32_t encode_octahedral(glm::vec3 n) {
    glm::dvec3 v(n);
    const double l1 = std::fabs(v.x) + std::fabs(v.y) + std::fabs(v.z);
    if (!(l1 > 0) || !std::isfinite(l1))
        v = {0, 0, 1};
    else
        v /= l1;
    double x = v.x, y = v.y;
    if (v.z < 0) {  // the lower hemisphere folds over the diagonals
        x = (1 - std::fabs(v.y)) * (v.x >= 0 ? 1 : -1);
        y = (1 - std::fabs(v.x)) * (v.y >= 0 ? 1 : -1);
    }
    // "Precise" encoding (the survey's): of the four codes around (x, y), the one whose decoding
    // is nearest the vector, rather than each coordinate rounded alone.
    const glm::dvec3 want = glm::normalize(v);
    const double fx = std::floor(std::clamp(x, -1.0, 1.0) * 32767.0),
                 fy = std::floor(std::clamp(y, -1.0, 1.0) * 32767.0);
    uint32_t best = pack_snorm16(fx, fy);
    double best_dot = -2;
    for (double cx : {fx, fx + 1})
        for (double cy : {fy, fy + 1}) {
            const uint32_t word = pack_snorm16(cx, cy);
            const double d = glm::dot(glm::normalize(glm::dvec3(decode_octahedral(word))), want);
            if (d > best_dot) best_dot = d, best = word;
        }
    return best;
}

glm::vec3 decode_octahedral(uint32_t word) {
    float x = from_snorm16(word & 0xffffu), y = from_snorm16(word >> 16);
    const float z = 1.0f - std::fabs(x) - std::fabs(y);
    if (z < 0.0f) {
        const float fx = (1.0f - std::fabs(y)) * (x >= 0.0f ? 1.0f : -1.0f);
        y = (1.0f - std::fabs(x)) * (y >= 0.0f ? 1.0f : -1.0f);
        x = fx;
    }
    return {x, y, z};
}

GBuffer decode_gbuffer(const GBuffer& exact, const GBufferLayout& l, const Camera& camera) {
    GBuffer g = exact;
    if (l.octahedral_normals)
        for (size_t i = 0; i < g.pixel.size(); ++i) {
            const glm::vec3 n = decode_octahedral(encode_octahedral({g.nx[i], g.ny[i], g.nz[i]}));
            const glm::vec3 ng = decode_octahedral(encode_octahedral({g.gx[i], g.gy[i], g.gz[i]}));
            g.nx[i] = n.x, g.ny[i] = n.y, g.nz[i] = n.z;
            g.gx[i] = ng.x, g.gy[i] = ng.y, g.gz[i] = ng.z;
        }
    if (l.position_from_depth) {
        // In float, as a kernel would, with v = corner + (x + 1/2) step_x + (y + 1/2) step_y:
        // eye + depth v, or eye + v + depth forward under an orthographic camera (PixelRays).
        const PixelRays rays = pixel_rays(camera, exact.width, exact.height);
        const glm::vec3 corner(rays.corner), step_x(rays.step_x), step_y(rays.step_y), eye(camera.position);
        const glm::vec3 forward(rays.forward);
        for (size_t i = 0; i < g.pixel.size(); ++i) {
            const float sx = float(g.pixel[i] % g.width) + 0.5f, sy = float(g.pixel[i] / g.width) + 0.5f;
            const glm::vec3 v = corner + sx * step_x + sy * step_y;
            const glm::vec3 P = rays.orthographic ? eye + v + g.depth[i] * forward : eye + g.depth[i] * v;
            g.px[i] = P.x, g.py[i] = P.y, g.pz[i] = P.z;
        }
    }
    return g;
}

std::vector<GBufferLayoutCase> measure_gbuffer_layouts(ComputeContext& compute, const Scene& scene,
                                                       const DeviceScene& device_scene,
                                                       const GBuffer& gbuffer, const DeviceGBuffer& device,
                                                       const Image& reference,
                                                       const LightingSettings& settings, unsigned repeats,
                                                       std::ostream& progress) {
    if (scene.materials.size() > size_t(std::numeric_limits<uint16_t>::max()) + 1)
        throw InputError("bench: more than 65,536 materials: 16-bit material ids cannot hold them");
    progress << "bench: G-buffer layouts: copies and errors ..." << std::endl;
    std::vector<uint32_t> n_oct(gbuffer.pixel.size()), g_oct(gbuffer.pixel.size());
    std::vector<uint16_t> material16(gbuffer.pixel.size());
    for (size_t i = 0; i < gbuffer.pixel.size(); ++i) {
        n_oct[i] = encode_octahedral({gbuffer.nx[i], gbuffer.ny[i], gbuffer.nz[i]});
        g_oct[i] = encode_octahedral({gbuffer.gx[i], gbuffer.gy[i], gbuffer.gz[i]});
        material16[i] = uint16_t(gbuffer.material[i]);
    }
    const LayoutBuffers packed{compute.upload(n_oct), compute.upload(g_oct), compute.upload(material16)};

    std::vector<GBufferLayoutCase> cases;
    std::vector<cl::Program> programs;
    const float background[4] = {0, 0, 0, 0};
    const cl::Buffer image = allocate_image(compute, gbuffer.width, gbuffer.height, background);
    for (const GBufferLayout& l : layouts) {
        GBufferLayoutCase c;
        c.layout = l;
        c.name = layout_name(l);
        c.bytes_read = gbuffer_layout_bytes(l);
        BuildConfig config;
        config.defines = {{"CLS_DEPTH_POSITION", l.position_from_depth},
                          {"CLS_PACKED_NORMALS", l.octahedral_normals},
                          {"CLS_MATERIAL16", l.material16}};
        programs.push_back(compute.program("kernels/copy_gbuffer_packed.cl", config));
        enqueue_layout_copy(compute, programs.back(), l, device, packed, image);  // compiles the work-group
        with_cl_errors([&] { compute.queue().finish(); });
        cases.push_back(c);
    }
    // Round robin, so that every layout sees the same drift in the machine's load.
    for (unsigned r = 0; r < std::max(repeats, 1u); ++r)
        for (size_t k = 0; k < cases.size(); ++k)
            cases[k].copy.samples_ms.push_back(time_once([&] {
                enqueue_layout_copy(compute, programs[k], cases[k].layout, device, packed, image);
                with_cl_errors([&] { compute.queue().finish(); });
            }));
    for (auto& c : cases) {
        c.copy.median_ms = median(c.copy.samples_ms);
        const GBuffer decoded = decode_gbuffer(gbuffer, c.layout, scene.camera);
        const Image shaded =
            render_direct_lighting(compute, device_scene, upload_gbuffer(compute, decoded), settings);
        c.error = frame_error(shaded, reference, gbuffer.pixel);
    }
    return cases;
}

}  // namespace clshade
