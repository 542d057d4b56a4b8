/* Material textures (host/scene/texture.hpp defines the sampling in double; this is the
 * same sequence of steps in float): a G-buffer sample's texture coordinates from its
 * triangle's vertices, its footprint and level of detail (the direct pass's), the texels
 * there (nearest or bilinear on one level, each of the four wrapped on its own, and between
 * mip levels nearest or blended) of the material's base colour, metallic-roughness, emissive
 * and occlusion textures, and the material they make; the normal texture's tilted shading
 * normal. Compiled in with CLS_HAS_TEXTURES only. */
#ifndef CLSHADE_TEXTURE_H
#define CLSHADE_TEXTURE_H

#include "lighting.h" /* cls_normalize */
#include "texel_source.h"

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

/* Level `level` of t (host/scene/texture.hpp: level k is max(1, width >> k) wide; levels
 * follow each other from t->first) sampled with `filter` at uv. */
inline float4 cls_sample_level(global const ClsTexture* t, CLS_TEXELS texels, uint level, uint filter,
                               float2 uv) {
#pragma OPENCL FP_CONTRACT OFF
    uint first = t->first, width = t->width, height = t->height;
    for (uint k = 0; k < level; ++k) {
        first += width * height;
        width = max(1u, width / 2u), height = max(1u, height / 2u);
    }
    const float x = cls_reduce_coordinate(uv.x, t->wrap_s) * (float)width;
    const float y = cls_reduce_coordinate(uv.y, t->wrap_t) * (float)height;
    if (filter == CLS_FILTER_NEAREST) {
        return cls_texel(texels, first + cls_wrap_texel((int)floor(y), height, t->wrap_t) * width +
                                     cls_wrap_texel((int)floor(x), width, t->wrap_s));
    }
    const float xs = x - 0.5f, ys = y - 0.5f;
    const float x0 = floor(xs), y0 = floor(ys);
    const float fx = xs - x0, fy = ys - y0;
    const uint i0 = cls_wrap_texel((int)x0, width, t->wrap_s), i1 = cls_wrap_texel((int)x0 + 1, width, t->wrap_s);
    const uint j0 = first + cls_wrap_texel((int)y0, height, t->wrap_t) * width,
               j1 = first + cls_wrap_texel((int)y0 + 1, height, t->wrap_t) * width;
    const float4 top = cls_texel(texels, j0 + i0) * (1.0f - fx) + cls_texel(texels, j0 + i1) * fx;
    const float4 bottom = cls_texel(texels, j1 + i0) * (1.0f - fx) + cls_texel(texels, j1 + i1) * fx;
    return top * (1.0f - fy) + bottom * fy;
}

/* t at uv without a footprint: level 0 with the magnification filter. */
inline float4 cls_sample_texture(global const ClsTexture* t, CLS_TEXELS texels, float2 uv) {
    return cls_sample_level(t, texels, 0u, t->filter, uv);
}

/* t at uv with level of detail lambda (sample_texture_lod's rules). */
inline float4 cls_sample_texture_lod(global const ClsTexture* t, CLS_TEXELS texels, float2 uv,
                                     float lambda) {
#pragma OPENCL FP_CONTRACT OFF
    if (!(lambda > 0.0f)) return cls_sample_texture(t, texels, uv);
    const uint last = t->levels - 1u;
    if (t->mip_filter == CLS_MIP_NONE) return cls_sample_level(t, texels, 0u, t->min_filter, uv);
    if (t->mip_filter == CLS_MIP_NEAREST) {
        const uint d = lambda >= (float)last ? last : lambda <= 0.5f ? 0u : (uint)(ceil(lambda + 0.5f) - 1.0f);
        return cls_sample_level(t, texels, min(d, last), t->min_filter, uv);
    }
    if (lambda >= (float)last) return cls_sample_level(t, texels, last, t->min_filter, uv);
    const float d = floor(lambda), f = lambda - d;
    return cls_sample_level(t, texels, (uint)d, t->min_filter, uv) * (1.0f - f) +
           cls_sample_level(t, texels, (uint)d + 1u, t->min_filter, uv) * f;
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

/* A fragment's footprint on its triangle (host/reference/texture_footprint.hpp defines it in
 * double): how its barycentrics change from its pixel to the next one right (db.x = db1/dx,
 * db.y = db2/dx) and down (db.z, db.w), where those pixels' rays meet the plane through P
 * normal to G. `unbounded` where a next ray runs parallel to the plane or away from it. */
typedef struct ClsFootprint {
    float4 db;
    int unbounded;
} ClsFootprint;

/* The point where the ray one pixel step s from the ray through P meets the plane through P
 * normal to n, less P: perspective (r = P - eye, depth = r . forward) depth n x (s x r) /
 * (n . r + depth n . s), the ray meeting the plane at a positive distance only when the
 * denominator has n . r's sign; orthographic (f the viewing axis) n x (s x f) / (n . f). The
 * triple products as s (n . r) - r (n . s): the dot products are needed anyway, and neither
 * form cancels more than the other (host/reference/texture_footprint.cpp bounds it). */
inline int cls_pixel_step_on_plane(float3 n, float3 s, float3 r, float depth, float nr, float3 f, float3* step) {
#pragma OPENCL FP_CONTRACT OFF
    const float ns = dot(n, s);
#if CLS_ORTHOGRAPHIC
    (void)r, (void)depth;
    const float nf = nr; /* n . f, passed as nr */
    *step = (s * nf - f * ns) / nf;
    return nf != 0.0f;
#else
    (void)f;
    const float k = nr + depth * ns;
    *step = (depth / k) * (s * nr - r * ns);
    return k / nr > 0.0f;
#endif
}

inline ClsFootprint cls_barycentric_footprint(float3 P, float3 G, float3 eye, float3 step_x, float3 step_y,
                                              float3 forward, global const float* positions,
                                              global const uint* triangles, uint tri) {
#pragma OPENCL FP_CONTRACT OFF
    ClsFootprint fp = {(float4)(0.0f), 0};
    if (all(step_x == 0.0f) && all(step_y == 0.0f)) return fp; /* no pixel rays: the finest level */
    const uint3 v = vload3(tri, triangles);
    const float3 p0 = vload3(v.x, positions);
    const float3 e1 = vload3(v.y, positions) - p0, e2 = vload3(v.z, positions) - p0;
    const float3 n = cross(e1, e2);
    const float nn = dot(n, n);
    if (!(nn > 0.0f) || isinf(nn)) return fp; /* no plane to map (in float): the finest level */
    const float3 r = P - eye;
#if CLS_ORTHOGRAPHIC
    const float depth = 0.0f, nr = dot(G, forward);
#else
    const float depth = dot(r, forward), nr = dot(G, r);
#endif
    float3 dx, dy;
    if (!cls_pixel_step_on_plane(G, step_x, r, depth, nr, forward, &dx) ||
        !cls_pixel_step_on_plane(G, step_y, r, depth, nr, forward, &dy)) {
        fp.unbounded = 1;
        return fp;
    }
    /* d = e1 db1 + e2 db2 for d in the plane: db1 = (d x e2) . n / n . n = d . (e2 x n) / n . n,
     * db2 = (e1 x d) . n / n . n = d . (n x e1) / n . n. */
    const float3 g1 = cross(e2, n), g2 = cross(n, e1);
    fp.db = (float4)(dot(dx, g1), dot(dx, g2), dot(dy, g1), dot(dy, g2)) / nn;
    return fp;
}

/* Texture use t's level of detail over footprint fp of triangle `tri` (texture_lod's rule):
 * its coordinates' change, transformed by its KHR_texture_transform's linear part, in texels. */
inline float cls_texture_lod(global const ClsTexture* t, global const uint* triangles, global const float* texcoords,
                             uint tri, const ClsFootprint* fp) {
#pragma OPENCL FP_CONTRACT OFF
    if (fp->unbounded) return INFINITY;
    const uint3 v = vload3(tri, triangles) + t->texcoord_first;
    const float2 t0 = vload2(v.x, texcoords);
    const float2 d1 = vload2(v.y, texcoords) - t0, d2 = vload2(v.z, texcoords) - t0;
    float2 dx = d1 * fp->db.x + d2 * fp->db.y, dy = d1 * fp->db.z + d2 * fp->db.w;
    if (t->transformed) {
        const float2 sx = (float2)(t->scale_u, t->scale_v) * dx, sy = (float2)(t->scale_u, t->scale_v) * dy;
        dx = (float2)(t->cos_rotation * sx.x + t->sin_rotation * sx.y, t->cos_rotation * sx.y - t->sin_rotation * sx.x);
        dy = (float2)(t->cos_rotation * sy.x + t->sin_rotation * sy.y, t->cos_rotation * sy.y - t->sin_rotation * sy.x);
    }
    const float2 size = (float2)((float)t->width, (float)t->height);
    dx = dx * size, dy = dy * size;
    return 0.5f * log2(fmax(dot(dx, dx), dot(dy, dy)));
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
    global const float* positions; /* 3 per vertex: footprints (the direct pass) and normal textures' sides */
    global const float* texcoords; /* 2 per vertex: TEXCOORD_0, then TEXCOORD_1 (ClsTexture.texcoord_first) */
    global const ClsTexture* textures;  /* the texels travel beside (texel_source.h) */
    global const float4* tangents; /* 1 per vertex (Scene::tangents), for normal textures */
    global const float4* colours;  /* 1 per vertex (Scene::vertex_colours), for vertex_coloured materials */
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

/* The coefficients the specular-glossiness texel t makes at a point whose base colour is
 * `base` (ClsMaterial's specular_glossiness_texture rule). */
inline void cls_apply_specular_glossiness(ClsMaterial* m, float3 base, float4 t) {
    const float3 spec = (float3)(m->f0_r, m->f0_g, m->f0_b) * t.xyz;
    const float rough = 1.0f - (1.0f - m->roughness) * t.w;
    const float3 kd = base * (1.0f - fmax(spec.x, fmax(spec.y, spec.z)));
    m->kd_r = m->ka_r = kd.x, m->kd_g = m->ka_g = kd.y, m->kd_b = m->ka_b = kd.z;
    m->ks_r = spec.x, m->ks_g = spec.y, m->ks_b = spec.z;
    m->ns = cls_roughness_to_ns(rough);
}

/* The point's f0 that KHR_materials_specular's texels make (s: the strength's, c: the
 * colour's; ClsMaterial's specular_texture rule): ks moved by its change and f0 replaced, so
 * that a metallic-roughness rule after this mixes the point's f0. */
inline void cls_apply_specular_texels(ClsMaterial* m, float4 s, float4 c) {
    const float3 f0 = fmin((float3)(m->f0c_r, m->f0c_g, m->f0c_b) * c.xyz, 1.0f) * (m->specular_factor * s.w);
    const float dielectric = 1.0f - m->metallic;
    m->ks_r += (f0.x - m->f0_r) * dielectric, m->ks_g += (f0.y - m->f0_g) * dielectric,
        m->ks_b += (f0.z - m->f0_b) * dielectric;
    m->f0_r = f0.x, m->f0_g = f0.y, m->f0_b = f0.z;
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

/* Whether texture use `texture` samples differently with a footprint: it has mip levels or
 * minifies with another filter than it magnifies (else every level of detail gives level 0
 * with its one filter, and no footprint is needed). */
inline int cls_texture_minifies(const ClsTextures* x, uint texture) {
    if (texture == CLS_NO_TEXTURE) return 0;
    global const ClsTexture* t = &x->textures[texture];
    return t->levels > 1u || t->min_filter != t->filter;
}

/* What multiplies a material's base colour at barycentrics (b1, b2) of triangle `tri`: the base
 * colour texture's texel t (1 without the texture) times the vertex colour there where the
 * material is vertex_coloured. */
inline float4 cls_base_multiplier(const ClsTextures* x, uint vertex_coloured, float4 t, uint tri, float b1,
                                  float b2) {
    if (!vertex_coloured) return t;
    const uint3 v = vload3(tri, x->triangles);
    return t * ((1.0f - b1 - b2) * x->colours[v.x] + b1 * x->colours[v.y] + b2 * x->colours[v.z]);
}

/* The texel of texture use `texture` at barycentrics (b1, b2) of triangle `tri`: over
 * footprint fp, or at the finest level without one (fp 0) or where the footprint cannot
 * change what it samples. */
inline float4 cls_texel_at(const ClsTextures* x, CLS_TEXELS texels, uint texture, uint tri, float b1, float b2,
                           const ClsFootprint* fp) {
    global const ClsTexture* t = &x->textures[texture];
    if (!fp || !cls_texture_minifies(x, texture))
        return cls_sample_texture(t, texels, cls_texcoord(t, x->triangles, x->texcoords, tri, b1, b2));
    return cls_sample_texture_lod(t, texels, cls_texcoord(t, x->triangles, x->texcoords, tri, b1, b2),
                                  cls_texture_lod(t, x->triangles, x->texcoords, tri, fp));
}

/* Where a fragment's footprint comes from (the direct pass's G-buffer sample and pixel rays;
 * cls_barycentric_footprint). */
typedef struct ClsFootprintSource {
    float3 P, G, eye, step_x, step_y, forward;
} ClsFootprintSource;

/* The shading normal m's normal texture makes of fragment normal N at barycentrics (b1, b2)
 * of triangle `tri` (ClsMaterial's normal_texture rule), seen from the side of the G-buffer's
 * geometric normal G: on a triangle seen from behind (G against the winding), N is the back
 * side's normal, and the frame is built on the front side's (-N) and the result reversed, as
 * the glTF sample viewer does. N itself where the frame degenerates (a zero normal, a tangent
 * along N, a tilted normal of length 0). */
inline float3 cls_normal_mapped(const ClsTextures* x, CLS_TEXELS texels, const ClsMaterial* m, uint tri, float b1,
                                float b2, const ClsFootprint* fp, float3 N, float3 G) {
    const float4 texel = cls_texel_at(x, texels, m->normal_texture, tri, b1, b2, fp);
    const float s = m->normal_scale;
    const float3 t = (float3)((2.0f * texel.x - 1.0f) * s, (2.0f * texel.y - 1.0f) * s, 2.0f * texel.z - 1.0f);
    const uint3 v = vload3(tri, x->triangles);
    const float3 p0 = vload3(v.x, x->positions);
    const float3 winding = cross(vload3(v.y, x->positions) - p0, vload3(v.z, x->positions) - p0);
    const float side = dot(winding, G) < 0.0f ? -1.0f : 1.0f;
    float3 n, tangent, tilted;
    float length;
    if (!cls_normalize(side * N, &n, &length)) return N;
    const float w0 = 1.0f - b1 - b2;
    const float4 T = w0 * x->tangents[v.x] + b1 * x->tangents[v.y] + b2 * x->tangents[v.z];
    if (!cls_normalize(T.xyz - n * dot(n, T.xyz), &tangent, &length)) return N;
    const float3 bitangent = (T.w < 0.0f ? -1.0f : 1.0f) * cross(n, tangent);
    if (!cls_normalize(tangent * t.x + bitangent * t.y + n * t.z, &tilted, &length)) return N;
    return side * tilted;
}

/* *m textured at barycentrics (b1, b2) of triangle `tri`, by each texture it has: over the
 * footprint `source` gives (computed only when one of them minifies), or without one (0) at
 * their finest levels. With N (the fragment's shading normal) and `source` given, a normal
 * texture tilts *N (cls_normal_mapped); without them it is not sampled. */
inline void cls_texture_material(const ClsTextures* x, CLS_TEXELS texels, ClsMaterial* m, uint tri, float b1, float b2,
                                 const ClsFootprintSource* source, float3* N) {
    const int normal_mapped = N && source && m->normal_texture != CLS_NO_TEXTURE;
    if (m->base_texture == CLS_NO_TEXTURE && m->emissive_texture == CLS_NO_TEXTURE &&
        m->occlusion_texture == CLS_NO_TEXTURE && m->metallic_roughness_texture == CLS_NO_TEXTURE &&
        m->specular_glossiness_texture == CLS_NO_TEXTURE && m->specular_texture == CLS_NO_TEXTURE &&
        m->specular_colour_texture == CLS_NO_TEXTURE && !m->vertex_coloured && !normal_mapped)
        return;
    ClsFootprint footprint;
    const ClsFootprint* fp = 0;
    if (source && (cls_texture_minifies(x, m->base_texture) || cls_texture_minifies(x, m->emissive_texture) ||
                   cls_texture_minifies(x, m->occlusion_texture) ||
                   cls_texture_minifies(x, m->metallic_roughness_texture) ||
                   cls_texture_minifies(x, m->specular_glossiness_texture) ||
                   cls_texture_minifies(x, m->specular_texture) ||
                   cls_texture_minifies(x, m->specular_colour_texture) ||
                   (normal_mapped && cls_texture_minifies(x, m->normal_texture)))) {
        footprint = cls_barycentric_footprint(source->P, source->G, source->eye, source->step_x, source->step_y,
                                              source->forward, x->positions, x->triangles, tri);
        fp = &footprint;
    }
    float4 base_texel = (float4)(1.0f);
    if (m->base_texture != CLS_NO_TEXTURE) base_texel = cls_texel_at(x, texels, m->base_texture, tri, b1, b2, fp);
    base_texel = cls_base_multiplier(x, m->vertex_coloured, base_texel, tri, b1, b2);
    if (m->specular_texture != CLS_NO_TEXTURE || m->specular_colour_texture != CLS_NO_TEXTURE) {
        float4 s = (float4)(1.0f), c = (float4)(1.0f);
        if (m->specular_texture != CLS_NO_TEXTURE) s = cls_texel_at(x, texels, m->specular_texture, tri, b1, b2, fp);
        if (m->specular_colour_texture != CLS_NO_TEXTURE)
            c = cls_texel_at(x, texels, m->specular_colour_texture, tri, b1, b2, fp);
        cls_apply_specular_texels(m, s, c);
    }
    if (m->metallic_roughness_texture != CLS_NO_TEXTURE)
        cls_apply_metallic_roughness(m, (float3)(m->base_r, m->base_g, m->base_b) * base_texel.xyz,
                                     cls_texel_at(x, texels, m->metallic_roughness_texture, tri, b1, b2, fp));
    else if (m->specular_glossiness_texture != CLS_NO_TEXTURE)
        cls_apply_specular_glossiness(m, (float3)(m->base_r, m->base_g, m->base_b) * base_texel.xyz,
                                      cls_texel_at(x, texels, m->specular_glossiness_texture, tri, b1, b2, fp));
    else if (m->base_texture != CLS_NO_TEXTURE || m->vertex_coloured)
        cls_apply_base_texel(m, base_texel);
    if (m->unlit) cls_apply_emissive_texel(m, base_texel); /* its emission is the base colour */
    if (m->emissive_texture != CLS_NO_TEXTURE)
        cls_apply_emissive_texel(m, cls_texel_at(x, texels, m->emissive_texture, tri, b1, b2, fp));
    if (m->occlusion_texture != CLS_NO_TEXTURE)
        cls_apply_occlusion(m, cls_texel_at(x, texels, m->occlusion_texture, tri, b1, b2, fp).x);
    if (normal_mapped) *N = cls_normal_mapped(x, texels, m, tri, b1, b2, fp, *N, source->G);
}

/* The emitted radiance `le` of an emitter's point at barycentrics (b1, b2) of triangle `tri`
 * whose material is m: times its emissive texture's texel there, if it has one; for an unlit
 * material, times what multiplies its base colour there (cls_texture_material's rules, at the
 * finest levels). */
inline float3 cls_textured_emission(const ClsTextures* x, CLS_TEXELS texels, global const ClsMaterial* m, float3 le,
                                    uint tri, float b1, float b2) {
    if (m->unlit) {
        float4 t = (float4)(1.0f);
        if (m->base_texture != CLS_NO_TEXTURE) t = cls_texel_at(x, texels, m->base_texture, tri, b1, b2, 0);
        return le * cls_base_multiplier(x, m->vertex_coloured, t, tri, b1, b2).xyz;
    }
    if (m->emissive_texture == CLS_NO_TEXTURE) return le;
    return le * cls_texel_at(x, texels, m->emissive_texture, tri, b1, b2, 0).xyz;
}

#endif /* CLSHADE_TEXTURE_H */
