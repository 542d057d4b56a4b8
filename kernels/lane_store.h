/* Writing a group's CLS_LANES colours (lighting_lanes.h's lanes) to the image's float4 pixels.
 *
 * Lane by lane, each float4 is gathered from three vectors and stored alone: `perf annotate` of
 * the 16-lane fragment kernel with one light put about a tenth of its samples on those inserts
 * and scalar stores (docs/PERFORMANCE.md, "The colours stored as rows"). A group's pixels are
 * almost always consecutive (the covered pixels in image order, every one covered inside an
 * object), so the colours are interleaved in registers instead (r, g, b, 1 per pixel, four
 * pixels per float16 or two per float8) and stored as whole vectors where the group's pixel
 * indices run on by one, else pixel by pixel from the same rows. Only data moves: every pixel
 * gets exactly the bits it got before. The interleave is clang's __builtin_shufflevector, one
 * instruction sequence the compiler chooses (PoCL and the other LLVM-based OpenCL compilers);
 * other compilers keep the lane-by-lane store. */
#ifndef CLSHADE_LANE_STORE_H
#define CLSHADE_LANE_STORE_H

#include "lighting_lanes.h"

#if defined(__clang__) && defined(__has_builtin)
#if __has_builtin(__builtin_shufflevector)
#define CLS_LANE_STORE_ROWS 1
#endif
#endif

#ifdef CLS_LANE_STORE_ROWS
#if CLS_LANES == 16
/* Lanes 0-7 and 8-15 of a and b alternated: a0 b0 a1 b1 ... */
#define CLS_ZIP_LO(a, b) __builtin_shufflevector(a, b, 0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23)
#define CLS_ZIP_HI(a, b) \
    __builtin_shufflevector(a, b, 8, 24, 9, 25, 10, 26, 11, 27, 12, 28, 13, 29, 14, 30, 15, 31)
/* Pairs of a and b alternated: a0 a1 b0 b1 a2 a3 b2 b3 ... over the first or the second half. */
#define CLS_ZIP2_LO(a, b) __builtin_shufflevector(a, b, 0, 1, 16, 17, 2, 3, 18, 19, 4, 5, 20, 21, 6, 7, 22, 23)
#define CLS_ZIP2_HI(a, b) \
    __builtin_shufflevector(a, b, 8, 9, 24, 25, 10, 11, 26, 27, 12, 13, 28, 29, 14, 15, 30, 31)
#define CLS_LANE_INDEX (uint16)(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15)
#define cls_vstore_row vstore16
#else
#define CLS_ZIP_LO(a, b) __builtin_shufflevector(a, b, 0, 8, 1, 9, 2, 10, 3, 11)
#define CLS_ZIP_HI(a, b) __builtin_shufflevector(a, b, 4, 12, 5, 13, 6, 14, 7, 15)
#define CLS_ZIP2_LO(a, b) __builtin_shufflevector(a, b, 0, 1, 8, 9, 2, 3, 10, 11)
#define CLS_ZIP2_HI(a, b) __builtin_shufflevector(a, b, 4, 5, 12, 13, 6, 7, 14, 15)
#define CLS_LANE_INDEX (uint8)(0, 1, 2, 3, 4, 5, 6, 7)
#define cls_vstore_row vstore8
#endif
#endif

/* image[pixel[k]] = (r, g, b, 1) of lane k, for the group whose pixel indices are `pixel`. */
CLS_FORCE_INLINE void clsl_store_colours(cls_floatl r, cls_floatl g, cls_floatl b, global const uint* pixel,
                                         global float4* image)
{
#ifdef CLS_LANE_STORE_ROWS
    const cls_floatl one = (cls_floatl)(1.0f);
    const cls_floatl rg_lo = CLS_ZIP_LO(r, g), rg_hi = CLS_ZIP_HI(r, g);
    const cls_floatl b1_lo = CLS_ZIP_LO(b, one), b1_hi = CLS_ZIP_HI(b, one);
    /* Row q holds the float4s of lanes q L/4 .. q L/4 + L/4 - 1, in order. */
    const cls_floatl row0 = CLS_ZIP2_LO(rg_lo, b1_lo), row1 = CLS_ZIP2_HI(rg_lo, b1_lo);
    const cls_floatl row2 = CLS_ZIP2_LO(rg_hi, b1_hi), row3 = CLS_ZIP2_HI(rg_hi, b1_hi);
    const cls_uintl p = cls_vloadl(0, pixel);
    if (clsl_all(p == p.s0 + CLS_LANE_INDEX)) {
        global float* out = (global float*)(image + p.s0);
        cls_vstore_row(row0, 0, out);
        cls_vstore_row(row1, 1, out);
        cls_vstore_row(row2, 2, out);
        cls_vstore_row(row3, 3, out);
        return;
    }
    float rows[4 * CLS_LANES];
    cls_vstore_row(row0, 0, rows);
    cls_vstore_row(row1, 1, rows);
    cls_vstore_row(row2, 2, rows);
    cls_vstore_row(row3, 3, rows);
    for (int k = 0; k < CLS_LANES; ++k) image[pixel[k]] = vload4(k, rows);
#else
    float cr[CLS_LANES], cg[CLS_LANES], cb[CLS_LANES];
    cls_vstorel(r, 0, cr);
    cls_vstorel(g, 0, cg);
    cls_vstorel(b, 0, cb);
    for (int k = 0; k < CLS_LANES; ++k) image[pixel[k]] = (float4)(cr[k], cg[k], cb[k], 1.0f);
#endif
}

#endif /* CLSHADE_LANE_STORE_H */
