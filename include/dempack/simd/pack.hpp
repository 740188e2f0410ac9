#pragma once
// The value types the contact laws are written over, and the one vocabulary they share.
//
// Every law is written once, as a template over a value type T:
//   T = double        one contact: the scalar path (ContactModel::evaluate, collide, analysis);
//   T = Pack4<Isa>    four contacts side by side: the batched force loop.
// Both speak the same small vocabulary, so one expression serves both:
//   + - * / and unary -, comparisons (giving mask_t<T>: bool, or a lane mask),
//   lanes::select(mask, a, b), lanes::any / all / none(mask), lanes::sqrt, cbrt, abs, min, max,
//   vec3_t<T> (Eigen's Vec3, or PackVec3<T>) with + - *, dot, cross, squaredNorm, norm, Zero().
// The named functions are in namespace dempack::lanes (overloaded for double, packs, masks and
// PackVec3), called qualified: lanes::sqrt(x). Kept out of namespace dempack itself, where sqrt or
// abs would clash with the C library's in code that says `using namespace dempack`.
// Every pack operation is the IEEE operation of the same name on each lane (add, sub, mul, div and
// sqrt are correctly rounded; negation and |x| flip or clear the sign bit; min and max are
// std::min and std::max lane by lane), so a lane gives the bits the scalar expression gives. No
// operation fuses a multiply and an add: an FMA rounds once where the scalar code rounds twice.
//
// Raw intrinsics live only here. The packs are GCC/Clang vector extensions: in a function
// compiled for baseline x86-64 they are two SSE2 halves, in one compiled for AVX2 (the force
// loop's AVX2 and AVX-512VL instances, picked at run time; the second is the same 4-lane pack with
// 32 registers instead of 16) one 256-bit register. Only sqrt and the lane-mask bits need the ISA
// by name; the Isa tag picks them.
//
// A pack never crosses a call between code compiled for different ISAs: a law compiled for
// baseline x86-64 returns a pack in memory, the AVX2 loop would expect it in a register. The
// batched loops are therefore flattened (every call in them inlined, the laws included, whether
// or not they are marked DEMPACK_LANES_INLINE), the AVX2 loops exist only in optimised builds
// (flatten needs the inliner), and the few AVX2 helpers below take their arguments by reference.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <utility>

#include <dempack/core/vec3.hpp>

#if defined(__GNUC__) && !defined(DEMPACK_NO_SIMD)
#define DEMPACK_HAVE_PACKS 1
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
// Only in optimised builds: there the batched loops are flattened, so no pack crosses a call
// between the AVX2 loop and code compiled for baseline x86-64. Unoptimised (-O0) builds inline
// nothing but always_inline functions, so they run the portable pack (the same bits) instead.
// DEMPACK_NO_AVX2 leaves the AVX2 instance out too (the asan preset does: the sanitizers check the
// portable instance of the same loop source, and the build takes a fraction of the time).
#if defined(__OPTIMIZE__) && !defined(DEMPACK_NO_AVX2)
#define DEMPACK_HAVE_AVX2_PACK 1
#endif
#endif
#endif

#if defined(__GNUC__)
// Pack operations and the built-in laws are forced inline: an out-of-line call costs the spill of
// every live register around it (and, from AVX2 code, a vzeroupper).
#define DEMPACK_LANES_INLINE [[gnu::always_inline]] inline
#else
#define DEMPACK_LANES_INLINE inline
#endif

namespace dempack {

// ---- the vocabulary on double (one contact) -------------------------------------------------
namespace lanes {
DEMPACK_LANES_INLINE double select(bool m, double a, double b) noexcept { return m ? a : b; }
DEMPACK_LANES_INLINE Vec3 select(bool m, const Vec3& a, const Vec3& b) noexcept { return m ? a : b; }
DEMPACK_LANES_INLINE bool any(bool m) noexcept { return m; }
DEMPACK_LANES_INLINE bool all(bool m) noexcept { return m; }
DEMPACK_LANES_INLINE bool none(bool m) noexcept { return !m; }
DEMPACK_LANES_INLINE double sqrt(double x) noexcept { return std::sqrt(x); }
DEMPACK_LANES_INLINE double abs(double x) noexcept { return std::abs(x); }
DEMPACK_LANES_INLINE double cbrt(double x) noexcept { return std::cbrt(x); }
DEMPACK_LANES_INLINE double min(double a, double b) noexcept { return std::min(a, b); }
DEMPACK_LANES_INLINE double max(double a, double b) noexcept { return std::max(a, b); }
}  // namespace lanes

#if defined(DEMPACK_HAVE_PACKS)

namespace simd {

/// ISA tags: which instructions a pack's sqrt and mask bits use.
struct Portable {};   ///< any target GCC or Clang compiles for
#if defined(DEMPACK_HAVE_AVX2_PACK)
struct Avx2 {};       ///< x86-64 with AVX2; only ever run where the CPU has it
#endif

using f64x4 = double __attribute__((vector_size(32)));
using f64x2 = double __attribute__((vector_size(16)));
using m64x4 = decltype(f64x4{} < f64x4{});   ///< lane masks: all ones or zero

namespace isa {
#if defined(DEMPACK_HAVE_AVX2_PACK)
// AVX2 instructions, callable from code of any ISA (arguments by reference: ABI-neutral); inlined
// into the AVX2 loop. They run only where the CPU has AVX2.
__attribute__((target("avx2"))) inline void sqrt(const f64x4& a, f64x4& r) noexcept {
  r = reinterpret_cast<f64x4>(_mm256_sqrt_pd(reinterpret_cast<__m256d>(a)));
}
__attribute__((target("avx2"))) inline int bits(const m64x4& m) noexcept {
  return _mm256_movemask_pd(reinterpret_cast<__m256d>(m));
}
#endif
DEMPACK_LANES_INLINE void portable_sqrt(const f64x4& a, f64x4& r) noexcept {
#if defined(__SSE2__)
  const __m128d lo = _mm_sqrt_pd(__m128d{a[0], a[1]}), hi = _mm_sqrt_pd(__m128d{a[2], a[3]});
  r = f64x4{lo[0], lo[1], hi[0], hi[1]};
#else
  for (int l = 0; l < 4; ++l) r[l] = std::sqrt(a[l]);
#endif
}
DEMPACK_LANES_INLINE int portable_bits(const m64x4& m) noexcept {
  return (m[0] != 0) | (m[1] != 0) << 1 | (m[2] != 0) << 2 | (m[3] != 0) << 3;
}
}  // namespace isa

template <class Isa>
struct Mask4 {
  m64x4 m;

  Mask4() noexcept = default;
  DEMPACK_LANES_INLINE explicit Mask4(const m64x4& x) noexcept : m(x) {}
  DEMPACK_LANES_INLINE Mask4(bool b) noexcept : m(m64x4{} - (b ? 1 : 0)) {}   // NOLINT: broadcast

  /// All-ones lanes where the flag is set.
  DEMPACK_LANES_INLINE static Mask4 lanes(bool a, bool b, bool c, bool d) noexcept {
    using lane = std::remove_cvref_t<decltype(m64x4{}[0])>;
    return Mask4(m64x4{-static_cast<lane>(a), -static_cast<lane>(b), -static_cast<lane>(c), -static_cast<lane>(d)});
  }
  /// Lane l's flag in bit l.
  DEMPACK_LANES_INLINE int bits() const noexcept {
#if defined(DEMPACK_HAVE_AVX2_PACK)
    if constexpr (std::is_same_v<Isa, Avx2>) return isa::bits(m);
#endif
    return isa::portable_bits(m);
  }
  DEMPACK_LANES_INLINE bool lane(int l) const noexcept { return m[l] != 0; }

  DEMPACK_LANES_INLINE friend Mask4 operator&(const Mask4& a, const Mask4& b) noexcept { return Mask4(a.m & b.m); }
  DEMPACK_LANES_INLINE friend Mask4 operator|(const Mask4& a, const Mask4& b) noexcept { return Mask4(a.m | b.m); }
  DEMPACK_LANES_INLINE friend Mask4 operator!(const Mask4& a) noexcept { return Mask4(~a.m); }
};

/// Four doubles, one per contact.
template <class Isa>
struct Pack4 {
  f64x4 v;

  static constexpr int width = 4;
  using mask_type = Mask4<Isa>;

  Pack4() noexcept = default;
  DEMPACK_LANES_INLINE explicit Pack4(const f64x4& x) noexcept : v(x) {}
  DEMPACK_LANES_INLINE Pack4(double x) noexcept : v(f64x4{x, x, x, x}) {}   // NOLINT: broadcast

  DEMPACK_LANES_INLINE static Pack4 lanes(double a, double b, double c, double d) noexcept {
    return Pack4(f64x4{a, b, c, d});
  }
  DEMPACK_LANES_INLINE static Pack4 load(const double* a) noexcept {
    f64x4 x;
    std::memcpy(&x, a, sizeof x);
    return Pack4(x);
  }
  DEMPACK_LANES_INLINE void store(double* out) const noexcept { std::memcpy(out, &v, sizeof v); }
  DEMPACK_LANES_INLINE double lane(int l) const noexcept { return v[l]; }
  /// base[index[l]] in lane l.
  DEMPACK_LANES_INLINE static Pack4 gather(const double* base, const std::uint32_t* index) noexcept {
    return lanes(base[index[0]], base[index[1]], base[index[2]], base[index[3]]);
  }
  /// The 3-vectors at a[0..3] (x, y, z consecutive), transposed into lanes: two 16-byte loads
  /// per pair of lanes for x and y.
  DEMPACK_LANES_INLINE static void gather3(const double* const* a, Pack4& x, Pack4& y, Pack4& z) noexcept {
    f64x2 a0, a1, a2, a3;
    std::memcpy(&a0, a[0], sizeof a0);
    std::memcpy(&a1, a[1], sizeof a1);
    std::memcpy(&a2, a[2], sizeof a2);
    std::memcpy(&a3, a[3], sizeof a3);
    const f64x4 xy02 = __builtin_shufflevector(a0, a2, 0, 1, 2, 3);   // x0 y0 x2 y2
    const f64x4 xy13 = __builtin_shufflevector(a1, a3, 0, 1, 2, 3);   // x1 y1 x3 y3
    x = Pack4(__builtin_shufflevector(xy02, xy13, 0, 4, 2, 6));
    y = Pack4(__builtin_shufflevector(xy02, xy13, 1, 5, 3, 7));
    z = lanes(a[0][2], a[1][2], a[2][2], a[3][2]);
  }
  /// The 3-vectors at base + stride index[l].
  DEMPACK_LANES_INLINE static void gather3(const double* base, const std::uint32_t* index, std::size_t stride,
                                           Pack4& x, Pack4& y, Pack4& z) noexcept {
    const double* a[4] = {base + stride * index[0], base + stride * index[1], base + stride * index[2],
                          base + stride * index[3]};
    gather3(a, x, y, z);
  }
  /// Lanes [0, n) of (x, y, z) to the 3-vectors at out[l]. The halves are taken by memcpy, which
  /// compiles to stores of the low half and to vextractf128 straight to memory for the high one.
  DEMPACK_LANES_INLINE static void scatter3(const Pack4& x, const Pack4& y, const Pack4& z, double* const* out,
                                            int n) noexcept {
    const f64x4 lo = __builtin_shufflevector(x.v, y.v, 0, 4, 2, 6);   // x0 y0 x2 y2
    const f64x4 hi = __builtin_shufflevector(x.v, y.v, 1, 5, 3, 7);   // x1 y1 x3 y3
    f64x2 xy02[2], xy13[2], zs[2];
    std::memcpy(xy02, &lo, sizeof lo);
    std::memcpy(xy13, &hi, sizeof hi);
    std::memcpy(zs, &z.v, sizeof z.v);
    const f64x2* xy[4] = {&xy02[0], &xy13[0], &xy02[1], &xy13[1]};
    for (int l = 0; l < 4; ++l) {
      if (l >= n) break;
      std::memcpy(out[l], xy[l], sizeof(f64x2));
      out[l][2] = zs[l / 2][l % 2];
    }
  }
  DEMPACK_LANES_INLINE static void scatter3(const Pack4& x, const Pack4& y, const Pack4& z, double* base,
                                            const std::uint32_t* index, std::size_t stride, int n) noexcept {
    double* a[4] = {base + stride * index[0], base + stride * index[1], base + stride * index[2],
                    base + stride * index[3]};
    scatter3(x, y, z, a, n);
  }
  /// All-ones in lanes [0, n).
  DEMPACK_LANES_INLINE static mask_type first_lanes(int n) noexcept {
    return mask_type(f64x4{0, 1, 2, 3} < static_cast<double>(n));
  }

  DEMPACK_LANES_INLINE friend Pack4 operator+(const Pack4& a, const Pack4& b) noexcept { return Pack4(a.v + b.v); }
  DEMPACK_LANES_INLINE friend Pack4 operator-(const Pack4& a, const Pack4& b) noexcept { return Pack4(a.v - b.v); }
  DEMPACK_LANES_INLINE friend Pack4 operator*(const Pack4& a, const Pack4& b) noexcept { return Pack4(a.v * b.v); }
  DEMPACK_LANES_INLINE friend Pack4 operator/(const Pack4& a, const Pack4& b) noexcept { return Pack4(a.v / b.v); }
  DEMPACK_LANES_INLINE friend Pack4 operator-(const Pack4& a) noexcept { return Pack4(-a.v); }
  DEMPACK_LANES_INLINE Pack4& operator+=(const Pack4& b) noexcept { return *this = *this + b; }
  DEMPACK_LANES_INLINE Pack4& operator-=(const Pack4& b) noexcept { return *this = *this - b; }
  DEMPACK_LANES_INLINE Pack4& operator*=(const Pack4& b) noexcept { return *this = *this * b; }
  DEMPACK_LANES_INLINE friend mask_type operator<(const Pack4& a, const Pack4& b) noexcept { return mask_type(a.v < b.v); }
  DEMPACK_LANES_INLINE friend mask_type operator>(const Pack4& a, const Pack4& b) noexcept { return mask_type(a.v > b.v); }
  DEMPACK_LANES_INLINE friend mask_type operator<=(const Pack4& a, const Pack4& b) noexcept { return mask_type(a.v <= b.v); }
  DEMPACK_LANES_INLINE friend mask_type operator>=(const Pack4& a, const Pack4& b) noexcept { return mask_type(a.v >= b.v); }

};

/// Lane numbers of the set bits of a 4-bit mask, in order, plus `base` (the rest is padding).
DEMPACK_LANES_INLINE void store_lane_numbers(unsigned mask, std::uint32_t base, std::uint32_t* out) noexcept {
  static constexpr std::uint8_t table[16][4] = {
      {0, 0, 0, 0}, {0, 0, 0, 0}, {1, 0, 0, 0}, {0, 1, 0, 0}, {2, 0, 0, 0}, {0, 2, 0, 0},
      {1, 2, 0, 0}, {0, 1, 2, 0}, {3, 0, 0, 0}, {0, 3, 0, 0}, {1, 3, 0, 0}, {0, 1, 3, 0},
      {2, 3, 0, 0}, {0, 2, 3, 0}, {1, 2, 3, 0}, {0, 1, 2, 3}};
  for (int l = 0; l < 4; ++l) out[l] = base + table[mask][l];
}

/// Three packs: a 3-vector per lane, with the member names of Eigen's Vec3 that the laws use.
template <class P>
struct PackVec3 {
  P x, y, z;

  DEMPACK_LANES_INLINE static PackVec3 Zero() noexcept { return {P(0.0), P(0.0), P(0.0)}; }   // NOLINT: Eigen's name
  DEMPACK_LANES_INLINE P dot(const PackVec3& b) const noexcept { return x * b.x + y * b.y + z * b.z; }
  DEMPACK_LANES_INLINE P squaredNorm() const noexcept { return x * x + y * y + z * z; }   // NOLINT: Eigen's name
  DEMPACK_LANES_INLINE P norm() const noexcept;
  DEMPACK_LANES_INLINE PackVec3 cross(const PackVec3& b) const noexcept {
    return {y * b.z - z * b.y, z * b.x - x * b.z, x * b.y - y * b.x};
  }
  DEMPACK_LANES_INLINE PackVec3& operator+=(const PackVec3& b) noexcept { return *this = *this + b; }
  DEMPACK_LANES_INLINE PackVec3& operator-=(const PackVec3& b) noexcept { return *this = *this - b; }
  DEMPACK_LANES_INLINE PackVec3& operator*=(const P& s) noexcept { return *this = *this * s; }

  DEMPACK_LANES_INLINE friend PackVec3 operator+(const PackVec3& a, const PackVec3& b) noexcept {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
  }
  DEMPACK_LANES_INLINE friend PackVec3 operator-(const PackVec3& a, const PackVec3& b) noexcept {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
  }
  DEMPACK_LANES_INLINE friend PackVec3 operator-(const PackVec3& a) noexcept { return {-a.x, -a.y, -a.z}; }
  DEMPACK_LANES_INLINE friend PackVec3 operator*(const PackVec3& a, const P& s) noexcept {
    return {a.x * s, a.y * s, a.z * s};
  }
  DEMPACK_LANES_INLINE friend PackVec3 operator*(const P& s, const PackVec3& a) noexcept {
    return {s * a.x, s * a.y, s * a.z};
  }
};

}  // namespace simd

namespace lanes {
template <class Isa>
DEMPACK_LANES_INLINE bool any(const simd::Mask4<Isa>& a) noexcept { return a.bits() != 0; }
template <class Isa>
DEMPACK_LANES_INLINE bool all(const simd::Mask4<Isa>& a) noexcept { return a.bits() == 15; }
template <class Isa>
DEMPACK_LANES_INLINE bool none(const simd::Mask4<Isa>& a) noexcept { return a.bits() == 0; }
template <class Isa>
DEMPACK_LANES_INLINE simd::Pack4<Isa> select(const simd::Mask4<Isa>& m, const simd::Pack4<Isa>& a,
                                             const simd::Pack4<Isa>& b) noexcept {
  return simd::Pack4<Isa>(m.m ? a.v : b.v);
}
template <class Isa>
DEMPACK_LANES_INLINE simd::Mask4<Isa> select(const simd::Mask4<Isa>& m, const simd::Mask4<Isa>& a,
                                             const simd::Mask4<Isa>& b) noexcept {
  return simd::Mask4<Isa>(m.m ? a.m : b.m);
}
template <class Isa>
DEMPACK_LANES_INLINE simd::Pack4<Isa> sqrt(const simd::Pack4<Isa>& a) noexcept {
  simd::Pack4<Isa> r;
#if defined(DEMPACK_HAVE_AVX2_PACK)
  if constexpr (std::is_same_v<Isa, simd::Avx2>) {
    simd::isa::sqrt(a.v, r.v);
    return r;
  }
#endif
  simd::isa::portable_sqrt(a.v, r.v);
  return r;
}
/// std::cbrt lane by lane: no ISA has a cube root, and calling the C library's per lane gives
/// each lane the scalar bits (the JKR law needs one per contact).
template <class Isa>
DEMPACK_LANES_INLINE simd::Pack4<Isa> cbrt(const simd::Pack4<Isa>& a) noexcept {
  simd::Pack4<Isa> r;
  for (int l = 0; l < 4; ++l) r.v[l] = std::cbrt(a.v[l]);
  return r;
}
/// |x|: the sign bit cleared (also of -0 and NaN), as std::abs does.
template <class Isa>
DEMPACK_LANES_INLINE simd::Pack4<Isa> abs(const simd::Pack4<Isa>& a) noexcept {
  using u64x4 = unsigned long long __attribute__((vector_size(32)));
  return simd::Pack4<Isa>(reinterpret_cast<simd::f64x4>(reinterpret_cast<u64x4>(a.v) & (~0ull >> 1)));
}
/// std::min and std::max lane by lane: min(a, b) = b < a ? b : a, max(a, b) = a < b ? b : a.
template <class Isa>
DEMPACK_LANES_INLINE simd::Pack4<Isa> min(const simd::Pack4<Isa>& a, const simd::Pack4<Isa>& b) noexcept {
  return select(b < a, b, a);
}
template <class Isa>
DEMPACK_LANES_INLINE simd::Pack4<Isa> max(const simd::Pack4<Isa>& a, const simd::Pack4<Isa>& b) noexcept {
  return select(a < b, b, a);
}
template <class P>
DEMPACK_LANES_INLINE simd::PackVec3<P> select(const typename P::mask_type& m, const simd::PackVec3<P>& a,
                                              const simd::PackVec3<P>& b) noexcept {
  return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}
}  // namespace lanes

template <class P>
DEMPACK_LANES_INLINE P simd::PackVec3<P>::norm() const noexcept {
  return lanes::sqrt(squaredNorm());
}

#endif  // DEMPACK_HAVE_PACKS

/// The 3-vector of a value type: Eigen's Vec3 for double, three packs for a pack.
template <class T>
struct Vec3Type {
#if defined(DEMPACK_HAVE_PACKS)
  using type = simd::PackVec3<T>;
#endif
};
template <>
struct Vec3Type<double> {
  using type = Vec3;
};
template <class T>
using vec3_t = typename Vec3Type<T>::type;

/// The result of comparing two T: bool, or a lane mask.
template <class T>
using mask_t = decltype(std::declval<T>() < std::declval<T>());

/// Whether T is the scalar value type.
template <class T>
inline constexpr bool is_scalar_v = std::is_same_v<T, double>;

}  // namespace dempack
