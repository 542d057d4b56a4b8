/* Plain-C structs shared by the host (C++) and the kernels (OpenCL C).
 *
 * Layout rule, checked on both sides: every struct is a sequence of 4-byte scalars
 * (cls_u32 / cls_f32) with no padding, listed in CLS_SHARED_FIELDS below. The host checks
 * each offset with static_assert (host/cl/shared_layout.hpp) and tests/shared_layout_test
 * checks that every OpenCL device computes the same sizes and offsets. No vector types
 * (float3 is 16 bytes in OpenCL C and 12 on the host) and no bool.
 */
#ifndef CLSHADE_SHARED_H
#define CLSHADE_SHARED_H

#ifdef __OPENCL_VERSION__
typedef uint cls_u32;
typedef float cls_f32;
#else
#include <stdint.h>
typedef uint32_t cls_u32;
typedef float cls_f32;
#endif

/* ---- gbuffer_view.cl --------------------------------------------------------------- */
#define CLS_VIEW_NORMAL 0u /* shading normal n mapped to colour 0.5 n + 0.5 */
#define CLS_VIEW_DEPTH 1u  /* depth mapped to grey: near white, far black */

typedef struct ClsViewParams {
    cls_u32 count;      /* covered pixels in the G-buffer */
    cls_u32 mode;       /* CLS_VIEW_* */
    cls_f32 depth_near; /* depth shown white */
    cls_f32 depth_far;  /* depth shown black */
} ClsViewParams;

/* Every shared struct and its fields, in declaration order: X(struct, field). */
#define CLS_SHARED_FIELDS(X)           \
    X(ClsViewParams, count, 0)         \
    X(ClsViewParams, mode, 1)          \
    X(ClsViewParams, depth_near, 2)    \
    X(ClsViewParams, depth_far, 3)

/* Every shared struct with its number of fields: S(struct, fields). */
#define CLS_SHARED_STRUCTS(S) S(ClsViewParams, 4)

#endif /* CLSHADE_SHARED_H */
