/* Direct lighting passes over the G-buffer (lighting.h does the shading):
 *   shade_fragment_lanes  per group of covered pixels in vector lanes, with the interpolated
 *                     normal (fragment shading; lighting_lanes.h), cull_lights its light masks
 *   shade_vertices    per vertex, front and (for double-sided scenes) back side
 *   interpolate_vertex_colours  per covered pixel, from the vertex colours (Gouraud)
 *   interpolate_vertex_light  the same for textured scenes, from the vertices' light
 *                     (shade_vertices' split_light), with the material per pixel */
#include "bvh_traverse.h"
#include "lane_store.h"
#include "lighting.h"
#include "lighting_lanes.h"
#include "ray_offset.h"
#include "texture.h"

/* The G-buffer's triangle and barycentrics and the scene's textures, for textured materials,
 * with the vertex positions for their footprints, the vertex tangents for normal textures and
 * the vertex colours (bound unused without CLS_HAS_TEXTURES). */
#define CLS_TEXTURE_ARGS                                                                              \
    global const uint *restrict triangle, global const float *restrict b1, global const float *restrict b2, \
        global const uint *restrict triangles, global const float *restrict positions,                   \
        global const float *restrict texcoords,                                                          \
        global const ClsTexture *restrict texture_list, CLS_TEXELS texels,            \
        global const float4 *restrict tangents, global const float4 *restrict colours

#if CLS_HAS_TEXTURES
/* Where the footprint of G-buffer sample P (geometric normal G) comes from: it and the pixel rays. */
inline ClsFootprintSource cls_fragment_footprint(const ClsShadeParams* p, float3 P, float3 G)
{
    const ClsFootprintSource s = {P, G, (float3)(p->eye_x, p->eye_y, p->eye_z),
                                  (float3)(p->step_x_x, p->step_x_y, p->step_x_z),
                                  (float3)(p->step_y_x, p->step_y_y, p->step_y_z),
                                  (float3)(p->forward_x, p->forward_y, p->forward_z)};
    return s;
}
#endif

/* The scene's BVH, for shadow rays when CLS_SHADOWS is 1 (otherwise unused), and with
 * CLS_HAS_ALPHA_MASK the alpha test that lets them pass cut-out points (else 0), whose texels
 * travel beside (texel_source.h). */
typedef struct ClsOccluders {
    global const CLS_BVH_NODE* nodes;
    global const CLS_BVH_TRIANGLES* tris;
    const ClsAlphaMask* mask;
} ClsOccluders;

/* Declares `occluders`: the scene's BVH, with the alpha test of shadow rays where the scene has
 * one (through `textures`, a ClsTextures that must stay in scope; unused without the test).
 * For the kernels below, whose arguments are named nodes, tris, materials and
 * triangle_material. */
#if CLS_HAS_ALPHA_MASK
#define CLS_DECLARE_OCCLUDERS(textures)                                                  \
    const ClsAlphaMask occluder_mask = {materials, triangle_material, &(textures)};      \
    const ClsOccluders occluders = {nodes, tris, &occluder_mask}
#else
#define CLS_DECLARE_OCCLUDERS(textures) const ClsOccluders occluders = {nodes, tris, 0}
#endif

#if CLS_SHADOWS
/* The shadow ray from P towards `light` (unit direction L): offset to the light's side of the
 * surface (normal G), up to the light (or without end for a directional one). */
inline float3 cls_shadow_origin(global const ClsLight* light, float3 P, float3 G, float3 L, float* distance)
{
    const float3 origin = cls_offset_ray_origin(P, dot(L, G) >= 0.0f ? G : -G);
    *distance = INFINITY;
    if (light->type != CLS_LIGHT_DIRECTIONAL)
        *distance = length((float3)(light->px, light->py, light->pz) - origin);
    return origin;
}
#endif

/* Whether `light` (unit direction L from P) reaches P: always without CLS_SHADOWS; else no
 * occluder on the shadow ray (cls_shadow_origin). */
inline int cls_unoccluded(const ClsOccluders* occluders, CLS_TEXELS texels, global const ClsLight* light, float3 P,
                          float3 G, float3 L)
{
#if CLS_SHADOWS
    float distance;
    const float3 origin = cls_shadow_origin(light, P, G, L, &distance);
    return !cls_trace_any(occluders->nodes, occluders->tris, occluders->mask, texels, origin, L, distance);
#else
    (void)texels;
    return 1;
#endif
}

#if CLS_SHADOWS
/* What the shadow rays of a group of lanes (shade_fragment_lanes) start from: each lane's point,
 * and its geometric normal (or shading normal, where the geometric one is unusable) normalised
 * as cls_add_reflected normalises it, so that each lane's shadow ray is the one cls_add_reflected
 * would trace for its point, to the bit, and sees the same occluders. */
typedef struct ClsLaneShadows {
    const ClsOccluders* occluders;
    float3 P[CLS_LANES], G[CLS_LANES];
} ClsLaneShadows;

/* The lanes among `lanes` that `light` reaches unoccluded: per lane, cls_add_reflected's light
 * direction and shadow ray (and its test of whether the light reaches at all). */
cls_intl clsl_unoccluded(const ClsLaneShadows* shadows, CLS_TEXELS texels, global const ClsLight* light,
                         cls_intl lanes)
{
    int lane[CLS_LANES], visible[CLS_LANES];
    cls_vstorel(lanes, 0, lane);
    /* Each lane the light reaches gets cls_add_reflected's shadow ray; the rays are then traced
     * two at a time (cls_trace_two: interleaved, each its own answer). */
    float3 origin[CLS_LANES], dir[CLS_LANES];
    float distance[CLS_LANES];
    int traced[CLS_LANES];
    int count = 0;
    for (int k = 0; k < CLS_LANES; ++k) {
        float3 L, E;
        visible[k] = 0;
        if (!lane[k] || !cls_light_at(light, shadows->P[k], &L, &E)) continue;
        origin[count] = cls_shadow_origin(light, shadows->P[k], shadows->G[k], L, &distance[count]);
        dir[count] = L;
        traced[count++] = k;
    }
    const ClsOccluders* o = shadows->occluders;
    int i = 0;
    for (; i + 1 < count; i += 2) {
        float t, b1, b2;
        uint hit;
        const uint hits = cls_trace_two(o->nodes, o->tris, o->mask, texels, origin[i], dir[i], distance[i],
                                        origin[i + 1], dir[i + 1], distance[i + 1], 1, &t, &hit, &b1, &b2);
        visible[traced[i]] = (hits & 1u) ? 0 : -1;
        visible[traced[i + 1]] = (hits & 2u) ? 0 : -1;
    }
    if (i < count) {
        const int occluded = cls_trace_any(o->nodes, o->tris, o->mask, texels, origin[i], dir[i], distance[i]);
        visible[traced[i]] = occluded ? 0 : -1;
    }
    return cls_vloadl(0, visible);
}
#endif


/* Whether a surface with normal N faces a light in direction L, as cls_reflect_light tests it:
 * a light it faces away from (or NaN) adds nothing to a colour (never -0 or NaN), so it needs no
 * shadow ray, and leaving it out changes no bit. */
inline int cls_faces(float3 N, float3 L) { return dot(N, L) > 0.0f; }

/* Adds the light of every light reaching P (shading normal N_in, fallback G_in), seen from
 * `eye`, as material m reflects it, to *colour, light by light (each sum clamped to FLT_MAX);
 * with m2 given, also as m2 reflects it to *colour2, over the same shadow rays. Adds nothing
 * where there is no usable normal. */
inline void cls_add_reflected(float3 P, float3 N_in, float3 G_in, float3 eye, const ClsMaterial* m,
                              const ClsMaterial* m2, global const ClsLight* lights, const ClsShadeParams* params,
                              const ClsOccluders* occluders, CLS_TEXELS texels, float3* colour, float3* colour2)
{
    float3 N = (float3)(0.0f), V = (float3)(0.0f); /* V stays unused when there is no view direction */
    float length;
    if (!cls_normalize(N_in, &N, &length) && !cls_normalize(G_in, &N, &length)) return;
    const int has_view =
        cls_view_direction(P, eye, (float3)(params->to_viewer_x, params->to_viewer_y, params->to_viewer_z), &V);
    float3 G;
    if (!cls_normalize(G_in, &G, &length)) G = N;  /* vertices have no geometric normal */

    uint first = 0;
#if CLS_HAS_DIRECTIONAL
    for (uint i = 0; i < params->directional_count; ++i) {
        float3 L, E;
        if (cls_light_at(&lights[i], P, &L, &E) && cls_faces(N, L) &&
            cls_unoccluded(occluders, texels, &lights[i], P, G, L)) {
            *colour = cls_clamp_finite(*colour + cls_reflect_light(N, V, L, E, has_view, m));
            if (m2) *colour2 = cls_clamp_finite(*colour2 + cls_reflect_light(N, V, L, E, has_view, m2));
        }
    }
#endif
    first += params->directional_count;
#if CLS_HAS_POINT || CLS_HAS_SPOT
    const uint end = first + params->point_count + params->spot_count;
    for (uint i = first; i < end; ++i) {
        float3 L, E;
        if (cls_light_at(&lights[i], P, &L, &E) && cls_faces(N, L) &&
            cls_unoccluded(occluders, texels, &lights[i], P, G, L)) {
            *colour = cls_clamp_finite(*colour + cls_reflect_light(N, V, L, E, has_view, m));
            if (m2) *colour2 = cls_clamp_finite(*colour2 + cls_reflect_light(N, V, L, E, has_view, m2));
        }
    }
#endif
}

/* Emission and ambient light of material m: what a point gives without any light. */
inline float3 cls_unlit(const ClsMaterial* m, const ClsShadeParams* params)
{
    float3 colour = (float3)(0.0f);
#if CLS_HAS_EMISSION
    colour += (float3)(m->e_r, m->e_g, m->e_b);
#endif
#if CLS_HAS_AMBIENT
    colour = cls_clamp_finite(colour + (float3)(m->ka_r, m->ka_g, m->ka_b) *
                              (float3)(params->ambient_r, params->ambient_g, params->ambient_b));
#endif
    return colour;
}

/* Outgoing light at P with shading normal N (fallback G) seen from `eye`. */
inline float3 cls_shade_point(float3 P, float3 N_in, float3 G_in, float3 eye,
                              const ClsMaterial* m, global const ClsLight* lights,
                              const ClsShadeParams* params, const ClsOccluders* occluders,
                              CLS_TEXELS texels)
{
    float3 colour = cls_unlit(m, params);
    cls_add_reflected(P, N_in, G_in, eye, m, 0, lights, params, occluders, texels, &colour, 0);
    return colour;
}

/* Light culling (light_culling.h): the bounds cull_lights tests the lights by, one work-item per
 * light of `padded` (the light count rounded up to a multiple of CLS_MAX_LANES). */
kernel void light_bounds(const uint count, const uint padded, global const ClsLight* restrict lights,
                         global float* restrict bounds)
{
    const uint k = get_global_id(0);
    if (k < padded) cls_write_light_bounds(lights, count, padded, k, bounds);
}

/* For tile t, covered pixels CLS_CULL_TILE t onwards (up to `count`), the mask of the lights
 * that may reach the bounding box of their positions (range and spot cone), in mask_words words
 * of 32 bits, CLS_LANES lights at a time. shade_fragment_lanes then tests only those lights'
 * ranges against each group of lanes (CLS_CULL_TILE is a multiple of CLS_LANES). */
kernel void cull_lights(const ClsShadeParams params,
                        global const float* restrict px, global const float* restrict py,
                        global const float* restrict pz,
                        global const float* restrict bounds,
                        const uint padded,
                        const uint mask_words,
                        global uint* restrict light_masks)
{
    const uint tile = get_global_id(0);
    const uint first = tile * CLS_CULL_TILE;
    if (first >= params.count) return;
    const uint end = min(params.count - first, CLS_CULL_TILE) + first;
    /* The tile's box, CLS_LANES points at a time: past `end` they are the G-buffer's padding
     * (copies of its last point) or, for a shorter count, the points after it, which can only
     * widen the box (DeviceGBuffer). */
    cls_floatl lo_x = INFINITY, lo_y = INFINITY, lo_z = INFINITY;
    cls_floatl hi_x = -INFINITY, hi_y = -INFINITY, hi_z = -INFINITY;
    for (uint i = first; i < end; i += CLS_LANES) {
        const cls_floatl x = cls_vloadl(0, px + i), y = cls_vloadl(0, py + i), z = cls_vloadl(0, pz + i);
        lo_x = fmin(lo_x, x), lo_y = fmin(lo_y, y), lo_z = fmin(lo_z, z);
        hi_x = fmax(hi_x, x), hi_y = fmax(hi_y, y), hi_z = fmax(hi_z, z);
    }
    const ClsBox box = {(float3)(clsl_min_lane(lo_x), clsl_min_lane(lo_y), clsl_min_lane(lo_z)),
                        (float3)(clsl_max_lane(hi_x), clsl_max_lane(hi_y), clsl_max_lane(hi_z))};
    const uint count = params.directional_count + params.point_count + params.spot_count;
    global uint* mask = light_masks + tile * mask_words;
    if (!(box.lo.x <= box.hi.x && box.lo.y <= box.hi.y && box.lo.z <= box.hi.z)) {
        /* no point with a position: every light counts as reaching */
        for (uint w = 0; w < mask_words; ++w) mask[w] = count - 32u * w >= 32u ? 0xffffffffu : (1u << (count - 32u * w)) - 1u;
        return;
    }
    const float3 centre = 0.5f * (box.lo + box.hi);
    const float radius = 0.5f * length(box.hi - box.lo) * 1.0001f;
    for (uint w = 0; w < mask_words; ++w) {
        uint bits = 0u;
        for (uint j = 0; j < 32u && 32u * w + j < padded; j += CLS_LANES)
            bits |= clsl_lights_reaching_box(bounds, padded, 32u * w + j, box, centre, radius) << j;
        mask[w] = bits;
    }
}

/* The G-buffer channels (and materials) the fragment lanes read. */
typedef struct ClsFragmentInputs {
    global const float *px, *py, *pz, *nx, *ny, *nz, *gx, *gy, *gz;
    global const uint* material;
    global const ClsMaterial* materials;
    global const uint* triangle; /* with b1 and b2, for textured materials */
    global const float *b1, *b2;
} ClsFragmentInputs;

/* Group g of covered pixels (L g .. L g + L - 1 in L = CLS_LANES lanes) begun for
 * clsl_shade_groups, each lane as cls_shade_point begins its pixel: its material (textured as
 * cls_texture_material textures a point, its normal too) gathered into *m, and with CLS_SHADOWS
 * its shadow rays' origins in *shadows (ClsLaneShadows). */
CLS_FORCE_INLINE ClsGroupL cls_begin_fragment_group(uint g, const ClsFragmentInputs* in, const ClsShadeParams* params,
                                                    const ClsTextures* textures, CLS_TEXELS texels,
                                                    const ClsOccluders* occluders, ClsMaterialL* m,
                                                    struct ClsLaneShadows* shadows)
{
    global const ClsMaterial* lane_material[CLS_LANES];
    for (int k = 0; k < CLS_LANES; ++k) lane_material[k] = &in->materials[in->material[CLS_LANES * g + k]];
#if CLS_HAS_TEXTURES
    ClsMaterial lane[CLS_LANES];
    float lane_nx[CLS_LANES], lane_ny[CLS_LANES], lane_nz[CLS_LANES];
    for (int k = 0; k < CLS_LANES; ++k) {
        const uint j = CLS_LANES * g + k;
        lane[k] = *lane_material[k];
        const ClsFootprintSource fp = cls_fragment_footprint(params, (float3)(in->px[j], in->py[j], in->pz[j]),
                                                             (float3)(in->gx[j], in->gy[j], in->gz[j]));
        float3 n = (float3)(in->nx[j], in->ny[j], in->nz[j]);
        cls_texture_material(textures, texels, &lane[k], in->triangle[j], in->b1[j], in->b2[j], &fp, &n);
        lane_nx[k] = n.x, lane_ny[k] = n.y, lane_nz[k] = n.z;
    }
    *m = clsl_private_materials(lane);
    const ClsVecL N = clsl(cls_vloadl(0, lane_nx), cls_vloadl(0, lane_ny), cls_vloadl(0, lane_nz));
#else
    (void)textures;
    (void)texels;
    const cls_uintl ids = cls_vloadl(g, in->material);
    *m = clsl_all(ids == (cls_uintl)(ids.s0)) ? clsl_uniform_material(lane_material[0]) : clsl_materials(lane_material);
    const ClsVecL N = clsl(cls_vloadl(g, in->nx), cls_vloadl(g, in->ny), cls_vloadl(g, in->nz));
#endif
    const ClsVecL P = clsl(cls_vloadl(g, in->px), cls_vloadl(g, in->py), cls_vloadl(g, in->pz));
    const ClsVecL G = clsl(cls_vloadl(g, in->gx), cls_vloadl(g, in->gy), cls_vloadl(g, in->gz));
#if CLS_SHADOWS
    shadows->occluders = occluders;
    float n_x[CLS_LANES], n_y[CLS_LANES], n_z[CLS_LANES];
    cls_vstorel(N.x, 0, n_x);
    cls_vstorel(N.y, 0, n_y);
    cls_vstorel(N.z, 0, n_z);
    for (int k = 0; k < CLS_LANES; ++k) {
        const uint j = CLS_LANES * g + k;
        float length;
        shadows->P[k] = (float3)(in->px[j], in->py[j], in->pz[j]);
        /* cls_add_reflected's G: the geometric normal, else the shading one (a lane with
         * neither never reaches a light, so what stays here is never read). */
        if (!cls_normalize((float3)(in->gx[j], in->gy[j], in->gz[j]), &shadows->G[k], &length) &&
            !cls_normalize((float3)(n_x[k], n_y[k], n_z[k]), &shadows->G[k], &length))
            shadows->G[k] = (float3)(0.0f);
    }
#else
    (void)occluders;
    shadows = 0;
#endif
    return clsl_begin_group(P, N, G, (float3)(params->eye_x, params->eye_y, params->eye_z), m, params, shadows);
}

/* Fragment shading in vector lanes (lighting_lanes.h): work-item i shades groups 2 i and 2 i + 1
 * of CLS_LANES covered pixels side by side (with CLS_GROUP_PAIRS 0, group i alone), each lane as
 * cls_shade_point shades its pixel (with CLS_SHADOWS, the same shadow rays: ClsLaneShadows). In
 * the last groups, lanes at params.count and past it read the G-buffer's padding, copies of the
 * last covered pixel (DeviceGBuffer, CLS_GBUFFER_PADDING), and store that pixel's colour again:
 * the same bits, since every lane computes from its own inputs alone. */
kernel void shade_fragment_lanes(const ClsShadeParams params,
                                 global const uint* restrict pixel,
                                 global const float* restrict px, global const float* restrict py,
                                 global const float* restrict pz,
                                 global const float* restrict nx, global const float* restrict ny,
                                 global const float* restrict nz,
                                 global const float* restrict gx, global const float* restrict gy,
                                 global const float* restrict gz,
                                 global const uint* restrict material,
                                 global const ClsMaterial* restrict materials,
                                 global const ClsLight* restrict lights,
                                 global const CLS_BVH_NODE* restrict nodes,
                                 global const CLS_BVH_TRIANGLES* restrict tris,
                                 /* each scene triangle's material, for the alpha test of shadow rays */
                                 global const uint* restrict triangle_material,
                                 /* cull_lights' masks (unused without CLS_CULL_LIGHTS) */
                                 global const uint* restrict light_masks,
                                 const uint mask_words,
                                 CLS_TEXTURE_ARGS,
                                 global float4* restrict image)
{
    const uint first = (1u + CLS_GROUP_PAIRS) * get_global_id(0);
    if (CLS_LANES * first >= params.count) return;
    /* Both groups lie in this tile: CLS_CULL_TILE is a multiple of CLS_GBUFFER_PADDING. */
    global const uint* tile_mask = light_masks + (CLS_LANES * first / CLS_CULL_TILE) * mask_words;
    const ClsFragmentInputs in = {px, py, pz, nx, ny, nz, gx, gy, gz, material, materials, triangle, b1, b2};
    const ClsTextures textures = {triangles, positions, texcoords, texture_list, tangents, colours};
#if CLS_SHADOWS
    CLS_DECLARE_OCCLUDERS(textures);
    const ClsOccluders* lane_occluders = &occluders;
    ClsLaneShadows shadows[2];
    struct ClsLaneShadows *shadows_a = &shadows[0], *shadows_b = &shadows[1];
#else
    (void)nodes;
    (void)tris;
    (void)triangle_material;
    const ClsOccluders* lane_occluders = 0;
    struct ClsLaneShadows *shadows_a = 0, *shadows_b = 0;
#endif
    ClsMaterialL m_a;
    ClsGroupL a = cls_begin_fragment_group(first, &in, &params, &textures, texels, lane_occluders, &m_a, shadows_a);
#if CLS_GROUP_PAIRS
    ClsMaterialL m_b;
    ClsGroupL b =
        cls_begin_fragment_group(first + 1u, &in, &params, &textures, texels, lane_occluders, &m_b, shadows_b);
    clsl_shade_groups(&a, &b, lights, &params, tile_mask, texels);
    clsl_store_colours(b.colour.x, b.colour.y, b.colour.z, pixel + CLS_LANES * (first + 1u), image);
#else
    (void)shadows_b;
    clsl_shade_groups(&a, 0, lights, &params, tile_mask, texels);
#endif
    clsl_store_colours(a.colour.x, a.colour.y, a.colour.z, pixel + CLS_LANES * first, image);
}

/* Per vertex v and side (the front; with CLS_HAS_DOUBLE_SIDED also the back, the normal
 * reversed, used where a double-sided triangle is seen from behind): with split_light 0 its
 * colour, out[side * count + v]; with split_light 1 (textured scenes: interpolate_vertex_light)
 * the light its material reflects with unit coefficients, diffuse (kd 1, ks 0) in
 * out[side * count + v] and specular (kd 0, ks 1, the material's exponent) in
 * out[(sides + side) * count + v], sides being 2 with CLS_HAS_DOUBLE_SIDED, else 1. */
kernel void shade_vertices(const ClsShadeParams params,
                           global const float* restrict positions, /* xyz per vertex */
                           global const float* restrict normals,   /* xyz per vertex */
                           global const uint* restrict vertex_material,
                           global const ClsMaterial* restrict materials,
                           global const ClsLight* restrict lights,
                           global const CLS_BVH_NODE* restrict nodes,
                           global const CLS_BVH_TRIANGLES* restrict tris,
                           /* for the alpha test of shadow rays: each scene triangle's material
                            * and vertices, the texture coordinates, the textures and the
                            * vertex colours */
                           global const uint* restrict triangle_material, global const uint* restrict triangles,
                           global const float* restrict texcoords, global const ClsTexture* restrict texture_list,
                           CLS_TEXELS texels, global const float4* restrict colours,
                           const uint split_light,
                           global float4* restrict out)
{
    const uint v = get_global_id(0);
    if (v >= params.count) return;
#if CLS_HAS_ALPHA_MASK
    const ClsTextures textures = {triangles, 0, texcoords, texture_list, 0, colours};
#endif
    CLS_DECLARE_OCCLUDERS(textures);
    const float3 eye = (float3)(params.eye_x, params.eye_y, params.eye_z);
    const float3 P = vload3(v, positions), N = vload3(v, normals);
    const ClsMaterial m = materials[vertex_material[v]];
    ClsMaterial diffuse = m;
    diffuse.kd_r = diffuse.kd_g = diffuse.kd_b = 1.0f;
    diffuse.ks_r = diffuse.ks_g = diffuse.ks_b = 0.0f;
    ClsMaterial specular = diffuse;
    specular.kd_r = specular.kd_g = specular.kd_b = 0.0f;
    specular.ks_r = specular.ks_g = specular.ks_b = 1.0f;
#if CLS_HAS_DOUBLE_SIDED
    const uint sides = 2u;
#else
    const uint sides = 1u;
#endif
    for (uint side = 0; side < sides; ++side) {
        const float3 n = side ? -N : N;
        if (!split_light) {
            out[side * params.count + v] =
                (float4)(cls_shade_point(P, n, (float3)(0.0f), eye, &m, lights, &params, &occluders, texels), 1.0f);
            continue;
        }
        float3 d = (float3)(0.0f), sp = (float3)(0.0f);
        cls_add_reflected(P, n, (float3)(0.0f), eye, &diffuse, &specular, lights, &params, &occluders, texels, &d,
                          &sp);
        out[side * params.count + v] = (float4)(d, 1.0f);
        out[(sides + side) * params.count + v] = (float4)(sp, 1.0f);
    }
}

/* Where pixel i's triangle (vertices v) takes its vertex values: 0, the front sides, or with
 * CLS_HAS_DOUBLE_SIDED vertex_count, the back sides, where the triangle is seen from behind.
 * The G-buffer's geometric normal (gx, gy, gz) is the winding normal, reversed where the
 * triangle is seen from behind: comparing the two tells which. */
inline uint cls_vertex_side(uint3 v, global const float* positions, float gx, float gy, float gz, uint vertex_count)
{
#if CLS_HAS_DOUBLE_SIDED
    const float3 p0 = vload3(v.x, positions);
    const float3 winding = cross(vload3(v.y, positions) - p0, vload3(v.z, positions) - p0);
    if (dot(winding, (float3)(gx, gy, gz)) < 0.0f) return vertex_count;
#else
    (void)v, (void)positions, (void)gx, (void)gy, (void)gz, (void)vertex_count;
#endif
    return 0u;
}

/* values[first + v.x], [.. v.y], [.. v.z] interpolated at barycentrics (b1, b2). The
 * rasterizer's barycentrics can lie a little outside [0, 1] (a pixel centre inside the snapped
 * triangle, a hair outside the exact one; or b1 + b2 a rounding over 1): each weight is
 * clamped at 0, so that no colour comes out negative. */
inline float4 cls_interpolate_vertices(global const float4* values, uint first, uint3 v, float b1, float b2)
{
    const float w1 = fmax(b1, 0.0f), w2 = fmax(b2, 0.0f), w0 = fmax(1.0f - b1 - b2, 0.0f);
    return w0 * values[first + v.x] + w1 * values[first + v.y] + w2 * values[first + v.z];
}

kernel void interpolate_vertex_colours(const uint count,
                                       const uint vertex_count,
                                       global const uint* restrict pixel,
                                       global const uint* restrict triangle,
                                       global const float* restrict b1, global const float* restrict b2,
                                       global const float* restrict gx, global const float* restrict gy,
                                       global const float* restrict gz,
                                       global const uint* restrict triangles,  /* 3 vertex ids each */
                                       global const float* restrict positions,
                                       global const float4* restrict colours,
                                       global float4* restrict image)
{
    const uint i = get_global_id(0);
    if (i >= count) return;
    const uint3 v = vload3(triangle[i], triangles);
    const uint side = cls_vertex_side(v, positions, gx[i], gy[i], gz[i], vertex_count);
    const float4 c = cls_interpolate_vertices(colours, side, v, b1[i], b2[i]);
    image[pixel[i]] = (float4)(fmin(c.xyz, (float3)(FLT_MAX)), 1.0f);  /* 3 colours of FLT_MAX may sum past it */
}

#if CLS_HAS_TEXTURES
/* Vertex shading of a textured scene: Gouraud's lighting per vertex, the material per pixel.
 * shade_vertices (split_light 1) gave each vertex the diffuse and specular light its material
 * reflects with unit coefficients; this interpolates both per pixel and weights them by the
 * pixel's textured material: e + ka ambient + kd diffuse + ks specular. The reflection is
 * linear in kd and ks, so an untextured material gets the colour split_light 0 gives (to
 * rounding); what stays per vertex is the lobe's exponent (the roughness factor, not its
 * texture) and the normal (no normal texture). */
kernel void interpolate_vertex_light(const ClsShadeParams params,
                                     const uint vertex_count,
                                     global const uint* restrict pixel,
                                     global const float* restrict px, global const float* restrict py,
                                     global const float* restrict pz,
                                     global const float* restrict gx, global const float* restrict gy,
                                     global const float* restrict gz,
                                     global const uint* restrict material,
                                     global const ClsMaterial* restrict materials,
                                     CLS_TEXTURE_ARGS,
                                     global const float4* restrict light,
                                     global float4* restrict image)
{
    const uint i = get_global_id(0);
    if (i >= params.count) return;
    const uint3 v = vload3(triangle[i], triangles);
    const uint side = cls_vertex_side(v, positions, gx[i], gy[i], gz[i], vertex_count);
#if CLS_HAS_DOUBLE_SIDED
    const uint specular_first = 2u * vertex_count;
#else
    const uint specular_first = vertex_count;
#endif
    const float3 G = (float3)(gx[i], gy[i], gz[i]);
    const ClsFootprintSource fp = cls_fragment_footprint(&params, (float3)(px[i], py[i], pz[i]), G);
    const ClsTextures textures = {triangles, positions, texcoords, texture_list, tangents, colours};
    ClsMaterial m = materials[material[i]];
    cls_texture_material(&textures, texels, &m, triangle[i], b1[i], b2[i], &fp, 0);
    /* (Each interpolated value clamped: 3 values of FLT_MAX may sum past it.) */
    const float3 d = cls_clamp_finite(cls_interpolate_vertices(light, side, v, b1[i], b2[i]).xyz);
    float3 colour = cls_unlit(&m, &params);
    colour = cls_clamp_finite(colour + cls_clamp_finite((float3)(m.kd_r, m.kd_g, m.kd_b) * d));
#if CLS_HAS_SPECULAR && CLS_MODEL != CLS_MODEL_LAMBERT
    const float3 sp = cls_clamp_finite(cls_interpolate_vertices(light, specular_first + side, v, b1[i], b2[i]).xyz);
    colour = cls_clamp_finite(colour + cls_clamp_finite((float3)(m.ks_r, m.ks_g, m.ks_b) * sp));
#else
    (void)specular_first;
#endif
    image[pixel[i]] = (float4)(colour, 1.0f);
}
#endif
