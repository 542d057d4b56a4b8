/* Runs the stochastic pass's sampling routines on given uniforms, for the chi-square and
 * pdf tests of tests/sampling_test.cpp. Model-independent: built with the default defines. */
#ifndef CLS_MODEL
#define CLS_MODEL CLS_MODEL_BLINN_PHONG
#endif
#ifndef CLS_POW_FORM
#define CLS_POW_FORM CLS_POW_EXP_LOG1P
#endif
#include "sampling.h"

kernel void probe_cosine(uint count, global const float* u, global const float* v, global float* out)
{
    const uint i = get_global_id(0);
    if (i < count) vstore3(cls_sample_cosine(u[i], v[i]), i, out);
}

kernel void probe_lobe(uint count, float n, global const float* u, global const float* v, global float* out)
{
    const uint i = get_global_id(0);
    if (i < count) vstore3(cls_sample_lobe(u[i], v[i], n), i, out);
}

/* cls_sincos_quarter of x (out: sin, cos) and cls_cossin_turn of v (out: cos, sin). */
kernel void probe_sincos(uint count, global const float* x, global float* out)
{
    const uint i = get_global_id(0);
    if (i < count) vstore2(cls_sincos_quarter(x[i]), i, out);
}

kernel void probe_cossin_turn(uint count, global const float* v, global float* out)
{
    const uint i = get_global_id(0);
    if (i < count) vstore2(cls_cossin_turn(v[i]), i, out);
}

kernel void probe_lobe_pdf(uint count, float n, global const float* d, global float* out)
{
    const uint i = get_global_id(0);
    if (i < count) out[i] = cls_lobe_pdf(d[i], n);
}

kernel void probe_triangle(uint count, global const float* u, global const float* v, global float* out)
{
    const uint i = get_global_id(0);
    if (i < count) vstore2(cls_sample_triangle(u[i], v[i]), i, out);
}

kernel void probe_pick(uint count, uint emitters_count, global const ClsEmitter* emitters, global const float* u,
                       global uint* out)
{
    const uint i = get_global_id(0);
    if (i < count) out[i] = cls_pick_emitter(emitters, emitters_count, u[i]);
}

/* The world-space frame: out holds t, b for each axis n (6 floats). */
kernel void probe_basis(uint count, global const float* n, global float* out)
{
    const uint i = get_global_id(0);
    if (i >= count) return;
    float3 t, b;
    cls_basis(vload3(i, n), &t, &b);
    vstore3(t, 2 * i, out);
    vstore3(b, 2 * i + 1, out);
}

#include "rng.h"

/* cls_random4 for (seed, pixel, sample, bounce, block) given as 5 uints per item. */
kernel void probe_random(uint count, global const uint* keys, global float* out)
{
    const uint i = get_global_id(0);
    if (i >= count) return;
    global const uint* k = keys + 5 * i;
    vstore4(cls_random4(k[0], k[1], k[2], k[3], k[4]), i, out);
}

/* cls_u01 of given 32-bit words. */
kernel void probe_u01(uint count, global const uint* words, global float* out)
{
    const uint i = get_global_id(0);
    if (i < count) out[i] = cls_u01(words[i]);
}

#include "sampler.h"

/* cls_sample4 (of the sampler CLS_SAMPLER selects) for (seed, pixel, sample, bounce, block)
 * given as 5 uints per item. */
kernel void probe_sample4(uint count, global const uint* keys, global float* out)
{
    const uint i = get_global_id(0);
    if (i >= count) return;
    global const uint* k = keys + 5 * i;
    const ClsSampleKey key = cls_sample_key(k[0], k[1], k[2]);
    vstore4(cls_sample4(&key, k[3], k[4]), i, out);
}

/* cls_sample_bounce, the path kernels' two blocks of a bounce at once, for the same keys (the
 * block word unused). */
kernel void probe_sample_bounce(uint count, global const uint* keys, global float* out)
{
    const uint i = get_global_id(0);
    if (i >= count) return;
    global const uint* k = keys + 5 * i;
    const ClsSampleKey key = cls_sample_key(k[0], k[1], k[2]);
    vstore8(cls_sample_bounce(&key, k[3]), i, out);
}
