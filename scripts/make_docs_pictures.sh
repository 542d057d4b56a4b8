#!/usr/bin/env bash
# Regenerates the pictures in docs/images from the scenes in scenes/ (run after
# scripts/setup.sh). Each picture is one `clshade render` command, listed here.
set -euo pipefail
cd "$(dirname "$0")/.."
export POCL_DEVICES="${POCL_DEVICES:-pthread}"
clshade=${CLSHADE:-./build/clshade}
[ -x "$clshade" ] || { echo "build clshade first (scripts/setup.sh)" >&2; exit 1; }
img=docs/images
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# The default scene, as README.md shows it.
$clshade render -o $img/default.png --width 960 --height 540

# Shadow rays through the BVH (--shadows).
$clshade render --shadows -o $img/default_shadows.png --width 640 --height 360

# Textures (scripts/make_textured_scene.py): each wrap mode and filter, and a metallic-roughness
# texture; the direct pass, and the path tracer (whose metals reflect the scene).
$clshade render scenes/textured.gltf -o $img/textured.png --width 640 --height 360
$clshade render scenes/textured.gltf --method path --spp 64 -o $img/textured_path.png --width 640 --height 360

# Minification (scripts/measure_minification.py's scene): a checkerboard to the horizon at one
# sample per pixel without mip levels (moire) and trilinear.
python3 scripts/measure_minification.py --scenes "$tmp"
$clshade render "$tmp/flat.gltf" -o "$tmp/flat.png" --width 480 --height 270
$clshade render "$tmp/mip.gltf" -o "$tmp/mip.png" --width 480 --height 270
oiiotool "$tmp/flat.png" "$tmp/mip.png" --mosaic 2x1 -o $img/minification.png

# Normal textures (scripts/make_normal_map_scene.py): a wall and a sphere without and with a
# normal map of studs, lit from the upper left (each stud bright on that side), the direct
# pass in the physical normalisation; then the path tracer on the studs (the sphere's shadow).
python3 scripts/make_normal_map_scene.py "$tmp"
$clshade render "$tmp/plain.gltf" --normalization physical -o "$tmp/plain.png" --width 480 --height 270
$clshade render "$tmp/studs.gltf" --normalization physical -o "$tmp/studs.png" --width 480 --height 270
$clshade render "$tmp/studs.gltf" --method path --spp 64 -o "$tmp/studs_path.png" --width 480 --height 270
oiiotool "$tmp/plain.png" "$tmp/studs.png" "$tmp/studs_path.png" --mosaic 3x1 -o $img/normal_textures.png

# Alpha masks (scripts/make_alpha_mask_scene.py): a board with round holes of texture alpha 0
# (alphaMode MASK) lit from behind; the holes are cut out of the G-buffer, and the shadow rays
# (direct pass, --shadows) and the path tracer's rays pass them, so its shadow has them too.
python3 scripts/make_alpha_mask_scene.py "$tmp"
$clshade render "$tmp/fence.gltf" --shadows --normalization physical -o "$tmp/fence.png" --width 480 --height 270
$clshade render "$tmp/fence.gltf" --method path --spp 64 -o "$tmp/fence_path.png" --width 480 --height 270
oiiotool "$tmp/fence.png" "$tmp/fence_path.png" --mosaic 2x1 -o $img/alpha_mask.png

# The three models of the source text on the default scene.
for model in lambert phong blinn-phong; do
  $clshade render --model $model -o "$tmp/$model.png" --width 480 --height 270
done
oiiotool "$tmp/lambert.png" "$tmp/phong.png" "$tmp/blinn-phong.png" --mosaic 3x1 -o $img/models.png

# Vertex against fragment shading, coarse and fine tessellation (the source text's horse).
for detail in low high; do
  for shading in vertex fragment; do
    $clshade render scenes/torus_$detail.gltf --model phong --shading $shading \
      -o "$tmp/torus_${detail}_$shading.png" --width 400 --height 300
  done
done
oiiotool "$tmp/torus_low_vertex.png" "$tmp/torus_low_fragment.png" \
         "$tmp/torus_high_vertex.png" "$tmp/torus_high_fragment.png" --mosaic 2x2 -o $img/vertex_vs_fragment.png
# The Cornell box by path tracing: 16, 256 and 4096 samples per pixel, and direct light only
# (one bounce) beside full global illumination at 256.
size="--width 192 --height 192"
for spp in 16 256 4096; do
  $clshade render scenes/cornell.gltf --method path --model lambert --spp $spp $size -o "$tmp/cornell_$spp.png"
done
$clshade render scenes/cornell.gltf --method path --model lambert --spp 256 --bounces 1 $size -o "$tmp/cornell_direct.png"
oiiotool "$tmp/cornell_16.png" "$tmp/cornell_256.png" "$tmp/cornell_4096.png" --mosaic 3x1 -o $img/cornell_spp.png
oiiotool "$tmp/cornell_direct.png" "$tmp/cornell_256.png" --mosaic 2x1 -o $img/cornell_direct_vs_gi.png
# Khronos glTF samples as Debian ships them (assimp-testmodels, which scripts/setup.sh
# installs), unlit in their files, so with the default headlight: a textured box, the
# KHR_texture_transform test (every arrow on its green marker), an engine, and two coordinate
# sets on one box.
samples=/usr/share/assimp/models/glTF2
for sample in BoxTextured-glTF/BoxTextured.gltf textureTransform/TextureTransformTest.gltf \
              2CylinderEngine-glTF-Binary/2CylinderEngine.glb BoxTexcoords-glTF/boxTexcoords.gltf; do
  $clshade render "$samples/$sample" --width 320 --height 240 -o "$tmp/$(basename "$sample").png" 2>/dev/null
done
oiiotool "$tmp/BoxTextured.gltf.png" "$tmp/TextureTransformTest.gltf.png" "$tmp/2CylinderEngine.glb.png" \
         "$tmp/boxTexcoords.gltf.png" --mosaic 4x1 -o $img/khronos_samples.png
echo "wrote $img/khronos_samples.png"
echo "wrote $img/default.png $img/default_shadows.png $img/minification.png $img/models.png $img/vertex_vs_fragment.png $img/cornell_spp.png $img/cornell_direct_vs_gi.png"
