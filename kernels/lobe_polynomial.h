/* The specular lobe's power x^n = exp(n log1p(-d)) (d = 1 - x in [0, 1), n > 0) with exp and
 * log1p written out for the only arguments the lobe gives them, in float and in float8 and
 * float16 lanes:
 * log1p of -d with d in [0, 1) is a log of x = 1 - d in [2^-24, 1] plus the rounding of 1 - d
 * carried as a correction, and exp of z <= 0 needs neither overflow nor infinity handling.
 * The library's routines accept every float, NaN and infinity, and check for them lane by
 * lane; these do not. Measured as `--power polynomial` in `bench lighting`'s power-form table
 * (docs/PERFORMANCE.md): no faster than the library's exp and log1p on PoCL, whose vector
 * forms are already branch-free, so it is a candidate there and not the default.
 *
 *   log(x): fdlibm's e_logf.c (Sun Microsystems, 1993; the form musl keeps): x = 2^k m with
 *     m in [sqrt(1/2), sqrt(2)), f = m - 1, s = f / (2 + f), log(m) = f - f^2/2 + s (f^2/2 +
 *     R(s^2)) with R its degree-4 minimax polynomial; error below 1 ulp.
 *   log1p(-d) = log(x) + ((1 - x) - d) / x, where x = 1 - d rounded and (1 - x) - d is its
 *     rounding error, computed exactly (Sterbenz: 1 - x is exact for x in [1/2, 1], and the
 *     difference of two floats that close is exact). For d < 2^-25, x = 1 and the result is -d.
 *   exp(z): Cephes' expf (S. L. Moshier): z = k ln 2 + r, k = floor(z / ln 2 + 1/2), r by a
 *     two-part ln 2 (exact for |k| < 2^15), e^r by its degree-7 polynomial (error below 2 ulp
 *     over |r| <= ln 2 / 2), times 2^k in two steps so that results down to the smallest
 *     subnormal come out as a single multiplication rounds them. Below z = -104 the result
 *     is 0 (e^-104 is under half the smallest subnormal).
 * A NaN d or n gives NaN, as the library's form does. tests/lobe_polynomial_test.cpp checks
 * both against double over the whole range and the edges. */
#ifndef CLSHADE_LOBE_POLYNOMIAL_H
#define CLSHADE_LOBE_POLYNOMIAL_H

/* T: float, float8 or float16; IT: the int type of the same width; SUFFIX names the pair. */
#define CLS_DEFINE_LOBE_POLYNOMIAL(T, IT, SUFFIX)                                                          \
    inline T cls_log1p_neg##SUFFIX(T d)                                                                    \
    {                                                                                                      \
        const T x = 1.0f - d;                                                                              \
        const T rounding = (1.0f - x) - d;                                                                 \
        const IT ix = as_##IT(x) + (0x3f800000 - 0x3f3504f3);                                              \
        const T k = convert_##T((ix >> 23) - 0x7f);                                                        \
        const T f = as_##T((ix & 0x007fffff) + 0x3f3504f3) - 1.0f;                                         \
        const T s = f / (2.0f + f);                                                                        \
        const T z = s * s, w = z * z;                                                                      \
        const T R = z * (0.66666662693f + w * 0.28498786688f) + w * (0.40000972152f + w * 0.24279078841f); \
        const T hfsq = 0.5f * f * f;                                                                       \
        const T log_x = s * (hfsq + R) + k * 9.0580006145e-06f - hfsq + f + k * 6.9313812256e-01f;        \
        return log_x + rounding / x;                                                                       \
    }                                                                                                      \
    inline T cls_exp_neg##SUFFIX(T z)                                                                      \
    {                                                                                                      \
        z = select(z, (T)(-104.0f), z < -104.0f); /* a NaN stays NaN */                                  \
        const T k = floor(z * 1.44269504088896341f + 0.5f);                                                \
        const T r = (z - k * 0.693359375f) - k * -2.12194440e-4f;                                          \
        const T p = (((((1.9875691500e-4f * r + 1.3981999507e-3f) * r + 8.3334519073e-3f) * r +            \
                       4.1665795894e-2f) * r + 1.6666665459e-1f) * r + 5.0000001201e-1f) * (r * r) +       \
                    r + 1.0f;                                                                              \
        const IT ki = convert_##IT(k); /* in [-150, 0]: each half at least -76 */                          \
        const IT k1 = ki >> 1, k2 = ki - k1;                                                               \
        return p * as_##T((k1 + 127) << 23) * as_##T((k2 + 127) << 23);                                    \
    }                                                                                                      \
    inline T cls_power_polynomial##SUFFIX(T d, T n) { return cls_exp_neg##SUFFIX(n * cls_log1p_neg##SUFFIX(d)); }

CLS_DEFINE_LOBE_POLYNOMIAL(float, int, )
CLS_DEFINE_LOBE_POLYNOMIAL(float8, int8, 8)
/* (clang warns that a float16 argument's ABI differs without AVX-512: these are inline and never
 * cross an ABI boundary.) */
#ifdef __clang__
#pragma clang diagnostic ignored "-Wpsabi"
#endif
CLS_DEFINE_LOBE_POLYNOMIAL(float16, int16, 16)

#endif /* CLSHADE_LOBE_POLYNOMIAL_H */
