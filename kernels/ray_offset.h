/* Where a ray leaving a surface should start, so that it cannot hit that surface again:
 * Wächter and Binder, "A Fast and Robust Method for Avoiding Self-Intersection", Ray Tracing
 * Gems (2019), chapter 6. The hit point is moved along the geometric normal by a fixed number
 * of ulps of each coordinate (an error proportional to the coordinate's magnitude, as the
 * error of a computed hit point is), and by a small fixed distance for coordinates near 0,
 * where ulps become too small to cover an error that came from larger vertex coordinates.
 * No scene-dependent epsilon. host/bvh/ray_offset.hpp is the same algorithm in C++.
 * docs/BVH.md, "Leaving a surface", says what it covers and what it does not. */
#ifndef CLSHADE_RAY_OFFSET_H
#define CLSHADE_RAY_OFFSET_H

#define CLS_OFFSET_ORIGIN (1.0f / 32.0f)        /* below this |coordinate|, offset in distance */
#define CLS_OFFSET_FLOAT_SCALE (1.0f / 65536.0f) /* that distance, per unit of normal */
#define CLS_OFFSET_INT_SCALE 256.0f              /* ulps per unit of normal elsewhere */

/* p: a point on the surface; n: the geometric normal (unit) on the side the new ray leaves
 * towards (flip it for transmission). */
inline float3 cls_offset_ray_origin(float3 p, float3 n)
{
    const int3 of_i = convert_int3(CLS_OFFSET_INT_SCALE * n);
    /* Moving the bit pattern by k moves the float by k ulps; the sign test makes a negative
     * coordinate's pattern move the same way along the axis as a positive one's. */
    const int3 pi = as_int3(p);
    const float3 p_i = as_float3(pi + select(of_i, -of_i, p < 0.0f));
    return select(p_i, p + CLS_OFFSET_FLOAT_SCALE * n, fabs(p) < CLS_OFFSET_ORIGIN);
}

#endif /* CLSHADE_RAY_OFFSET_H */
