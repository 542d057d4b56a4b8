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

/* Spot cones: a spot light adds exactly 0 wherever cos(angle to its axis) * scale + offset <= 0
 * (cls_light_at's clamp), i.e. outside its outer cone, whose cosine is -offset / scale. The
 * culling cone is that one widened by CLS_CONE_MARGIN radians: a point outside it is at least
 * 1e-2 rad off the outer cone, so its cosine is below the outer one's by at least
 * ~m^2/2 = 5e-5 (narrow cones) to ~m (wide ones), far more than the kernel's ~1e-6 error in
 * computing that cosine, times at most scale = 1e3. */
#define CLS_CONE_MARGIN 0.01f

/* 0 only if the box's bounding sphere lies wholly outside the widened cone of spot `light`
 * (the sphere-cone test of Wronski 2016, "Cull that cone": the distance from the sphere's
 * centre to the cone's surface exceeds its radius, or the sphere lies behind the apex), the
 * radius and that distance padded for their own rounding. Cones of 90 degrees or more (with
 * the margin) and anything NaN count as reaching. */
inline int cls_spot_may_reach_box(global const ClsLight* light, ClsBox box)
{
    if (light->type != CLS_LIGHT_SPOT) return 1;
    const float cos_outer = -light->spot_offset / light->spot_scale;
    if (!(cos_outer >= -1.0f && cos_outer <= 1.0f)) return 1;
    const float angle = acos(cos_outer) + CLS_CONE_MARGIN;
    if (!(angle < 1.5707963f)) return 1;
    const float3 centre = 0.5f * (box.lo + box.hi);
    const float radius = 0.5f * length(box.hi - box.lo) * 1.0001f;
    const float3 v = centre - (float3)(light->px, light->py, light->pz);
    const float3 axis = (float3)(light->dx, light->dy, light->dz);
    const float length2 = dot(v, v), along = dot(v, axis);
    const float pad = 1e-4f * sqrt(length2);
    const float to_surface = cos(angle) * sqrt(fmax(length2 - along * along, 0.0f)) - along * sin(angle);
    const int outside = to_surface > radius + pad || along < -(radius + pad);
    return !outside;
}

/* Bit k % 32 of word k / 32 of a tile's mask: light k may reach some pixel of the tile. */
inline int cls_mask_has(global const uint* mask, uint k) { return (mask[k / 32u] >> (k % 32u)) & 1u; }

#endif /* CLSHADE_LIGHT_CULLING_H */
