/* What the stochastic pass's two schedules share (kernels/path_trace.cl, one path per
 * work-item; kernels/path_wavefront.cl, the bounce loop split into kernels over queues): the
 * BSDF and its sampling, surface points, and each step of a path's bounce as a function, so
 * that both compute the same estimator with the same floating-point operations in the same
 * order (docs/PATH_TRACING.md; the reference: host/reference/path_trace_reference.cpp). */
#ifndef CLS_PATH_COMMON_H
#define CLS_PATH_COMMON_H

#include "bvh_traverse.h"
#include "lighting.h"
#include "ray_offset.h"
#include "sampler.h"
#include "sampling.h"
#include "texture.h"

/* Probability of sampling the specular lobe rather than the diffuse one. */
inline float cls_specular_weight(const ClsMaterial* m)
{
#if CLS_HAS_SPECULAR && CLS_MODEL != CLS_MODEL_LAMBERT
    const float s = m->ks_r + m->ks_g + m->ks_b, d = m->kd_r + m->kd_g + m->kd_b;
    return s + d > 0.0f ? s / (s + d) : 0.0f;
#else
    return 0.0f;
#endif
}

/* The pdf with which cls_sample_bsdf picks w_i (solid angle). */
inline float cls_bsdf_pdf(float3 N, float3 V, float3 wi, float p_spec, float n)
{
    const float cos_i = dot(N, wi);
    if (!(cos_i > 0.0f)) return 0.0f;
    float pdf = (1.0f - p_spec) * cos_i / CLS_PI;
#if CLS_HAS_SPECULAR && CLS_MODEL == CLS_MODEL_PHONG
    if (p_spec > 0.0f) pdf += p_spec * cls_lobe_pdf(cls_deviation(wi, 2.0f * dot(N, V) * N - V), n);
#elif CLS_HAS_SPECULAR && CLS_MODEL == CLS_MODEL_BLINN_PHONG
    float3 H;
    float length;
    if (p_spec > 0.0f && cls_normalize(wi + V, &H, &length)) {
        const float vh = dot(V, H);
        if (vh > 0.0f) pdf += p_spec * cls_lobe_pdf(cls_deviation(N, H), n) / (4.0f * vh);
    }
#endif
    return pdf;
}

/* Samples w_i: the specular lobe (around the mirror direction for Phong, the half vector
 * around N for Blinn-Phong) with probability p_spec, else the cosine hemisphere. */
inline float3 cls_sample_bsdf(float3 N, float3 V, float p_spec, float n, float4 r)
{
#if CLS_HAS_SPECULAR && CLS_MODEL == CLS_MODEL_PHONG
    if (r.x < p_spec) return cls_to_world(cls_sample_lobe(r.y, r.z, n), 2.0f * dot(N, V) * N - V);
#elif CLS_HAS_SPECULAR && CLS_MODEL == CLS_MODEL_BLINN_PHONG
    if (r.x < p_spec) {
        const float3 H = cls_to_world(cls_sample_lobe(r.y, r.z, n), N);
        return 2.0f * dot(V, H) * H - V;
    }
#endif
    return cls_to_world(cls_sample_cosine(r.y, r.z), N);
}

/* f_r cos(theta) for direction wi: the direct pass's physical terms with unit irradiance. */
inline float3 cls_f_cos(float3 N, float3 V, float3 wi, const ClsMaterial* m)
{
    return cls_reflect_light(N, V, wi, (float3)(1.0f), 1, m);
}

/* The filter's inverse CDF (host/stochastic/pixel_filter.hpp), interpolated linearly
 * between its `knots` entries: the offset from the pixel centre, in pixels, for u in [0, 1). */
inline float cls_filter_offset(global const float* table, uint knots, float u)
{
    const float x = u * (float)(knots - 1u);
    const uint k = min((uint)x, knots - 2u);
    return mix(table[k], table[k + 1u], x - (float)k);
}

inline float cls_max3(float3 v) { return fmax(v.x, fmax(v.y, v.z)); }

/* v with every component that overflowed clamped to FLT_MAX: radiance saturates like the
 * direct pass's products (docs/RELIABILITY.md). A NaN is kept, for the sample's final check
 * (fmin would turn it into FLT_MAX). */
inline float3 cls_saturate(float3 v) { return select(v, (float3)(FLT_MAX), isgreater(v, (float3)(FLT_MAX))); }

/* The power heuristic's weight for the strategy with pdf `a` against the one with pdf `b`,
 * a^2 / (a^2 + b^2), in a form whose squares cannot overflow (a pdf of 1e20 at a grazing
 * emitter would make Inf / Inf = NaN). */
inline float cls_power_heuristic(float a, float b)
{
    if (!(a > 0.0f)) return 0.0f;
    if (!(a > b)) {
        const float r = a / b;
        return r * r / (1.0f + r * r);
    }
    const float r = b / a;
    return 1.0f / (1.0f + r * r);
}

/* A surface point: position, shading normal and geometric normal on the side the path
 * arrives from, material. */
typedef struct ClsVertex {
    float3 P, N, Ng;
    uint material;
    uint triangle; /* where on which triangle, for its texture (CLS_HAS_TEXTURES) */
    float b1, b2;
} ClsVertex;

/* The material of the surface at x: textured there when it has a texture, and x's shading
 * normal tilted by its normal texture (once per vertex: every vertex of a path is made with
 * its interpolated normal and meets this once). */
inline ClsMaterial cls_vertex_material(global const ClsMaterial* materials, const ClsTextures* textures,
                                       CLS_TEXELS texels, ClsVertex* x)
{
    ClsMaterial m = materials[x->material];
#if CLS_HAS_TEXTURES
    cls_texture_material(textures, texels, &m, x->triangle, x->b1, x->b2, 0, 0); /* the finest levels: the pixel's samples average the footprint */
    if (m.normal_texture != CLS_NO_TEXTURE)
        x->N = cls_normal_mapped(textures, texels, &m, x->triangle, x->b1, x->b2, 0, x->N, x->Ng);
#endif
    return m;
}

/* The radiance material `mi` emits at barycentrics (b1, b2) of triangle `tri`: its emission,
 * times its emissive texture there if it has one. */
inline float3 cls_emission_at(global const ClsMaterial* materials, const ClsTextures* textures,
                              CLS_TEXELS texels, uint mi, uint tri, float b1, float b2)
{
    global const ClsMaterial* m = &materials[mi];
    const float3 le = (float3)(m->e_r, m->e_g, m->e_b);
#if CLS_HAS_TEXTURES
    return cls_textured_emission(textures, texels, m, le, tri, b1, b2);
#else
    return le;
#endif
}

/* Solid-angle pdf of light sampling the emitter `e` in direction wi at distance t, with
 * cos_l the cosine at the emitter. */
inline float cls_light_pdf(global const ClsEmitter* e, float t, float cos_l)
{
    return e->pick * t * t / (e->area * cos_l);
}

/* The surface point a ray along `dir` hit at barycentrics (b1, b2) of `tri`: its shading
 * and geometric normals turned to the side the ray arrives from, and whether that is the
 * front (counter-clockwise) side. Ng_front is the unturned face normal. */
inline void cls_surface_at(const ClsTriangle* tri, float b1, float b2, float3 dir, global const float* normals,
                           global const uint* triangles, global const uint* triangle_material, ClsVertex* x,
                           int* front, float3* Ng_front)
{
    const float3 v0 = (float3)(tri->v0_x, tri->v0_y, tri->v0_z);
    const float3 e1 = (float3)(tri->v1_x, tri->v1_y, tri->v1_z) - v0;
    const float3 e2 = (float3)(tri->v2_x, tri->v2_y, tri->v2_z) - v0;
    float3 Ng = normalize(cross(e1, e2));
    *Ng_front = Ng;
    *front = dot(Ng, dir) < 0.0f;
    const uint3 v = vload3(tri->id, triangles);
    const float w0 = 1.0f - b1 - b2;
    float3 N = w0 * vload3(v.x, normals) + b1 * vload3(v.y, normals) + b2 * vload3(v.z, normals);
    if (!*front) {
        Ng = -Ng;
        N = -N;
    }
    float n_length;
    if (!cls_normalize(N, &N, &n_length)) N = Ng;
    x->P = v0 + b1 * e1 + b2 * e2;
    x->N = N;
    x->Ng = Ng;
    x->material = triangle_material[tri->id];
    x->triangle = tri->id;
    x->b1 = b1;
    x->b2 = b2;
}

/* One step of a path at vertex x, as functions both schedules call. Each adds to radiance as
 * L = cls_saturate(L + term), in the order the megakernel's bounce loop meets the terms:
 * punctual lights, the emitter sample, then (after the BSDF-sampled ray is traced) what that
 * ray finds. */

/* Next-event estimation of a punctual light at x (deterministic: one shadow ray): the shadow
 * ray from `origin` along *dir up to *tmax (in units of |dir|), and what it adds to the path's
 * radiance unless something blocks it: *scale times *value, here the throughput beta times
 * the light's reflected radiance. The caller adds them as L + scale * value, one expression,
 * which the compiler may contract to a fused multiply-add as it did when this was written
 * inline: both schedules and the earlier kernel give the same floats. 0: it adds nothing, no
 * ray to trace. */
inline int cls_light_estimate(global const ClsLight* light, const ClsVertex* x, float3 V, const ClsMaterial* m,
                              float3 origin, float3 beta, float3* dir, float* tmax, float3* scale, float3* value)
{
    float3 Ld, E;
    if (!cls_light_at(light, x->P, &Ld, &E) || !(dot(Ld, x->Ng) > 0.0f)) return 0;
    const float3 contribution = cls_reflect_light(x->N, V, Ld, E, 1, m);
    if (!(cls_max3(contribution) > 0.0f)) return 0;
    float distance = INFINITY;
    if (light->type != CLS_LIGHT_DIRECTIONAL) distance = length((float3)(light->px, light->py, light->pz) - origin);
    *dir = Ld;
    *tmax = distance;
    *scale = beta;
    *value = contribution;
    return 1;
}

#if CLS_HAS_EMISSION
/* One emitter sample at x (random numbers rl: CLS_BLOCK_LIGHT of this bounce), weighted against
 * BSDF sampling by the power heuristic: its shadow ray (*tmax 1: the ray ends at the target)
 * and what it adds if unblocked, as cls_light_estimate (scale f L_e, value w / pdf). */
inline int cls_emitter_estimate(const ClsTraceParams* p, float4 rl, global const ClsEmitter* emitters,
                                global const ClsMaterial* materials, const ClsTextures* textures, CLS_TEXELS texels,
                                const ClsVertex* x, float3 V, const ClsMaterial* m, float p_spec, float3 origin,
                                float3 beta, float3* dir, float* tmax, float3* scale, float3* value)
{
    global const ClsEmitter* e = &emitters[cls_pick_emitter(emitters, p->emitter_count, rl.x)];
    const float3 e1 = (float3)(e->e1_x, e->e1_y, e->e1_z), e2 = (float3)(e->e2_x, e->e2_y, e->e2_z);
    const float2 b = cls_sample_triangle(rl.y, rl.z);
    const float3 nl = normalize(cross(e1, e2));
    const float3 Q = (float3)(e->v0_x, e->v0_y, e->v0_z) + b.x * e1 + b.y * e2;
#if CLS_HAS_ALPHA_MASK
    /* A point its material's alpha cuts out emits nothing (and no ray can hit it). */
    if (!cls_material_keeps(&materials[e->material], textures, texels, e->triangle, b.x, b.y)) return 0;
#endif
    float3 wi;
    float t;
    if (!cls_normalize(Q - x->P, &wi, &t) || !(dot(wi, x->Ng) > 0.0f)) return 0;
    float cos_l = -dot(nl, wi);
    if (e->two_sided) cos_l = fabs(cos_l);
    const float3 fcos = cls_f_cos(x->N, V, wi, m);
    if (!(cos_l > 0.0f) || !(cls_max3(fcos) > 0.0f)) return 0;
    /* The target is offset off the emitter towards the point, so the shadow ray stops short
     * of the emitter without an epsilon. */
    const float3 target = cls_offset_ray_origin(Q, dot(nl, wi) < 0.0f ? nl : -nl);
    *dir = target - origin;
    *tmax = 1.0f;
    const float pdf_l = cls_light_pdf(e, t, cos_l);
    const float pdf_b = cls_bsdf_pdf(x->N, V, wi, p_spec, m->ns);
    const float w = cls_power_heuristic(pdf_l, pdf_b);
    /* saturated step by step: FLT_MAX * 0 is 0, Inf * 0 would be NaN */
    float3 le = (float3)(e->le_r, e->le_g, e->le_b);
#if CLS_HAS_TEXTURES
    le = cls_textured_emission(textures, texels, &materials[e->material], le, e->triangle, b.x, b.y);
#endif
    *scale = cls_saturate(cls_saturate(beta * fcos) * le);
    *value = (float3)(pdf_l > 0.0f ? w / pdf_l : 0.0f);
    return 1;
}
#endif

/* Continues the path by sampling the BSDF with rb (CLS_BLOCK_BSDF of this bounce): the
 * direction *wi, its pdf, and the throughput times f cos / pdf. 0: the path ends here. */
inline int cls_continue_path(const ClsVertex* x, float3 V, const ClsMaterial* m, float p_spec, float4 rb,
                             float3* beta, float3* wi, float* pdf_b)
{
    *wi = normalize(cls_sample_bsdf(x->N, V, p_spec, m->ns, rb));
    if (!(dot(*wi, x->Ng) > 0.0f)) return 0; /* below the surface: no light arrives that way */
    *pdf_b = cls_bsdf_pdf(x->N, V, *wi, p_spec, m->ns);
    if (!(*pdf_b > 0.0f) || !isfinite(*pdf_b)) return 0; /* an infinite pdf carries no weight */
    *beta = cls_saturate(*beta * cls_f_cos(x->N, V, *wi, m) / *pdf_b);
    return 1;
}

#if CLS_HAS_EMISSION
/* L plus what the BSDF-sampled ray along wi (pdf pdf_b) finds on the triangle it hit at
 * distance t, when that is an emitter seen from its emitting side: its emission (material
 * `next`, textured there) weighted against light sampling by the power heuristic. */
inline float3 cls_add_hit_emission(float3 L, global const ClsEmitter* emitters, global const uint* triangle_emitter,
                                   uint triangle, int front, float3 Ng_front, float3 wi, float t, float pdf_b,
                                   float3 beta, const ClsMaterial* next)
{
    const uint emitter = triangle_emitter[triangle];
    if (emitter == CLS_NO_EMITTER || !(front || emitters[emitter].two_sided)) return L;
    const float pdf_l = cls_light_pdf(&emitters[emitter], t, fabs(dot(Ng_front, wi)));
    const float w = cls_power_heuristic(pdf_b, pdf_l);
    return cls_saturate(L + cls_saturate(beta * (float3)(next->e_r, next->e_g, next->e_b)) * w);
}
#endif

/* Russian roulette after bounce `bounce` (u: that bounce's CLS_BLOCK_BSDF .w): from rr_depth
 * on, the path survives with probability q and survivors are weighed by 1/q. 0: it ends. */
inline int cls_roulette(const ClsTraceParams* p, uint bounce, float u, float3* beta)
{
    if (bounce + 1 >= p->rr_depth) {
        const float q = fmin(cls_max3(*beta), 0.95f);
        if (!(u < q)) return 0;
        *beta = cls_saturate(*beta / q);
    }
    return 1;
}

/* Kahan-compensated sums: the running error stays at a float's rounding of the sum, however
 * many terms (1e5 samples per pixel lose nothing to the 24-bit mantissa). `c` holds the
 * negated low-order part lost so far. */
inline void cls_kahan_add(float4* sum, float4* c, float4 x)
{
    const float4 y = x - *c;
    const float4 t = *sum + y;
    *c = (t - *sum) - y;
    *sum = t;
}

/* Adds a pass's compensated sum (x, with its compensation xc) to the device's. */
inline void cls_accumulate(global float4* sum, global float4* compensation, uint i, float4 x, float4 xc)
{
    const float4 y = x - (compensation[i] + xc);
    const float4 t = sum[i] + y;
    compensation[i] = (t - sum[i]) - y;
    sum[i] = t;
}

/* Luminance (Rec. 709), the quantity adaptive sampling tests. */
inline float cls_luminance(float3 c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

/* Adds one sample's radiance L to a pass's compensated sums of a pixel: radiance and coverage
 * 1 in `total`, squared radiance and squared luminance in `squares`. */
inline void cls_add_sample(float4* total, float4* total_c, float4* squares, float4* squares_c, float3 L)
{
    /* Every product along a path saturates at FLT_MAX, so L is finite and non-negative; a NaN
     * from anything unforeseen counts as black, never as NaN. */
    if (!all(isfinite(L))) L = (float3)(0.0f);
    const float Y = fmin(cls_luminance(L), FLT_MAX);
    /* Sums in units of CLS_SUM_SCALE; squares saturate where L^2 exceeds a float. */
    cls_kahan_add(total, total_c, (float4)(L, 1.0f) * CLS_SUM_SCALE);
    cls_kahan_add(squares, squares_c, fmin((float4)(L * L, Y * Y), (float4)(FLT_MAX)) * CLS_SUM_SCALE);
}

/* Sample s of a pixel through the filter: a camera ray at the sampled sub-pixel position
 * (offsets drawn from the filter's inverse CDF, filter importance sampling), started on the
 * near plane as the rasterizer clips there. 0: no ray (a degenerate direction). */
inline int cls_camera_ray(const ClsTraceParams* p, const ClsSampleKey* key, global const float* filter,
                          float3* origin, float3* dir, float* tmax)
{
    const uint pixel = key->pixel;
    const float4 u = cls_sample4(key, 0u, CLS_BLOCK_CAMERA);
    const float sx = (float)(pixel % p->width) + 0.5f + cls_filter_offset(filter, p->filter_knots, u.x);
    const float sy = (float)(pixel / p->width) + 0.5f + cls_filter_offset(filter, p->filter_knots, u.y);
    const float3 d = (float3)(p->corner_x, p->corner_y, p->corner_z) + sx * (float3)(p->step_x_x, p->step_x_y, p->step_x_z) +
                     sy * (float3)(p->step_y_x, p->step_y_y, p->step_y_z);
    const float3 eye = (float3)(p->eye_x, p->eye_y, p->eye_z);
#if CLS_ORTHOGRAPHIC
    /* d is the offset in the image plane; the ray runs along the viewing axis from the near
     * plane to the far one (an orthographic camera always has one). */
    *dir = (float3)(p->forward_x, p->forward_y, p->forward_z);
    *origin = eye + d + p->znear * *dir;
    *tmax = p->zfar - p->znear;
#else
    float d_length;
    if (!cls_normalize(d, dir, &d_length)) return 0;
    /* d has unit depth along the viewing axis: z_near d is on the near plane. */
    *tmax = p->zfar > 0.0f ? (p->zfar - p->znear) * d_length : INFINITY;
    *origin = eye + p->znear * d;
#endif
    return 1;
}

/* The first vertex a camera ray along `dir` found (slot `hit` of the BVH's triangles at
 * barycentrics b1, b2), the direction to the eye, and the emission seen there. */
inline void cls_camera_hit(float3 dir, uint hit, float b1, float b2, global const CLS_BVH_TRIANGLES* tris,
                           global const float* normals, global const uint* triangles,
                           global const uint* triangle_material, global const ClsMaterial* materials,
                           global const ClsEmitter* emitters, global const uint* triangle_emitter,
                           const ClsTextures* textures, CLS_TEXELS texels, ClsVertex* x, float3* V, float3* Le)
{
    int front;
    float3 Ng_front;
    const ClsTriangle hit_triangle = cls_hit_triangle(tris, hit);
    cls_surface_at(&hit_triangle, b1, b2, dir, normals, triangles, triangle_material, x, &front, &Ng_front);
    *V = -dir;
    *Le = (float3)(0.0f);
#if CLS_HAS_EMISSION
    const uint emitter = triangle_emitter[hit_triangle.id];
    if (emitter != CLS_NO_EMITTER && (front || emitters[emitter].two_sided))
        *Le = cls_emission_at(materials, textures, texels, x->material, x->triangle, x->b1, x->b2);
#endif
}

/* Slot i's first vertex from the G-buffer: its pixel-centre hit (which faces the camera), the
 * direction to the eye, and the emission seen there. */
inline ClsVertex cls_gbuffer_vertex(const ClsTraceParams* p, uint i, global const float* px, global const float* py,
                                    global const float* pz, global const float* nx, global const float* ny,
                                    global const float* nz, global const float* gx, global const float* gy,
                                    global const float* gz, global const uint* material, global const uint* triangle,
                                    global const float* b1, global const float* b2,
                                    global const ClsMaterial* materials, const ClsTextures* textures,
                                    CLS_TEXELS texels, float3* V, float3* Le)
{
    ClsVertex x;
    x.triangle = triangle[i];
    x.b1 = b1[i];
    x.b2 = b2[i];
    x.P = (float3)(px[i], py[i], pz[i]);
    x.Ng = (float3)(gx[i], gy[i], gz[i]);
    float length;
    if (!cls_normalize((float3)(nx[i], ny[i], nz[i]), &x.N, &length)) x.N = x.Ng;
    x.material = material[i];
    if (!cls_view_direction(x.P, (float3)(p->eye_x, p->eye_y, p->eye_z), -(float3)(p->forward_x, p->forward_y, p->forward_z),
                            V))
        *V = x.N;
    *Le = cls_emission_at(materials, textures, texels, x.material, x.triangle, x.b1, x.b2);
    return x;
}

#endif /* CLS_PATH_COMMON_H */
