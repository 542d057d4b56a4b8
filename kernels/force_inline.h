/* CLS_FORCE_INLINE: a function the kernel compiler must inline. PoCL's clang leaves the
 * vector shading helpers (lighting_lanes.h) out of line, so every call passes its ClsVecL
 * arguments through the stack; inlined (with two smaller changes), the 16-light Blinn-Phong
 * pass took 0.84x the time (docs/PERFORMANCE.md, "Inlined lane helpers"). Inlining changes no
 * result: each expression keeps its own operations and contraction. Other compilers get plain
 * inline. */
#ifndef CLSHADE_FORCE_INLINE_H
#define CLSHADE_FORCE_INLINE_H

#if defined(__clang__)
#define CLS_FORCE_INLINE __attribute__((always_inline)) inline
#else
#define CLS_FORCE_INLINE inline
#endif

#endif /* CLSHADE_FORCE_INLINE_H */
