// Issue 12, item 3: what a smaller G-buffer would buy the direct pass. For each candidate
// layout (16-bit material ids, octahedral 2 x 16-bit normals, position from view depth and
// the pixel ray, and all three), `bench lighting` measures
//   - its floor: kernels/copy_gbuffer_packed.cl reading exactly that layout's bytes, beside
//     the float layout's copy, round robin;
//   - its error: the G-buffer as a kernel would decode it from that layout (on the host, in
//     float, as a kernel would compute it), shaded by the default pass and compared with the
//     reference on the exact G-buffer.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "bench/bench_timing.hpp"
#include "bench/frame_error.hpp"
#include "cl/compute_context.hpp"
#include "passes/direct_lighting.hpp"
#include "raster/gbuffer.hpp"
#include "scene/scene.hpp"

namespace clshade {

struct GBufferLayout {
    bool material16 = false, octahedral_normals = false, position_from_depth = false;
};

struct GBufferLayoutCase {
    GBufferLayout layout;
    std::string name;
    size_t bytes_read = 0;  // per covered pixel, besides the 16 B written
    Timing copy;            // the layout's copy kernel into an image allocated beforehand
    FrameError error;       // the decoded G-buffer shaded, against the reference on the exact one
};

// The bytes per covered pixel a fragment kernel reads from `layout`.
size_t gbuffer_layout_bytes(const GBufferLayout& layout);

// Octahedral unit-vector map (Cigolle et al. 2014, "A Survey of Efficient Representations for
// Independent Unit Vectors", JCGT 3(2)), each coordinate signed-normalised to 16 bits (x in
// the low half, y in the high half), the code chosen among the four around the vector as the
// survey's precise variant does. A zero or non-finite vector encodes as +z.
uint32_t encode_octahedral(glm::vec3 n);
// The decoding a kernel would do, in float (not renormalised: the pass normalises).
glm::vec3 decode_octahedral(uint32_t word);

// The G-buffer as a kernel would see it from `layout` (materials are unchanged: 16-bit ids
// hold them exactly when there are at most 65,536).
GBuffer decode_gbuffer(const GBuffer& exact, const GBufferLayout& layout, const Camera& camera);

// Every candidate layout on `scene`'s G-buffer (`device_scene` and `device_gbuffer` their
// uploads); `reference` is reference_direct_lighting of the exact G-buffer with `settings`.
std::vector<GBufferLayoutCase> measure_gbuffer_layouts(
    ComputeContext& compute, const Scene& scene, const DeviceScene& device_scene, const GBuffer& gbuffer,
    const DeviceGBuffer& device_gbuffer, const Image& reference, const LightingSettings& settings,
    unsigned repeats, std::ostream& progress);

}  // namespace clshade
