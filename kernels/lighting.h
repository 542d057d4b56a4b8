/* Direct lighting at one point: the Lambert, Phong and Blinn-Phong models of the source
 * text (classic) or their normalised BRDFs (physical), summed over punctual lights with
 * KHR_lights_punctual falloff. Every guard is listed in docs/LIGHTING.md and repeated, with
 * its own code, by the double-precision reference (host/reference/direct_lighting_reference.cpp).
 * Needs clshade_shared.h and the CLS_* defines it documents. */
#ifndef CLSHADE_LIGHTING_H
#define CLSHADE_LIGHTING_H

#include "clshade_shared.h"
#include "lobe_polynomial.h"

#define CLS_PI 3.14159265358979323846f

/* 1: point and spot lights without distance falloff, as the source text's point light
 * (--falloff none); 0: inverse square, as KHR_lights_punctual. */
#ifndef CLS_FALLOFF_NONE
#define CLS_FALLOFF_NONE 0
#endif

/* Scale-safe normalisation: dividing by the largest component first keeps |v|^2 in [1, 3],
 * so vectors with components of 1e-30 or 1e30 normalise without underflow or overflow.
 * Returns 0 for a zero, infinite or NaN vector (the caller falls back). (lighting8.h's lanes
 * scale by a power of two instead, which is exact and cheaper there.) */
inline int cls_normalize(float3 v, float3* unit, float* length)
{
    const float m = fmax(fmax(fabs(v.x), fabs(v.y)), fabs(v.z));
    if (!(m > 0.0f) || !isfinite(m)) return 0;
    const float3 s = v / m;
    const float l = sqrt(dot(s, s));
    *unit = s / l;
    *length = m * l;
    return 1;
}

/* 1: an orthographic camera, whose viewer is in the same direction from every point. */
#ifndef CLS_ORTHOGRAPHIC
#define CLS_ORTHOGRAPHIC 0
#endif

/* The unit direction from P to the viewer: towards the eye, or with CLS_ORTHOGRAPHIC the
 * camera's backward axis `to_viewer` (unit). Returns 0 where there is none (P at the eye). */
inline int cls_view_direction(float3 P, float3 eye, float3 to_viewer, float3* V)
{
#if CLS_ORTHOGRAPHIC
    *V = to_viewer;
    return 1;
#else
    float length;
    return cls_normalize(eye - P, V, &length);
#endif
}

/* The specular lobe x^n with x = 1 - d in [0, 1] given by its deviation d = 1 - x, n >= 0.
 * For unit vectors a, b: 1 - a.b = |a - b|^2 / 2, which float computes to a few ulp of d
 * itself, whereas a.b carries an absolute error of ~1e-7 that x^n amplifies n times
 * (a 10% error at n = 1e6). 0^0 is defined as 1: n = 0 is a constant lobe, the limit of x^n
 * as n -> 0 for every x > 0. (On PoCL powr(0, 0) is NaN while pow(0, 0) is 1, so the edge
 * cases are decided here, never by the library.) */
inline float cls_lobe(float d, float n)
{
    if (n == 0.0f) return 1.0f;
    if (d >= 1.0f) return 0.0f;
    d = fmax(d, 0.0f);
#if CLS_POW_FORM == CLS_POW_EXP_LOG1P
    return exp(n * log1p(-d));
#elif CLS_POW_FORM == CLS_POW_POLYNOMIAL
    return cls_power_polynomial(d, n);
#elif CLS_POW_FORM == CLS_POW_EXP2_LOG2
    return exp2(n * log2(1.0f - d));
#elif CLS_POW_FORM == CLS_POW_POW
    return pow(1.0f - d, n);
#else
    return powr(1.0f - d, n);
#endif
}

/* 1 - a.b for unit vectors, to a few ulp of the result. */
inline float cls_deviation(float3 a, float3 b)
{
    const float3 t = a - b;
    return 0.5f * dot(t, t);
}

/* Below this |L + V|^2, cls_half_deviation scales L + V up first: |L + V| < 2^-30, where the
 * squares of its components (and of the cross product's) would lose bits to underflow. */
#define CLS_HALF_VECTOR_TINY 0x1p-60f

/* 1 - N.H for the unit half vector H of the unit directions L and V at a unit normal N, where
 * N.L > 0 and N.V > 0 (a lobe is evaluated only there), without normalising h = L + V: for a
 * unit N, |h|^2 - (N.h)^2 = |N x h|^2, so
 *     1 - N.h / |h| = |N x h|^2 / (|h| (|h| + N.h)),
 * and every sum in it is of like-signed terms (N.h = N.L + N.V > 0): no cancellation. d comes
 * to a few ulp of itself plus the rounding of h's direction, as cls_deviation(N, H) gives it
 * from a normalised H, for one square root and one division where normalising h costs a square
 * root and three divisions (docs/LIGHTING.md, "The half vector's deviation"; bounds in
 * tests/half_deviation_test.cpp). N.h is taken from h itself, not as N.L + N.V: their
 * roundings are absolute, as large as a short h's whole length. The quotient does not change
 * when h is scaled, so a short h is first scaled by the power of two below its largest
 * component, which is exact. */
inline float cls_half_deviation(float3 N, float3 L, float3 V)
{
    float3 h = L + V;
    float hh = dot(h, h);
    if (hh < CLS_HALF_VECTOR_TINY) {
        const float m = fmax(fmax(fabs(h.x), fabs(h.y)), fabs(h.z));
        h *= as_float((254 - clamp(as_int(m) >> 23, 2, 252)) << 23);
        hh = dot(h, h);
    }
    const float hl = sqrt(hh);
    const float3 x = cross(N, h);
    return dot(x, x) / (hl * (hl + dot(N, h)));
}

inline float3 cls_clamp_finite(float3 v) { return fmin(v, (float3)(FLT_MAX)); }

/* Irradiance scale (colour x intensity x attenuation) and unit direction L from the point
 * to light `light`. Returns 0 when the light cannot reach the point's side of anything
 * (zero distance, outside the cone or range). */
inline int cls_light_at(global const ClsLight* light, float3 P, float3* L, float3* E)
{
    const float3 colour = (float3)(light->r, light->g, light->b);
    if (light->type == CLS_LIGHT_DIRECTIONAL) {
        *L = -(float3)(light->dx, light->dy, light->dz);
        *E = colour;
        return 1;
    }
    float d;
    if (!cls_normalize((float3)(light->px, light->py, light->pz) - P, L, &d)) return 0;
    d = fmax(d, CLS_MIN_LIGHT_DISTANCE);
#if CLS_FALLOFF_NONE
    float attenuation = 1.0f;  /* the source text's point light: no falloff with distance */
#else
    float attenuation = 1.0f / (d * d);  /* inverse square; 0 when d*d overflows */
#endif
    if (light->range > 0.0f) {
        const float r = d / light->range;
        const float r2 = r * r;
        attenuation *= clamp(1.0f - r2 * r2, 0.0f, 1.0f);
    }
    if (light->type == CLS_LIGHT_SPOT) {
        const float cd = -dot((float3)(light->dx, light->dy, light->dz), *L);
        float a = clamp(cd * light->spot_scale + light->spot_offset, 0.0f, 1.0f);
        attenuation *= a * a;
    }
    if (!(attenuation > 0.0f)) return 0;
    *E = cls_clamp_finite(colour * attenuation);
    return 1;
}

/* Reflected light from one light: diffuse + specular, each clamped to FLT_MAX. */
inline float3 cls_reflect_light(float3 N, float3 V, float3 L, float3 E, int has_view,
                                const ClsMaterial* m)
{
    float cos_theta = dot(N, L);
    if (!(cos_theta > 0.0f)) return (float3)(0.0f);  /* light behind the surface (or NaN) */
    cos_theta = fmin(cos_theta, 1.0f);
    const float3 kd = (float3)(m->kd_r, m->kd_g, m->kd_b);
#if CLS_PHYSICAL
    float3 result = cls_clamp_finite(kd * (cos_theta / CLS_PI) * E);
#else
    float3 result = cls_clamp_finite(kd * cos_theta * E);
#endif

#if CLS_HAS_SPECULAR && CLS_MODEL != CLS_MODEL_LAMBERT
    const float3 ks = (float3)(m->ks_r, m->ks_g, m->ks_b);
    /* No highlight for a viewer behind the shading surface: that also keeps L + V away from 0,
     * where the half vector is undefined, since N.(L + V) > 0. */
    if (has_view && dot(N, V) > 0.0f && any(ks != (float3)(0.0f))) {
#if CLS_MODEL == CLS_MODEL_PHONG
        const float3 R = 2.0f * cos_theta * N - L;
        const float d = cls_deviation(V, R);
#if CLS_PHYSICAL
        const float norm = (m->ns + 2.0f) / (2.0f * CLS_PI) * cos_theta;
#endif
#else
        const float d = cls_half_deviation(N, L, V);
#if CLS_PHYSICAL
        const float norm = (m->ns + 8.0f) / (8.0f * CLS_PI) * cos_theta;
#endif
#endif
        const float lobe = cls_lobe(d, m->ns);
#if CLS_PHYSICAL
        result = cls_clamp_finite(result + cls_clamp_finite(ks * (lobe * norm) * E));
#else
        result = cls_clamp_finite(result + cls_clamp_finite(ks * lobe * E));
#endif
    }
#endif
    return result;
}

#endif /* CLSHADE_LIGHTING_H */
