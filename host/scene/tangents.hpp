// Tangents for normal textures (Scene::tangents' rules).
#pragma once

#include "scene/scene.hpp"

namespace clshade {

// Makes scene.tangents one per position: keeps each entry whose w is nonzero (a file's
// TANGENT) and generates the rest from the triangles whose materials have a normal texture
// (their positions and that texture's coordinate set; tangents.cpp says how).
void generate_tangents(Scene& scene);

}  // namespace clshade
