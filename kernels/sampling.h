/* Sampling routines of the stochastic pass, each with its pdf (tests/sampling_test.cpp checks
 * them with chi-square tests and integrates every pdf to 1). Directions are in a local frame
 * whose z axis is the lobe's axis. */
#ifndef CLSHADE_SAMPLING_H
#define CLSHADE_SAMPLING_H

#include "lighting.h"

/* An orthonormal basis around unit n (Duff et al. 2017, "Building an Orthonormal Basis,
 * Revisited", JCGT 6(1)): branch-free and continuous except at n.z = -0. */
inline void cls_basis(float3 n, float3* t, float3* b)
{
    const float sign = copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float c = n.x * n.y * a;
    *t = (float3)(1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x);
    *b = (float3)(c, sign + n.y * n.y * a, -n.y);
}

inline float3 cls_to_world(float3 d, float3 axis)
{
    float3 t, b;
    cls_basis(axis, &t, &b);
    return d.x * t + d.y * b + d.z * axis;
}

/* Cosine-weighted hemisphere by Shirley and Chiu's concentric disk map lifted to the
 * hemisphere (Malley's method): pdf cos(theta) / pi. */
inline float3 cls_sample_cosine(float u, float v)
{
    const float a = 2.0f * u - 1.0f, b = 2.0f * v - 1.0f;
    float r = 0.0f, phi = 0.0f;
    if (a != 0.0f || b != 0.0f) {
        if (fabs(a) > fabs(b)) {
            r = a;
            phi = (CLS_PI / 4.0f) * (b / a);
        } else {
            r = b;
            phi = (CLS_PI / 2.0f) - (CLS_PI / 4.0f) * (a / b);
        }
    }
    const float x = r * cos(phi), y = r * sin(phi);
    return (float3)(x, y, sqrt(fmax(0.0f, 1.0f - x * x - y * y)));
}

/* The power-cosine lobe (n + 1)/(2 pi) cos^n(alpha) around z: cos alpha = (1 - u)^(1/(n+1)).
 * 1 - cos alpha is computed by expm1/log1p so that n = 1e6 keeps its precision (cos alpha
 * itself would round to 1 and sin alpha to 0). */
inline float3 cls_sample_lobe(float u, float v, float n)
{
    const float one_minus_cos = -expm1(log1p(-u) / (n + 1.0f));
    const float cos_a = 1.0f - one_minus_cos;
    const float sin_a = sqrt(fmax(0.0f, one_minus_cos * (2.0f - one_minus_cos)));
    const float phi = 2.0f * CLS_PI * v;
    return (float3)(sin_a * cos(phi), sin_a * sin(phi), cos_a);
}

/* The lobe's pdf from the deviation d = 1 - cos(alpha) (cls_deviation of two unit vectors). */
inline float cls_lobe_pdf(float d, float n) { return (n + 1.0f) / (2.0f * CLS_PI) * cls_lobe(d, n); }

/* A uniform point on a triangle: barycentrics (b1, b2) of vertices 1 and 2 (pdf 1/area). */
inline float2 cls_sample_triangle(float u, float v)
{
    const float s = sqrt(u);
    return (float2)(s * (1.0f - v), s * v);
}

/* The emitter whose cdf interval holds u (binary search); the last one catches rounding. */
inline uint cls_pick_emitter(global const ClsEmitter* emitters, uint count, float u)
{
    uint lo = 0, hi = count - 1;
    while (lo < hi) {
        const uint mid = (lo + hi) / 2;
        if (u < emitters[mid].cdf) hi = mid;
        else lo = mid + 1;
    }
    return lo;
}

#endif /* CLSHADE_SAMPLING_H */
