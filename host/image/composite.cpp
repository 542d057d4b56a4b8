#include <algorithm>

#include "image/image.hpp"

namespace clshade {

void composite_over(Image& image, const std::array<float, 4>& background) {
    for (size_t p = 0; p < image.rgba.size(); p += 4) {
        const float a = std::clamp(image.rgba[p + 3], 0.0f, 1.0f), behind = (1.0f - a) * background[3];
        for (size_t c = 0; c < 3; ++c) image.rgba[p + c] += behind * background[c];
        image.rgba[p + 3] = a + behind;
    }
}

}  // namespace clshade
