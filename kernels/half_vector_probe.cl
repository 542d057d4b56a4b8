/* cls_half_deviation (lighting.h) and clsl_half_deviation (lighting_lanes.h, at the CLS_LANES the
 * host builds this with) on given unit-ish N, L and V, for tests/half_deviation_test.cpp. The
 * vectors come as nine planes of `count` floats (N.x, N.y, N.z, L.x, ..., V.z); out holds two
 * floats per case: the scalar form's d, then the lanes form's. */
#include "lighting_lanes.h"

inline float3 cls_probe_vector(global const float* planes, uint count, uint which, uint i)
{
    return (float3)(planes[(3u * which) * count + i], planes[(3u * which + 1u) * count + i],
                    planes[(3u * which + 2u) * count + i]);
}

/* The lanes' vector `which` of the CLS_LANES cases from `first` on (all in range). */
inline ClsVecL clsl_probe_vector(global const float* planes, uint count, uint which, uint first)
{
    return clsl(cls_vloadl(0, planes + (3u * which) * count + first),
                cls_vloadl(0, planes + (3u * which + 1u) * count + first),
                cls_vloadl(0, planes + (3u * which + 2u) * count + first));
}

kernel void probe_half_deviation(uint count, global const float* planes, global float* out)
{
    const uint i = get_global_id(0);
    if (i >= count) return;
    const float3 N = cls_probe_vector(planes, count, 0u, i), L = cls_probe_vector(planes, count, 1u, i),
                 V = cls_probe_vector(planes, count, 2u, i);
    out[2u * i] = cls_half_deviation(N, L, V);
    /* Lane i % CLS_LANES of a group whose other lanes hold the neighbouring cases, so that a
     * lane's result is seen not to depend on them; the last short group is case i alone. */
    const uint lane = i % CLS_LANES, first = i - lane;
    ClsVecL Nl = clsl_splat(N), Ll = clsl_splat(L), Vl = clsl_splat(V);
    uint k = 0u;
    if (first + CLS_LANES <= count) {
        Nl = clsl_probe_vector(planes, count, 0u, first);
        Ll = clsl_probe_vector(planes, count, 1u, first);
        Vl = clsl_probe_vector(planes, count, 2u, first);
        k = lane;
    }
    float d[CLS_LANES];
    cls_vstorel(clsl_half_deviation(Nl, Ll, Vl), 0, d);
    out[2u * i + 1u] = d[k];
}
