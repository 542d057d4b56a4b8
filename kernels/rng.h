/* Counter-based random numbers: Random123's Philox4x32-10 keyed by (seed, pixel) with the
 * counter (sample, bounce, block), so every number of every path is known in advance and
 * the host reference (host/stochastic/random.hpp) draws the very same ones on any device,
 * at any sample count, in any order. Each block yields four uniforms in [0, 1). */
#ifndef CLSHADE_RNG_H
#define CLSHADE_RNG_H

#include "Random123/philox.h"

/* The top 24 bits as k 2^-24: every float in [0, 1) so produced is exact, and the largest is
 * 1 - 2^-24, never 1.0 (converting the full 32 bits would round up to 1.0). */
inline float cls_u01(uint x) { return (float)(x >> 8) * 0x1.0p-24f; }

inline float4 cls_random4(uint seed, uint pixel, uint sample, uint bounce, uint block)
{
    philox4x32_key_t key = {{seed, pixel}};
    philox4x32_ctr_t counter = {{sample, bounce, block, 0u}};
    philox4x32_ctr_t r = philox4x32(counter, key);
    return (float4)(cls_u01(r.v[0]), cls_u01(r.v[1]), cls_u01(r.v[2]), cls_u01(r.v[3]));
}

/* Blocks of one bounce, each four numbers. */
#define CLS_BLOCK_BSDF 0u  /* lobe choice, direction u, direction v, Russian roulette */
#define CLS_BLOCK_LIGHT 1u /* emitter choice, point u, point v, unused */

#endif /* CLSHADE_RNG_H */
