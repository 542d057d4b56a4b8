// Textures as the passes and references sample them (docs/ARCHITECTURE.md, "Textures"):
// an image decoded to linear RGBA floats with its glTF sampler's wrap modes and filter.
// sample_texture is the double-precision definition the references use; the kernels' float
// version (kernels/texture.h) follows it step by step.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "clshade_shared.h"

namespace clshade {

// glTF sampler wrap modes (the numbers are the kernels' CLS_WRAP_*).
enum class TextureWrap : uint32_t {
    Repeat = CLS_WRAP_REPEAT,                  // glTF 10497, the default
    ClampToEdge = CLS_WRAP_CLAMP_TO_EDGE,      // 33071
    MirroredRepeat = CLS_WRAP_MIRRORED_REPEAT  // 33648
};

// Nearest texel or the bilinear blend of four (glTF magFilter/minFilter 9728 NEAREST and
// 9729 LINEAR; the mip-map minification filters are sampled as LINEAR: no mip levels yet).
enum class TextureFilter : uint32_t { Nearest = CLS_FILTER_NEAREST, Linear = CLS_FILTER_LINEAR };

struct Texture {
    uint32_t width = 0, height = 0;  // both > 0 once loaded
    // Linear RGBA, row by row from the image's top row, which is where glTF's v = 0 lies
    // (glTF 2.0, "Images": the first pixel is the upper left corner).
    std::vector<glm::vec4> texels;
    TextureWrap wrap_s = TextureWrap::Repeat, wrap_t = TextureWrap::Repeat;
    TextureFilter filter = TextureFilter::Linear;

    glm::vec4 texel(uint32_t x, uint32_t y) const { return texels[size_t(y) * width + x]; }
};

// u less whole periods of the wrap (1 for repeat, 2 for mirrored repeat; exact), or clamped
// to [-1, 2] for clamp to edge, beyond which every sample is an edge texel's: the texels a
// coordinate lands on do not change.
double reduce_texture_coordinate(double u, TextureWrap wrap);

// The texel column (or row) that index i (any integer) lands on in a texture `size` wide.
uint32_t wrap_texel_index(int64_t i, uint32_t size, TextureWrap wrap);

// The texture at (u, v) in double: texel centres at (i + 0.5) / width; bilinear weights from
// x = u width - 0.5, y = v height - 0.5, each of the four texels wrapped on its own (OpenGL's
// rule, as glTF viewers sample). Repeat and mirrored coordinates are first reduced by whole
// periods (1 and 2), exactly, so a large u costs no precision.
glm::dvec4 sample_texture(const Texture& t, glm::dvec2 uv);

}  // namespace clshade
