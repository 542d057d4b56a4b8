#include "reference/gbuffer_view_reference.hpp"

#include <algorithm>

namespace clshade {

Image reference_gbuffer_view(const GBuffer& g, const ViewSettings& settings) {
    Image image(g.width, g.height);
    for (size_t p = 0; p < image.rgba.size(); p += 4)
        std::copy(settings.background, settings.background + 4, image.rgba.begin() + long(p));
    const double near_depth = settings.depth.near_depth, far_depth = settings.depth.far_depth;
    for (size_t i = 0; i < g.covered(); ++i) {
        float* out = &image.rgba[size_t(g.pixel[i]) * 4];
        double rgb[3];
        if (settings.view == GBufferView::Normal) {
            rgb[0] = 0.5 * g.nx[i] + 0.5;
            rgb[1] = 0.5 * g.ny[i] + 0.5;
            rgb[2] = 0.5 * g.nz[i] + 0.5;
        } else {
            double t = (double(g.depth[i]) - near_depth) / (far_depth - near_depth);
            rgb[0] = rgb[1] = rgb[2] = 1.0 - std::clamp(t, 0.0, 1.0);
        }
        for (int c = 0; c < 3; ++c) out[c] = static_cast<float>(rgb[c]);
        out[3] = 1.0f;
    }
    return image;
}

}  // namespace clshade
