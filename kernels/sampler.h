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

inline uint cls_reverse_bits(uint x)
{
    x = (x << 16) | (x >> 16);
    x = ((x & 0x00ff00ffu) << 8) | ((x & 0xff00ff00u) >> 8);
    x = ((x & 0x0f0f0f0fu) << 4) | ((x & 0xf0f0f0f0u) >> 4);
    x = ((x & 0x33333333u) << 2) | ((x & 0xccccccccu) >> 2);
    return ((x & 0x55555555u) << 1) | ((x & 0xaaaaaaaau) >> 1);
}

/* Chris Wellons' "lowbias32" integer hash: the keys of the scrambles. */
inline uint cls_hash(uint x)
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
inline uint cls_laine_karras(uint x, uint seed)
{
    x ^= x * 0x3d20adeau;
    x += seed;
    x *= (seed >> 16) | 1u;
    x ^= x * 0x05526c56u;
    x ^= x * 0x53a22864u;
    return x;
}

inline uint cls_owen_scramble(uint x, uint seed)
{
    return cls_reverse_bits(cls_laine_karras(cls_reverse_bits(x), seed));
}

/* The second Sobol' dimension (primitive polynomial x + 1, all m_i = 1), bit-reversed: its
 * direction numbers v_1 = 2^31, v_{k+1} = v_k ^ (v_k >> 1) are the rows of Pascal's triangle
 * mod 2, so by Lucas' theorem bit j of the reversed point is the parity of the index bits k
 * whose positions contain j's (k & j == j): a superset sum over the 5-bit positions, five
 * shift-and-xor steps instead of a loop over 32 direction numbers. The same integer as
 * reverse_bits of the loop's result, exactly (tests/sampler_test.cpp checks the kernel's
 * points against the host's loop). The first dimension is the van der Corput sequence,
 * reverse_bits(i). */
inline uint cls_sobol_second_reversed(uint i)
{
    i ^= (i >> 1) & 0x55555555u;
    i ^= (i >> 2) & 0x33333333u;
    i ^= (i >> 4) & 0x0f0f0f0fu;
    i ^= (i >> 8) & 0x00ff00ffu;
    i ^= (i >> 16) & 0x0000ffffu;
    return i;
}

/* The keys of one decision of one pixel: index shuffle, then the value scrambles. */
inline uint cls_decision_key(uint seed, uint pixel, uint bounce, uint decision)
{
    return cls_hash(cls_hash(cls_hash(seed) ^ pixel) ^ (bounce * CLS_DECISIONS_PER_BOUNCE + decision));
}

inline float cls_sobol_1d(uint key, uint sample)
{
    const uint index = cls_owen_scramble(sample, key);
    /* owen(reverse(index)) = reverse(laine_karras(index)): one reversal saved */
    return cls_u01(cls_reverse_bits(cls_laine_karras(index, cls_hash(key ^ 0x9e3779b9u))));
}

inline float2 cls_sobol_2d(uint key, uint sample)
{
    const uint index = cls_owen_scramble(sample, key);
    const uint x = cls_reverse_bits(cls_laine_karras(index, cls_hash(key ^ 0x9e3779b9u)));
    /* owen(second(index)) = reverse(laine_karras(reverse(second(index)))) */
    const uint y = cls_reverse_bits(cls_laine_karras(cls_sobol_second_reversed(index), cls_hash(key ^ 0x7f4a7c15u)));
    return (float2)(cls_u01(x), cls_u01(y));
}

/* The four numbers of one block (see above), from the sampler chosen at build time. */
inline float4 cls_sample4(uint seed, uint pixel, uint sample, uint bounce, uint block)
{
#if CLS_SAMPLER == CLS_SAMPLER_SOBOL
    if (block == CLS_BLOCK_BSDF) {
        const float2 d = cls_sobol_2d(cls_decision_key(seed, pixel, bounce, CLS_DECISION_BSDF), sample);
        return (float4)(cls_sobol_1d(cls_decision_key(seed, pixel, bounce, CLS_DECISION_LOBE), sample), d,
                        cls_sobol_1d(cls_decision_key(seed, pixel, bounce, CLS_DECISION_ROULETTE), sample));
    }
    if (block == CLS_BLOCK_LIGHT) {
        const float2 q = cls_sobol_2d(cls_decision_key(seed, pixel, bounce, CLS_DECISION_LIGHT), sample);
        return (float4)(cls_sobol_1d(cls_decision_key(seed, pixel, bounce, CLS_DECISION_EMITTER), sample), q, 0.0f);
    }
    return (float4)(cls_sobol_2d(cls_decision_key(seed, pixel, bounce, CLS_DECISION_CAMERA), sample), 0.0f, 0.0f);
#else
    return cls_random4(seed, pixel, sample, bounce, block);
#endif
}

#endif /* CLSHADE_SAMPLER_H */
