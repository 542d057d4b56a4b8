/* The stochastic pass: a Monte Carlo estimate of the rendering equation
 *   L_o(x, w_o) = L_e(x, w_o) + integral L_i(x, w_i) f_r(x, w_i, w_o) cos(theta_i) dw_i
 * from the G-buffer's first hits. Punctual lights by next-event estimation; emissive
 * triangles by light sampling and BSDF sampling combined with the power heuristic; the
 * physical BRDFs of lighting.h (CLS_PHYSICAL=1) sampled by their lobes; Russian roulette
 * from rr_depth on. docs/PATH_TRACING.md states the estimator; the double-precision
 * reference (host/reference/path_trace_reference.cpp) computes the same one with the same
 * random numbers. */
#include "bvh_traverse.h"
#include "lighting.h"
#include "ray_offset.h"
#include "rng.h"
#include "sampling.h"

/* Probability of sampling the specular lobe rather than the diffuse one. */
inline float cls_specular_weight(global const ClsMaterial* m)
{
#if CLS_HAS_SPECULAR && CLS_MODEL != CLS_MODEL_LAMBERT
    const float s = m->ks_r + m->ks_g + m->ks_b, d = m->kd_r + m->kd_g + m->kd_b;
    return s + d > 0.0f ? s / (s + d) : 0.0f;
#else
    return 0.0f;
#endif
}

/* The pdf with which cls_sample_bsdf picks w_i (solid angle). */
inline float cls_bsdf_pdf(float3 N, float3 V, float3 wi, float p_spec, float n)
{
    const float cos_i = dot(N, wi);
    if (!(cos_i > 0.0f)) return 0.0f;
    float pdf = (1.0f - p_spec) * cos_i / CLS_PI;
#if CLS_HAS_SPECULAR && CLS_MODEL == CLS_MODEL_PHONG
    if (p_spec > 0.0f) pdf += p_spec * cls_lobe_pdf(cls_deviation(wi, 2.0f * dot(N, V) * N - V), n);
#elif CLS_HAS_SPECULAR && CLS_MODEL == CLS_MODEL_BLINN_PHONG
    float3 H;
    float length;
    if (p_spec > 0.0f && cls_normalize(wi + V, &H, &length)) {
        const float vh = dot(V, H);
        if (vh > 0.0f) pdf += p_spec * cls_lobe_pdf(cls_deviation(N, H), n) / (4.0f * vh);
    }
#endif
    return pdf;
}

/* Samples w_i: the specular lobe (around the mirror direction for Phong, the half vector
 * around N for Blinn-Phong) with probability p_spec, else the cosine hemisphere. */
inline float3 cls_sample_bsdf(float3 N, float3 V, float p_spec, float n, float4 r)
{
#if CLS_HAS_SPECULAR && CLS_MODEL == CLS_MODEL_PHONG
    if (r.x < p_spec) return cls_to_world(cls_sample_lobe(r.y, r.z, n), 2.0f * dot(N, V) * N - V);
#elif CLS_HAS_SPECULAR && CLS_MODEL == CLS_MODEL_BLINN_PHONG
    if (r.x < p_spec) {
        const float3 H = cls_to_world(cls_sample_lobe(r.y, r.z, n), N);
        return 2.0f * dot(V, H) * H - V;
    }
#endif
    return cls_to_world(cls_sample_cosine(r.y, r.z), N);
}

/* f_r cos(theta) for direction wi: the direct pass's physical terms with unit irradiance. */
inline float3 cls_f_cos(float3 N, float3 V, float3 wi, global const ClsMaterial* m)
{
    return cls_reflect_light(N, V, wi, (float3)(1.0f), 1, m);
}

inline float cls_max3(float3 v) { return fmax(v.x, fmax(v.y, v.z)); }

/* A surface point: position, shading normal and geometric normal on the side the path
 * arrives from, material. */
typedef struct ClsVertex {
    float3 P, N, Ng;
    uint material;
} ClsVertex;

/* Solid-angle pdf of light sampling the emitter `e` in direction wi at distance t, with
 * cos_l the cosine at the emitter. */
inline float cls_light_pdf(global const ClsEmitter* e, float t, float cos_l)
{
    return e->pick * t * t / (e->area * cos_l);
}

inline float3 cls_path(const ClsTraceParams* p, uint pix, uint s, ClsVertex x, float3 V,
                       global const ClsMaterial* materials, global const ClsLight* lights,
                       global const ClsEmitter* emitters, global const uint* triangle_emitter,
                       global const ClsBvhNode* nodes, global const ClsTriangle* tris,
                       global const float* normals, global const uint* triangles,
                       global const uint* triangle_material)
{
    float3 L = (float3)(0.0f), beta = (float3)(1.0f);
    global const ClsMaterial* m = &materials[x.material];
#if CLS_HAS_EMISSION
    L += (float3)(m->e_r, m->e_g, m->e_b);  /* a first hit always faces the camera */
#endif
    const uint light_count = p->directional_count + p->point_count + p->spot_count;
    for (uint bounce = 0; bounce < p->max_bounces; ++bounce) {
        const float4 rb = cls_random4(p->seed, pix, s, bounce, CLS_BLOCK_BSDF);
        const float p_spec = cls_specular_weight(m);
        const float3 origin = cls_offset_ray_origin(x.P, x.Ng);

        /* Next-event estimation of every punctual light (deterministic: one shadow ray each). */
        for (uint k = 0; k < light_count; ++k) {
            float3 Ld, E;
            if (!cls_light_at(&lights[k], x.P, &Ld, &E) || !(dot(Ld, x.Ng) > 0.0f)) continue;
            const float3 contribution = cls_reflect_light(x.N, V, Ld, E, 1, m);
            if (!(cls_max3(contribution) > 0.0f)) continue;
            float distance = INFINITY;
            if (lights[k].type != CLS_LIGHT_DIRECTIONAL)
                distance = length((float3)(lights[k].px, lights[k].py, lights[k].pz) - origin);
            if (!cls_trace_any(nodes, tris, origin, Ld, distance)) L += beta * contribution;
        }

#if CLS_HAS_EMISSION
        /* One emitter sample, weighted against BSDF sampling by the power heuristic. */
        if (p->emitter_count > 0) {
            const float4 rl = cls_random4(p->seed, pix, s, bounce, CLS_BLOCK_LIGHT);
            global const ClsEmitter* e = &emitters[cls_pick_emitter(emitters, p->emitter_count, rl.x)];
            const float3 e1 = (float3)(e->e1_x, e->e1_y, e->e1_z), e2 = (float3)(e->e2_x, e->e2_y, e->e2_z);
            const float2 b = cls_sample_triangle(rl.y, rl.z);
            const float3 nl = normalize(cross(e1, e2));
            const float3 Q = (float3)(e->v0_x, e->v0_y, e->v0_z) + b.x * e1 + b.y * e2;
            float3 wi;
            float t;
            if (cls_normalize(Q - x.P, &wi, &t) && dot(wi, x.Ng) > 0.0f) {
                float cos_l = -dot(nl, wi);
                if (e->two_sided) cos_l = fabs(cos_l);
                const float3 fcos = cls_f_cos(x.N, V, wi, m);
                if (cos_l > 0.0f && cls_max3(fcos) > 0.0f) {
                    /* The target is offset off the emitter towards the point, so the shadow
                     * ray stops short of the emitter without an epsilon. */
                    const float3 target = cls_offset_ray_origin(Q, dot(nl, wi) < 0.0f ? nl : -nl);
                    const float3 to_target = target - origin;
                    if (!cls_trace_any(nodes, tris, origin, to_target, 1.0f)) {
                        const float pdf_l = cls_light_pdf(e, t, cos_l);
                        const float pdf_b = cls_bsdf_pdf(x.N, V, wi, p_spec, m->ns);
                        const float w = pdf_l * pdf_l / (pdf_l * pdf_l + pdf_b * pdf_b);
                        L += beta * fcos * (float3)(e->le_r, e->le_g, e->le_b) * (w / pdf_l);
                    }
                }
            }
        }
#endif

        /* Continue the path by sampling the BSDF. */
        const float3 wi = normalize(cls_sample_bsdf(x.N, V, p_spec, m->ns, rb));
        if (!(dot(wi, x.Ng) > 0.0f)) break;  /* below the surface: no light arrives that way */
        const float pdf_b = cls_bsdf_pdf(x.N, V, wi, p_spec, m->ns);
        if (!(pdf_b > 0.0f)) break;
        beta *= cls_f_cos(x.N, V, wi, m) / pdf_b;

        float t, b1, b2;
        uint hit;
        if (!cls_trace_closest(nodes, tris, origin, wi, INFINITY, &t, &hit, &b1, &b2)) {
            L += beta * (float3)(p->env_r, p->env_g, p->env_b);
            break;
        }
        global const ClsTriangle* tri = &tris[hit];
        const float3 v0 = (float3)(tri->v0_x, tri->v0_y, tri->v0_z);
        const float3 e1 = (float3)(tri->v1_x, tri->v1_y, tri->v1_z) - v0;
        const float3 e2 = (float3)(tri->v2_x, tri->v2_y, tri->v2_z) - v0;
        float3 Ng = normalize(cross(e1, e2));
        const int front = dot(Ng, wi) < 0.0f;
        const uint id = tri->id;
        const uint next_material = triangle_material[id];
        global const ClsMaterial* next = &materials[next_material];

#if CLS_HAS_EMISSION
        const uint emitter = triangle_emitter[id];
        if (emitter != CLS_NO_EMITTER && (front || emitters[emitter].two_sided)) {
            const float pdf_l = cls_light_pdf(&emitters[emitter], t, fabs(dot(Ng, wi)));
            const float w = pdf_b * pdf_b / (pdf_b * pdf_b + pdf_l * pdf_l);
            L += beta * (float3)(next->e_r, next->e_g, next->e_b) * w;
        }
#endif
        /* Russian roulette: survive with probability q, and weigh survivors by 1/q. */
        if (bounce + 1 >= p->rr_depth) {
            const float q = fmin(cls_max3(beta), 0.95f);
            if (!(rb.w < q)) break;
            beta /= q;
        }

        /* The next vertex, its normals turned to the side the path arrives from. */
        const uint3 v = vload3(id, triangles);
        const float w0 = 1.0f - b1 - b2;
        float3 N = w0 * vload3(v.x, normals) + b1 * vload3(v.y, normals) + b2 * vload3(v.z, normals);
        if (!front) {
            Ng = -Ng;
            N = -N;
        }
        float n_length;
        if (!cls_normalize(N, &N, &n_length)) N = Ng;
        x.P = v0 + b1 * e1 + b2 * e2;
        x.N = N;
        x.Ng = Ng;
        x.material = next_material;
        m = next;
        V = -wi;
    }
    return L;
}

/* Kahan-compensated sums: the running error stays at a float's rounding of the sum, however
 * many terms (1e5 samples per pixel lose nothing to the 24-bit mantissa). `c` holds the
 * negated low-order part lost so far. */
inline void cls_kahan_add(float3* sum, float3* c, float3 x)
{
    const float3 y = x - *c;
    const float3 t = *sum + y;
    *c = (t - *sum) - y;
    *sum = t;
}

/* Adds a pass's compensated sum (x, with its compensation xc) to the device's. */
inline void cls_accumulate(global float4* sum, global float4* compensation, uint i, float4 x, float4 xc)
{
    const float4 y = x - (compensation[i] + xc);
    const float4 t = sum[i] + y;
    compensation[i] = (t - sum[i]) - y;
    sum[i] = t;
}

kernel void path_trace(const ClsTraceParams params,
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
                       global const ClsEmitter* restrict emitters,
                       global const uint* restrict triangle_emitter,
                       global const ClsBvhNode* restrict nodes,
                       global const ClsTriangle* restrict tris,
                       global const float* restrict normals,
                       global const uint* restrict triangles,
                       global const uint* restrict triangle_material,
                       global float4* restrict sum, global float4* restrict sum_compensation,
                       global float4* restrict squares, global float4* restrict squares_compensation)
{
    const uint i = get_global_id(0);
    if (i >= params.count) return;
    ClsVertex first;
    first.P = (float3)(px[i], py[i], pz[i]);
    first.Ng = (float3)(gx[i], gy[i], gz[i]);
    float length;
    if (!cls_normalize((float3)(nx[i], ny[i], nz[i]), &first.N, &length)) first.N = first.Ng;
    first.material = material[i];
    float3 V;
    if (!cls_normalize((float3)(params.eye_x, params.eye_y, params.eye_z) - first.P, &V, &length)) V = first.N;

    /* The pass's own sums are compensated too (a pass can hold hundreds of samples), and their
     * compensation is carried into the device sums. */
    float3 total = (float3)(0.0f), total_c = (float3)(0.0f);
    float3 squares_total = (float3)(0.0f), squares_c = (float3)(0.0f);
    for (uint k = 0; k < params.sample_count; ++k) {
        float3 L = cls_path(&params, pixel[i], params.sample_begin + k, first, V, materials, lights, emitters,
                            triangle_emitter, nodes, tris, normals, triangles, triangle_material);
        if (!all(isfinite(L))) L = (float3)(0.0f);  /* a failed sample counts as black, never NaN */
        cls_kahan_add(&total, &total_c, L);
        cls_kahan_add(&squares_total, &squares_c, L * L);
    }
    cls_accumulate(sum, sum_compensation, i, (float4)(total, 0.0f), (float4)(total_c, 0.0f));
    cls_accumulate(squares, squares_compensation, i, (float4)(squares_total, 0.0f), (float4)(squares_c, 0.0f));
}
