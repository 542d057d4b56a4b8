/* Direct lighting passes over the G-buffer (lighting.h does the shading):
 *   shade_fragments   per covered pixel, with the interpolated normal (fragment shading)
 *   shade_vertices    per vertex, front and (for double-sided scenes) back side
 *   interpolate_vertex_colours  per covered pixel, from the vertex colours (Gouraud) */
#include "lighting.h"

kernel void shade_fragments(const ClsShadeParams params,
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
                            global float4* restrict image)
{
    const uint i = get_global_id(0);
    if (i >= params.count) return;
    const float3 eye = (float3)(params.eye_x, params.eye_y, params.eye_z);
    const float3 colour = cls_shade_point((float3)(px[i], py[i], pz[i]), (float3)(nx[i], ny[i], nz[i]),
                                          (float3)(gx[i], gy[i], gz[i]), eye, &materials[material[i]],
                                          lights, &params);
    image[pixel[i]] = (float4)(colour, 1.0f);
}

/* colours[v] is the front side of vertex v; with CLS_HAS_DOUBLE_SIDED, colours[count + v]
 * is its back side (normal reversed), used where a double-sided triangle is seen from behind. */
kernel void shade_vertices(const ClsShadeParams params,
                           global const float* restrict positions, /* xyz per vertex */
                           global const float* restrict normals,   /* xyz per vertex */
                           global const uint* restrict vertex_material,
                           global const ClsMaterial* restrict materials,
                           global const ClsLight* restrict lights,
                           global float4* restrict colours)
{
    const uint v = get_global_id(0);
    if (v >= params.count) return;
    const float3 eye = (float3)(params.eye_x, params.eye_y, params.eye_z);
    const float3 P = vload3(v, positions), N = vload3(v, normals);
    global const ClsMaterial* m = &materials[vertex_material[v]];
    colours[v] = (float4)(cls_shade_point(P, N, (float3)(0.0f), eye, m, lights, &params), 1.0f);
#if CLS_HAS_DOUBLE_SIDED
    colours[params.count + v] = (float4)(cls_shade_point(P, -N, (float3)(0.0f), eye, m, lights, &params), 1.0f);
#endif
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
    const uint t = triangle[i];
    const uint3 v = vload3(t, triangles);
    uint side = 0;
#if CLS_HAS_DOUBLE_SIDED
    /* The G-buffer's geometric normal is the winding normal, reversed where the triangle is
     * seen from behind: comparing the two tells which side of the vertices to use. */
    const float3 p0 = vload3(v.x, positions);
    const float3 winding = cross(vload3(v.y, positions) - p0, vload3(v.z, positions) - p0);
    if (dot(winding, (float3)(gx[i], gy[i], gz[i])) < 0.0f) side = vertex_count;
#endif
    const float w1 = b1[i], w2 = b2[i], w0 = 1.0f - w1 - w2;
    const float4 c = w0 * colours[side + v.x] + w1 * colours[side + v.y] + w2 * colours[side + v.z];
    image[pixel[i]] = (float4)(c.xyz, 1.0f);
}
