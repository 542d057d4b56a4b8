/* The bandwidth floor of candidate smaller G-buffers (issue 12, item 3; clshade bench
 * lighting's "G-buffer layouts" table): copy_gbuffer (copy_gbuffer.cl) with some fields
 * stored smaller, reading exactly the bytes a fragment kernel would read from that layout.
 * Built with each of these 0 or 1:
 *   CLS_DEPTH_POSITION   the position as view depth (4 B) instead of x, y, z (12 B); the pixel
 *                        ray it would be multiplied by comes from the camera, not memory
 *   CLS_PACKED_NORMALS   shading and geometric normal as octahedral 2 x 16 bit (4 B each
 *                        instead of 12)
 *   CLS_MATERIAL16       16-bit material ids (2 B instead of 4)
 * Every input feeds the output, so the compiler cannot drop a load; the decoding itself is
 * not done (what it costs is the shading kernel's, not the floor's). */
kernel void copy_gbuffer_packed(const uint count, global const uint* restrict pixel,
#if CLS_DEPTH_POSITION
                                global const float* restrict depth,
#else
                                global const float* restrict px, global const float* restrict py,
                                global const float* restrict pz,
#endif
#if CLS_PACKED_NORMALS
                                global const uint* restrict n_oct, global const uint* restrict g_oct,
#else
                                global const float* restrict nx, global const float* restrict ny,
                                global const float* restrict nz, global const float* restrict gx,
                                global const float* restrict gy, global const float* restrict gz,
#endif
#if CLS_MATERIAL16
                                global const ushort* restrict material,
#else
                                global const uint* restrict material,
#endif
                                global float4* restrict image) {
    const uint i = get_global_id(0);
    if (i >= count) return;
#if CLS_DEPTH_POSITION
    const float3 p = (float3)(depth[i]);
#else
    const float3 p = (float3)(px[i], py[i], pz[i]);
#endif
#if CLS_PACKED_NORMALS
    const uint n = n_oct[i] ^ g_oct[i];
    const float3 normals = (float3)((float)(n & 0xffffu), (float)(n >> 16), 0.0f);
#else
    const float3 normals = (float3)(nx[i] + gx[i], ny[i] + gy[i], nz[i] + gz[i]);
#endif
    image[pixel[i]] = (float4)(p + normals, (float)material[i]);
}
