/* The stochastic pass's sample values: sample s of pixel p for one decision of one bounce,
 * as a pure function of (seed, p, s, bounce, decision), so that the kernel and the
 * double-precision reference (host/stochastic/sampler.hpp, its own code) draw identical
 * numbers, and any subset of samples can be rendered anywhere, in any order.
 *
 * CLS_SAMPLER (a -D from host/passes/path_tracing.cpp) picks the sampler:
 *   CLS_SAMPLER_INDEPENDENT  Philox4x32-10 (rng.h): independent uniforms in every dimension.
 *   CLS_SAMPLER_SOBOL        Owen-scrambled Sobol' points with per-pixel shuffling, after
 *       Burley 2020, "Practical Hash-based Owen Scrambling" (JCGT 9(4)). Every decision gets
 *       its own dimension: a 2D decision (pixel position, BSDF direction, point on an
 *       emitter) the first two Sobol' dimensions, a (0,2)-sequence; a 1D one (lobe choice,
 *       emitter choice, Russian roulette) the first. Each decision shuffles the sample index
 *       with its own per-pixel key (so decisions are decorrelated: "padding") and
 *       Owen-scrambles the values with their own keys. The index shuffle is itself a nested
 *       uniform scramble, which maps every aligned power-of-two block of indices onto an
 *       aligned block: the first 2^k samples of a pixel are a scrambled (0,k,2)-net in every
 *       2D decision and 2^k strata in every 1D one.
 * docs/PATH_TRACING.md, "Samplers", lists the dimensions. */
#ifndef CLSHADE_SAMPLER_H
#define CLSHADE_SAMPLER_H

#include "rng.h"

#define CLS_SAMPLER_INDEPENDENT 0
#define CLS_SAMPLER_SOBOL 1
#ifndef CLS_SAMPLER
#define CLS_SAMPLER CLS_SAMPLER_SOBOL
#endif

/* Blocks of one bounce, each four numbers (rng.h names the first two):
 *   CLS_BLOCK_BSDF    lobe choice, direction u, direction v, Russian roulette
 *   CLS_BLOCK_LIGHT   emitter choice, point u, point v, unused
 *   CLS_BLOCK_CAMERA  pixel position x, y (bounce 0 only), unused, unused */
#define CLS_BLOCK_CAMERA 2u

/* The decisions of one bounce, each its own Sobol' dimension (or pair). */
#define CLS_DECISION_CAMERA 0u   /* 2D */
#define CLS_DECISION_LOBE 1u     /* 1D */
#define CLS_DECISION_BSDF 2u     /* 2D */
#define CLS_DECISION_ROULETTE 3u /* 1D */
#define CLS_DECISION_EMITTER 4u  /* 1D */
#define CLS_DECISION_LIGHT 5u    /* 2D */
#define CLS_DECISIONS_PER_BOUNCE 8u

/* The integer steps work on eight lanes at once, each lane by the same operations as one word
 * alone, so every lane's word is the scalar chain's to the bit: a bounce's numbers are
 * independent chains, and in lanes they overlap (docs/PERFORMANCE.md, "The sampler in lanes").
 * Eight lanes hold both blocks of a bounce, one AVX2 register; the words every number of a
 * sample shares (the pixel's key, the reversed sample index) are computed once per sample
 * (ClsSampleKey). */
inline uint8 cls_reverse_bits8(uint8 x)
{
    x = (x << 16) | (x >> 16);
    x = ((x & 0x00ff00ffu) << 8) | ((x & 0xff00ff00u) >> 8);
    x = ((x & 0x0f0f0f0fu) << 4) | ((x & 0xf0f0f0f0u) >> 4);
    x = ((x & 0x33333333u) << 2) | ((x & 0xccccccccu) >> 2);
    return ((x & 0x55555555u) << 1) | ((x & 0xaaaaaaaau) >> 1);
}

/* Chris Wellons' "lowbias32" integer hash: the keys of the scrambles. */
inline uint8 cls_hash8(uint8 x)
{
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    return x ^ (x >> 16);
}

/* A bijection of 32-bit words in which bit b depends only on bits 0..b and the seed: the
 * Laine-Karras construction with Nathan Vegdahl's constants (the improved hash of Burley's
 * paper's follow-up). Applied to bit-reversed words it is an Owen (nested uniform)
 * scramble: digit k of a fraction is flipped by a function of the digits above it. */
inline uint8 cls_laine_karras8(uint8 x, uint8 seed)
{
    x ^= x * 0x3d20adeau;
    x += seed;
    x *= (seed >> 16) | 1u;
    x ^= x * 0x05526c56u;
    x ^= x * 0x53a22864u;
    return x;
}

/* The second Sobol' dimension (primitive polynomial x + 1, all m_i = 1), bit-reversed: its
 * direction numbers v_1 = 2^31, v_{k+1} = v_k ^ (v_k >> 1) are the rows of Pascal's triangle
 * mod 2, so by Lucas' theorem bit j of the reversed point is the parity of the index bits k
 * whose positions contain j's (k & j == j): a superset sum over the 5-bit positions, five
 * shift-and-xor steps instead of a loop over 32 direction numbers. The same integer as
 * reverse_bits of the loop's result, exactly (tests/sampler_test.cpp checks the kernel's
 * points against the host's loop). The first dimension is the van der Corput sequence,
 * reverse_bits(i). */
inline uint8 cls_sobol_second_reversed8(uint8 i)
{
    i ^= (i >> 1) & 0x55555555u;
    i ^= (i >> 2) & 0x33333333u;
    i ^= (i >> 4) & 0x0f0f0f0fu;
    i ^= (i >> 8) & 0x00ff00ffu;
    i ^= (i >> 16) & 0x0000ffffu;
    return i;
}

inline float8 cls_u01_8(uint8 x) { return convert_float8(x >> 8) * 0x1.0p-24f; }

/* Mixed into a decision's key for the value scramble of its first and second dimension. */
#define CLS_SALT_FIRST 0x9e3779b9u
#define CLS_SALT_SECOND 0x7f4a7c15u

/* One sample of one pixel: its counter (the independent sampler's) and the two words all of
 * its Sobol' numbers start from. */
typedef struct ClsSampleKey {
    uint seed, pixel, sample;
    uint pixel_key;       /* hash(hash(seed) ^ pixel) */
    uint reversed_sample; /* reverse_bits(sample) */
} ClsSampleKey;

inline ClsSampleKey cls_sample_key(uint seed, uint pixel, uint sample)
{
    ClsSampleKey k;
    k.seed = seed;
    k.pixel = pixel;
    k.sample = sample;
    /* in lanes like every other word, lane 0 taken: once per sample */
    k.pixel_key = cls_hash8(cls_hash8((uint8)(seed)) ^ pixel).s0;
    k.reversed_sample = cls_reverse_bits8((uint8)(sample)).s0;
    return k;
}

/* Eight values of one sample in lanes: lane k is the first dimension (second[k] = 0) or the
 * second (-1) of decision decision[k] of `bounce`. Each decision's key is
 *   key = hash(hash(hash(seed) ^ pixel) ^ (bounce * CLS_DECISIONS_PER_BOUNCE + decision)),
 * its shuffled index the Owen scramble of the sample index with that key,
 *   index = reverse(laine_karras(reverse(sample), key)),
 * and a dimension's value the Owen scramble of the index's point in it with its own key,
 *   reverse(laine_karras(point, hash(key ^ salt))), point = index or second_reversed(index),
 * (owen(reverse(index)) = reverse(laine_karras(index)): the first dimension's reversals cancel),
 * with salt CLS_SALT_FIRST or CLS_SALT_SECOND for the dimension. */
inline float8 cls_sobol8(const ClsSampleKey* k, uint bounce, uint8 decision, int8 second)
{
    const uint8 key = cls_hash8((uint8)(k->pixel_key) ^ ((uint8)(bounce * CLS_DECISIONS_PER_BOUNCE) + decision));
    const uint8 index = cls_reverse_bits8(cls_laine_karras8((uint8)(k->reversed_sample), key));
    const uint8 point = select(index, cls_sobol_second_reversed8(index), second);
    const uint8 salt = select((uint8)(CLS_SALT_FIRST), (uint8)(CLS_SALT_SECOND), second);
    return cls_u01_8(cls_reverse_bits8(cls_laine_karras8(point, cls_hash8(key ^ salt))));
}

/* Both blocks of a bounce (see above) from the sampler chosen at build time: CLS_BLOCK_BSDF's
 * four numbers in .lo, CLS_BLOCK_LIGHT's in .hi (its unused fourth 0 for the Sobol' sampler). */
inline float8 cls_sample_bounce(const ClsSampleKey* k, uint bounce)
{
#if CLS_SAMPLER == CLS_SAMPLER_SOBOL
    /* lanes: the two blocks in order (the light block's unused fourth: the emitter choice
     * again, set to 0) */
    float8 v = cls_sobol8(k, bounce,
                          (uint8)(CLS_DECISION_LOBE, CLS_DECISION_BSDF, CLS_DECISION_BSDF, CLS_DECISION_ROULETTE,
                                  CLS_DECISION_EMITTER, CLS_DECISION_LIGHT, CLS_DECISION_LIGHT, CLS_DECISION_EMITTER),
                          (int8)(0, 0, -1, 0, 0, 0, -1, 0));
    v.s7 = 0.0f;
    return v;
#else
    return (float8)(cls_random4(k->seed, k->pixel, k->sample, bounce, CLS_BLOCK_BSDF),
                    cls_random4(k->seed, k->pixel, k->sample, bounce, CLS_BLOCK_LIGHT));
#endif
}

/* The four numbers of any one block (see above). */
inline float4 cls_sample4(const ClsSampleKey* k, uint bounce, uint block)
{
    if (block == CLS_BLOCK_BSDF) return cls_sample_bounce(k, bounce).lo;
    if (block == CLS_BLOCK_LIGHT) return cls_sample_bounce(k, bounce).hi;
#if CLS_SAMPLER == CLS_SAMPLER_SOBOL
    /* lanes: pixel position x, y (the other six the same two again) */
    const float8 v = cls_sobol8(k, bounce, (uint8)(CLS_DECISION_CAMERA), (int8)(0, -1, 0, -1, 0, -1, 0, -1));
    return (float4)(v.s01, 0.0f, 0.0f);
#else
    return cls_random4(k->seed, k->pixel, k->sample, bounce, block);
#endif
}

#endif /* CLSHADE_SAMPLER_H */
