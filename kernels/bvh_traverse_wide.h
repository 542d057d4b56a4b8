/* Closest-hit and any-hit queries over the 8-wide BVH (ClsWideNode in clshade_shared.h,
 * built by host/bvh/wide_bvh.cpp): the same contract, ray setup, triangle test and
 * conservative slab rounding as the binary traversal in bvh_traverse.h, which includes this
 * file. A node's eight child boxes are tested at once in float8 lanes; the children hit are
 * pushed farthest first, so the nearest is taken next, and a deferred child is dropped once
 * a hit closer than its entry distance is known. */
#ifndef CLSHADE_BVH_TRAVERSE_WIDE_H
#define CLSHADE_BVH_TRAVERSE_WIDE_H

/* Each visited node replaces itself by at most 8 children, so the stack never holds more than
 * 7 per level below the root plus one: 7 x kBvhMaxDepth + 1 (host/bvh/bvh.hpp; a wide tree is
 * never deeper than the binary one it is collapsed from). */
#ifndef CLS_WIDE_STACK_SIZE
#define CLS_WIDE_STACK_SIZE (7 * CLS_BVH_STACK_SIZE + 1)
#endif

/* A deferred child: a wide node (count 0) or a leaf's triangle range. */
typedef struct ClsWideEntry {
    uint first, count;
    float t; /* where the ray enters its box */
} ClsWideEntry;

inline int cls_trace_wide(global const ClsWideNode* nodes, global const ClsTriangle* tris, float3 origin,
                          float3 dir, float tmax, int any, float* t, uint* triangle_index, float* b1, float* b2)
{
    ClsRay r;
    if (!cls_make_ray(origin, dir, tmax, &r)) return 0;
    float t_best = tmax;
    int hit = 0;
    ClsWideEntry stack[CLS_WIDE_STACK_SIZE];
    uint sp = 0;
    stack[sp++] = (ClsWideEntry){0u, 0u, 0.0f};
    const float8 ox = (float8)(r.o.x), oy = (float8)(r.o.y), oz = (float8)(r.o.z);
    const float8 ix = (float8)(r.inv.x), iy = (float8)(r.inv.y), iz = (float8)(r.inv.z);
    while (sp > 0) {
        const ClsWideEntry e = stack[--sp];
        /* The entry distance carries the slab test's rounding: compare it as the test does. */
        if (!(e.t <= t_best * CLS_SLAB_ROUNDING)) continue;
        if (e.count > 0) {
            for (uint i = e.first; i < e.first + e.count; ++i) {
                if (cls_intersect_triangle(&r, &tris[i], &t_best, b1, b2)) {
                    hit = 1;
                    *triangle_index = i;
                    if (any) {
                        *t = t_best;
                        return 1;
                    }
                }
            }
            continue;
        }
        global const ClsWideNode* n = &nodes[e.first];
        const float8 lx = vload8(0, n->lo_x), hx = vload8(0, n->hi_x);
        const float8 ly = vload8(0, n->lo_y), hy = vload8(0, n->hi_y);
        const float8 lz = vload8(0, n->lo_z), hz = vload8(0, n->hi_z);
        /* Near and far planes by the ray's direction signs, as cls_enter_box chooses them; an
         * empty slot (lo +inf, hi -inf) enters at +inf and leaves at -inf: never hit. */
        const float8 tnx = ((r.neg.x ? hx : lx) - ox) * ix, tfx = ((r.neg.x ? lx : hx) - ox) * ix;
        const float8 tny = ((r.neg.y ? hy : ly) - oy) * iy, tfy = ((r.neg.y ? ly : hy) - oy) * iy;
        const float8 tnz = ((r.neg.z ? hz : lz) - oz) * iz, tfz = ((r.neg.z ? lz : hz) - oz) * iz;
        const float8 t0 = fmax(fmax(tnx, tny), fmax(tnz, (float8)(0.0f)));
        const float8 t1 = fmin(fmin(tfx, tfy), fmin(tfz, (float8)(t_best))) * CLS_SLAB_ROUNDING;
        const int8 inside = islessequal(t0, t1); /* -1 in the lanes whose box the ray enters */
        float enter[8];
        int lane_hit[8];
        vstore8(t0, 0, enter);
        vstore8(inside, 0, lane_hit);
        const uint base = sp;
        for (int k = 0; k < CLS_WIDE_ARITY; ++k) {
            if (!lane_hit[k] || sp >= CLS_WIDE_STACK_SIZE) continue; /* (full only for a broken tree) */
            const ClsWideEntry c = (ClsWideEntry){n->first[k], n->count[k], enter[k]};
            uint j = sp++;
            /* Closest hit: insertion keeps this node's children sorted, farthest deepest. Any
             * hit: every hit ends the query, so order only matters for speed; none is kept. */
            while (!any && j > base && stack[j - 1].t < c.t) {
                stack[j] = stack[j - 1];
                --j;
            }
            stack[j] = c;
        }
    }
    if (hit) *t = t_best;
    return hit;
}

#endif /* CLSHADE_BVH_TRAVERSE_WIDE_H */
