/* Plain-C structs shared by the host (C++) and the kernels (OpenCL C).
 *
 * Layout rule, checked on both sides: every struct is a sequence of 4-byte scalars
 * (cls_u32 / cls_f32, or fixed arrays of them) with no padding, listed in CLS_SHARED_FIELDS below. The host checks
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

/* ---- direct_lighting.cl ------------------------------------------------------------ */
/* Compile-time choices (-D, from host/passes/lighting_settings.cpp):
 *   CLS_MODEL          CLS_MODEL_LAMBERT | CLS_MODEL_PHONG | CLS_MODEL_BLINN_PHONG
 *   CLS_PHYSICAL       0: the source text's formulas; 1: normalised BRDFs x cos (docs/LIGHTING.md)
 *   CLS_POW_FORM       CLS_POW_EXP_LOG1P | CLS_POW_POWR | CLS_POW_POW | CLS_POW_EXP2_LOG2 |
 *                      CLS_POW_POLYNOMIAL
 *   CLS_HAS_DIRECTIONAL, CLS_HAS_POINT, CLS_HAS_SPOT, CLS_HAS_SPECULAR, CLS_HAS_AMBIENT,
 *   CLS_HAS_EMISSION, CLS_HAS_TEXTURES, CLS_HAS_ALPHA_MASK, CLS_HAS_DOUBLE_SIDED
 *                      0 or 1: what the scene needs; 0 compiles it out */
#define CLS_MODEL_LAMBERT 0
#define CLS_MODEL_PHONG 1
#define CLS_MODEL_BLINN_PHONG 2
#define CLS_POW_POWR 0
#define CLS_POW_POW 1
#define CLS_POW_EXP2_LOG2 2
#define CLS_POW_EXP_LOG1P 3
#define CLS_POW_POLYNOMIAL 4 /* exp(n log1p(-d)) by kernels/lobe_polynomial.h */

/* The widest group of consecutive covered pixels the fragment kernel shades in vector lanes
 * (CLS_LANES, 8 or 16); a work-item shades two groups. The G-buffer's channels are uploaded
 * padded to a multiple of two such groups, CLS_GBUFFER_PADDING, the last covered pixel repeated,
 * so that the last work-item reads whole vectors too: its lanes past the end shade that pixel
 * again, from the same inputs to the same bits, and store it again. */
#define CLS_MAX_LANES 16u
#define CLS_GBUFFER_PADDING (2u * CLS_MAX_LANES)

/* Light culling (kernels/light_culling.h): the direct pass's cull_lights kernel keeps one mask
 * per tile of this many consecutive covered pixels (a multiple of CLS_GBUFFER_PADDING, so a
 * work-item's groups of lanes never straddle two tiles), one bit per light, in words of 32 bits. */
#define CLS_CULL_TILE 256u
/* The fields of cull_lights' per-light bounds (kernels/light_culling.h, CLS_BOUND_*), each an
 * array of the light count rounded up to a multiple of CLS_MAX_LANES. */
#define CLS_LIGHT_BOUND_FIELDS 10u

/* Point and spot lights closer than this count as this far (docs/LIGHTING.md, guards). */
#define CLS_MIN_LIGHT_DISTANCE 1e-10f

typedef struct ClsLight {
    cls_f32 r, g, b;     /* colour x intensity: candela (point, spot) or lux (directional) */
    cls_f32 px, py, pz;  /* world position (point, spot) */
    cls_f32 dx, dy, dz;  /* unit direction the light travels (directional, spot) */
    cls_f32 range;       /* 0: unlimited */
    cls_f32 spot_scale;  /* 1 / max(cos(inner) - cos(outer), 1e-3), glTF's lightAngleScale */
    cls_f32 spot_offset; /* -cos(outer) * spot_scale, glTF's lightAngleOffset */
    cls_u32 type;        /* CLS_LIGHT_* (lights are sorted: directional, point, spot) */
} ClsLight;
#define CLS_LIGHT_DIRECTIONAL 0u
#define CLS_LIGHT_POINT 1u
#define CLS_LIGHT_SPOT 2u

typedef struct ClsMaterial {
    cls_f32 ka_r, ka_g, ka_b;
    cls_f32 kd_r, kd_g, kd_b;
    cls_f32 ks_r, ks_g, ks_b;
    cls_f32 ns;
    cls_f32 e_r, e_g, e_b; /* emitted radiance */
    /* CLS_HAS_TEXTURES: the ClsTexture (a material's use of a texture) whose texel t multiplies the base colour
     * (CLS_NO_TEXTURE: none): kd t, ka t and ks + ksb (t - 1) (host/scene/scene.hpp). */
    cls_u32 base_texture;
    cls_f32 ksb_r, ksb_g, ksb_b;
    cls_u32 emissive_texture;  /* its texel multiplies the emission (e_r, e_g, e_b) */
    cls_u32 occlusion_texture; /* its red channel ao: ka (1 + occlusion_strength (ao - 1)) */
    cls_f32 occlusion_strength;
    /* metallic_roughness_texture (texel t): metal = metallic t.z, rough = roughness t.y,
     * base = (base_r, base_g, base_b) times the base colour texel; then kd = ka = base
     * (1 - metal), ks = f0 (1 - metal) + base metal, ns = CLS_ROUGHNESS_TO_NS(rough). */
    cls_u32 metallic_roughness_texture;
    cls_f32 base_r, base_g, base_b;
    cls_f32 metallic, roughness;
    cls_f32 f0_r, f0_g, f0_b;
    /* normal_texture (texel t) tilts the shading normal N to the unit vector along
     * T x + B y + N z, (x, y, z) = ((2 t.x - 1) s, (2 t.y - 1) s, 2 t.z - 1), s = normal_scale,
     * with the interpolated vertex tangent T made perpendicular to N and B = w cross(N, T)
     * (host/scene/scene.hpp, Scene::tangents; kernels/texture.h, cls_normal_mapped). */
    cls_u32 normal_texture;
    cls_f32 normal_scale;
    /* CLS_HAS_ALPHA_MASK: a point is cut out (rays pass it) where base_alpha times the
     * base_texture texel's alpha (finest level, magnification filter) is below alpha_cutoff;
     * alpha_cutoff < 0: no test (host/scene/alpha_mask.hpp; kernels/alpha_mask.h). */
    cls_f32 alpha_cutoff, base_alpha;
    /* 1: the interpolated vertex colour c (COLOR_0) multiplies the base colour after the
     * base_texture texel t, as t c would (its alpha too, in the alpha test); 0: none
     * (host/scene/scene.hpp, Material::vertex_coloured; kernels/texture.h). */
    cls_u32 vertex_coloured;
    /* specular_glossiness_texture (texel t; KHR_materials_pbrSpecularGlossiness): spec = f0
     * t.xyz, rough = 1 - (1 - roughness) t.w, base as above; then kd = ka = base (1 - the
     * largest channel of spec), ks = spec, ns = CLS_ROUGHNESS_TO_NS(rough). Never with a
     * metallic_roughness_texture. */
    cls_u32 specular_glossiness_texture;
    /* KHR_materials_specular's specular_texture (texel s) and specular_colour_texture (texel c):
     * the point's f0 = min(f0c c.xyz, 1) specular_factor s.w (1 for a texture it lacks), which
     * takes the place of (f0_r, f0_g, f0_b) in the metallic-roughness rule; without that rule,
     * ks + (f0 - (f0_r, f0_g, f0_b)) (1 - metallic). */
    cls_u32 specular_texture, specular_colour_texture;
    cls_f32 f0c_r, f0c_g, f0c_b;
    cls_f32 specular_factor;
    /* 1: KHR_materials_unlit (host/scene/scene.hpp, Material::unlit): ka = kd = ks = 0 and the
     * emission (e_r, e_g, e_b) is the base colour factor, which the base_texture texel and the
     * vertex colour multiply at each point as they multiply a lit material's base colour. */
    cls_u32 unlit;
} ClsMaterial;

/* The specular exponent glTF roughness r in [0, 1] maps to (host/scene/materials.cpp):
 * with a = r^2, max(2 / a^2 - 2, CLS_MIN_DERIVED_NS), and CLS_MAX_DERIVED_NS where a^2 is at
 * most 2 / (CLS_MAX_DERIVED_NS + 2). */
#define CLS_MIN_DERIVED_NS 1.0f
#define CLS_MAX_DERIVED_NS 1e6f

typedef struct ClsShadeParams {
    cls_u32 count;             /* work-items: covered pixels or vertices */
    cls_u32 directional_count; /* lights[0 .. directional_count) */
    cls_u32 point_count;       /* then the point lights */
    cls_u32 spot_count;        /* then the spot lights */
    cls_f32 eye_x, eye_y, eye_z;
    cls_f32 ambient_r, ambient_g, ambient_b;
    cls_f32 to_viewer_x, to_viewer_y, to_viewer_z; /* CLS_ORTHOGRAPHIC: -(the view axis), unit */
    /* The G-buffer's pixel rays (host/raster/gbuffer.hpp, PixelRays): one pixel's step right
     * and down in the image plane of unit depth, and the viewing axis. A texture's footprint
     * (kernels/texture.h) is where the next pixel's ray meets the surface's plane; all 0 in
     * a G-buffer without pixel rays: no footprint, the finest level. */
    cls_f32 step_x_x, step_x_y, step_x_z;
    cls_f32 step_y_x, step_y_y, step_y_z;
    cls_f32 forward_x, forward_y, forward_z;
} ClsShadeParams;

/* ---- textures (host/scene/texture.hpp; kernels/texture.h samples them) ------------- */
#define CLS_WRAP_REPEAT 0u
#define CLS_WRAP_CLAMP_TO_EDGE 1u
#define CLS_WRAP_MIRRORED_REPEAT 2u
#define CLS_FILTER_NEAREST 0u
#define CLS_FILTER_LINEAR 1u
/* Between mip levels (glTF minFilter's mip-map part): the finest level only, the nearest
 * level, or the blend of the two nearest (host/scene/texture.hpp, sample_texture_lod). */
#define CLS_MIP_NONE 0u
#define CLS_MIP_NEAREST 1u
#define CLS_MIP_LINEAR 2u
#define CLS_NO_TEXTURE 0xffffffffu

/* A material's use of a texture: the texture's place in the texel buffer (linear RGBA, one
 * float4 per texel, row by row from the image's top) and its sampler, the texture coordinate
 * set it samples through and that set's KHR_texture_transform (host/scene/scene.hpp's
 * TextureTransform: u' = offset + R (scale uv)). One per material and texture it uses, so
 * several may share texels. */
typedef struct ClsTexture {
    cls_u32 width, height;
    cls_u32 wrap_s, wrap_t; /* CLS_WRAP_* */
    cls_u32 filter;         /* CLS_FILTER_*: magnification, and the texture without a footprint */
    cls_u32 first;          /* its first texel in the buffer; levels 1, 2, ... follow level 0 */
    cls_u32 texcoord_first; /* its set's first vertex in the texture coordinate buffer */
    cls_u32 transformed;    /* 0: the coordinates as they are (the rest unused) */
    cls_f32 offset_u, offset_v;
    cls_f32 cos_rotation, sin_rotation;
    cls_f32 scale_u, scale_v;
    /* Minification (a footprint's level of detail > 0): the filter within a level
     * (CLS_FILTER_*) and between levels (CLS_MIP_*); level k is max(1, width >> k) by
     * max(1, height >> k), levels of them (1: level 0 only). */
    cls_u32 min_filter, mip_filter, levels;
} ClsTexture;

/* ---- BVH (host/bvh builds it, kernels/bvh_traverse.h walks it) ----------------------- */
/* Depth-first layout: an inner node's left child is the next node, its right child is at
 * `first`; a leaf holds triangles[first .. first + count). */
typedef struct ClsBvhNode {
    cls_f32 min_x, min_y, min_z;
    cls_f32 max_x, max_y, max_z;
    cls_u32 first; /* leaf: first triangle; inner node: index of the right child */
    cls_u32 count; /* leaf: number of triangles (> 0); inner node: 0 */
} ClsBvhNode;

/* A node of the 8-wide BVH (host/bvh/wide_bvh.hpp), collapsed from the binary one: the boxes
 * of its up to 8 children in structure-of-arrays order, so that one vector operation per
 * plane tests them all (kernels/bvh_traverse_wide.h). The root is node 0. */
#define CLS_WIDE_ARITY 8
#define CLS_WIDE_EMPTY 0xffffffffu
typedef struct ClsWideNode {
    cls_f32 lo_x[8], lo_y[8], lo_z[8]; /* child boxes; an empty slot has lo = +inf, hi = -inf */
    cls_f32 hi_x[8], hi_y[8], hi_z[8];
    cls_u32 first[8]; /* inner child: its node; leaf child: its first slot in the triangle
                         blocks (a multiple of CLS_LEAF_LANES); empty: CLS_WIDE_EMPTY */
    cls_u32 count[8]; /* leaf child: its triangles (> 0); inner child and empty slot: 0 */
} ClsWideNode;

/* The wide BVH's leaf triangles, CLS_LEAF_LANES to a block in structure-of-arrays order, so
 * that one vector operation per step of the watertight test handles a whole block
 * (kernels/bvh_traverse_wide.h). Every leaf starts a block; the lanes past its end are
 * padding (vertices 0, id CLS_WIDE_EMPTY) and never tested. Slot s is lane s % 4 of block
 * s / 4. */
#define CLS_LEAF_LANES 4
typedef struct ClsTriangleBlock {
    cls_f32 v0_x[4], v0_y[4], v0_z[4];
    cls_f32 v1_x[4], v1_y[4], v1_z[4];
    cls_f32 v2_x[4], v2_y[4], v2_z[4];
    cls_u32 id[4]; /* the lane's index into Scene::triangles */
} ClsTriangleBlock;

/* Rays a work-item of the packet kernels takes (kernels/bvh_traverse_packet.h,
 * host/bvh/ray_tracer.cpp): one per lane of a float8 over the wide node's children. */
#define CLS_PACKET_RAYS 8

/* A triangle in BVH order, with its index into Scene::triangles. */
typedef struct ClsTriangle {
    cls_f32 v0_x, v0_y, v0_z;
    cls_f32 v1_x, v1_y, v1_z;
    cls_f32 v2_x, v2_y, v2_z;
    cls_u32 id;
} ClsTriangle;

/* ---- path_trace.cl ------------------------------------------------------------------ */
/* An emissive triangle, sampled as an area light in proportion to its power. */
typedef struct ClsEmitter {
    cls_f32 v0_x, v0_y, v0_z;
    cls_f32 e1_x, e1_y, e1_z; /* v1 - v0 */
    cls_f32 e2_x, e2_y, e2_z; /* v2 - v0 */
    cls_f32 le_r, le_g, le_b; /* emitted radiance */
    cls_f32 area;
    cls_f32 pick;             /* probability of choosing this emitter */
    cls_f32 cdf;              /* sum of `pick` over this and the emitters before it */
    cls_u32 two_sided;        /* emits from the back too (double-sided material) */
    cls_u32 triangle;         /* the scene's triangle, for an emissive texture (CLS_HAS_TEXTURES) */
    cls_u32 material;         /* its material */
} ClsEmitter;
#define CLS_NO_EMITTER 0xffffffffu

/* The per-pixel sums hold sample values times CLS_SUM_SCALE = 2^-25, so that the largest
 * frame (CLS_MAX_SAMPLES samples per pixel, each at most FLT_MAX) cannot overflow a float
 * sum, Kahan's rounding included. A power of two scales exactly: the mean is the same to the
 * bit for every value above 2^-101 (4e-31) radiance, below which it degrades gradually
 * through the subnormals (docs/RELIABILITY.md). */
#define CLS_SUM_SCALE 2.98023223876953125e-8f /* 2^-25 */
#define CLS_MAX_SAMPLES 16777216u              /* 2^24 samples per pixel */

typedef struct ClsTraceParams {
    cls_u32 count;        /* covered pixels */
    cls_u32 seed;
    cls_u32 sample_begin; /* first sample index of this pass */
    cls_u32 sample_count; /* samples per pixel in this pass */
    cls_u32 max_bounces;  /* 0: emission only; 1: direct light; n: paths of n segments */
    cls_u32 rr_depth;     /* Russian roulette from this bounce on */
    cls_u32 directional_count, point_count, spot_count;
    cls_u32 emitter_count;
    cls_f32 env_r, env_g, env_b; /* uniform environment radiance */
    cls_f32 eye_x, eye_y, eye_z; /* the camera, which sees the G-buffer's first hits */
    /* Camera rays (CLS_CAMERA_RAYS=1, antialiasing): with v = corner + sx step_x + sy step_y
     * for image point (sx, sy), in pixels from the top-left corner, the ray is eye + t v, v of
     * unit depth along the viewing axis; with CLS_ORTHOGRAPHIC=1 it is eye + v + t forward,
     * v in the image plane (host/raster/gbuffer.hpp, PixelRays). */
    cls_u32 width;        /* image width: pixel p is at (p % width, p / width) */
    cls_u32 filter_knots; /* entries of the pixel filter's inverse CDF */
    cls_f32 corner_x, corner_y, corner_z;
    cls_f32 step_x_x, step_x_y, step_x_z;
    cls_f32 step_y_x, step_y_y, step_y_z;
    cls_f32 znear, zfar;  /* zfar 0: none */
    cls_f32 forward_x, forward_y, forward_z; /* the viewing axis, unit */
} ClsTraceParams;

/* Every shared struct and its fields, in declaration order: X(struct, field). */
#define CLS_SHARED_FIELDS(X)           \
    X(ClsViewParams, count, 0)         \
    X(ClsViewParams, mode, 1)          \
    X(ClsViewParams, depth_near, 2)    \
    X(ClsViewParams, depth_far, 3)     \
    X(ClsLight, r, 0)                  \
    X(ClsLight, g, 1)                  \
    X(ClsLight, b, 2)                  \
    X(ClsLight, px, 3)                 \
    X(ClsLight, py, 4)                 \
    X(ClsLight, pz, 5)                 \
    X(ClsLight, dx, 6)                 \
    X(ClsLight, dy, 7)                 \
    X(ClsLight, dz, 8)                 \
    X(ClsLight, range, 9)              \
    X(ClsLight, spot_scale, 10)        \
    X(ClsLight, spot_offset, 11)       \
    X(ClsLight, type, 12)              \
    X(ClsMaterial, ka_r, 0)            \
    X(ClsMaterial, ka_g, 1)            \
    X(ClsMaterial, ka_b, 2)            \
    X(ClsMaterial, kd_r, 3)            \
    X(ClsMaterial, kd_g, 4)            \
    X(ClsMaterial, kd_b, 5)            \
    X(ClsMaterial, ks_r, 6)            \
    X(ClsMaterial, ks_g, 7)            \
    X(ClsMaterial, ks_b, 8)            \
    X(ClsMaterial, ns, 9)              \
    X(ClsMaterial, e_r, 10)            \
    X(ClsMaterial, e_g, 11)            \
    X(ClsMaterial, e_b, 12)            \
    X(ClsMaterial, base_texture, 13)   \
    X(ClsMaterial, ksb_r, 14)          \
    X(ClsMaterial, ksb_g, 15)          \
    X(ClsMaterial, ksb_b, 16)          \
    X(ClsMaterial, emissive_texture, 17) \
    X(ClsMaterial, occlusion_texture, 18) \
    X(ClsMaterial, occlusion_strength, 19) \
    X(ClsMaterial, metallic_roughness_texture, 20) \
    X(ClsMaterial, base_r, 21)         \
    X(ClsMaterial, base_g, 22)         \
    X(ClsMaterial, base_b, 23)         \
    X(ClsMaterial, metallic, 24)       \
    X(ClsMaterial, roughness, 25)      \
    X(ClsMaterial, f0_r, 26)           \
    X(ClsMaterial, f0_g, 27)           \
    X(ClsMaterial, f0_b, 28)           \
    X(ClsMaterial, normal_texture, 29) \
    X(ClsMaterial, normal_scale, 30)   \
    X(ClsMaterial, alpha_cutoff, 31)   \
    X(ClsMaterial, base_alpha, 32)     \
    X(ClsMaterial, vertex_coloured, 33) \
    X(ClsMaterial, specular_glossiness_texture, 34) \
    X(ClsMaterial, specular_texture, 35) \
    X(ClsMaterial, specular_colour_texture, 36) \
    X(ClsMaterial, f0c_r, 37) \
    X(ClsMaterial, f0c_g, 38) \
    X(ClsMaterial, f0c_b, 39) \
    X(ClsMaterial, specular_factor, 40) \
    X(ClsMaterial, unlit, 41) \
    X(ClsTexture, width, 0)            \
    X(ClsTexture, height, 1)           \
    X(ClsTexture, wrap_s, 2)           \
    X(ClsTexture, wrap_t, 3)           \
    X(ClsTexture, filter, 4)           \
    X(ClsTexture, first, 5)            \
    X(ClsTexture, texcoord_first, 6)   \
    X(ClsTexture, transformed, 7)      \
    X(ClsTexture, offset_u, 8)         \
    X(ClsTexture, offset_v, 9)         \
    X(ClsTexture, cos_rotation, 10)    \
    X(ClsTexture, sin_rotation, 11)    \
    X(ClsTexture, scale_u, 12)         \
    X(ClsTexture, scale_v, 13)         \
    X(ClsTexture, min_filter, 14)      \
    X(ClsTexture, mip_filter, 15)      \
    X(ClsTexture, levels, 16)          \
    X(ClsShadeParams, count, 0)        \
    X(ClsShadeParams, directional_count, 1) \
    X(ClsShadeParams, point_count, 2)  \
    X(ClsShadeParams, spot_count, 3)   \
    X(ClsShadeParams, eye_x, 4)        \
    X(ClsShadeParams, eye_y, 5)        \
    X(ClsShadeParams, eye_z, 6)        \
    X(ClsShadeParams, ambient_r, 7)    \
    X(ClsShadeParams, ambient_g, 8)    \
    X(ClsShadeParams, ambient_b, 9)    \
    X(ClsShadeParams, to_viewer_x, 10) \
    X(ClsShadeParams, to_viewer_y, 11) \
    X(ClsShadeParams, to_viewer_z, 12) \
    X(ClsShadeParams, step_x_x, 13)    \
    X(ClsShadeParams, step_x_y, 14)    \
    X(ClsShadeParams, step_x_z, 15)    \
    X(ClsShadeParams, step_y_x, 16)    \
    X(ClsShadeParams, step_y_y, 17)    \
    X(ClsShadeParams, step_y_z, 18)    \
    X(ClsShadeParams, forward_x, 19)   \
    X(ClsShadeParams, forward_y, 20)   \
    X(ClsShadeParams, forward_z, 21)   \
    X(ClsBvhNode, min_x, 0)            \
    X(ClsBvhNode, min_y, 1)            \
    X(ClsBvhNode, min_z, 2)            \
    X(ClsBvhNode, max_x, 3)            \
    X(ClsBvhNode, max_y, 4)            \
    X(ClsBvhNode, max_z, 5)            \
    X(ClsBvhNode, first, 6)            \
    X(ClsBvhNode, count, 7)            \
    X(ClsWideNode, lo_x, 0)            \
    X(ClsWideNode, lo_y, 8)            \
    X(ClsWideNode, lo_z, 16)           \
    X(ClsWideNode, hi_x, 24)           \
    X(ClsWideNode, hi_y, 32)           \
    X(ClsWideNode, hi_z, 40)           \
    X(ClsWideNode, first, 48)          \
    X(ClsWideNode, count, 56)          \
    X(ClsTriangleBlock, v0_x, 0)       \
    X(ClsTriangleBlock, v0_y, 4)       \
    X(ClsTriangleBlock, v0_z, 8)       \
    X(ClsTriangleBlock, v1_x, 12)      \
    X(ClsTriangleBlock, v1_y, 16)      \
    X(ClsTriangleBlock, v1_z, 20)      \
    X(ClsTriangleBlock, v2_x, 24)      \
    X(ClsTriangleBlock, v2_y, 28)      \
    X(ClsTriangleBlock, v2_z, 32)      \
    X(ClsTriangleBlock, id, 36)        \
    X(ClsTriangle, v0_x, 0)            \
    X(ClsTriangle, v0_y, 1)            \
    X(ClsTriangle, v0_z, 2)            \
    X(ClsTriangle, v1_x, 3)            \
    X(ClsTriangle, v1_y, 4)            \
    X(ClsTriangle, v1_z, 5)            \
    X(ClsTriangle, v2_x, 6)            \
    X(ClsTriangle, v2_y, 7)            \
    X(ClsTriangle, v2_z, 8)            \
    X(ClsTriangle, id, 9)              \
    X(ClsEmitter, v0_x, 0)             \
    X(ClsEmitter, v0_y, 1)             \
    X(ClsEmitter, v0_z, 2)             \
    X(ClsEmitter, e1_x, 3)             \
    X(ClsEmitter, e1_y, 4)             \
    X(ClsEmitter, e1_z, 5)             \
    X(ClsEmitter, e2_x, 6)             \
    X(ClsEmitter, e2_y, 7)             \
    X(ClsEmitter, e2_z, 8)             \
    X(ClsEmitter, le_r, 9)             \
    X(ClsEmitter, le_g, 10)            \
    X(ClsEmitter, le_b, 11)            \
    X(ClsEmitter, area, 12)            \
    X(ClsEmitter, pick, 13)            \
    X(ClsEmitter, cdf, 14)             \
    X(ClsEmitter, two_sided, 15)       \
    X(ClsEmitter, triangle, 16)        \
    X(ClsEmitter, material, 17)        \
    X(ClsTraceParams, count, 0)        \
    X(ClsTraceParams, seed, 1)         \
    X(ClsTraceParams, sample_begin, 2) \
    X(ClsTraceParams, sample_count, 3) \
    X(ClsTraceParams, max_bounces, 4)  \
    X(ClsTraceParams, rr_depth, 5)     \
    X(ClsTraceParams, directional_count, 6) \
    X(ClsTraceParams, point_count, 7)  \
    X(ClsTraceParams, spot_count, 8)   \
    X(ClsTraceParams, emitter_count, 9) \
    X(ClsTraceParams, env_r, 10)       \
    X(ClsTraceParams, env_g, 11)       \
    X(ClsTraceParams, env_b, 12)       \
    X(ClsTraceParams, eye_x, 13)       \
    X(ClsTraceParams, eye_y, 14)       \
    X(ClsTraceParams, eye_z, 15)       \
    X(ClsTraceParams, width, 16)       \
    X(ClsTraceParams, filter_knots, 17) \
    X(ClsTraceParams, corner_x, 18)    \
    X(ClsTraceParams, corner_y, 19)    \
    X(ClsTraceParams, corner_z, 20)    \
    X(ClsTraceParams, step_x_x, 21)    \
    X(ClsTraceParams, step_x_y, 22)    \
    X(ClsTraceParams, step_x_z, 23)    \
    X(ClsTraceParams, step_y_x, 24)    \
    X(ClsTraceParams, step_y_y, 25)    \
    X(ClsTraceParams, step_y_z, 26)    \
    X(ClsTraceParams, znear, 27)       \
    X(ClsTraceParams, zfar, 28)        \
    X(ClsTraceParams, forward_x, 29)   \
    X(ClsTraceParams, forward_y, 30)   \
    X(ClsTraceParams, forward_z, 31)

/* Every shared struct with its number of fields: S(struct, fields). */
#define CLS_SHARED_STRUCTS(S) S(ClsViewParams, 4) S(ClsLight, 13) S(ClsMaterial, 42) S(ClsTexture, 17) S(ClsShadeParams, 22) \
    S(ClsBvhNode, 8) S(ClsWideNode, 64) S(ClsTriangleBlock, 40) S(ClsTriangle, 10) S(ClsEmitter, 18) \
    S(ClsTraceParams, 32)

#endif /* CLSHADE_SHARED_H */
