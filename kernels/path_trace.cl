/* The stochastic pass: a Monte Carlo estimate of the rendering equation
 *   L_o(x, w_o) = L_e(x, w_o) + integral L_i(x, w_i) f_r(x, w_i, w_o) cos(theta_i) dw_i
 * from the G-buffer's first hits. Punctual lights by next-event estimation; emissive
 * triangles by light sampling and BSDF sampling combined with the power heuristic; the
 * physical BRDFs of lighting.h (CLS_PHYSICAL=1) sampled by their lobes; Russian roulette
 * from rr_depth on. docs/PATH_TRACING.md states the estimator; the double-precision
 * reference (host/reference/path_trace_reference.cpp) computes the same one with the same
 * random numbers. This file is the megakernel schedule, one path per work-item;
 * kernels/path_wavefront.cl splits the same bounce loop into kernels over queues. */
#include "path_common.h"

inline float3 cls_path(const ClsTraceParams* p, const ClsSampleKey* key, ClsVertex x, float3 V,
                       global const ClsMaterial* materials, global const ClsLight* lights,
                       global const ClsEmitter* emitters, global const uint* triangle_emitter,
                       global const CLS_BVH_NODE* nodes, global const CLS_BVH_TRIANGLES* tris,
                       global const float* normals, global const uint* triangles,
                       global const uint* triangle_material, const ClsTextures* textures, CLS_TEXELS texels,
                       const ClsAlphaMask* mask)
{
    float3 L = (float3)(0.0f), beta = (float3)(1.0f);
    ClsMaterial material = cls_vertex_material(materials, textures, texels, &x);
    const ClsMaterial* m = &material;
    const uint light_count = p->directional_count + p->point_count + p->spot_count;
    for (uint bounce = 0; bounce < p->max_bounces; ++bounce) {
        const float8 rbl = cls_sample_bounce(key, bounce); /* CLS_BLOCK_BSDF, CLS_BLOCK_LIGHT */
        const float4 rb = rbl.lo;
        const float p_spec = cls_specular_weight(m);
        const float3 origin = cls_offset_ray_origin(x.P, x.Ng);

        /* Next-event estimation of every punctual light, then one emitter sample. Rays are traced
         * two at a time (cls_trace_two): the punctual lights' shadow rays in pairs, and the
         * bounce's last shadow ray (the emitter sample's; without emitters, an odd punctual
         * light's) with the path's next ray, below. Each light is added in the order of one at a
         * time, before anything the next ray brings, so every sample is the same float as when
         * each ray was traced alone. */
        float3 dir, scale, value;
        float tmax;
        uint k = 0;
        for (; k + 1 < light_count; k += 2) {
            float3 dir_b, scale_b, value_b;
            float tmax_b;
            const int a = cls_light_estimate(&lights[k], &x, V, m, origin, beta, &dir, &tmax, &scale, &value);
            const int b = cls_light_estimate(&lights[k + 1], &x, V, m, origin, beta, &dir_b, &tmax_b, &scale_b,
                                             &value_b);
            /* bit 0: light k adds nothing (no ray, or its ray met a surface); bit 1: light k + 1 */
            uint blocked = 3u;
            if (a && b) {
                float t_b, b1_b, b2_b;
                uint hit_b;
                blocked = cls_trace_two(nodes, tris, mask, texels, origin, dir, tmax, origin, dir_b, tmax_b, 1,
                                        &t_b, &hit_b, &b1_b, &b2_b);
            } else if (a) {
                blocked = 2u | (cls_trace_any(nodes, tris, mask, texels, origin, dir, tmax) ? 1u : 0u);
            } else if (b) {
                blocked = 1u | (cls_trace_any(nodes, tris, mask, texels, origin, dir_b, tmax_b) ? 2u : 0u);
            }
            if (!(blocked & 1u)) L = cls_saturate(L + scale * value);
            if (!(blocked & 2u)) L = cls_saturate(L + scale_b * value_b);
        }
        int shadow_ray = 0; /* dir, tmax, scale and value hold the ray to trace with the next one */
        if (k < light_count)
            shadow_ray = cls_light_estimate(&lights[k], &x, V, m, origin, beta, &dir, &tmax, &scale, &value);
#if CLS_HAS_EMISSION
        if (p->emitter_count > 0) {
            /* the odd punctual light alone, the emitter sample's ray with the next ray */
            if (shadow_ray && !cls_trace_any(nodes, tris, mask, texels, origin, dir, tmax))
                L = cls_saturate(L + scale * value);
            shadow_ray = cls_emitter_estimate(p, rbl.hi, emitters, materials, textures, texels, &x, V, m, p_spec,
                                              origin, beta, &dir, &tmax, &scale, &value);
        }
#endif

        /* Continue the path by sampling the BSDF. */
        float3 wi;
        float pdf_b;
        if (!cls_continue_path(&x, V, m, p_spec, rb, &beta, &wi, &pdf_b)) {
            if (shadow_ray && !cls_trace_any(nodes, tris, mask, texels, origin, dir, tmax))
                L = cls_saturate(L + scale * value);
            break;
        }
        float t, b1, b2;
        uint hit;
        int found;
        if (shadow_ray) {
            const uint hits = cls_trace_two(nodes, tris, mask, texels, origin, dir, tmax, origin, wi, INFINITY, 0,
                                            &t, &hit, &b1, &b2);
            if (!(hits & 1u)) L = cls_saturate(L + scale * value);
            found = (hits & 2u) != 0u;
        } else {
            found = cls_trace_closest(nodes, tris, mask, texels, origin, wi, INFINITY, &t, &hit, &b1, &b2);
        }
        if (!found) {
            L = cls_saturate(L + beta * (float3)(p->env_r, p->env_g, p->env_b));
            break;
        }
        int front;
        float3 Ng_front;
        const ClsTriangle hit_triangle = cls_hit_triangle(tris, hit);
        cls_surface_at(&hit_triangle, b1, b2, wi, normals, triangles, triangle_material, &x, &front, &Ng_front);
        material = cls_vertex_material(materials, textures, texels, &x);
#if CLS_HAS_EMISSION
        L = cls_add_hit_emission(L, emitters, triangle_emitter, hit_triangle.id, front, Ng_front, wi, t, pdf_b, beta,
                                 m);
#endif
        if (!cls_roulette(p, bounce, rb.w, &beta)) break;
        V = -wi;
    }
    return L;
}

/* Sample s of a pixel through the filter: its camera ray and the first vertex it finds.
 * Returns 0 when it leaves the scene; else the vertex, the direction to the eye and the
 * emission seen there. */
inline int cls_camera_vertex(const ClsTraceParams* p, const ClsSampleKey* key, global const float* filter,
                             global const CLS_BVH_NODE* nodes, global const CLS_BVH_TRIANGLES* tris,
                             global const float* normals, global const uint* triangles,
                             global const uint* triangle_material, global const ClsMaterial* materials,
                             global const ClsEmitter* emitters, global const uint* triangle_emitter,
                             const ClsTextures* textures, CLS_TEXELS texels, const ClsAlphaMask* mask, ClsVertex* x,
                             float3* V, float3* Le)
{
    float3 origin, dir;
    float tmax, t, b1, b2;
    uint hit;
    if (!cls_camera_ray(p, key, filter, &origin, &dir, &tmax)) return 0;
    if (!cls_trace_closest(nodes, tris, mask, texels, origin, dir, tmax, &t, &hit, &b1, &b2)) return 0;
    cls_camera_hit(dir, hit, b1, b2, tris, normals, triangles, triangle_material, materials, emitters,
                   triangle_emitter, textures, texels, x, V, Le);
    return 1;
}

/* One pass: params.sample_count samples, from params.sample_begin on, for each pixel of the
 * work list `live` (indices into the tracer's pixel list: all pixels, or the pixels adaptive
 * sampling has not yet stopped). The device sums per pixel: radiance and coverage (alpha) in
 * `sum`, squared radiance and squared luminance in `squares`. */
kernel void path_trace(const ClsTraceParams params,
                       global const uint* restrict live,
                       global const uint* restrict pixel,
                       global const float* restrict px, global const float* restrict py,
                       global const float* restrict pz,
                       global const float* restrict nx, global const float* restrict ny,
                       global const float* restrict nz,
                       global const float* restrict gx, global const float* restrict gy,
                       global const float* restrict gz,
                       global const uint* restrict material,
                       global const float* restrict filter,
                       global const ClsMaterial* restrict materials,
                       global const ClsLight* restrict lights,
                       global const ClsEmitter* restrict emitters,
                       global const uint* restrict triangle_emitter,
                       global const CLS_BVH_NODE* restrict nodes,
                       global const CLS_BVH_TRIANGLES* restrict tris,
                       global const float* restrict normals,
                       global const uint* restrict triangles,
                       global const uint* restrict triangle_material,
                       /* the G-buffer's triangle and barycentrics, and the scene's textures */
                       global const uint* restrict triangle, global const float* restrict b1,
                       global const float* restrict b2, global const float* restrict texcoords,
                       global const ClsTexture* restrict texture_list, CLS_TEXELS texels,
                       /* the vertex positions and tangents, for normal textures, and the vertex colours */
                       global const float* restrict positions, global const float4* restrict tangents,
                       global const float4* restrict colours,
                       global float4* restrict sum, global float4* restrict sum_compensation,
                       global float4* restrict squares, global float4* restrict squares_compensation)
{
    const uint work = get_global_id(0);
    if (work >= params.count) return;
    const uint i = live[work];
    const ClsTextures textures = {triangles, positions, texcoords, texture_list, tangents, colours};
#if CLS_HAS_ALPHA_MASK
    const ClsAlphaMask alpha_mask = {materials, triangle_material, &textures};
    const ClsAlphaMask* mask = &alpha_mask;
#else
    const ClsAlphaMask* mask = 0;
#endif
#if !CLS_CAMERA_RAYS
    float3 V, first_emission;
    const ClsVertex first = cls_gbuffer_vertex(&params, i, px, py, pz, nx, ny, nz, gx, gy, gz, material, triangle, b1,
                                               b2, materials, &textures, texels, &V, &first_emission);
#endif

    /* The pass's own sums are compensated too (a pass can hold hundreds of samples), and their
     * compensation is carried into the device sums. */
    float4 total = (float4)(0.0f), total_c = (float4)(0.0f);
    float4 squares_total = (float4)(0.0f), squares_c = (float4)(0.0f);
    for (uint k = 0; k < params.sample_count; ++k) {
        const ClsSampleKey key = cls_sample_key(params.seed, pixel[i], params.sample_begin + k);
#if CLS_CAMERA_RAYS
        ClsVertex first;
        float3 V, L;
        if (!cls_camera_vertex(&params, &key, filter, nodes, tris, normals, triangles, triangle_material,
                               materials, emitters, triangle_emitter, &textures, texels, mask, &first, &V, &L))
            continue;  /* nothing seen: no radiance, no coverage */
#else
        /* a G-buffer first hit faces the camera: its emission is seen */
        float3 L = first_emission;
#endif
        L = cls_saturate(L + cls_path(&params, &key, first, V, materials, lights, emitters,
                                          triangle_emitter, nodes, tris, normals, triangles, triangle_material,
                                          &textures, texels, mask));
        cls_add_sample(&total, &total_c, &squares_total, &squares_c, L);
    }
    cls_accumulate(sum, sum_compensation, i, total, total_c);
    cls_accumulate(squares, squares_compensation, i, squares_total, squares_c);
}
