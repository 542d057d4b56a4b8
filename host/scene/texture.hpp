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

// Within one level: the nearest texel or the bilinear blend of four (glTF magFilter and
// minFilter 9728 NEAREST and 9729 LINEAR, and the first word of the mip-map minFilters).
enum class TextureFilter : uint32_t { Nearest = CLS_FILTER_NEAREST, Linear = CLS_FILTER_LINEAR };

// Between mip levels (the second word of glTF's minFilter 9984-9987): none (NEAREST and
// LINEAR: the finest level only), the nearest level, or the blend of the two nearest.
enum class MipFilter : uint32_t { None = CLS_MIP_NONE, Nearest = CLS_MIP_NEAREST, Linear = CLS_MIP_LINEAR };

// One level of a texture: `width` x `height` linear RGBA texels, row by row.
struct TextureLevel {
    uint32_t width = 0, height = 0;
    std::vector<glm::vec4> texels;
};

// A level's texels, wherever they are kept.
struct TextureLevelView {
    uint32_t width = 0, height = 0;
    const glm::vec4* texels = nullptr;
    glm::vec4 texel(uint32_t x, uint32_t y) const { return texels[size_t(y) * width + x]; }
};

struct Texture {
    uint32_t width = 0, height = 0;  // both > 0 once loaded
    // Linear RGBA, row by row from the image's top row, which is where glTF's v = 0 lies
    // (glTF 2.0, "Images": the first pixel is the upper left corner).
    std::vector<glm::vec4> texels;
    TextureWrap wrap_s = TextureWrap::Repeat, wrap_t = TextureWrap::Repeat;
    // Magnification (a footprint's level of detail at most 0), and every sample without a
    // footprint (the path tracer's: its pixel samples average the footprint themselves).
    TextureFilter filter = TextureFilter::Linear;
    // Minification: the filter within a level and between levels. glTF leaves an absent
    // minFilter to the viewer; like the Khronos sample viewer and three.js, LINEAR_MIPMAP_LINEAR.
    TextureFilter min_filter = TextureFilter::Linear;
    MipFilter mip_filter = MipFilter::Linear;
    // Levels 1, 2, ... down to 1 x 1 (build_mip_levels); empty: level 0 only.
    std::vector<TextureLevel> mips;

    glm::vec4 texel(uint32_t x, uint32_t y) const { return texels[size_t(y) * width + x]; }
    uint32_t levels() const { return uint32_t(1 + mips.size()); }
    TextureLevelView level(uint32_t k) const;  // 0 <= k < levels()
};

// The level below a `size` x ... level: max(1, size / 2), as OpenGL sizes them, so level k
// of a texture is max(1, width >> k) wide.
uint32_t next_level_size(uint32_t size);

// Fills t.mips from its texels: each level the box filter of the one above over each of its
// texels' exact footprint (a texel of a level half as wide, rounded down, covers 2 texels
// above, or 2 + 1/size of them when the size above is odd), in double, in linear RGBA (so an
// sRGB texture is averaged as light, not as codes), down to 1 x 1.
void build_mip_levels(Texture& t);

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

// The same on level `level` of t, with filter `filter` (sample_texture is level 0 with t.filter).
glm::dvec4 sample_texture_level(const Texture& t, uint32_t level, TextureFilter filter, glm::dvec2 uv);

// The level of detail of a footprint: the texture coordinates' change duv_dx and duv_dy from
// one pixel to the next (right and down), in texels of level 0, the longer of the two:
// lambda = log2 max(|duv_dx (w, h)|, |duv_dy (w, h)|) (OpenGL 4.6, 8.14.1, with its
// isotropic rho). -infinity for no footprint, +infinity for an unbounded one.
double texture_lod(const Texture& t, glm::dvec2 duv_dx, glm::dvec2 duv_dy);

// t at (u, v) with level of detail lambda (OpenGL's rules, with c = 0): lambda <= 0 (or
// NaN) samples level 0 with the magnification filter, as sample_texture does. Above 0 the
// minification filter samples: MipFilter::None level 0; Nearest level ceil(lambda + 1/2) - 1
// (0 up to lambda 1/2), clamped to the last; Linear levels floor(lambda) and the next, blended
// by lambda's fraction, the last alone from lambda = levels - 1 on.
glm::dvec4 sample_texture_lod(const Texture& t, glm::dvec2 uv, double lambda);

}  // namespace clshade
