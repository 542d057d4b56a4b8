/* The bandwidth floor of the direct-lighting pass (clshade bench lighting): reads exactly
 * the G-buffer bytes the fragment kernel reads (pixel, position, shading and geometric normal,
 * material: 44 B per covered pixel) and writes one float4 per covered pixel where
 * the fragment kernel writes it (16 B), with next to no arithmetic. Every input feeds the
 * output, so the compiler cannot drop a load. */
kernel void copy_gbuffer(const uint count,
                         global const uint* restrict pixel,
                         global const float* restrict px, global const float* restrict py,
                         global const float* restrict pz,
                         global const float* restrict nx, global const float* restrict ny,
                         global const float* restrict nz,
                         global const float* restrict gx, global const float* restrict gy,
                         global const float* restrict gz,
                         global const uint* restrict material,
                         global float4* restrict image)
{
    const uint i = get_global_id(0);
    if (i >= count) return;
    image[pixel[i]] = (float4)(px[i] + nx[i] + gx[i], py[i] + ny[i] + gy[i], pz[i] + nz[i] + gz[i],
                               (float)material[i]);
}
