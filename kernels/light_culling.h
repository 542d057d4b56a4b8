/* Light culling for the direct pass (docs/LIGHTING.md, "Light culling"): a point or spot light
 * with a finite range contributes exactly 0 at every point at least `range` away from it
 * (cls_light_at's window 1 - (d / range)^4 clamps to 0), so a group of pixels whose positions'
 * bounding box lies beyond the range of a light can skip it without changing a bit of the
 * result. Lights are evaluated in the same order, culled or not, and a skipped light would
 * have added exactly 0 to every lane. */
#ifndef CLSHADE_LIGHT_CULLING_H
#define CLSHADE_LIGHT_CULLING_H

#include "clshade_shared.h"

/* The test skips a light only where the box's squared distance from it exceeds range^2 by
 * this factor. Why it is safe: each axis term of the box distance, fl(lo - c) or fl(c - hi),
 * is no larger than the kernel's fl(c - p) for any point p in the box (rounding is
 * monotone), and the sums, squares and cls_normalize's length add a few ulps of relative
 * error (~1e-6); a margin of 2^-10 (~1e-3) on the square dwarfs them, so every skipped light
 * has computed d / range >= 1 at every point of the box, where the window is exactly 0. */
#define CLS_CULL_MARGIN 1.0009765625f /* 1 + 2^-10 */

typedef struct ClsBox {
    float3 lo, hi;
} ClsBox;

/* The box of points that have been added so far: empty (lo = +inf, hi = -inf) to start. A NaN
 * coordinate is left out (fmin and fmax return the other operand); such a point receives no
 * light anyway (cls_light_at fails for it). */
inline ClsBox cls_empty_box(void) { return (ClsBox){(float3)(INFINITY), (float3)(-INFINITY)}; }
inline ClsBox cls_box_add(ClsBox b, float3 p) { return (ClsBox){fmin(b.lo, p), fmax(b.hi, p)}; }

/* 0 only if `light` provably adds nothing anywhere in `box`: a point or spot light with a
 * range whose sphere misses the box (by CLS_CULL_MARGIN). Lights without a range, directional
 * lights, an empty box and anything NaN always count as reaching. */
inline int cls_light_may_reach_box(global const ClsLight* light, ClsBox box)
{
    if (light->type == CLS_LIGHT_DIRECTIONAL || !(light->range > 0.0f)) return 1;
    if (!(box.lo.x <= box.hi.x && box.lo.y <= box.hi.y && box.lo.z <= box.hi.z)) return 1;
    const float3 c = (float3)(light->px, light->py, light->pz);
    const float3 outside = fmax(fmax(box.lo - c, c - box.hi), (float3)(0.0f));
    const float distance2 = dot(outside, outside);
    return !(distance2 > light->range * light->range * CLS_CULL_MARGIN);
}

/* Bit k % 32 of word k / 32 of a tile's mask: light k may reach some pixel of the tile. */
inline int cls_mask_has(global const uint* mask, uint k) { return (mask[k / 32u] >> (k % 32u)) & 1u; }

#endif /* CLSHADE_LIGHT_CULLING_H */
