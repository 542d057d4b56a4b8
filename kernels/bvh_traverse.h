/* Closest-hit and any-hit ray queries over the BVH of host/bvh (layouts: ClsBvhNode, binary,
 * and ClsWideNode, 8-wide, in clshade_shared.h; method and citations: docs/BVH.md).
 *
 *   int cls_trace_closest(global const CLS_BVH_NODE* nodes, global const CLS_BVH_TRIANGLES* tris,
 *                         const ClsAlphaMask* mask, CLS_TEXELS texels, float3 origin, float3 dir,
 *                         float tmax, float* t, uint* triangle_index, float* b1, float* b2);
 *   int cls_trace_any(global const CLS_BVH_NODE* nodes, global const CLS_BVH_TRIANGLES* tris,
 *                     const ClsAlphaMask* mask, CLS_TEXELS texels, float3 origin, float3 dir, float tmax);
 *
 * A hit is a point origin + t dir with 0 < t < tmax (tmax may be +inf; dir need not be unit,
 * t is in units of |dir|) that the alpha test keeps: with CLS_HAS_ALPHA_MASK and a mask
 * (alpha_mask.h), the points texture alpha cuts out are passed (their texels read from
 * `texels`, texel_source.h); without, `mask` and `texels` are unused (pass 0).
 * triangle_index is a position in `tris` (cls_hit_triangle reads it; its id is the scene's
 * index);
 * b1, b2 are the barycentric weights of vertices 1 and 2. A ray with a NaN or infinite origin
 * or direction component, a zero direction or a NaN or non-positive tmax misses. Both loops
 * end for any input: each node is entered at most once (the hierarchy is a tree), so they
 * run at most `node count` iterations, whatever the ray. */
#ifndef CLSHADE_BVH_TRAVERSE_H
#define CLSHADE_BVH_TRAVERSE_H

#include "clshade_shared.h"
#include "texel_source.h"

#if CLS_HAS_ALPHA_MASK
#include "alpha_mask.h"
#else
/* No material is alpha-tested: every candidate is kept, and the mask is never read. */
typedef struct ClsAlphaMask {
    int unused;
} ClsAlphaMask;
inline int cls_alpha_keeps(const ClsAlphaMask* mask, CLS_TEXELS texels, uint tri, float b1, float b2)
{
    (void)mask, (void)texels, (void)tri, (void)b1, (void)b2;
    return 1;
}
#endif

/* Private stack depth: host/bvh/bvh.hpp's kBvhMaxDepth, which the builder guarantees
 * (checked against each other by tests/bvh_test.cpp on every device). */
#ifndef CLS_BVH_STACK_SIZE
#define CLS_BVH_STACK_SIZE 64
#endif

/* 1 + 2 gamma(3), gamma(n) = n u / (1 - n u), u = 2^-24, rounded up: the factor that makes a
 * float slab test conservative (Ize 2013, "Robust BVH Ray Traversal", JCGT 2(2)). */
#define CLS_SLAB_ROUNDING 1.0000003576278687f

typedef struct ClsRay {
    float3 o;      /* origin */
    float3 inv;    /* 1 / dir, with IEEE infinities for +-0 components */
    int3 neg;      /* -1 where inv < 0 (sign bit of dir, so -0 counts as negative) */
    /* The Woop et al. shear-and-scale transform: the permuted axes kx, ky, kz, the shear
     * sx = dir[kx] / dir[kz], sy = dir[ky] / dir[kz], the scale sz = 1 / dir[kz], and the origin's
     * coordinates on the permuted axes. */
    int kx, ky, kz;
    float sx, sy, sz;
    float okx, oky, okz;
} ClsRay;

inline float cls_axis_of(float3 v, int k) { return k == 0 ? v.x : (k == 1 ? v.y : v.z); }

/* Woop, Benthin and Wald 2013, "Watertight Ray/Triangle Intersection", JCGT 2(1): the ray
 * becomes the +z axis through a permutation (kz: the largest |dir| component, kx, ky the next
 * two, swapped when dir[kz] < 0 to keep the winding) and a shear. The triangle tests read a
 * vertex's permuted coordinates straight from memory (cls_triangle_coord, cls_block_coord). */
inline int cls_make_ray(float3 origin, float3 dir, float tmax, ClsRay* r)
{
    if (!all(isfinite(origin)) || !all(isfinite(dir)) || !(tmax > 0.0f)) return 0;
    const float3 a = fabs(dir);
    if (!(a.x > 0.0f || a.y > 0.0f || a.z > 0.0f)) return 0;
    const int kz = a.x >= a.y ? (a.x >= a.z ? 0 : 2) : (a.y >= a.z ? 1 : 2);
    int kx = kz == 2 ? 0 : kz + 1;
    int ky = kx == 2 ? 0 : kx + 1;
    const float dz = kz == 0 ? dir.x : (kz == 1 ? dir.y : dir.z);
    if (dz < 0.0f) {
        const int k = kx;
        kx = ky;
        ky = k;
    }
    r->kx = kx;
    r->ky = ky;
    r->kz = kz;
    r->sx = cls_axis_of(dir, kx) / dz;
    r->sy = cls_axis_of(dir, ky) / dz;
    r->sz = 1.0f / dz;
    r->okx = cls_axis_of(origin, kx);
    r->oky = cls_axis_of(origin, ky);
    r->okz = cls_axis_of(origin, kz);
    r->o = origin;
    r->inv = 1.0f / dir;
    r->neg = signbit(dir);
    return 1;
}

/* Coordinate k (0 x, 1 y, 2 z) of vertex v (0, 1, 2) of a triangle: ClsTriangle stores v0_x,
 * v0_y, v0_z, v1_x, ... as consecutive floats (clshade_shared.h; the offsets are checked on
 * every device by tests/shared_layout_test), so it is float 3 v + k. */
inline float cls_triangle_coord(global const ClsTriangle* tri, int v, int k)
{
    return ((global const float*)tri)[3 * v + k];
}

/* a*d - b*c with the sign of the exact value (0 only when it is exactly 0, barring underflow):
 * Kahan's algorithm with fma, relative error below 2 ulp (Jeannerod, Louvet and Muller 2013).
 * It stands in for the paper's double-precision fallback, which needs fp64. */
inline float cls_exact_sign_det(float a, float b, float c, float d)
{
    const float w = b * c;
    const float e = fma(-b, c, w); /* w - b c, exactly */
    const float f = fma(a, d, -w);
    return f + e;
}

/* Intersects triangle `tri`; on a hit with 0 < t < *t_best that the mask keeps updates
 * *t_best, *b1, *b2. */
inline int cls_intersect_triangle(const ClsRay* r, global const ClsTriangle* tri, const ClsAlphaMask* mask,
                                  CLS_TEXELS texels, float* t_best, float* b1, float* b2)
{
    /* The edge functions below must be computed as written: a contracted a*b - c*d is no
     * longer the exact negation of the same edge seen from the neighbouring triangle. */
#pragma OPENCL FP_CONTRACT OFF
    /* Each vertex relative to the origin on the permuted axes, then sheared: a function of the
     * vertex and the ray alone, so every triangle that shares the vertex sees the same
     * values, which is all watertightness needs of the transform. */
    const float Akx = cls_triangle_coord(tri, 0, r->kx) - r->okx, Aky = cls_triangle_coord(tri, 0, r->ky) - r->oky;
    const float Akz = cls_triangle_coord(tri, 0, r->kz) - r->okz;
    const float Bkx = cls_triangle_coord(tri, 1, r->kx) - r->okx, Bky = cls_triangle_coord(tri, 1, r->ky) - r->oky;
    const float Bkz = cls_triangle_coord(tri, 1, r->kz) - r->okz;
    const float Ckx = cls_triangle_coord(tri, 2, r->kx) - r->okx, Cky = cls_triangle_coord(tri, 2, r->ky) - r->oky;
    const float Ckz = cls_triangle_coord(tri, 2, r->kz) - r->okz;
    const float ax = Akx - r->sx * Akz, ay = Aky - r->sy * Akz;
    const float bx = Bkx - r->sx * Bkz, by = Bky - r->sy * Bkz;
    const float cx = Ckx - r->sx * Ckz, cy = Cky - r->sy * Ckz;
    float u = cx * by - cy * bx;
    float v = ax * cy - ay * cx;
    float w = bx * ay - by * ax;
    /* A rounded zero has an unknown sign; recompute all three with an exact sign (the paper
     * does this in double). Without it a ray through a vertex can see 0, 0, 0 and miss. */
    if (u == 0.0f || v == 0.0f || w == 0.0f) {
        u = cls_exact_sign_det(cx, cy, bx, by);
        v = cls_exact_sign_det(ax, ay, cx, cy);
        w = cls_exact_sign_det(bx, by, ax, ay);
    }
    if ((u < 0.0f || v < 0.0f || w < 0.0f) && (u > 0.0f || v > 0.0f || w > 0.0f)) return 0;
    const float det = u + v + w;
    if (det == 0.0f) return 0;
    const float az = r->sz * Akz, bz = r->sz * Bkz, cz = r->sz * Ckz;
    const float T = u * az + v * bz + w * cz;
    /* 0 < T/det < t_best without dividing: compare with det's sign folded in. */
    const float sdet = fabs(det), sT = det < 0.0f ? -T : T;
    if (!(sT > 0.0f) || !(sT < *t_best * sdet)) return 0;
    const float inv = 1.0f / det;
    const float t = T * inv;
    if (!(t < *t_best)) return 0; /* the division rounded up onto the bound */
    const float hit_b1 = v * inv, hit_b2 = w * inv;
    if (!cls_alpha_keeps(mask, texels, tri->id, hit_b1, hit_b2)) return 0; /* cut out: the ray goes on */
    *t_best = t;
    *b1 = hit_b1;
    *b2 = hit_b2;
    return 1;
}

/* Entry distance of the ray into node `n` if it enters before t_max, else +inf. The planes
 * are chosen by direction sign, so a ray parallel to a slab gives 0 * inf = NaN only for a
 * plane it lies in; fmin/fmax return their other operand for one NaN, and the ray's own
 * bounds (0, t_max: never NaN) come last, so such a slab is ignored, not a miss. */
inline float cls_enter_box(const ClsRay* r, global const ClsBvhNode* n, float t_max)
{
    const float3 lo = (float3)(n->min_x, n->min_y, n->min_z), hi = (float3)(n->max_x, n->max_y, n->max_z);
    const float3 tn = (select(lo, hi, r->neg) - r->o) * r->inv;
    const float3 tf = (select(hi, lo, r->neg) - r->o) * r->inv;
    const float t0 = fmax(fmax(tn.x, tn.y), fmax(tn.z, 0.0f));
    const float t1 = fmin(fmin(tf.x, tf.y), fmin(tf.z, t_max)) * CLS_SLAB_ROUNDING;
    return t0 <= t1 ? t0 : INFINITY;
}

/* The shared loop: `any` stops at the first hit. */
inline int cls_trace(global const ClsBvhNode* nodes, global const ClsTriangle* tris, const ClsAlphaMask* mask,
                     CLS_TEXELS texels, float3 origin, float3 dir, float tmax, int any, float* t,
                     uint* triangle_index, float* b1, float* b2)
{
    ClsRay r;
    if (!cls_make_ray(origin, dir, tmax, &r)) return 0;
    if (nodes[0].count == 0 && nodes[0].first == 0) return 0; /* the empty BVH */
    if (!(cls_enter_box(&r, &nodes[0], tmax) < INFINITY)) return 0;
    float t_best = tmax;
    int hit = 0;
    /* Deferred far children with their entry distances, skipped once a closer hit is known. */
    uint stack[CLS_BVH_STACK_SIZE];
    float entry[CLS_BVH_STACK_SIZE];
    uint sp = 0, node = 0;
    for (;;) {
        global const ClsBvhNode* n = &nodes[node];
        if (n->count > 0) {
            for (uint i = n->first; i < n->first + n->count; ++i) {
                if (cls_intersect_triangle(&r, &tris[i], mask, texels, &t_best, b1, b2)) {
                    hit = 1;
                    *triangle_index = i;
                    if (any) {
                        *t = t_best;
                        return 1;
                    }
                }
            }
        } else {
            const uint left = node + 1, right = n->first;
            const float tl = cls_enter_box(&r, &nodes[left], t_best);
            const float tr = cls_enter_box(&r, &nodes[right], t_best);
            if (tl < INFINITY || tr < INFINITY) {
                const int left_first = tl <= tr;
                node = left_first ? left : right;
                /* The builder bounds the depth so the stack cannot fill; the test keeps a broken
                 * BVH from writing past it (it would only lose nodes). */
                if (tl < INFINITY && tr < INFINITY && sp < CLS_BVH_STACK_SIZE) {
                    stack[sp] = left_first ? right : left;
                    entry[sp++] = left_first ? tr : tl;
                }
                continue;
            }
        }
        /* The entry distance carries the slab test's rounding: compare it as the test does. */
        while (sp > 0 && !(entry[sp - 1] <= t_best * CLS_SLAB_ROUNDING)) --sp;
        if (sp == 0) break;
        node = stack[--sp];
    }
    if (hit) *t = t_best;
    return hit;
}

#include "bvh_traverse_wide.h"

/* CLS_BVH_WIDE (host/bvh/wide_bvh.hpp, BvhLayout) picks the hierarchy the two queries walk:
 * 1 the 8-wide one (ClsWideNode, its triangles in ClsTriangleBlock), 0 (unset) the binary
 * one (ClsBvhNode, ClsTriangle). A hit's triangle_index is a position in CLS_BVH_TRIANGLES;
 * cls_hit_triangle reads the triangle there. */
#ifndef CLS_BVH_WIDE
#define CLS_BVH_WIDE 0
#endif
#if CLS_BVH_WIDE
#define CLS_BVH_NODE ClsWideNode
#define CLS_BVH_TRIANGLES ClsTriangleBlock
#define CLS_TRACE cls_trace_wide
#else
#define CLS_BVH_NODE ClsBvhNode
#define CLS_BVH_TRIANGLES ClsTriangle
#define CLS_TRACE cls_trace
#endif

inline ClsTriangle cls_hit_triangle(global const CLS_BVH_TRIANGLES* tris, uint triangle_index)
{
#if CLS_BVH_WIDE
    global const ClsTriangleBlock* b = &tris[triangle_index / CLS_LEAF_LANES];
    const uint k = triangle_index % CLS_LEAF_LANES;
    return (ClsTriangle){b->v0_x[k], b->v0_y[k], b->v0_z[k], b->v1_x[k], b->v1_y[k], b->v1_z[k],
                         b->v2_x[k], b->v2_y[k], b->v2_z[k], b->id[k]};
#else
    return tris[triangle_index];
#endif
}

inline int cls_trace_closest(global const CLS_BVH_NODE* nodes, global const CLS_BVH_TRIANGLES* tris,
                             const ClsAlphaMask* mask, CLS_TEXELS texels, float3 origin, float3 dir, float tmax,
                             float* t, uint* triangle_index, float* b1, float* b2)
{
    return CLS_TRACE(nodes, tris, mask, texels, origin, dir, tmax, 0, t, triangle_index, b1, b2);
}

inline int cls_trace_any(global const CLS_BVH_NODE* nodes, global const CLS_BVH_TRIANGLES* tris,
                         const ClsAlphaMask* mask, CLS_TEXELS texels, float3 origin, float3 dir, float tmax)
{
    float t, b1, b2;
    uint i;
    return CLS_TRACE(nodes, tris, mask, texels, origin, dir, tmax, 1, &t, &i, &b1, &b2);
}

/* Two rays traced together: ray a a shadow ray (any hit, from origin_a along dir_a up to tmax_a),
 * ray b another (any_b) or a closest-hit query. On the 8-wide BVH their traversals' steps are
 * interleaved (cls_traverse_wide_pair: each ray's own traversal, so each answer is the one it
 * gets alone, while the core overlaps the two chains; docs/BVH.md, "Two rays at a time"); on the
 * binary one they are traced one after the other. Returns the rays that met a surface as bits
 * (a bit 0, b bit 1); for a closest-hit ray b that did, its t, triangle index and barycentrics,
 * as cls_trace_closest gives them. */
inline uint cls_trace_two(global const CLS_BVH_NODE* nodes, global const CLS_BVH_TRIANGLES* tris,
                          const ClsAlphaMask* mask, CLS_TEXELS texels, float3 origin_a, float3 dir_a, float tmax_a,
                          float3 origin_b, float3 dir_b, float tmax_b, int any_b, float* t, uint* hit, float* b1,
                          float* b2)
{
#if CLS_BVH_WIDE
    ClsRay a, b;
    if (cls_make_ray(origin_a, dir_a, tmax_a, &a) && cls_make_ray(origin_b, dir_b, tmax_b, &b)) {
        float pt[2], pb1[2], pb2[2];
        uint ph[2];
        const uint hits =
            cls_traverse_wide_pair(nodes, tris, mask, texels, &a, &b, tmax_a, tmax_b, 1, any_b, pt, ph, pb1, pb2);
        if (hits & 2u) *t = pt[1], *hit = ph[1], *b1 = pb1[1], *b2 = pb2[1];
        return hits;
    }
#endif
    uint hits = cls_trace_any(nodes, tris, mask, texels, origin_a, dir_a, tmax_a) ? 1u : 0u;
    if (any_b ? cls_trace_any(nodes, tris, mask, texels, origin_b, dir_b, tmax_b)
              : cls_trace_closest(nodes, tris, mask, texels, origin_b, dir_b, tmax_b, t, hit, b1, b2))
        hits |= 2u;
    return hits;
}

#endif /* CLSHADE_BVH_TRAVERSE_H */
