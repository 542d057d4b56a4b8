#include "scene/texture.hpp"

#include <algorithm>
#include <cmath>

namespace clshade {

TextureLevelView Texture::level(uint32_t k) const {
    if (k == 0) return {width, height, texels.data()};
    const TextureLevel& l = mips[k - 1];
    return {l.width, l.height, l.texels.data()};
}

uint32_t next_level_size(uint32_t size) {
    return std::max(1u, size / 2);
}

namespace {

// A texel of the level above and its weight in a texel of the level below.
struct Tap {
    uint32_t index;
    double weight;
};

// For each of the `to` texels of a row (or column) of the level below, the texels of the
// `from` above that its footprint [i from / to, (i + 1) from / to) covers, weighted by the
// length covered over the footprint's. In units of 1 / to the bounds are the integers
// i from and (i + 1) from, so every overlap, and every weight (overlap / from), is exact.
std::vector<std::vector<Tap>> box_taps(uint32_t from, uint32_t to) {
    std::vector<std::vector<Tap>> taps(to);
    for (uint64_t i = 0; i < to; ++i) {
        const uint64_t lo = i * from, hi = (i + 1) * from;  // in units of 1 / to
        for (uint64_t j = lo / to; j * to < hi; ++j) {
            const uint64_t overlap = std::min(hi, (j + 1) * to) - std::max(lo, j * to);
            if (overlap > 0) taps[i].push_back({uint32_t(j), double(overlap) / double(from)});
        }
    }
    return taps;
}

TextureLevel downsample(TextureLevelView above) {
    TextureLevel below;
    below.width = next_level_size(above.width);
    below.height = next_level_size(above.height);
    const auto across = box_taps(above.width, below.width), down = box_taps(above.height, below.height);
    // Rows first (below.width x above.height), then columns, in double.
    std::vector<glm::dvec4> rows(size_t(below.width) * above.height, glm::dvec4(0.0));
    for (uint32_t y = 0; y < above.height; ++y)
        for (uint32_t x = 0; x < below.width; ++x)
            for (const Tap& tap : across[x])
                rows[size_t(y) * below.width + x] += tap.weight * glm::dvec4(above.texel(tap.index, y));
    below.texels.resize(size_t(below.width) * below.height);
    for (uint32_t y = 0; y < below.height; ++y)
        for (uint32_t x = 0; x < below.width; ++x) {
            glm::dvec4 sum(0.0);
            for (const Tap& tap : down[y]) sum += tap.weight * rows[size_t(tap.index) * below.width + x];
            below.texels[size_t(y) * below.width + x] = glm::vec4(sum);
        }
    return below;
}

}  // namespace

void build_mip_levels(Texture& t) {
    t.mips.clear();
    while (true) {
        const TextureLevelView last = t.level(t.levels() - 1);
        if (last.width == 1 && last.height == 1) break;
        t.mips.push_back(downsample(last));
    }
}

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

glm::dvec4 sample_texture_level(const Texture& t, uint32_t level, TextureFilter filter, glm::dvec2 uv) {
    const TextureLevelView l = t.level(level);
    const double x = reduce_texture_coordinate(uv.x, t.wrap_s) * l.width;
    const double y = reduce_texture_coordinate(uv.y, t.wrap_t) * l.height;
    if (filter == TextureFilter::Nearest) {
        const uint32_t i = wrap_texel_index(int64_t(std::floor(x)), l.width, t.wrap_s);
        const uint32_t j = wrap_texel_index(int64_t(std::floor(y)), l.height, t.wrap_t);
        return glm::dvec4(l.texel(i, j));
    }
    const double xs = x - 0.5, ys = y - 0.5;
    const double x0 = std::floor(xs), y0 = std::floor(ys);
    const double fx = xs - x0, fy = ys - y0;
    const uint32_t i0 = wrap_texel_index(int64_t(x0), l.width, t.wrap_s);
    const uint32_t i1 = wrap_texel_index(int64_t(x0) + 1, l.width, t.wrap_s);
    const uint32_t j0 = wrap_texel_index(int64_t(y0), l.height, t.wrap_t);
    const uint32_t j1 = wrap_texel_index(int64_t(y0) + 1, l.height, t.wrap_t);
    const glm::dvec4 top = glm::dvec4(l.texel(i0, j0)) * (1.0 - fx) + glm::dvec4(l.texel(i1, j0)) * fx;
    const glm::dvec4 bottom = glm::dvec4(l.texel(i0, j1)) * (1.0 - fx) + glm::dvec4(l.texel(i1, j1)) * fx;
    return top * (1.0 - fy) + bottom * fy;
}

glm::dvec4 sample_texture(const Texture& t, glm::dvec2 uv) {
    return sample_texture_level(t, 0, t.filter, uv);
}

double texture_lod(const Texture& t, glm::dvec2 duv_dx, glm::dvec2 duv_dy) {
    const glm::dvec2 size(t.width, t.height);
    const glm::dvec2 dx = duv_dx * size, dy = duv_dy * size;
    return 0.5 * std::log2(std::fmax(glm::dot(dx, dx), glm::dot(dy, dy)));
}

glm::dvec4 sample_texture_lod(const Texture& t, glm::dvec2 uv, double lambda) {
    if (!(lambda > 0.0)) return sample_texture(t, uv);
    const uint32_t last = t.levels() - 1;
    switch (t.mip_filter) {
        case MipFilter::None:
            return sample_texture_level(t, 0, t.min_filter, uv);
        case MipFilter::Nearest: {
            const uint32_t d = lambda >= double(last) ? last
                               : lambda <= 0.5        ? 0
                                                      : uint32_t(std::ceil(lambda + 0.5) - 1.0);
            return sample_texture_level(t, std::min(d, last), t.min_filter, uv);
        }
        case MipFilter::Linear:
        default: {
            if (lambda >= double(last)) return sample_texture_level(t, last, t.min_filter, uv);
            const double d = std::floor(lambda), f = lambda - d;
            return sample_texture_level(t, uint32_t(d), t.min_filter, uv) * (1.0 - f) +
                   sample_texture_level(t, uint32_t(d) + 1, t.min_filter, uv) * f;
        }
    }
}

}  // namespace clshade
