#pragma once
// VTI_SIMD_CLONES: compile a hot function twice, for AVX2 and for the baseline x86-64 ISA, and
// pick the one the CPU supports when the program loads (GCC/Clang function multiversioning).
// The build stays portable (no -march=native). FMA is deliberately not enabled: AVX2's wider
// multiplies and adds round every lane exactly as SSE2 does, so both clones give the same bits
// and results do not depend on the machine.
//
// A helper that a cloned function calls is compiled once, for the baseline, unless it is inlined
// into the clone: VTI_INLINE_INTO_CLONES on the helper makes sure it is.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(VTI_NO_SIMD_CLONES)
#define VTI_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#define VTI_INLINE_INTO_CLONES __attribute__((always_inline)) inline
#else
#define VTI_SIMD_CLONES
#define VTI_INLINE_INTO_CLONES inline
#endif
