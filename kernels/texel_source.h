/* Where the kernels read texels from (host/passes/texel_storage.hpp chooses): with
 * CLS_TEXELS_IN_IMAGE, a 1D image over the texel buffer (CL_RGBA, CL_FLOAT), read without a
 * sampler so that it goes through the device's texture cache and returns each float4 as
 * stored; otherwise the buffer itself. Texel i is the same four floats either way, so the
 * filtering in texture.h (done in the kernel, not by the sampler hardware, whose precision
 * is the driver's) gives the same colours to the bit. OpenCL C allows no image in a struct:
 * a CLS_TEXELS travels beside the ClsTextures (or ClsAlphaMask) that needs it. */
#ifndef CLSHADE_TEXEL_SOURCE_H
#define CLSHADE_TEXEL_SOURCE_H

#ifndef CLS_TEXELS_IN_IMAGE
#define CLS_TEXELS_IN_IMAGE 0
#endif

#if CLS_TEXELS_IN_IMAGE
#define CLS_TEXELS read_only image1d_buffer_t
#define cls_texel(texels, i) read_imagef((texels), (int)(i))
#else
#define CLS_TEXELS global const float4*
#define cls_texel(texels, i) ((texels)[(i)])
#endif

#endif /* CLSHADE_TEXEL_SOURCE_H */
