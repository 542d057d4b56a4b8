/* Runs the power forms of the specular lobe on given (d, n) pairs, for
 * tests/lobe_polynomial_test.cpp: the polynomial form in float and in float8 lanes, and the
 * library form exp(n log1p(-d)) beside them. out holds three floats per pair. */
#include "lobe_polynomial.h"

kernel void probe_power_forms(uint count, global const float* d, global const float* n, global float* out) {
    const uint i = get_global_id(0);
    if (i >= count) return;
    out[3 * i] = cls_power_polynomial(d[i], n[i]);
    /* lane i % 8 of a float8 whose other lanes hold other pairs: each lane on its own */
    const uint base = i - i % 8u, lane = i % 8u;
    float8 dv = (float8)(d[i]), nv = (float8)(n[i]);
    if (base + 8u <= count) {
        dv = vload8(0, d + base);
        nv = vload8(0, n + base);
    }
    float lanes[8];
    vstore8(cls_power_polynomial8(dv, nv), 0, lanes);
    out[3 * i + 1] = base + 8u <= count ? lanes[lane] : lanes[0];
    out[3 * i + 2] = exp(n[i] * log1p(-d[i]));
}
