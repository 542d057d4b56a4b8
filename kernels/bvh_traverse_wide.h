/* Closest-hit and any-hit queries over the 8-wide BVH (ClsWideNode in clshade_shared.h,
 * built by host/bvh/wide_bvh.cpp): the same contract, ray setup, triangle test and
 * conservative slab rounding as the binary traversal in bvh_traverse.h, which includes this
 * file. A node's eight child boxes are tested at once in float8 lanes; the children hit are
 * pushed farthest first, so the nearest is taken next, and a deferred child is dropped once
 * a hit closer than its entry distance is known. A leaf's triangles are tested in blocks of
 * CLS_LEAF_LANES (ClsTriangleBlock) with the binary traversal's arithmetic, lane by lane, so
 * the two traversals report the same hits to the bit (tests/bvh_kernel_test.cpp). */
#ifndef CLSHADE_BVH_TRAVERSE_WIDE_H
#define CLSHADE_BVH_TRAVERSE_WIDE_H

#include "force_inline.h"

/* Each visited node replaces itself by at most 8 children, so the stack never holds more than
 * 7 per level below the root plus one: 7 x kBvhMaxDepth + 1 (host/bvh/bvh.hpp; a wide tree is
 * never deeper than the binary one it is collapsed from). */
#ifndef CLS_WIDE_STACK_SIZE
#define CLS_WIDE_STACK_SIZE (7 * CLS_BVH_STACK_SIZE + 1)
#endif

/* Coordinate k of vertex v of a block's four triangles: ClsTriangleBlock stores v0_x[4],
 * v0_y[4], v0_z[4], v1_x[4], ... consecutively (clshade_shared.h; offsets checked on every
 * device by tests/shared_layout_test), so it is the (3 v + k)-th float4. */
inline float4 cls_block_coord(global const ClsTriangleBlock* blk, int v, int k)
{
    return vload4(3 * v + k, (global const float*)blk);
}

/* cls_exact_sign_det in each lane. */
inline float4 cls_exact_sign_det4(float4 a, float4 b, float4 c, float4 d)
{
    const float4 w = b * c;
    const float4 e = fma(-b, c, w);
    const float4 f = fma(a, d, -w);
    return f + e;
}

/* cls_intersect_triangle on the first `lanes` triangles of block `blk`: the edge functions,
 * determinant and scaled distance of every lane at once, computed exactly as the scalar test
 * computes them (same operations, same order, no contraction), then the lanes that pass
 * taken in order as the one-at-a-time loop takes them (each against the bound the lanes
 * before it left), so the hit, t and barycentrics are the scalar loop's to the bit. A lane
 * that fails against the bound on entry fails against every lower one (the product
 * t_best * |det| only falls with t_best). A lane the mask cuts out is passed, as the scalar
 * test passes it. Returns the lane of the last hit taken, -1 for none; with `first_only`,
 * stops at the first. */
inline int cls_intersect_block(const ClsRay* r, global const ClsTriangleBlock* blk, uint lanes,
                               const ClsAlphaMask* mask, CLS_TEXELS texels, int first_only, float* t_best,
                               float* b1, float* b2)
{
#pragma OPENCL FP_CONTRACT OFF
    const float4 Akx = cls_block_coord(blk, 0, r->kx) - r->okx, Aky = cls_block_coord(blk, 0, r->ky) - r->oky;
    const float4 Akz = cls_block_coord(blk, 0, r->kz) - r->okz;
    const float4 Bkx = cls_block_coord(blk, 1, r->kx) - r->okx, Bky = cls_block_coord(blk, 1, r->ky) - r->oky;
    const float4 Bkz = cls_block_coord(blk, 1, r->kz) - r->okz;
    const float4 Ckx = cls_block_coord(blk, 2, r->kx) - r->okx, Cky = cls_block_coord(blk, 2, r->ky) - r->oky;
    const float4 Ckz = cls_block_coord(blk, 2, r->kz) - r->okz;
    const float4 ax = Akx - r->sx * Akz, ay = Aky - r->sy * Akz;
    const float4 bx = Bkx - r->sx * Bkz, by = Bky - r->sy * Bkz;
    const float4 cx = Ckx - r->sx * Ckz, cy = Cky - r->sy * Ckz;
    float4 u = cx * by - cy * bx;
    float4 v = ax * cy - ay * cx;
    float4 w = bx * ay - by * ax;
    /* A lane with a rounded zero recomputes all three with an exact sign, as the scalar test. */
    const int4 rounded_zero = (u == 0.0f) | (v == 0.0f) | (w == 0.0f);
    if (any(rounded_zero)) {
        u = select(u, cls_exact_sign_det4(cx, cy, bx, by), rounded_zero);
        v = select(v, cls_exact_sign_det4(ax, ay, cx, cy), rounded_zero);
        w = select(w, cls_exact_sign_det4(bx, by, ax, ay), rounded_zero);
    }
    const int4 mixed_signs = ((u < 0.0f) | (v < 0.0f) | (w < 0.0f)) & ((u > 0.0f) | (v > 0.0f) | (w > 0.0f));
    const float4 det = u + v + w;
    const float4 az = r->sz * Akz, bz = r->sz * Bkz, cz = r->sz * Ckz;
    const float4 T = u * az + v * bz + w * cz;
    const float4 sdet = fabs(det), sT = select(T, -T, det < 0.0f);
    const int4 in_block = (int4)(0, 1, 2, 3) < (int4)((int)lanes);
    const int4 pass = in_block & (mixed_signs == 0) & (det != 0.0f) & (sT > 0.0f) & (sT < *t_best * sdet);
    if (!any(pass)) return -1;
    float det_k[4], T_k[4], sdet_k[4], sT_k[4], v_k[4], w_k[4];
    int pass_k[4];
    vstore4(det, 0, det_k);
    vstore4(T, 0, T_k);
    vstore4(sdet, 0, sdet_k);
    vstore4(sT, 0, sT_k);
    vstore4(v, 0, v_k);
    vstore4(w, 0, w_k);
    vstore4(pass, 0, pass_k);
    int taken = -1;
    for (int k = 0; k < CLS_LEAF_LANES; ++k) {
        if (!pass_k[k] || !(sT_k[k] < *t_best * sdet_k[k])) continue;
        const float inv = 1.0f / det_k[k];
        const float t = T_k[k] * inv;
        if (!(t < *t_best)) continue; /* the division rounded up onto the bound */
        const float hit_b1 = v_k[k] * inv, hit_b2 = w_k[k] * inv;
        if (!cls_alpha_keeps(mask, texels, blk->id[k], hit_b1, hit_b2)) continue;
        *t_best = t;
        *b1 = hit_b1;
        *b2 = hit_b2;
        taken = k;
        if (first_only) break;
    }
    return taken;
}

/* A cache-line prefetch: clang's builtin where the kernel compiler is clang (PoCL, and the
 * other LLVM-based OpenCL compilers), which becomes the CPU's prefetch instruction; else
 * OpenCL's prefetch(), a hint a driver may honour (PoCL's does nothing measurable). */
#if defined(__clang__) && defined(__has_builtin)
#if __has_builtin(__builtin_prefetch)
#define CLS_PREFETCH_LINE(p) __builtin_prefetch(p)
#endif
#endif
#ifndef CLS_PREFETCH_LINE
#define CLS_PREFETCH_LINE(p) prefetch((global const char*)(p), 64)
#endif

/* Starts loading a child that was just pushed, so that by the time it is popped the cache
 * misses of an incoherent ray are under way (docs/BVH.md, "Prefetching"): the four lines of
 * its wide node, or the first 256 B of its leaf's triangle blocks (a block of four and most
 * of the next). Changes no result: it only reads. */
inline void cls_prefetch_child(global const ClsWideNode* nodes, global const ClsTriangleBlock* blocks, uint first,
                               uint count)
{
    global const char* p = count > 0 ? (global const char*)&blocks[first / CLS_LEAF_LANES]
                                     : (global const char*)&nodes[first];
    CLS_PREFETCH_LINE(p);
    CLS_PREFETCH_LINE(p + 64);
    CLS_PREFETCH_LINE(p + 128);
    CLS_PREFETCH_LINE(p + 192);
}

/* The index of the lowest set bit (bits != 0). */
inline int cls_lowest_bit(uint bits) { return 31 - (int)clz(bits & (0u - bits)); }

/* The lanes of a comparison result (-1 where true) as bits, lane k as bit k. */
inline uint cls_lane_bits8(int8 lanes)
{
    const int8 bits = lanes & (int8)(1, 2, 4, 8, 16, 32, 64, 128);
    const int4 b4 = bits.lo | bits.hi;
    const int2 b2 = b4.lo | b4.hi;
    return (uint)(b2.x | b2.y);
}

/* A deferred child: a wide node (count 0) or a leaf's slots. */
typedef struct ClsWideEntry {
    uint first, count;
    float t; /* where the ray enters its box */
} ClsWideEntry;

/* One ray's query under way: its stack of deferred children and the nearest hit so far. */
typedef struct ClsWideQuery {
    ClsRay r;
    float t_best;
    int any, hit;
    uint triangle_index;
    float b1, b2;
    uint sp;
    ClsWideEntry stack[CLS_WIDE_STACK_SIZE];
} ClsWideQuery;

inline void cls_wide_begin(ClsWideQuery* q, const ClsRay* ray, float tmax, int any)
{
    q->r = *ray;
    q->t_best = tmax;
    q->any = any;
    q->hit = 0;
    q->sp = 0;
    q->stack[q->sp++] = (ClsWideEntry){0u, 0u, 0.0f};
}

/* Takes the query's next deferred child: a leaf's blocks tested in order, each in lanes, or a
 * node's eight boxes tested at once and the children entered pushed. Returns 0 once the query
 * is over (nothing deferred, or an any-hit query's first hit found). */
CLS_FORCE_INLINE int cls_wide_step(ClsWideQuery* q, global const ClsWideNode* nodes,
                                   global const ClsTriangleBlock* blocks, const ClsAlphaMask* mask,
                                   CLS_TEXELS texels)
{
    if (q->sp == 0) return 0;
    const ClsWideEntry e = q->stack[--q->sp];
    /* The entry distance carries the slab test's rounding: compare it as the test does. */
    if (!(e.t <= q->t_best * CLS_SLAB_ROUNDING)) return 1;
    const ClsRay* r = &q->r;
    if (e.count > 0) {
        /* A leaf: its blocks in order, each tested in lanes. */
        const uint first_block = e.first / CLS_LEAF_LANES;
        for (uint b = first_block, left = e.count; left > 0; ++b) {
            const uint lanes = min(left, (uint)CLS_LEAF_LANES);
            left -= lanes;
            const int lane = cls_intersect_block(r, &blocks[b], lanes, mask, texels, q->any, &q->t_best, &q->b1,
                                                 &q->b2);
            if (lane >= 0) {
                q->hit = 1;
                q->triangle_index = b * CLS_LEAF_LANES + (uint)lane;
                if (q->any) return 0;
            }
        }
        return 1;
    }
    global const ClsWideNode* n = &nodes[e.first];
    const float8 lx = vload8(0, n->lo_x), hx = vload8(0, n->hi_x);
    const float8 ly = vload8(0, n->lo_y), hy = vload8(0, n->hi_y);
    const float8 lz = vload8(0, n->lo_z), hz = vload8(0, n->hi_z);
    const float8 ox = (float8)(r->o.x), oy = (float8)(r->o.y), oz = (float8)(r->o.z);
    const float8 ix = (float8)(r->inv.x), iy = (float8)(r->inv.y), iz = (float8)(r->inv.z);
    /* Near and far planes by the ray's direction signs, as cls_enter_box chooses them; an
     * empty slot (lo +inf, hi -inf) enters at +inf and leaves at -inf: never hit. */
    const float8 tnx = ((r->neg.x ? hx : lx) - ox) * ix, tfx = ((r->neg.x ? lx : hx) - ox) * ix;
    const float8 tny = ((r->neg.y ? hy : ly) - oy) * iy, tfy = ((r->neg.y ? ly : hy) - oy) * iy;
    const float8 tnz = ((r->neg.z ? hz : lz) - oz) * iz, tfz = ((r->neg.z ? lz : hz) - oz) * iz;
    const float8 t0 = fmax(fmax(tnx, tny), fmax(tnz, (float8)(0.0f)));
    const float8 t1 = fmin(fmin(tfx, tfy), fmin(tfz, (float8)(q->t_best))) * CLS_SLAB_ROUNDING;
    const int8 inside = islessequal(t0, t1); /* -1 in the lanes whose box the ray enters */
    float enter[8];
    vstore8(t0, 0, enter);
    /* The lanes hit as bits, visited lowest first: a loop over the children hit alone, where
     * a test per lane cost a mispredicted branch for most of them (docs/BVH.md). */
    const uint base = q->sp;
    for (uint bits = cls_lane_bits8(inside); bits != 0u; bits &= bits - 1u) {
        const int k = cls_lowest_bit(bits);
        if (q->sp >= CLS_WIDE_STACK_SIZE) break; /* (full only for a broken tree) */
        const ClsWideEntry c = (ClsWideEntry){n->first[k], n->count[k], enter[k]};
        cls_prefetch_child(nodes, blocks, c.first, c.count);
        uint j = q->sp++;
        /* Closest hit: insertion keeps this node's children sorted, farthest deepest. Any
         * hit: every hit ends the query, so order only matters for speed; none is kept. */
        while (!q->any && j > base && q->stack[j - 1].t < c.t) {
            q->stack[j] = q->stack[j - 1];
            --j;
        }
        q->stack[j] = c;
    }
    return 1;
}

/* The query's answer, in cls_trace_wide's terms. */
inline int cls_wide_result(const ClsWideQuery* q, float* t, uint* triangle_index, float* b1, float* b2)
{
    if (!q->hit) return 0;
    *t = q->t_best;
    *triangle_index = q->triangle_index;
    *b1 = q->b1;
    *b2 = q->b2;
    return 1;
}

/* cls_trace_wide for a ray cls_make_ray accepted. */
inline int cls_traverse_wide(global const ClsWideNode* nodes, global const ClsTriangleBlock* blocks,
                             const ClsAlphaMask* mask, CLS_TEXELS texels, const ClsRay* ray, float tmax, int any,
                             float* t, uint* triangle_index, float* b1, float* b2)
{
    ClsWideQuery q;
    cls_wide_begin(&q, ray, tmax, any);
    while (cls_wide_step(&q, nodes, blocks, mask, texels)) {
    }
    return cls_wide_result(&q, t, triangle_index, b1, b2);
}

/* Two rays' cls_traverse_wide (each a closest- or any-hit query, any_a and any_b), their steps
 * interleaved: each ray's query is the same operations in the same order as alone, so each gets
 * the same answer to the bit, while the out-of-order core overlaps one ray's node loads and
 * dependent arithmetic with the other's (docs/BVH.md, "Two rays at a time"). Returns the rays
 * hit as bits (ray a bit 0, b bit 1); t[0], triangle_index[0], ... are ray a's. */
inline uint cls_traverse_wide_pair(global const ClsWideNode* nodes, global const ClsTriangleBlock* blocks,
                                   const ClsAlphaMask* mask, CLS_TEXELS texels, const ClsRay* ray_a,
                                   const ClsRay* ray_b, float tmax_a, float tmax_b, int any_a, int any_b, float* t,
                                   uint* triangle_index, float* b1, float* b2)
{
    ClsWideQuery a, b;
    cls_wide_begin(&a, ray_a, tmax_a, any_a);
    cls_wide_begin(&b, ray_b, tmax_b, any_b);
    int more_a = 1, more_b = 1;
    while (more_a & more_b) {
        more_a = cls_wide_step(&a, nodes, blocks, mask, texels);
        more_b = cls_wide_step(&b, nodes, blocks, mask, texels);
    }
    while (more_a) more_a = cls_wide_step(&a, nodes, blocks, mask, texels);
    while (more_b) more_b = cls_wide_step(&b, nodes, blocks, mask, texels);
    uint hits = (uint)cls_wide_result(&a, &t[0], &triangle_index[0], &b1[0], &b2[0]);
    hits |= (uint)cls_wide_result(&b, &t[1], &triangle_index[1], &b1[1], &b2[1]) << 1;
    return hits;
}

/* The same query as cls_trace; *triangle_index is a slot of `blocks` (cls_hit_triangle). */
inline int cls_trace_wide(global const ClsWideNode* nodes, global const ClsTriangleBlock* blocks,
                          const ClsAlphaMask* mask, CLS_TEXELS texels, float3 origin, float3 dir, float tmax,
                          int any, float* t, uint* triangle_index, float* b1, float* b2)
{
    ClsRay r;
    if (!cls_make_ray(origin, dir, tmax, &r)) return 0;
    return cls_traverse_wide(nodes, blocks, mask, texels, &r, tmax, any, t, triangle_index, b1, b2);
}

#endif /* CLSHADE_BVH_TRAVERSE_WIDE_H */
