/* The alpha test of alphaMode MASK for traced rays: a ray passes the points of a triangle
 * whose material's base colour texture or vertex colours make them transparent, as the
 * rasteriser cuts them out of the G-buffer (host/scene/alpha_mask.hpp does the same in double; ClsMaterial's
 * alpha_cutoff rule). bvh_traverse.h includes this with CLS_HAS_ALPHA_MASK only; without it,
 * no material is alpha-tested and the traversal tests nothing. */
#ifndef CLSHADE_ALPHA_MASK_H
#define CLSHADE_ALPHA_MASK_H

#include "texture.h"

/* What a candidate hit needs for its test: the material of its triangle and the textures. */
typedef struct ClsAlphaMask {
    global const ClsMaterial* materials;
    global const uint* triangle_material; /* per scene triangle (ClsTriangle.id) */
    const ClsTextures* textures;          /* triangles, texcoords and textures are read */
} ClsAlphaMask;                           /* (and the texels, which travel beside: texel_source.h) */

/* Whether material m keeps the point at barycentrics (b1, b2) of triangle `tri`: always
 * without the test, else where base_alpha times the texture's alpha (1 without one) times the
 * vertex colour's (where m is vertex_coloured) reaches the cutoff. */
inline int cls_material_keeps(global const ClsMaterial* m, const ClsTextures* textures, CLS_TEXELS texels, uint tri,
                              float b1, float b2)
{
    if (!(m->alpha_cutoff >= 0.0f)) return 1;
    float4 t = (float4)(1.0f);
    if (m->base_texture != CLS_NO_TEXTURE) t = cls_texel_at(textures, texels, m->base_texture, tri, b1, b2, 0);
    return m->base_alpha * cls_base_multiplier(textures, m->vertex_coloured, t, tri, b1, b2).w >= m->alpha_cutoff;
}

/* cls_material_keeps for triangle `tri`'s own material; every point without a mask (0). */
inline int cls_alpha_keeps(const ClsAlphaMask* mask, CLS_TEXELS texels, uint tri, float b1, float b2)
{
    if (!mask) return 1;
    return cls_material_keeps(&mask->materials[mask->triangle_material[tri]], mask->textures, texels, tri, b1, b2);
}

#endif /* CLSHADE_ALPHA_MASK_H */
