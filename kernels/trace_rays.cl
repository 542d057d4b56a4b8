/* Ray queries over an array of rays, for tests and the ray benchmark (host/bvh/ray_tracer.cpp):
 *   trace_closest_rays  closest hit: t, barycentrics and the scene's triangle index
 *   trace_any_rays      occlusion: 1 if anything is hit with 0 < t < tmax
 *   trace_closest_packets, trace_any_packets  the same, 8 rays a work-item as a ray packet
 *                       (the 8-wide BVH only)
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

#if CLS_BVH_WIDE
#include "bvh_traverse_packet.h"

/* The same queries, CLS_PACKET_RAYS consecutive rays a work-item, traced as one packet where
 * they are coherent (bvh_traverse_packet.h): one work-item per packet, the last one short. */
inline uint cls_load_packet(const uint count, global const float4* restrict origin_tmax,
                            global const float4* restrict direction, float3* o, float3* d, float* tmax, uint* first)
{
    const uint packets = count / CLS_PACKET_RAYS + (count % CLS_PACKET_RAYS != 0u);
    if (get_global_id(0) >= packets) return 0u;
    *first = (uint)get_global_id(0) * CLS_PACKET_RAYS; /* below count: no overflow */
    const uint n = min(count - *first, (uint)CLS_PACKET_RAYS);
    for (uint k = 0; k < n; ++k) {
        const float4 ot = origin_tmax[*first + k];
        o[k] = ot.xyz;
        tmax[k] = ot.w;
        d[k] = direction[*first + k].xyz;
    }
    return n;
}

kernel void trace_closest_packets(const uint count,
                                  global const float4* restrict origin_tmax,
                                  global const float4* restrict direction,
                                  global const ClsWideNode* restrict nodes,
                                  global const ClsTriangleBlock* restrict tris,
                                  global float4* restrict hit,      /* (t, b1, b2, 0) */
                                  global uint* restrict triangle)   /* scene index or CLS_NO_HIT */
{
    float3 o[CLS_PACKET_RAYS], d[CLS_PACKET_RAYS];
    float tmax[CLS_PACKET_RAYS], t[CLS_PACKET_RAYS], b1[CLS_PACKET_RAYS], b2[CLS_PACKET_RAYS];
    uint slot[CLS_PACKET_RAYS], first = 0;
    const uint n = cls_load_packet(count, origin_tmax, direction, o, d, tmax, &first);
    if (n == 0u) return;
    const uint hits = cls_trace_wide8(nodes, tris, 0, 0, o, d, tmax, n, 0, t, slot, b1, b2);
    for (uint k = 0; k < n; ++k) {
        const int is_hit = (hits >> k) & 1u;
        hit[first + k] = is_hit ? (float4)(t[k], b1[k], b2[k], 0.0f) : (float4)(0.0f);
        triangle[first + k] = is_hit ? cls_hit_triangle(tris, slot[k]).id : CLS_NO_HIT;
    }
}

kernel void trace_any_packets(const uint count,
                              global const float4* restrict origin_tmax,
                              global const float4* restrict direction,
                              global const ClsWideNode* restrict nodes,
                              global const ClsTriangleBlock* restrict tris,
                              global uchar* restrict occluded)
{
    float3 o[CLS_PACKET_RAYS], d[CLS_PACKET_RAYS];
    float tmax[CLS_PACKET_RAYS], t[CLS_PACKET_RAYS], b1[CLS_PACKET_RAYS], b2[CLS_PACKET_RAYS];
    uint slot[CLS_PACKET_RAYS], first = 0;
    const uint n = cls_load_packet(count, origin_tmax, direction, o, d, tmax, &first);
    if (n == 0u) return;
    const uint hits = cls_trace_wide8(nodes, tris, 0, 0, o, d, tmax, n, 1, t, slot, b1, b2);
    for (uint k = 0; k < n; ++k) occluded[first + k] = (uchar)((hits >> k) & 1u);
}
#endif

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
