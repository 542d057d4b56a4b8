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

/* sin and cos of x for |x| <= pi/4 (float2: sin, cos), by the minimax polynomials of Cephes'
 * sinf and cosf (S. L. Moshier), which need no argument reduction there and stay within a few
 * units in the last place (tests/sampling_test.cpp checks them against double). The library's
 * sin and cos reduce every argument first, a measured tenth of a Cornell-box path's time in
 * PoCL; the callers below know their angles' range, so they reduce them exactly themselves. */
inline float2 cls_sincos_quarter(float x)
{
    const float z = x * x;
    const float s = x + x * z * (-1.6666654611e-1f + z * (8.3321608736e-3f + z * -1.9515295891e-4f));
    const float c =
        1.0f - 0.5f * z + z * z * (4.166664568298827e-2f + z * (-1.388731625493765e-3f + z * 2.443315711809948e-5f));
    return (float2)(s, c);
}

/* (cos, sin) of 2 pi v for v in [0, 1): v in quarter turns, q = 4v, is split exactly into the
 * nearest whole quarter k and the rest (q - k is exact in float), whose angle is within pi/4;
 * the whole quarters rotate the result by exact sign swaps. */
inline float2 cls_cossin_turn(float v)
{
    const float q = 4.0f * v;
    const float k = rint(q);
    const float2 sc = cls_sincos_quarter((q - k) * (CLS_PI / 2.0f));
    switch ((int)k & 3) {
    case 0: return (float2)(sc.y, sc.x);
    case 1: return (float2)(-sc.x, sc.y);
    case 2: return (float2)(-sc.y, -sc.x);
    default: return (float2)(sc.x, -sc.y);
    }
}

/* Cosine-weighted hemisphere by Shirley and Chiu's concentric disk map lifted to the
 * hemisphere (Malley's method): pdf cos(theta) / pi. The map's angle is pi/4 (b/a) in the
 * wedges around the x axis and pi/2 - pi/4 (a/b) in those around y, whose cosine and sine are
 * the sine and cosine of pi/4 (a/b): both within pi/4 of zero. */
inline float3 cls_sample_cosine(float u, float v)
{
    const float a = 2.0f * u - 1.0f, b = 2.0f * v - 1.0f;
    float x = 0.0f, y = 0.0f;
    if (fabs(a) > fabs(b)) {
        const float2 sc = cls_sincos_quarter((CLS_PI / 4.0f) * (b / a));
        x = a * sc.y;
        y = a * sc.x;
    } else if (b != 0.0f) {
        const float2 sc = cls_sincos_quarter((CLS_PI / 4.0f) * (a / b));
        x = b * sc.x;
        y = b * sc.y;
    }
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
    const float2 phi = cls_cossin_turn(v);
    return (float3)(sin_a * phi.x, sin_a * phi.y, cos_a);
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
