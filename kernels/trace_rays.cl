/* Ray queries over an array of rays, for tests and the ray benchmark (host/bvh/ray_tracer.cpp):
 *   trace_closest_rays  closest hit: t, barycentrics and the scene's triangle index
 *   trace_any_rays      occlusion: 1 if anything is hit with 0 < t < tmax
 *   bvh_stack_size      reports CLS_BVH_STACK_SIZE, so the host can check it against kBvhMaxDepth
 * A ray is origin_tmax[i] = (origin, tmax) and direction[i] = (dir, unused). Every triangle is
 * opaque here (no alpha mask): these queries see the geometry alone. */
#include "bvh_traverse.h"

#define CLS_NO_HIT 0xffffffffu

kernel void trace_closest_rays(const uint count,
                               global const float4* restrict origin_tmax,
                               global const float4* restrict direction,
                               global const CLS_BVH_NODE* restrict nodes,
                               global const CLS_BVH_TRIANGLES* restrict tris,
                               global float4* restrict hit,      /* (t, b1, b2, 0) */
                               global uint* restrict triangle)   /* scene index or CLS_NO_HIT */
{
    const uint i = get_global_id(0);
    if (i >= count) return;
    const float4 o = origin_tmax[i];
    float t = 0.0f, b1 = 0.0f, b2 = 0.0f;
    uint slot = 0;
    if (cls_trace_closest(nodes, tris, 0, 0, o.xyz, direction[i].xyz, o.w, &t, &slot, &b1, &b2)) {
        hit[i] = (float4)(t, b1, b2, 0.0f);
        triangle[i] = cls_hit_triangle(tris, slot).id;
    } else {
        hit[i] = (float4)(0.0f);
        triangle[i] = CLS_NO_HIT;
    }
}

kernel void trace_any_rays(const uint count,
                           global const float4* restrict origin_tmax,
                           global const float4* restrict direction,
                           global const CLS_BVH_NODE* restrict nodes,
                           global const CLS_BVH_TRIANGLES* restrict tris,
                           global uchar* restrict occluded)
{
    const uint i = get_global_id(0);
    if (i >= count) return;
    const float4 o = origin_tmax[i];
    occluded[i] = (uchar)cls_trace_any(nodes, tris, 0, 0, o.xyz, direction[i].xyz, o.w);
}

kernel void bvh_stack_size(global uint* out)
{
    if (get_global_id(0) == 0) out[0] = CLS_BVH_STACK_SIZE;
}

/* cls_offset_ray_origin on the device, for the tests that compare it with the host's. */
#include "ray_offset.h"
kernel void offset_ray_origins(const uint count, global const float4* restrict p, global const float4* restrict n,
                               global float4* restrict out)
{
    const uint i = get_global_id(0);
    if (i >= count) return;
    out[i] = (float4)(cls_offset_ray_origin(p[i].xyz, n[i].xyz), 0.0f);
}
