/* Material textures (host/scene/texture.hpp defines the sampling in double; this is the
 * same sequence of steps in float): a G-buffer sample's texture coordinates from its
 * triangle's vertices, the texels there (nearest or bilinear, each of the four wrapped on its
 * own) of the material's base colour, metallic-roughness, emissive and occlusion textures,
 * and the material they make. Compiled in with CLS_HAS_TEXTURES only. */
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

/* Texture coordinates of texture use t at barycentrics (b1, b2) of triangle `tri` (vertex 0
 * weighs 1 - b1 - b2): its coordinate set's, transformed by its KHR_texture_transform. */
inline float2 cls_texcoord(global const ClsTexture* t, global const uint* triangles,
                           global const float* texcoords, uint tri, float b1, float b2) {
#pragma OPENCL FP_CONTRACT OFF
    const uint3 v = vload3(tri, triangles) + t->texcoord_first;
    const float2 uv =
        vload2(v.x, texcoords) * (1.0f - b1 - b2) + vload2(v.y, texcoords) * b1 + vload2(v.z, texcoords) * b2;
    if (!t->transformed) return uv;
    const float su = t->scale_u * uv.x, sv = t->scale_v * uv.y;
    return (float2)(t->offset_u + (t->cos_rotation * su + t->sin_rotation * sv),
                    t->offset_v + (t->cos_rotation * sv - t->sin_rotation * su));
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
    global const float* texcoords; /* 2 per vertex: TEXCOORD_0, then TEXCOORD_1 (ClsTexture.texcoord_first) */
    global const ClsTexture* textures;
    global const float4* texels;
} ClsTextures;

/* glTF roughness r to the specular exponent (CLS_MIN_DERIVED_NS's rule, in float). */
inline float cls_roughness_to_ns(float r) {
    r = clamp(r, 0.0f, 1.0f);
    const float a2 = (r * r) * (r * r);
    if (a2 <= 2.0f / (CLS_MAX_DERIVED_NS + 2.0f)) return CLS_MAX_DERIVED_NS;
    return clamp(2.0f / a2 - 2.0f, CLS_MIN_DERIVED_NS, CLS_MAX_DERIVED_NS);
}

/* The material a metallic-roughness texel t makes with base colour `base` (ClsMaterial's
 * metallic_roughness_texture rule). */
inline void cls_apply_metallic_roughness(ClsMaterial* m, float3 base, float4 t) {
    const float metal = m->metallic * t.z, rough = m->roughness * t.y;
    const float3 kd = base * (1.0f - metal);
    const float3 ks = (float3)(m->f0_r, m->f0_g, m->f0_b) * (1.0f - metal) + base * metal;
    m->kd_r = m->ka_r = kd.x, m->kd_g = m->ka_g = kd.y, m->kd_b = m->ka_b = kd.z;
    m->ks_r = ks.x, m->ks_g = ks.y, m->ks_b = ks.z;
    m->ns = cls_roughness_to_ns(rough);
}

/* The emission texel t makes: e t (ClsMaterial's emissive_texture rule). */
inline void cls_apply_emissive_texel(ClsMaterial* m, float4 t) {
    m->e_r *= t.x, m->e_g *= t.y, m->e_b *= t.z;
}

/* The ambient reflectance the occlusion ao makes: ka (1 + strength (ao - 1)). */
inline void cls_apply_occlusion(ClsMaterial* m, float ao) {
    const float k = 1.0f + m->occlusion_strength * (ao - 1.0f);
    m->ka_r *= k, m->ka_g *= k, m->ka_b *= k;
}

/* The texel of texture use `texture` at barycentrics (b1, b2) of triangle `tri`. */
inline float4 cls_texel_at(const ClsTextures* x, uint texture, uint tri, float b1, float b2) {
    global const ClsTexture* t = &x->textures[texture];
    return cls_sample_texture(t, x->texels, cls_texcoord(t, x->triangles, x->texcoords, tri, b1, b2));
}

/* *m textured at barycentrics (b1, b2) of triangle `tri`, by each texture it has. */
inline void cls_texture_material(const ClsTextures* x, ClsMaterial* m, uint tri, float b1, float b2) {
    if (m->base_texture == CLS_NO_TEXTURE && m->emissive_texture == CLS_NO_TEXTURE &&
        m->occlusion_texture == CLS_NO_TEXTURE && m->metallic_roughness_texture == CLS_NO_TEXTURE)
        return;
    float4 base_texel = (float4)(1.0f);
    if (m->base_texture != CLS_NO_TEXTURE) base_texel = cls_texel_at(x, m->base_texture, tri, b1, b2);
    if (m->metallic_roughness_texture != CLS_NO_TEXTURE)
        cls_apply_metallic_roughness(m, (float3)(m->base_r, m->base_g, m->base_b) * base_texel.xyz,
                                     cls_texel_at(x, m->metallic_roughness_texture, tri, b1, b2));
    else if (m->base_texture != CLS_NO_TEXTURE)
        cls_apply_base_texel(m, base_texel);
    if (m->emissive_texture != CLS_NO_TEXTURE)
        cls_apply_emissive_texel(m, cls_texel_at(x, m->emissive_texture, tri, b1, b2));
    if (m->occlusion_texture != CLS_NO_TEXTURE)
        cls_apply_occlusion(m, cls_texel_at(x, m->occlusion_texture, tri, b1, b2).x);
}

/* The emitted radiance `le` of an emitter's point at barycentrics (b1, b2) of triangle `tri`
 * whose material is m: times its emissive texture's texel there, if it has one. */
inline float3 cls_textured_emission(const ClsTextures* x, global const ClsMaterial* m, float3 le, uint tri,
                                    float b1, float b2) {
    if (m->emissive_texture == CLS_NO_TEXTURE) return le;
    return le * cls_texel_at(x, m->emissive_texture, tri, b1, b2).xyz;
}

#endif /* CLSHADE_TEXTURE_H */
