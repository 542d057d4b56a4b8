/* Base colour textures (host/scene/texture.hpp defines the sampling in double; this is the
 * same sequence of steps in float): a G-buffer sample's texture coordinates from its
 * triangle's vertices, the texel there (nearest or bilinear, each of the four wrapped on its
 * own), and the material that texel makes. Compiled in with CLS_HAS_TEXTURES only. */
#ifndef CLSHADE_TEXTURE_H
#define CLSHADE_TEXTURE_H

/* The texel column (or row) index i lands on in a texture `size` wide. */
inline uint cls_wrap_texel(int i, uint size, uint wrap) {
    const int n = (int)size;
    if (wrap == CLS_WRAP_CLAMP_TO_EDGE) return (uint)clamp(i, 0, n - 1);
    if (wrap == CLS_WRAP_MIRRORED_REPEAT) {
        const int p = ((i % (2 * n)) + 2 * n) % (2 * n);
        return (uint)(p < n ? p : 2 * n - 1 - p);
    }
    return (uint)(((i % n) + n) % n);
}

/* u less whole periods of its wrap (exact: the difference of two floats this close is), or
 * clamped where every sample is an edge texel's. */
inline float cls_reduce_coordinate(float u, uint wrap) {
    if (wrap == CLS_WRAP_REPEAT) return u - floor(u);
    if (wrap == CLS_WRAP_MIRRORED_REPEAT) return u - 2.0f * floor(0.5f * u);
    return clamp(u, -1.0f, 2.0f);
}

inline float4 cls_texel(global const ClsTexture* t, global const float4* texels, uint x, uint y) {
    return texels[t->first + y * t->width + x];
}

inline float4 cls_sample_texture(global const ClsTexture* t, global const float4* texels, float2 uv) {
#pragma OPENCL FP_CONTRACT OFF
    const float x = cls_reduce_coordinate(uv.x, t->wrap_s) * (float)t->width;
    const float y = cls_reduce_coordinate(uv.y, t->wrap_t) * (float)t->height;
    if (t->filter == CLS_FILTER_NEAREST) {
        return cls_texel(t, texels, cls_wrap_texel((int)floor(x), t->width, t->wrap_s),
                         cls_wrap_texel((int)floor(y), t->height, t->wrap_t));
    }
    const float xs = x - 0.5f, ys = y - 0.5f;
    const float x0 = floor(xs), y0 = floor(ys);
    const float fx = xs - x0, fy = ys - y0;
    const uint i0 = cls_wrap_texel((int)x0, t->width, t->wrap_s),
               i1 = cls_wrap_texel((int)x0 + 1, t->width, t->wrap_s);
    const uint j0 = cls_wrap_texel((int)y0, t->height, t->wrap_t),
               j1 = cls_wrap_texel((int)y0 + 1, t->height, t->wrap_t);
    const float4 top = cls_texel(t, texels, i0, j0) * (1.0f - fx) + cls_texel(t, texels, i1, j0) * fx;
    const float4 bottom = cls_texel(t, texels, i0, j1) * (1.0f - fx) + cls_texel(t, texels, i1, j1) * fx;
    return top * (1.0f - fy) + bottom * fy;
}

/* Texture coordinates at barycentrics (b1, b2) of triangle `tri` (vertex 0 weighs 1 - b1 - b2). */
inline float2 cls_texcoord(global const uint* triangles, global const float* texcoords, uint tri, float b1,
                           float b2) {
#pragma OPENCL FP_CONTRACT OFF
    const uint3 v = vload3(tri, triangles);
    return vload2(v.x, texcoords) * (1.0f - b1 - b2) + vload2(v.y, texcoords) * b1 +
           vload2(v.z, texcoords) * b2;
}

/* The material texel t makes of *m (ClsMaterial's base_texture rule). */
inline void cls_apply_base_texel(ClsMaterial* m, float4 t) {
    m->kd_r *= t.x, m->kd_g *= t.y, m->kd_b *= t.z;
    m->ka_r *= t.x, m->ka_g *= t.y, m->ka_b *= t.z;
    m->ks_r += m->ksb_r * (t.x - 1.0f), m->ks_g += m->ksb_g * (t.y - 1.0f),
        m->ks_b += m->ksb_b * (t.z - 1.0f);
}

/* The scene's textures, as the direct pass and the path tracer bind them. */
typedef struct ClsTextures {
    global const uint* triangles;  /* 3 vertex ids per triangle */
    global const float* texcoords; /* 2 per vertex */
    global const ClsTexture* textures;
    global const float4* texels;
} ClsTextures;

/* *m textured at barycentrics (b1, b2) of triangle `tri`, if its material has a texture. */
inline void cls_texture_material(const ClsTextures* x, ClsMaterial* m, uint tri, float b1, float b2) {
    if (m->base_texture == CLS_NO_TEXTURE) return;
    const float2 uv = cls_texcoord(x->triangles, x->texcoords, tri, b1, b2);
    cls_apply_base_texel(m, cls_sample_texture(&x->textures[m->base_texture], x->texels, uv));
}

#endif /* CLSHADE_TEXTURE_H */
