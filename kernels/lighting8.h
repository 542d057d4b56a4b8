/* lighting.h's fragment shading for 8 consecutive covered pixels at once, in float8 lanes
 * over the G-buffer's structure of arrays: PoCL does not vectorise the scalar kernel across
 * work-items (its light loop and guards defeat the implicit vectoriser), while explicit
 * vector types reach the CPU's SIMD width. Every guard of lighting.h is here as a lane
 * mask and select() instead of a branch; tests compare both paths with the reference. */
#ifndef CLSHADE_LIGHTING8_H
#define CLSHADE_LIGHTING8_H

#include "force_inline.h"
#include "light_culling.h"
#include "lighting.h"
#include "texel_source.h"

/* Shadows (CLS_SHADOWS): the kernel that includes this file defines ClsLaneShadows (what the
 * lanes' shadow rays need) and cls8_unoccluded, the lanes among `lanes` that `light` reaches
 * unoccluded (direct_lighting.cl: each lane's shadow ray traced as the scalar kernel traces
 * it). Without shadows neither is used. */
struct ClsLaneShadows;
#if CLS_SHADOWS
int8 cls8_unoccluded(const struct ClsLaneShadows* shadows, CLS_TEXELS texels, global const ClsLight* light,
                     int8 lanes);
#endif

typedef struct ClsVec8 {
    float8 x, y, z;
} ClsVec8;

inline ClsVec8 cls8(float8 x, float8 y, float8 z) { ClsVec8 v = {x, y, z}; return v; }
inline ClsVec8 cls8_splat(float3 v) { return cls8((float8)(v.x), (float8)(v.y), (float8)(v.z)); }
inline ClsVec8 cls8_sub(ClsVec8 a, ClsVec8 b) { return cls8(a.x - b.x, a.y - b.y, a.z - b.z); }
inline ClsVec8 cls8_add(ClsVec8 a, ClsVec8 b) { return cls8(a.x + b.x, a.y + b.y, a.z + b.z); }
inline ClsVec8 cls8_scale(ClsVec8 a, float8 s) { return cls8(a.x * s, a.y * s, a.z * s); }
inline float8 cls8_dot(ClsVec8 a, ClsVec8 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline ClsVec8 cls8_select(ClsVec8 if_false, ClsVec8 if_true, int8 mask)
{
    return cls8(select(if_false.x, if_true.x, mask), select(if_false.y, if_true.y, mask),
                select(if_false.z, if_true.z, mask));
}
inline ClsVec8 cls8_clamp_finite(ClsVec8 v)
{
    return cls8(fmin(v.x, (float8)(FLT_MAX)), fmin(v.y, (float8)(FLT_MAX)), fmin(v.z, (float8)(FLT_MAX)));
}

/* cls_normalize per lane, the mask saying which lanes had a usable vector; scaled first by the
 * power of two 2^-k below the largest component (k clamped to [-125, 125]) rather than divided
 * by the component: the scaling is exact and a multiplication, where three divisions per
 * vector cost 5 % of a 16-light Blinn-Phong frame (docs/PERFORMANCE.md). |v|^2 stays in
 * [1, 12] (2^-48 to 2^8 for the components beyond the clamp), so 1e-30 and 1e30 still
 * normalise. */
CLS_FORCE_INLINE int8 cls8_normalize(ClsVec8 v, ClsVec8* unit, float8* length)
{
    const float8 m = fmax(fmax(fabs(v.x), fabs(v.y)), fabs(v.z));
    const int8 ok = (m > 0.0f) & isfinite(m);
    const int8 e = clamp(as_int8(m) >> 23, 2, 252);
    const ClsVec8 s = cls8_scale(v, as_float8((254 - e) << 23));
    const float8 l = sqrt(cls8_dot(s, s));
    *unit = cls8(s.x / l, s.y / l, s.z / l);
    *length = l * as_float8(e << 23);
    return ok;
}

inline float8 cls8_deviation(ClsVec8 a, ClsVec8 b)
{
    const ClsVec8 t = cls8_sub(a, b);
    return 0.5f * cls8_dot(t, t);
}

/* cls_lobe per lane. */
inline float8 cls8_lobe(float8 d, float8 n)
{
    const float8 dc = clamp(d, 0.0f, 1.0f);
#if CLS_POW_FORM == CLS_POW_EXP_LOG1P
    const float8 y = exp(n * log1p(-dc));
#elif CLS_POW_FORM == CLS_POW_POLYNOMIAL
    const float8 y = cls_power_polynomial8(dc, n);
#elif CLS_POW_FORM == CLS_POW_EXP2_LOG2
    const float8 y = exp2(n * log2(1.0f - dc));
#elif CLS_POW_FORM == CLS_POW_POW
    const float8 y = pow(1.0f - dc, n);
#else
    const float8 y = powr(1.0f - dc, n);
#endif
    return select(select(y, (float8)(0.0f), d >= 1.0f), (float8)(1.0f), n == 0.0f);
}

/* The material coefficients of the 8 lanes. */
typedef struct ClsMaterial8 {
    ClsVec8 ka, kd, ks, e;
    float8 ns;
} ClsMaterial8;

/* One field of eight materials in lanes: through pointers into global memory, or from
 * copies in private memory (the fragment kernel's textured materials). */
#define CLS_GATHER8(m, field) \
    (float8)(m[0]->field, m[1]->field, m[2]->field, m[3]->field, m[4]->field, m[5]->field, m[6]->field, m[7]->field)
#define CLS_GATHER8_PRIVATE(m, field) \
    (float8)(m[0].field, m[1].field, m[2].field, m[3].field, m[4].field, m[5].field, m[6].field, m[7].field)

/* The ClsMaterial8 of eight materials m, each field gathered by GATHER(m, field). */
#define CLS_MATERIAL8(m, GATHER)                                                           \
    (ClsMaterial8)                                                                         \
    {                                                                                      \
        cls8(GATHER(m, ka_r), GATHER(m, ka_g), GATHER(m, ka_b)),                           \
            cls8(GATHER(m, kd_r), GATHER(m, kd_g), GATHER(m, kd_b)),                       \
            cls8(GATHER(m, ks_r), GATHER(m, ks_g), GATHER(m, ks_b)),                       \
            cls8(GATHER(m, e_r), GATHER(m, e_g), GATHER(m, e_b)), GATHER(m, ns)            \
    }

inline ClsMaterial8 cls8_materials(global const ClsMaterial* m[8]) { return CLS_MATERIAL8(m, CLS_GATHER8); }

inline ClsMaterial8 cls8_private_materials(const ClsMaterial m[8]) { return CLS_MATERIAL8(m, CLS_GATHER8_PRIVATE); }

/* One material in every lane: the same values as gathering it eight times, for one load per
 * field instead of eight (8 consecutive pixels mostly show one surface). */
#define CLS_SPLAT8(m, field) ((float8)((m)->field))
inline ClsMaterial8 cls8_uniform_material(global const ClsMaterial* m) { return CLS_MATERIAL8(m, CLS_SPLAT8); }

/* cls_light_at for one light (uniform across lanes) at the lanes' points. */
CLS_FORCE_INLINE int8 cls8_light_at(global const ClsLight* light, ClsVec8 P, ClsVec8* L, ClsVec8* E)
{
    const float3 colour = (float3)(light->r, light->g, light->b);
    if (light->type == CLS_LIGHT_DIRECTIONAL) {
        *L = cls8_splat(-(float3)(light->dx, light->dy, light->dz));
        *E = cls8_splat(colour);
        return (int8)(-1);
    }
    float8 d;
    int8 ok = cls8_normalize(cls8_sub(cls8_splat((float3)(light->px, light->py, light->pz)), P), L, &d);
    d = fmax(d, CLS_MIN_LIGHT_DISTANCE);
#if CLS_FALLOFF_NONE
    float8 attenuation = (float8)(1.0f);
#else
    float8 attenuation = 1.0f / (d * d);
#endif
    if (light->range > 0.0f) {
        const float8 r = d / light->range;
        const float8 r2 = r * r;
        attenuation *= clamp(1.0f - r2 * r2, 0.0f, 1.0f);
    }
    if (light->type == CLS_LIGHT_SPOT) {
        const float8 cd = -cls8_dot(cls8_splat((float3)(light->dx, light->dy, light->dz)), *L);
        const float8 a = clamp(cd * light->spot_scale + light->spot_offset, 0.0f, 1.0f);
        attenuation *= a * a;
    }
    ok &= attenuation > 0.0f;
    *E = cls8_clamp_finite(cls8((float8)(colour.x) * attenuation, (float8)(colour.y) * attenuation,
                                (float8)(colour.z) * attenuation));
    return ok;
}

/* cls_reflect_light per lane; lanes outside `mask` give 0. */
CLS_FORCE_INLINE ClsVec8 cls8_reflect_light(ClsVec8 N, ClsVec8 V, ClsVec8 L, ClsVec8 E, int8 mask,
                                            int8 has_view, const ClsMaterial8* m)
{
    float8 cos_theta = cls8_dot(N, L);
    const int8 lit = mask & (cos_theta > 0.0f);
    cos_theta = fmin(cos_theta, 1.0f);
#if CLS_PHYSICAL
    const float8 diffuse_scale = cos_theta / CLS_PI;
#else
    const float8 diffuse_scale = cos_theta;
#endif
    ClsVec8 result = cls8_clamp_finite(cls8(m->kd.x * diffuse_scale * E.x, m->kd.y * diffuse_scale * E.y,
                                            m->kd.z * diffuse_scale * E.z));
#if CLS_HAS_SPECULAR && CLS_MODEL != CLS_MODEL_LAMBERT
    const int8 has_ks = (m->ks.x != 0.0f) | (m->ks.y != 0.0f) | (m->ks.z != 0.0f);
    const int8 specular = lit & has_view & (cls8_dot(N, V) > 0.0f) & has_ks;
#if CLS_MODEL == CLS_MODEL_PHONG
    const ClsVec8 R = cls8_sub(cls8_scale(N, 2.0f * cos_theta), L);
    const float8 d = cls8_deviation(V, R);
#if CLS_PHYSICAL
    const float8 norm = (m->ns + 2.0f) / (2.0f * CLS_PI) * cos_theta;
#endif
#else
    ClsVec8 H;
    float8 h_length;
    const int8 has_h = cls8_normalize(cls8_add(L, V), &H, &h_length);
    const float8 d = select((float8)(1.0f), cls8_deviation(N, H), has_h);
#if CLS_PHYSICAL
    const float8 norm = (m->ns + 8.0f) / (8.0f * CLS_PI) * cos_theta;
#endif
#endif
    const float8 lobe = cls8_lobe(d, m->ns);
#if CLS_PHYSICAL
    const float8 s = lobe * norm;
#else
    const float8 s = lobe;
#endif
    const ClsVec8 spec = cls8_clamp_finite(cls8(m->ks.x * s * E.x, m->ks.y * s * E.y, m->ks.z * s * E.z));
    result = cls8_select(result, cls8_clamp_finite(cls8_add(result, spec)), specular);
#endif
    return cls8_select(cls8_splat((float3)(0.0f)), result, lit);
}

/* Adds light `light` to the lanes it reaches (with CLS_SHADOWS, unoccluded); a light that
 * reaches no lane costs no shadow ray and no lobe. */
CLS_FORCE_INLINE void cls8_add_light(global const ClsLight* light, ClsVec8 P, ClsVec8 N, ClsVec8 V,
                                     int8 has_normal, int8 has_view, const ClsMaterial8* m,
                                     const struct ClsLaneShadows* shadows, CLS_TEXELS texels, ClsVec8* colour)
{
    ClsVec8 L, E;
    int8 reaches = cls8_light_at(light, P, &L, &E) & has_normal;
    if (!any(reaches)) return;
#if CLS_SHADOWS
    reaches = cls8_unoccluded(shadows, texels, light, reaches);
    if (!any(reaches)) return;
#else
    (void)shadows;
    (void)texels;
#endif
    const ClsVec8 c = cls8_reflect_light(N, V, L, E, reaches, has_view, m);
    *colour = cls8_select(*colour, cls8_clamp_finite(cls8_add(*colour, c)), reaches);
}

/* cls_shade_point for 8 lanes; with CLS_SHADOWS, `shadows` traces the lanes' shadow rays. With
 * CLS_CULL_LIGHTS, `tile_mask` is the mask cull_lights made for the lanes' tile: only the
 * lights in it whose range reaches the lanes' own bounding box are evaluated, in the same
 * order, which changes no bit of the result (light_culling.h). */
CLS_FORCE_INLINE ClsVec8 cls8_shade(ClsVec8 P, ClsVec8 N_in, ClsVec8 G_in, float3 eye, const ClsMaterial8* m,
                                    global const ClsLight* lights, const ClsShadeParams* params,
                                    global const uint* tile_mask, const struct ClsLaneShadows* shadows,
                                    CLS_TEXELS texels)
{
    ClsVec8 colour = cls8_splat((float3)(0.0f));
#if CLS_HAS_EMISSION
    colour = cls8_add(colour, m->e);
#endif
#if CLS_HAS_AMBIENT
    colour = cls8_clamp_finite(cls8_add(colour, cls8(m->ka.x * params->ambient_r, m->ka.y * params->ambient_g,
                                                     m->ka.z * params->ambient_b)));
#endif
    ClsVec8 N, V;
    float8 length;
    const int8 has_n = cls8_normalize(N_in, &N, &length);
    int8 has_normal = has_n; /* else: ambient and emission only */
    if (!all(has_n)) {
        /* The geometric normal stands in where the shading normal is unusable; normalised only
         * then, since the lanes' shading normals nearly always are. */
        ClsVec8 G;
        const int8 has_g = cls8_normalize(G_in, &G, &length);
        N = cls8_select(G, N, has_n);
        has_normal |= has_g;
    }
#if CLS_ORTHOGRAPHIC
    V = cls8_splat((float3)(params->to_viewer_x, params->to_viewer_y, params->to_viewer_z));
    const int8 has_view = (int8)(-1);
#else
    const int8 has_view = cls8_normalize(cls8_sub(cls8_splat(eye), P), &V, &length);
#endif
    const uint count = params->directional_count + params->point_count + params->spot_count;
#if CLS_CULL_LIGHTS
    float x[8], y[8], z[8];
    vstore8(P.x, 0, x);
    vstore8(P.y, 0, y);
    vstore8(P.z, 0, z);
    ClsBox box = cls_empty_box();
    for (int k = 0; k < 8; ++k) box = cls_box_add(box, (float3)(x[k], y[k], z[k]));
    for (uint w = 0; 32u * w < count; ++w) {
        /* the lights of this word in the tile's mask, lowest index first */
        for (uint bits = tile_mask[w]; bits != 0u; bits &= bits - 1u) {
            const uint i = 32u * w + (31u - clz(bits & (0u - bits)));
            if (cls_light_may_reach_box(&lights[i], box))
                cls8_add_light(&lights[i], P, N, V, has_normal, has_view, m, shadows, texels, &colour);
        }
    }
#else
    for (uint i = 0; i < count; ++i)
        cls8_add_light(&lights[i], P, N, V, has_normal, has_view, m, shadows, texels, &colour);
#endif
    return colour;
}

#endif /* CLSHADE_LIGHTING8_H */
