#include "scene/texture.hpp"

#include <algorithm>
#include <cmath>

namespace clshade {

double reduce_texture_coordinate(double u, TextureWrap wrap) {
    if (wrap == TextureWrap::Repeat) return u - std::floor(u);
    if (wrap == TextureWrap::MirroredRepeat) return u - 2.0 * std::floor(0.5 * u);
    return std::clamp(u, -1.0, 2.0);  // beyond the edge texels every sample is theirs
}

uint32_t wrap_texel_index(int64_t i, uint32_t size, TextureWrap wrap) {
    const auto n = int64_t(size);
    switch (wrap) {
        case TextureWrap::ClampToEdge:
            return uint32_t(std::clamp<int64_t>(i, 0, n - 1));
        case TextureWrap::MirroredRepeat: {
            const int64_t p = ((i % (2 * n)) + 2 * n) % (2 * n);
            return uint32_t(p < n ? p : 2 * n - 1 - p);
        }
        case TextureWrap::Repeat:
        default:
            return uint32_t(((i % n) + n) % n);
    }
}

glm::dvec4 sample_texture(const Texture& t, glm::dvec2 uv) {
    const double x = reduce_texture_coordinate(uv.x, t.wrap_s) * t.width;
    const double y = reduce_texture_coordinate(uv.y, t.wrap_t) * t.height;
    if (t.filter == TextureFilter::Nearest) {
        const uint32_t i = wrap_texel_index(int64_t(std::floor(x)), t.width, t.wrap_s);
        const uint32_t j = wrap_texel_index(int64_t(std::floor(y)), t.height, t.wrap_t);
        return glm::dvec4(t.texel(i, j));
    }
    const double xs = x - 0.5, ys = y - 0.5;
    const double x0 = std::floor(xs), y0 = std::floor(ys);
    const double fx = xs - x0, fy = ys - y0;
    const uint32_t i0 = wrap_texel_index(int64_t(x0), t.width, t.wrap_s);
    const uint32_t i1 = wrap_texel_index(int64_t(x0) + 1, t.width, t.wrap_s);
    const uint32_t j0 = wrap_texel_index(int64_t(y0), t.height, t.wrap_t);
    const uint32_t j1 = wrap_texel_index(int64_t(y0) + 1, t.height, t.wrap_t);
    const glm::dvec4 top = glm::dvec4(t.texel(i0, j0)) * (1.0 - fx) + glm::dvec4(t.texel(i1, j0)) * fx;
    const glm::dvec4 bottom = glm::dvec4(t.texel(i0, j1)) * (1.0 - fx) + glm::dvec4(t.texel(i1, j1)) * fx;
    return top * (1.0 - fy) + bottom * fy;
}

}  // namespace clshade
