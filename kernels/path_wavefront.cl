/* The stochastic pass as a wavefront (issue 8): the megakernel's bounce loop
 * (kernels/path_trace.cl) split into kernels over queues of live paths, the path state and
 * its rays in structure-of-arrays buffers (one array per field group), so that each kernel
 * does one thing over many paths. The host (host/passes/path_wavefront.cpp) runs, per wave of
 * paths (one sample of a chunk of the live pixels):
 *
 *   wavefront_start    every path of the wave: its first vertex (the G-buffer's) queued for
 *                      shading, or its camera ray queued for tracing
 *   wavefront_shade    each queued path: what its last ray found (emission, environment,
 *                      Russian roulette), then at its vertex the shadow rays of next-event
 *                      estimation and the BSDF-sampled next ray; paths that go on are queued
 *                      for the next shading, those with rays to trace for tracing
 *   wavefront_trace    each queued path's shadow rays (any hit, in light order, adding what
 *                      the unblocked ones carry), then its next ray (closest hit)
 *   wavefront_finish   every path of the wave: its sample added to its pixel's sums
 *
 * shade and trace repeat until no path is queued. One kernel traces a path's shadow rays and
 * its next ray, which share an origin and meet the same BVH nodes: one launch and one pass
 * over the queue fewer per bounce than separate shadow and extension kernels, which were
 * measured 8 % slower on the Cornell box and no different on the 1M-triangle scene
 * (docs/PERFORMANCE.md, "Path tracing"). Each kernel calls the step
 * functions of path_common.h that the megakernel calls, in the same order per path, so both
 * schedules give the same floats: every sample bit for bit (tests/path_wavefront_test.cpp). */
#include "path_common.h"

/* Where a path is (path_ids.w). */
#define CLS_WF_AT_VERTEX 0u   /* at its G-buffer first vertex, nothing traced yet */
#define CLS_WF_CAMERA_RAY 1u  /* its camera ray traced: ray_hit says what it found */
#define CLS_WF_BOUNCE_RAY 2u  /* its BSDF-sampled ray traced: ray_hit says what it found */
#define CLS_WF_DONE 3u        /* ended: its radiance is final */
#define CLS_WF_UNSEEN 4u      /* its camera ray found nothing: no radiance, no coverage */

/* ray_hit.x for a ray that left the scene (a hit's distance is never negative). */
#define CLS_WF_MISS (-1.0f)

/* counters[0]: paths queued by the last kernel that queues (start or shade) for shading next;
 * counters[1]: paths the shade kernel queued for tracing. */

/* The path state, one entry per path of the wave. Vertex x: P, b1 in path_P; N, b2 in
 * path_N; Ng in path_Ng; material, triangle, bounce and where (CLS_WF_*) in path_ids. The
 * BSDF-sampled ray's pdf rides in path_Ng.w, its roulette number in path_V.w. */
inline ClsVertex cls_wf_vertex(uint i, global const float4* path_P, global const float4* path_N,
                               global const float4* path_Ng, global const uint4* path_ids)
{
    ClsVertex x;
    const float4 P = path_P[i], N = path_N[i];
    const uint4 ids = path_ids[i];
    x.P = P.xyz;
    x.b1 = P.w;
    x.N = N.xyz;
    x.b2 = N.w;
    x.Ng = path_Ng[i].xyz;
    x.material = ids.x;
    x.triangle = ids.y;
    return x;
}

inline void cls_wf_store_vertex(uint i, const ClsVertex* x, float pdf_b, global float4* path_P, global float4* path_N,
                                global float4* path_Ng)
{
    path_P[i] = (float4)(x->P, x->b1);
    path_N[i] = (float4)(x->N, x->b2);
    path_Ng[i] = (float4)(x->Ng, pdf_b);
}

/* The wave's path state and rays (see above), for the step functions below. */
typedef struct ClsWavefrontState {
    global float4 *P, *N, *Ng, *V, *beta, *L, *Le;
    global uint4* ids;
    global float4 *ray_origin, *ray_dir;
    global const float4* ray_hit;
    global float4 *shadow_ray, *shadow_scale, *shadow_value;
} ClsWavefrontState;

/* Appends path w to queue_a where take_a and to queue_b where take_b (counters[0] and [1]
 * count them), with one global atomic per work-group and queue: a work-item's own atomic on
 * a counter every core writes cost a quarter of the shading kernel's time. Each group's
 * entries stay in work-item order. Every work-item of the group must call it. */
inline void cls_wf_append(int take_a, int take_b, uint w, global uint* queue_a, global uint* queue_b,
                          volatile global uint* counters, local uint* group_count, local uint* group_base)
{
    if (get_local_id(0) == 0) group_count[0] = group_count[1] = 0u;
    barrier(CLK_LOCAL_MEM_FENCE);
    const uint slot_a = take_a ? atomic_inc(&group_count[0]) : 0u;
    const uint slot_b = take_b ? atomic_inc(&group_count[1]) : 0u;
    barrier(CLK_LOCAL_MEM_FENCE);
    if (get_local_id(0) == 0) {
        group_base[0] = atomic_add(&counters[0], group_count[0]);
        group_base[1] = atomic_add(&counters[1], group_count[1]);
    }
    barrier(CLK_LOCAL_MEM_FENCE);
    if (take_a) queue_a[group_base[0] + slot_a] = w;
    if (take_b) queue_b[group_base[1] + slot_b] = w;
}

kernel void wavefront_start(const ClsTraceParams params, const uint wave_first, const uint wave_count,
                            const uint sample, const uint first_sample_of_pass,
                            global const uint* restrict live, global const uint* restrict pixel,
                            global const float* restrict px, global const float* restrict py,
                            global const float* restrict pz, global const float* restrict nx,
                            global const float* restrict ny, global const float* restrict nz,
                            global const float* restrict gx, global const float* restrict gy,
                            global const float* restrict gz, global const uint* restrict material,
                            global const uint* restrict triangle, global const float* restrict b1,
                            global const float* restrict b2, global const float* restrict filter,
                            global const ClsMaterial* restrict materials, global const uint* restrict triangles,
                            global const float* restrict texcoords, global const ClsTexture* restrict texture_list,
                            CLS_TEXELS texels, global const float* restrict positions,
                            global const float4* restrict tangents, global const float4* restrict colours,
                            global float4* restrict path_P, global float4* restrict path_N,
                            global float4* restrict path_Ng, global float4* restrict path_V,
                            global float4* restrict path_beta, global float4* restrict path_L,
                            global float4* restrict path_Le, global uint4* restrict path_ids,
                            global float4* restrict ray_origin, global float4* restrict ray_dir,
                            global float4* restrict pass_sums, global uint* restrict queue,
                            global uint* restrict counters)
{
    local uint group_count[2], group_base[2];
    const uint w = get_global_id(0);
    int queued = 0;
    if (w < wave_count) {
        const uint i = live[wave_first + w];
        /* The pass's compensated sums (total, its compensation, squares, theirs) start at 0. */
        if (first_sample_of_pass)
            for (uint k = 0; k < 4u; ++k) pass_sums[4u * w + k] = (float4)(0.0f);
        path_beta[w] = (float4)(1.0f, 1.0f, 1.0f, 0.0f);
        path_L[w] = (float4)(0.0f);
#if CLS_CAMERA_RAYS
        float3 origin, dir;
        float tmax;
        const ClsSampleKey key = cls_sample_key(params.seed, pixel[i], sample);
        queued = cls_camera_ray(&params, &key, filter, &origin, &dir, &tmax);
        if (queued) {
            ray_origin[w] = (float4)(origin, tmax);
            ray_dir[w] = (float4)(dir, 0.0f);
        }
        path_ids[w] = (uint4)(0u, 0u, 0u, queued ? CLS_WF_CAMERA_RAY : CLS_WF_UNSEEN);
#else
        const ClsTextures textures = {triangles, positions, texcoords, texture_list, tangents, colours};
        float3 V, Le;
        const ClsVertex x = cls_gbuffer_vertex(&params, i, px, py, pz, nx, ny, nz, gx, gy, gz, material, triangle, b1,
                                               b2, materials, &textures, texels, &V, &Le);
        path_Le[w] = (float4)(Le, 0.0f);
        cls_wf_store_vertex(w, &x, 0.0f, path_P, path_N, path_Ng);
        path_V[w] = (float4)(V, 0.0f);
        path_ids[w] = (uint4)(x.material, x.triangle, 0u, CLS_WF_AT_VERTEX);
        queued = 1;
#endif
    }
    cls_wf_append(queued, 0, w, queue, queue, counters, group_count, group_base);
}

/* Shades path w of the queue: what its last ray found, then at its new vertex the shadow
 * rays and the next ray. Returns which queues it joins (CLS_WF_TO_*). */
#define CLS_WF_TO_EXTEND 1u /* its next ray, to trace and shade */
#define CLS_WF_TO_SHADOW 2u /* shadow rays to trace */
inline uint cls_wf_shade(const ClsTraceParams* p, uint w, uint pix, uint sample, const ClsWavefrontState* s,
                         global const ClsMaterial* materials, global const ClsLight* lights,
                         global const ClsEmitter* emitters, global const uint* triangle_emitter,
                         global const CLS_BVH_TRIANGLES* tris, global const float* normals,
                         global const uint* triangles, global const uint* triangle_material,
                         const ClsTextures* textures, CLS_TEXELS texels)
{
    uint4 ids = s->ids[w];
    uint bounce = ids.z;
    ClsVertex x;
    float3 V;
    float3 beta = s->beta[w].xyz, L = s->L[w].xyz;
    /* The vertex's material, once: a bounce ray's hit needs it for its emission already. */
    ClsMaterial material;
    int has_material = 0;

    /* What the ray traced last found. */
    if (ids.w == CLS_WF_CAMERA_RAY) {
        const float4 h = s->ray_hit[w];
        if (h.x == CLS_WF_MISS) {
            s->ids[w].w = CLS_WF_UNSEEN;
            return 0u;
        }
        float3 Le;
        cls_camera_hit(s->ray_dir[w].xyz, as_uint(h.w), h.y, h.z, tris, normals, triangles, triangle_material,
                       materials, emitters, triangle_emitter, textures, texels, &x, &V, &Le);
        s->Le[w] = (float4)(Le, 0.0f);
    } else if (ids.w == CLS_WF_BOUNCE_RAY) {
        const float4 h = s->ray_hit[w];
        const float3 wi = s->ray_dir[w].xyz;
        if (h.x == CLS_WF_MISS) {
            s->L[w] = (float4)(cls_saturate(L + beta * (float3)(p->env_r, p->env_g, p->env_b)), 0.0f);
            s->ids[w].w = CLS_WF_DONE;
            return 0u;
        }
        int front;
        float3 Ng_front;
        const ClsTriangle hit_triangle = cls_hit_triangle(tris, as_uint(h.w));
        cls_surface_at(&hit_triangle, h.y, h.z, wi, normals, triangles, triangle_material, &x, &front, &Ng_front);
#if CLS_HAS_EMISSION
        material = cls_vertex_material(materials, textures, texels, &x);
        has_material = 1;
        L = cls_add_hit_emission(L, emitters, triangle_emitter, hit_triangle.id, front, Ng_front, wi, h.x,
                                 s->Ng[w].w, beta, &material);
#endif
        const int survives = cls_roulette(p, bounce, s->V[w].w, &beta);
        ++bounce;
        if (!survives) bounce = p->max_bounces; /* ends below, with what it has */
        V = -wi;
    } else {
        x = cls_wf_vertex(w, s->P, s->N, s->Ng, s->ids);
        V = s->V[w].xyz;
    }
    if (bounce >= p->max_bounces) {
        s->L[w] = (float4)(L, 0.0f);
        s->ids[w].w = CLS_WF_DONE;
        return 0u;
    }

    /* At vertex x of bounce `bounce`: next-event estimation's shadow rays, then the next ray. */
    if (!has_material) material = cls_vertex_material(materials, textures, texels, &x);
    const ClsMaterial* m = &material;
    const ClsSampleKey key = cls_sample_key(p->seed, pix, sample);
    const float8 rbl = cls_sample_bounce(&key, bounce); /* CLS_BLOCK_BSDF, CLS_BLOCK_LIGHT */
    const float4 rb = rbl.lo;
    const float p_spec = cls_specular_weight(m);
    const float3 origin = cls_offset_ray_origin(x.P, x.Ng);
    const uint light_count = p->directional_count + p->point_count + p->spot_count;
#if CLS_HAS_EMISSION
    const uint rays = light_count + (p->emitter_count > 0 ? 1u : 0u); /* the host's count */
#else
    const uint rays = light_count;
#endif
    int shadowed = 0;
    for (uint k = 0; k < rays; ++k) {
        float3 dir, scale, value;
        float tmax;
        int estimate;
#if CLS_HAS_EMISSION
        if (k == light_count)
            estimate = cls_emitter_estimate(p, rbl.hi, emitters, materials, textures, texels, &x, V, m,
                                            p_spec, origin, beta, &dir, &tmax, &scale, &value);
        else
#endif
            estimate = cls_light_estimate(&lights[k], &x, V, m, origin, beta, &dir, &tmax, &scale, &value);
        /* tmax -1: nothing to trace for this light */
        s->shadow_ray[w * rays + k] = estimate ? (float4)(dir, tmax) : (float4)(0.0f, 0.0f, 0.0f, -1.0f);
        if (estimate) {
            s->shadow_scale[w * rays + k] = (float4)(scale, 0.0f);
            s->shadow_value[w * rays + k] = (float4)(value, 0.0f);
        }
        shadowed |= estimate;
    }
    const uint shadow = shadowed ? CLS_WF_TO_SHADOW : 0u;

    float3 wi;
    float pdf_b;
    const int goes_on = cls_continue_path(&x, V, m, p_spec, rb, &beta, &wi, &pdf_b);
    cls_wf_store_vertex(w, &x, goes_on ? pdf_b : 0.0f, s->P, s->N, s->Ng);
    s->V[w] = (float4)(V, rb.w);
    s->beta[w] = (float4)(beta, 0.0f);
    s->L[w] = (float4)(L, 0.0f);
    s->ray_origin[w] = (float4)(origin, INFINITY);
    if (goes_on) {
        s->ray_dir[w] = (float4)(wi, 0.0f);
        s->ids[w] = (uint4)(x.material, x.triangle, bounce, CLS_WF_BOUNCE_RAY);
        return CLS_WF_TO_EXTEND | shadow;
    }
    s->ids[w] = (uint4)(x.material, x.triangle, bounce, CLS_WF_DONE);
    return shadow;
}


kernel void wavefront_shade(const ClsTraceParams params, const uint wave_first, const uint sample, const uint count,
                            global const uint* restrict queue, global const uint* restrict live,
                            global const uint* restrict pixel, global const ClsMaterial* restrict materials,
                            global const ClsLight* restrict lights, global const ClsEmitter* restrict emitters,
                            global const uint* restrict triangle_emitter, global const CLS_BVH_TRIANGLES* restrict tris,
                            global const float* restrict normals, global const uint* restrict triangles,
                            global const uint* restrict triangle_material, global const float* restrict texcoords,
                            global const ClsTexture* restrict texture_list, CLS_TEXELS texels,
                            global const float* restrict positions, global const float4* restrict tangents,
                            global const float4* restrict colours, global float4* restrict path_P, global float4* restrict path_N,
                            global float4* restrict path_Ng, global float4* restrict path_V,
                            global float4* restrict path_beta, global float4* restrict path_L,
                            global float4* restrict path_Le, global uint4* restrict path_ids,
                            global float4* restrict ray_origin, global float4* restrict ray_dir,
                            global const float4* restrict ray_hit, global float4* restrict shadow_ray,
                            global float4* restrict shadow_scale, global float4* restrict shadow_value,
                            global uint* restrict next_queue,
                            global uint* restrict trace_queue, global uint* restrict counters)
{
    local uint group_count[2], group_base[2];
    const uint q = get_global_id(0);
    uint w = 0u, joins = 0u;
    if (q < count) {
        w = queue[q];
        const ClsTextures textures = {triangles, positions, texcoords, texture_list, tangents, colours};
        const ClsWavefrontState s = {path_P, path_N, path_Ng, path_V, path_beta, path_L, path_Le, path_ids,
                                     ray_origin, ray_dir, ray_hit, shadow_ray, shadow_scale, shadow_value};
        joins = cls_wf_shade(&params, w, pixel[live[wave_first + w]], sample, &s, materials, lights, emitters,
                             triangle_emitter, tris, normals, triangles, triangle_material, &textures, texels);
    }
    cls_wf_append(joins & CLS_WF_TO_EXTEND, joins != 0u, w, next_queue, trace_queue, counters, group_count,
                  group_base);
}

kernel void wavefront_trace(const uint count, const uint rays, global const uint* restrict queue,
                            global const CLS_BVH_NODE* restrict nodes, global const CLS_BVH_TRIANGLES* restrict tris,
                            /* the alpha test's materials and textures (CLS_HAS_ALPHA_MASK; else unused) */
                            global const ClsMaterial* restrict materials,
                            global const uint* restrict triangle_material, global const uint* restrict triangles,
                            global const float* restrict texcoords, global const ClsTexture* restrict texture_list,
                            CLS_TEXELS texels, global const float4* restrict colours,
                            global const uint4* restrict path_ids, global const float4* restrict ray_origin,
                            global const float4* restrict ray_dir, global float4* restrict ray_hit,
                            global const float4* restrict shadow_ray, global const float4* restrict shadow_scale,
                            global const float4* restrict shadow_value, global float4* restrict path_L)
{
    const uint q = get_global_id(0);
    if (q >= count) return;
    const uint w = queue[q];
    const uint where = path_ids[w].w;
    const float4 o = ray_origin[w];
#if CLS_HAS_ALPHA_MASK
    const ClsTextures textures = {triangles, 0, texcoords, texture_list, 0, colours};
    const ClsAlphaMask alpha_mask = {materials, triangle_material, &textures};
    const ClsAlphaMask* mask = &alpha_mask;
#else
    const ClsAlphaMask* mask = 0;
#endif
    /* Shaded at a vertex (not a camera ray): its shadow rays, in light order, from the origin
     * its next ray shares. */
    if (where != CLS_WF_CAMERA_RAY) {
        float3 L = path_L[w].xyz;
        for (uint k = 0; k < rays; ++k) {
            const float4 r = shadow_ray[w * rays + k];
            if (r.w >= 0.0f && !cls_trace_any(nodes, tris, mask, texels, o.xyz, r.xyz, r.w))
                L = cls_saturate(L + shadow_scale[w * rays + k].xyz * shadow_value[w * rays + k].xyz);
        }
        path_L[w] = (float4)(L, 0.0f);
    }
    if (where == CLS_WF_CAMERA_RAY || where == CLS_WF_BOUNCE_RAY) {
        float t, b1, b2;
        uint hit;
        if (cls_trace_closest(nodes, tris, mask, texels, o.xyz, ray_dir[w].xyz, o.w, &t, &hit, &b1, &b2))
            ray_hit[w] = (float4)(t, b1, b2, as_float(hit));
        else
            ray_hit[w] = (float4)(CLS_WF_MISS, 0.0f, 0.0f, 0.0f);
    }
}

kernel void wavefront_finish(const uint wave_first, const uint wave_count, const uint last_sample_of_pass,
                             global const uint* restrict live, global const float4* restrict path_L,
                             global const float4* restrict path_Le, global const uint4* restrict path_ids,
                             global float4* restrict pass_sums, global float4* restrict sum,
                             global float4* restrict sum_compensation, global float4* restrict squares,
                             global float4* restrict squares_compensation)
{
    const uint w = get_global_id(0);
    if (w >= wave_count) return;
    float4 total = pass_sums[4u * w], total_c = pass_sums[4u * w + 1u];
    float4 squares_total = pass_sums[4u * w + 2u], squares_c = pass_sums[4u * w + 3u];
    if (path_ids[w].w != CLS_WF_UNSEEN) {
        const float3 L = cls_saturate(path_Le[w].xyz + path_L[w].xyz);
        cls_add_sample(&total, &total_c, &squares_total, &squares_c, L);
    }
    if (last_sample_of_pass) {
        const uint i = live[wave_first + w];
        cls_accumulate(sum, sum_compensation, i, total, total_c);
        cls_accumulate(squares, squares_compensation, i, squares_total, squares_c);
    } else {
        pass_sums[4u * w] = total;
        pass_sums[4u * w + 1u] = total_c;
        pass_sums[4u * w + 2u] = squares_total;
        pass_sums[4u * w + 3u] = squares_c;
    }
}
