#pragma once
// Four contacts at a time (private to the force loop). The laws are written once, over a value
// type (concepts.hpp); the batched loops (batch_kernel.inc) evaluate a lane model's
// ContactModel::evaluate on packs of four contacts, and every lane performs the IEEE operations of
// the scalar evaluation in the same order, so a batch gives the bits one contact at a time gives:
// tests/solver/test_batch_kernel.cpp checks this for every model of the model table, pairs and
// walls, sticking and sliding, touching or not.
//
// Why: a contact costs five square roots and several divisions in a chain; one at a time they wait
// on each other, four at a time they overlap (and AVX2 does four in one instruction). A model with
// a law written for double only takes the scalar loops; nothing else changes.
//
// The loops are compiled from one source up to three times: for AVX-512VL and for AVX2 (regions
// compiled for them, the first the CPU has picked at run time) and portable (baseline
// instructions; the batched path where there is no AVX2 pack, and the reference the test compares
// on every machine).
#include <memory>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include <dempack/contact/concepts.hpp>
#include <dempack/contact/contact_model.hpp>
#include <dempack/contact/geometry.hpp>
#include <dempack/core/particle_system.hpp>
#include <dempack/simd/fields.hpp>
#include <dempack/simd/pack.hpp>
#include <dempack/solver/force_data.hpp>
#include <dempack/walls/box.hpp>

#if defined(DEMPACK_HAVE_PACKS)

namespace dempack::detail {

/// Whether the force loop evaluates `Model` a pack of contacts at a time.
template <class Model>
inline constexpr bool batched_model = requires { Model::lane_model; } && Model::lane_model;

// The loops are inlined into their callers' ISA: their packs stay in registers.
#define DEMPACK_KERNEL_INLINE [[gnu::always_inline]] inline

namespace portable {
using KernelPack = simd::Pack4<simd::Portable>;
#include <dempack/solver/detail/batch_kernel.inc>
}  // namespace portable

#if defined(DEMPACK_HAVE_AVX2_PACK)
// Three-operand instructions on 256-bit registers (4 contacts), no FMA (a fused multiply-add would
// round differently from the scalar laws).
#pragma GCC push_options
#pragma GCC target("avx2")
namespace avx2 {
using KernelPack = simd::Pack4<simd::Avx2>;
#include <dempack/solver/detail/batch_kernel.inc>
}  // namespace avx2
#pragma GCC pop_options

/// Whether this CPU (and its operating system) runs AVX2 code; checked once.
inline bool cpu_has_avx2() noexcept {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}

// GCC only: the region needs its optimize pragma (below), which Clang does not have.
#if !defined(DEMPACK_NO_AVX512) && !defined(__clang__)
#define DEMPACK_HAVE_AVX512_LOOPS 1
// The AVX2 loops again, with AVX-512VL's encodings: the same 4-lane pack on 256-bit registers, but
// 32 of them instead of 16. A law over 3-vectors needs more than 16, and the AVX2 instance keeps
// about 30% of its vector instructions on the stack; this one spills less (on an Intel Xeon, the
// Hooke and cohesive beds 3-12% faster, Hertz within the noise; BENCHMARKS.md). No pack is wider,
// so there is no 512-bit arithmetic. AVX-512F brings FMA, which would round differently from the
// scalar laws: contraction is off here whatever flags the includer compiles with.
#pragma GCC push_options
#pragma GCC target("avx2,avx512f,avx512vl,avx512dq")
#pragma GCC optimize("fp-contract=off")
namespace avx512 {
using KernelPack = simd::Pack4<simd::Avx2>;
#include <dempack/solver/detail/batch_kernel.inc>
}  // namespace avx512
#pragma GCC pop_options

/// Whether this CPU (and its operating system) runs AVX-512F, VL and DQ code; checked once.
inline bool cpu_has_avx512() noexcept {
  static const bool has = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
                          __builtin_cpu_supports("avx512dq");
  return has;
}
#endif
#endif

}  // namespace dempack::detail

#endif  // DEMPACK_HAVE_PACKS
