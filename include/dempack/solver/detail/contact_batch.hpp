#pragma once
// Four contacts at a time (private to the force loop). For the laws the study uses, each law has a
// lane-parallel twin (batch_kernel.inc) that performs, lane by lane, exactly the floating-point operations of
// its scalar evaluate() in the same order (the comments quote the scalar expression), so a batch
// gives the bits ContactModel::evaluate gives: tests/solver/test_batch_kernel.cpp checks this for
// every model of dispatch.hpp, pairs and walls, sticking and sliding, touching or not.
//
// Why: a contact costs five square roots and several divisions in a chain; one at a time they wait
// on each other, four at a time they overlap (and AVX2 does four in one instruction). A model
// whose laws have no twin (a user's own law) takes the scalar path; nothing else changes.
//
// Keep a twin in step with its law: the test fails on the first differing bit.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <tuple>
#include <type_traits>

#include <dempack/contact/cohesion/none.hpp>
#include <dempack/contact/cohesion/sjkr.hpp>
#include <dempack/contact/cohesion/sum.hpp>
#include <dempack/contact/cohesion/vdw.hpp>
#include <dempack/contact/contact_model.hpp>
#include <dempack/contact/normal/hertz.hpp>
#include <dempack/contact/normal/hooke.hpp>
#include <dempack/contact/rolling/cdt.hpp>
#include <dempack/contact/rolling/none.hpp>
#include <dempack/contact/tangential/history.hpp>
#include <dempack/contact/tangential/none.hpp>
#include <dempack/core/particle_system.hpp>
#include <dempack/solver/detail/simd_pack.hpp>
#include <dempack/solver/force_data.hpp>
#include <dempack/walls/box.hpp>

#if defined(DEMPACK_HAVE_SIMD_PACK)

namespace dempack::detail {

/// The pair-only constant a normal law may cache per pair (Hooke's k_n): computed with the law's
/// own function, so the cached value is the one evaluate() would compute.
template <class N>
double normal_pair_constant(const typename N::Params& p, double radius_eff, double mass_eff) {
  if constexpr (std::is_same_v<N, Hooke>) {
    return Hooke::stiffness(p, radius_eff, mass_eff);
  } else {
    (void)p, (void)radius_eff, (void)mass_eff;
    return 0.0;
  }
}

template <class History>
inline const Vec3& displacement_of(const History& h) noexcept {
  return h.tangential.displacement;
}

// The twins are inlined into the loops: their packs stay in registers.
#define DEMPACK_KERNEL_INLINE [[gnu::always_inline]] inline

// The kernel for AVX2: three-operand instructions on 256-bit registers (4 contacts), no FMA (a
// fused multiply-add would round differently from the scalar laws).
#pragma GCC push_options
#pragma GCC target("avx2")
namespace avx2 {
using KernelPack = Avx2Pack;
#include <dempack/solver/detail/batch_kernel.inc>
}  // namespace avx2
#pragma GCC pop_options

/// Whether the force loop evaluates `Model` a pack of contacts at a time (every law has a twin).
template <class Model>
inline constexpr bool batched_model = avx2::ModelTwin<Model>::available;

}  // namespace dempack::detail

#endif  // DEMPACK_HAVE_SIMD_PACK
