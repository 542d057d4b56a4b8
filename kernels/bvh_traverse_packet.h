/* Ray packets: up to CLS_PACKET_RAYS rays traced together over the 8-wide BVH, for coherent
 * rays such as a camera's through neighbouring pixels (docs/BVH.md, "Ray packets").
 *
 * A node's eight children are tested once for the whole packet, against its frustum. The
 * rays share an origin o and their direction signs, so along each axis they pick the same
 * near and far planes p, and a ray's slab distance round((p - o) * inv) lies between
 * round((p - o) * inv_lo) and round((p - o) * inv_hi), inv_lo and inv_hi being the least and
 * greatest inverse direction of the packet on that axis: rounding is monotone. So the least
 * entry and the greatest exit over the packet bound every ray's own, and a box the frustum
 * test rejects (against the packet's greatest t_best) is rejected by every ray's own test. A
 * leaf child is then tested ray by ray with the single-ray slab test (the same operations in
 * lanes, so the same answer), and each ray that enters it tests its triangles with
 * cls_intersect_block. Every ray therefore tests every triangle its own traversal
 * (cls_traverse_wide) reaches, with the same arithmetic: the same hits, apart from ties
 * between triangles around a shared vertex or edge (t equal to an ulp or so), which the
 * packet's visiting order may break the other way (docs/BVH.md); the same any-hit answers.
 *
 * Rays that do not share an origin and direction signs, or have a zero direction component
 * (an infinite inverse, which makes the products above NaN), are traced two at a time with
 * cls_traverse_wide_pair (each ray's own single-ray traversal, the two interleaved step by
 * step), a last odd one and a packet of a single ray with cls_traverse_wide.
 *
 * Only trace_rays.cl uses packets, without an alpha mask; with one, each ray's candidates would
 * pass through cls_intersect_block's alpha test as they do alone, but no test covers that. */
#ifndef CLSHADE_BVH_TRAVERSE_PACKET_H
#define CLSHADE_BVH_TRAVERSE_PACKET_H

#include "bvh_traverse.h" /* and CLS_PACKET_RAYS, from clshade_shared.h */

/* A deferred child of the packet traversal. */
typedef struct ClsPacketEntry {
    uint first, count; /* as ClsWideEntry: a wide node (count 0) or a leaf's slots */
    float t;           /* no ray of the packet enters the box before this distance */
    uint rays;         /* the rays that test it, as bits */
} ClsPacketEntry;

inline float cls_max8(float8 v)
{
    const float4 a = fmax(v.lo, v.hi);
    const float2 b = fmax(a.lo, a.hi);
    return fmax(b.x, b.y);
}

inline float cls_min8(float8 v)
{
    const float4 a = fmin(v.lo, v.hi);
    const float2 b = fmin(a.lo, a.hi);
    return fmin(b.x, b.y);
}

/* 1 where the rays of `live` (at least two, each accepted by cls_make_ray) can be traced as
 * one packet: one origin, one sign per axis, every inverse direction finite. */
inline int cls_packet_coherent(const ClsRay* ray, uint live)
{
    if ((live & (live - 1u)) == 0u) return 0;
    const int f = cls_lowest_bit(live);
    for (uint bits = live; bits != 0u; bits &= bits - 1u) {
        const int k = cls_lowest_bit(bits);
        if (!all(isfinite(ray[k].inv))) return 0;
        if (any(ray[k].o != ray[f].o) || any(ray[k].neg != ray[f].neg)) return 0;
    }
    return 1;
}

/* Traces the rays of `live` (cls_packet_coherent) as one packet. t_best[k] holds ray k's tmax
 * on entry and its hit's t on return; returns the rays hit as bits, with triangle_index[k],
 * b1[k], b2[k] as cls_traverse_wide gives them. `any_hit` stops each ray at its first hit. */
inline uint cls_traverse_packet(global const ClsWideNode* nodes, global const ClsTriangleBlock* blocks,
                                const ClsAlphaMask* mask, CLS_TEXELS texels, const ClsRay* ray, uint live,
                                int any_hit, float* t_best, uint* triangle_index, float* b1, float* b2)
{
    const int f = cls_lowest_bit(live);
    const float3 o = ray[f].o;
    const int3 neg = ray[f].neg;
    float3 inv_lo = ray[f].inv, inv_hi = ray[f].inv;
    /* Each ray's inverse and bound in a lane; a lane without a live ray copies ray f's inverse
     * and has bound -inf, so it enters nothing. */
    float inv_x[CLS_PACKET_RAYS], inv_y[CLS_PACKET_RAYS], inv_z[CLS_PACKET_RAYS], bound[CLS_PACKET_RAYS];
    for (int k = 0; k < CLS_PACKET_RAYS; ++k) {
        const int in_packet = (live >> k) & 1u;
        const float3 inv = ray[in_packet ? k : f].inv;
        inv_x[k] = inv.x;
        inv_y[k] = inv.y;
        inv_z[k] = inv.z;
        bound[k] = in_packet ? t_best[k] : -INFINITY;
        inv_lo = fmin(inv_lo, inv);
        inv_hi = fmax(inv_hi, inv);
    }
    const float8 ix = vload8(0, inv_x), iy = vload8(0, inv_y), iz = vload8(0, inv_z);
    float8 tb = vload8(0, bound);
    float tb_max = cls_max8(tb);
    uint hits = 0u;
    ClsPacketEntry stack[CLS_WIDE_STACK_SIZE];
    uint sp = 0;
    stack[sp++] = (ClsPacketEntry){0u, 0u, 0.0f, live};
    while (sp > 0) {
        const ClsPacketEntry e = stack[--sp];
        if (!(e.t <= tb_max * CLS_SLAB_ROUNDING)) continue;
        if (e.count > 0) {
            /* A leaf: each ray that entered it and may still meet it (no ray enters before
             * e.t) tests its blocks, as cls_traverse_wide does. */
            const uint first_block = e.first / CLS_LEAF_LANES;
            uint rays = e.rays & live & cls_lane_bits8(islessequal((float8)(e.t), tb * CLS_SLAB_ROUNDING));
            for (; rays != 0u; rays &= rays - 1u) {
                const int k = cls_lowest_bit(rays);
                for (uint b = first_block, left = e.count; left > 0; ++b) {
                    const uint lanes = min(left, (uint)CLS_LEAF_LANES);
                    left -= lanes;
                    const int lane =
                        cls_intersect_block(&ray[k], &blocks[b], lanes, mask, texels, any_hit, &bound[k], &b1[k], &b2[k]);
                    if (lane >= 0) {
                        hits |= 1u << k;
                        triangle_index[k] = b * CLS_LEAF_LANES + (uint)lane;
                        if (any_hit) break;
                    }
                }
                if (any_hit && ((hits >> k) & 1u)) {
                    /* Done: its answer kept, its lane closed. */
                    t_best[k] = bound[k];
                    bound[k] = -INFINITY;
                    live &= ~(1u << k);
                }
            }
            if (live == 0u) break;
            tb = vload8(0, bound);
            tb_max = cls_max8(tb);
            continue;
        }
        global const ClsWideNode* n = &nodes[e.first];
        const float8 lx = vload8(0, n->lo_x), hx = vload8(0, n->hi_x);
        const float8 ly = vload8(0, n->lo_y), hy = vload8(0, n->hi_y);
        const float8 lz = vload8(0, n->lo_z), hz = vload8(0, n->hi_z);
        /* The frustum: each plane's distance from the shared origin, times the least and the
         * greatest inverse; the nearer product bounds the rays' entries, the farther their
         * exits. An empty slot (lo +inf, hi -inf) enters at +inf and leaves at -inf. */
        const float8 nx = (neg.x ? hx : lx) - o.x, fx = (neg.x ? lx : hx) - o.x;
        const float8 ny = (neg.y ? hy : ly) - o.y, fy = (neg.y ? ly : hy) - o.y;
        const float8 nz = (neg.z ? hz : lz) - o.z, fz = (neg.z ? lz : hz) - o.z;
        const float8 tnx = fmin(nx * inv_lo.x, nx * inv_hi.x), tfx = fmax(fx * inv_lo.x, fx * inv_hi.x);
        const float8 tny = fmin(ny * inv_lo.y, ny * inv_hi.y), tfy = fmax(fy * inv_lo.y, fy * inv_hi.y);
        const float8 tnz = fmin(nz * inv_lo.z, nz * inv_hi.z), tfz = fmax(fz * inv_lo.z, fz * inv_hi.z);
        const float8 t0 = fmax(fmax(tnx, tny), fmax(tnz, (float8)(0.0f)));
        const float8 t1 = fmin(fmin(tfx, tfy), fmin(tfz, (float8)(tb_max))) * CLS_SLAB_ROUNDING;
        float enter[8];
        vstore8(t0, 0, enter);
        const uint rays = e.rays & live;
        const uint base = sp;
        for (uint bits = cls_lane_bits8(islessequal(t0, t1)); bits != 0u; bits &= bits - 1u) {
            const int k = cls_lowest_bit(bits);
            if (sp >= CLS_WIDE_STACK_SIZE) break; /* (full only for a broken tree) */
            ClsPacketEntry c = (ClsPacketEntry){n->first[k], n->count[k], enter[k], rays};
            if (c.count > 0) {
                /* A leaf: the rays that enter its box, each by its own slab test (the
                 * operations of cls_traverse_wide's, one ray a lane). */
                const float px = neg.x ? n->hi_x[k] : n->lo_x[k], qx = neg.x ? n->lo_x[k] : n->hi_x[k];
                const float py = neg.y ? n->hi_y[k] : n->lo_y[k], qy = neg.y ? n->lo_y[k] : n->hi_y[k];
                const float pz = neg.z ? n->hi_z[k] : n->lo_z[k], qz = neg.z ? n->lo_z[k] : n->hi_z[k];
                const float8 r0 = fmax(fmax((px - o.x) * ix, (py - o.y) * iy), fmax((pz - o.z) * iz, (float8)(0.0f)));
                const float8 r1 =
                    fmin(fmin((qx - o.x) * ix, (qy - o.y) * iy), fmin((qz - o.z) * iz, tb)) * CLS_SLAB_ROUNDING;
                const int8 entered = islessequal(r0, r1);
                c.rays &= cls_lane_bits8(entered);
                if (c.rays == 0u) continue;
                c.t = cls_min8(select((float8)(INFINITY), r0, entered));
            }
            cls_prefetch_child(nodes, blocks, c.first, c.count);
            uint j = sp++;
            /* Nearest first for closest hits, as cls_traverse_wide orders them. */
            while (!any_hit && j > base && stack[j - 1].t < c.t) {
                stack[j] = stack[j - 1];
                --j;
            }
            stack[j] = c;
        }
    }
    if (!any_hit)
        for (uint bits = hits; bits != 0u; bits &= bits - 1u) t_best[cls_lowest_bit(bits)] = bound[cls_lowest_bit(bits)];
    return hits;
}

/* Up to CLS_PACKET_RAYS rays with cls_trace_wide's contract each (ray k: origin[k], dir[k],
 * tmax[k], for k < count): as one packet where cls_packet_coherent allows, else in pairs.
 * Returns the rays hit as bits; t[k], triangle_index[k], b1[k], b2[k] are set for each. */
inline uint cls_trace_wide8(global const ClsWideNode* nodes, global const ClsTriangleBlock* blocks,
                            const ClsAlphaMask* mask, CLS_TEXELS texels, const float3* origin, const float3* dir,
                            const float* tmax, uint count, int any_hit, float* t, uint* triangle_index, float* b1,
                            float* b2)
{
    ClsRay ray[CLS_PACKET_RAYS];
    uint live = 0u;
    for (uint k = 0; k < min(count, (uint)CLS_PACKET_RAYS); ++k)
        if (cls_make_ray(origin[k], dir[k], tmax[k], &ray[k])) live |= 1u << k;
    if (cls_packet_coherent(ray, live)) {
        for (int k = 0; k < CLS_PACKET_RAYS; ++k) t[k] = (live >> k) & 1u ? tmax[k] : 0.0f;
        return cls_traverse_packet(nodes, blocks, mask, texels, ray, live, any_hit, t, triangle_index, b1, b2);
    }
    /* Incoherent: two rays at a time, their steps interleaved, the last one alone. */
    uint hits = 0u;
    uint bits = live;
    while (bits != 0u) {
        const int k = cls_lowest_bit(bits);
        bits &= bits - 1u;
        if (bits == 0u) {
            if (cls_traverse_wide(nodes, blocks, mask, texels, &ray[k], tmax[k], any_hit, &t[k], &triangle_index[k],
                                  &b1[k], &b2[k]))
                hits |= 1u << k;
            break;
        }
        const int j = cls_lowest_bit(bits);
        bits &= bits - 1u;
        float pt[2], pb1[2], pb2[2];
        uint pslot[2];
        const uint pair = cls_traverse_wide_pair(nodes, blocks, mask, texels, &ray[k], &ray[j], tmax[k], tmax[j],
                                                 any_hit, any_hit, pt, pslot, pb1, pb2);
        if (pair & 1u) t[k] = pt[0], triangle_index[k] = pslot[0], b1[k] = pb1[0], b2[k] = pb2[0], hits |= 1u << k;
        if (pair & 2u) t[j] = pt[1], triangle_index[j] = pslot[1], b1[j] = pb1[1], b2[j] = pb2[1], hits |= 1u << j;
    }
    return hits;
}

#endif /* CLSHADE_BVH_TRAVERSE_PACKET_H */
