// G-buffer channels as full-frame named EXR channels ("AOVs"): N.X N.Y N.Z (shading
// normal), Z (depth), P.X P.Y P.Z (world position). Uncovered pixels hold 0 in every AOV
// channel; the image's alpha tells covered (1) from uncovered (0).
#pragma once

#include <string>
#include <vector>

#include "image/image.hpp"
#include "raster/gbuffer.hpp"

namespace clshade {

// `names` are AOV names: "normal", "depth", "position". Throws InputError for others.
std::vector<NamedChannel> aov_channels(const GBuffer& gbuffer, const std::vector<std::string>& names);

}  // namespace clshade
