// Scalar, double-precision reference for the G-buffer visualisation kernel.
#pragma once

#include "image/image.hpp"
#include "passes/gbuffer_view.hpp"
#include "raster/gbuffer.hpp"

namespace clshade {

Image reference_gbuffer_view(const GBuffer& gbuffer, const ViewSettings& settings);

}  // namespace clshade
