#pragma once
// Four doubles evaluated side by side (private to the force loop). The contact kernel computes
// four contacts at once with these: the divisions and square roots of the laws then overlap
// instead of waiting on each other. Every operation is the IEEE operation of the same name on each
// lane (add, sub, mul, div, sqrt are correctly rounded; negation and |x| flip or clear the sign
// bit), so a lane gives the bits the scalar code gives for the same expression.
//
// Avx2Pack (4 lanes in a 256-bit register) is compiled in a region for AVX2 only, so that the
// portable release build (baseline x86-64) can run it where the CPU has AVX2 (checked at run time;
// elsewhere the force loop stays scalar). It uses no FMA: a fused multiply-add rounds once where
// the scalar code rounds twice.
#include <cstddef>
#include <cstdint>

#if (defined(__x86_64__) || defined(__i386__)) && defined(__GNUC__) && !defined(DEMPACK_NO_SIMD)
#include <immintrin.h>
#define DEMPACK_HAVE_SIMD_PACK 1
#endif

#if defined(DEMPACK_HAVE_SIMD_PACK)


namespace dempack::detail {

// Compiled for AVX2 only (this region): used by the AVX2 instance of the kernel, which runs when
// the CPU has AVX2.
#pragma GCC push_options
#pragma GCC target("avx2")

// Every operation is forced inline: an out-of-line call costs a vzeroupper and the spill of every
// live 256-bit register around it.
#define DEMPACK_PACK_INLINE [[gnu::always_inline]] inline

struct Avx2Pack {
  __m256d v;

  static constexpr int width = 4;
  // Trivial (uninitialised, like a double): the implicit constructors of the kernel's structs of
  // packs are compiled without AVX2 and could not inline a non-trivial one.
  Avx2Pack() noexcept = default;
  DEMPACK_PACK_INLINE Avx2Pack(__m256d x) noexcept : v(x) {}   // NOLINT
  DEMPACK_PACK_INLINE Avx2Pack(double x) noexcept : v(_mm256_set1_pd(x)) {}   // NOLINT: broadcast
  DEMPACK_PACK_INLINE static Avx2Pack lanes(double a, double b, double c, double d) noexcept { return _mm256_set_pd(d, c, b, a); }
  DEMPACK_PACK_INLINE double lane(int k) const noexcept {
    alignas(32) double t[4];
    _mm256_store_pd(t, v);
    return t[k];
  }
  DEMPACK_PACK_INLINE void store(double* out) const noexcept { _mm256_storeu_pd(out, v); }
  DEMPACK_PACK_INLINE static Avx2Pack load(const double* a) noexcept { return _mm256_loadu_pd(a); }
  DEMPACK_PACK_INLINE static Avx2Pack gather(const double* base, const std::uint32_t* index) noexcept {
    return _mm256_set_pd(base[index[3]], base[index[2]], base[index[1]], base[index[0]]);
  }
  DEMPACK_PACK_INLINE static void gather3(const double* const* a, Avx2Pack& x, Avx2Pack& y, Avx2Pack& z) noexcept {
    const __m256d xy02 = _mm256_set_m128d(_mm_loadu_pd(a[2]), _mm_loadu_pd(a[0]));   // x0 y0 x2 y2
    const __m256d xy13 = _mm256_set_m128d(_mm_loadu_pd(a[3]), _mm_loadu_pd(a[1]));   // x1 y1 x3 y3
    x = _mm256_unpacklo_pd(xy02, xy13);
    y = _mm256_unpackhi_pd(xy02, xy13);
    z = _mm256_set_pd(a[3][2], a[2][2], a[1][2], a[0][2]);
  }
  DEMPACK_PACK_INLINE static void gather3(const double* base, const std::uint32_t* index, std::size_t stride, Avx2Pack& x,
                             Avx2Pack& y, Avx2Pack& z) noexcept {
    const double* a[4] = {base + stride * index[0], base + stride * index[1], base + stride * index[2],
                          base + stride * index[3]};
    gather3(a, x, y, z);
  }
  DEMPACK_PACK_INLINE static void scatter3(const Avx2Pack& x, const Avx2Pack& y, const Avx2Pack& z, double* base,
                              const std::uint32_t* index, std::size_t stride, int n) noexcept {
    double* a[4] = {base + stride * index[0], base + stride * index[1], base + stride * index[2],
                    base + stride * index[3]};
    scatter3(x, y, z, a, n);
  }
  DEMPACK_PACK_INLINE static void scatter3(const Avx2Pack& x, const Avx2Pack& y, const Avx2Pack& z, double* const* out,
                              int n) noexcept {
    const __m256d lo = _mm256_unpacklo_pd(x.v, y.v);   // x0 y0 x2 y2
    const __m256d hi = _mm256_unpackhi_pd(x.v, y.v);   // x1 y1 x3 y3
    const __m128d z01 = _mm256_castpd256_pd128(z.v), z23 = _mm256_extractf128_pd(z.v, 1);
    if (n > 0) {
      _mm_storeu_pd(out[0], _mm256_castpd256_pd128(lo));
      _mm_store_sd(out[0] + 2, z01);
    }
    if (n > 1) {
      _mm_storeu_pd(out[1], _mm256_castpd256_pd128(hi));
      _mm_storeh_pd(out[1] + 2, z01);
    }
    if (n > 2) {
      _mm_storeu_pd(out[2], _mm256_extractf128_pd(lo, 1));
      _mm_store_sd(out[2] + 2, z23);
    }
    if (n > 3) {
      _mm_storeu_pd(out[3], _mm256_extractf128_pd(hi, 1));
      _mm_storeh_pd(out[3] + 2, z23);
    }
  }
  /// All-ones in lanes [0, n), zero in the others.
  DEMPACK_PACK_INLINE static Avx2Pack first_lanes(int n) noexcept {
    return _mm256_cmp_pd(_mm256_set_pd(3, 2, 1, 0), _mm256_set1_pd(n), _CMP_LT_OQ);
  }
  DEMPACK_PACK_INLINE int bits() const noexcept { return _mm256_movemask_pd(v); }
  DEMPACK_PACK_INLINE static Avx2Pack mask(bool a, bool b, bool c, bool d) noexcept {
    return _mm256_castsi256_pd(_mm256_set_epi64x(d ? -1LL : 0LL, c ? -1LL : 0LL, b ? -1LL : 0LL, a ? -1LL : 0LL));
  }
};

DEMPACK_PACK_INLINE Avx2Pack operator+(Avx2Pack a, Avx2Pack b) noexcept { return _mm256_add_pd(a.v, b.v); }
DEMPACK_PACK_INLINE Avx2Pack operator-(Avx2Pack a, Avx2Pack b) noexcept { return _mm256_sub_pd(a.v, b.v); }
DEMPACK_PACK_INLINE Avx2Pack operator*(Avx2Pack a, Avx2Pack b) noexcept { return _mm256_mul_pd(a.v, b.v); }
DEMPACK_PACK_INLINE Avx2Pack operator/(Avx2Pack a, Avx2Pack b) noexcept { return _mm256_div_pd(a.v, b.v); }
DEMPACK_PACK_INLINE Avx2Pack operator-(Avx2Pack a) noexcept { return _mm256_xor_pd(a.v, _mm256_set1_pd(-0.0)); }
DEMPACK_PACK_INLINE Avx2Pack sqrt(Avx2Pack a) noexcept { return _mm256_sqrt_pd(a.v); }
DEMPACK_PACK_INLINE Avx2Pack abs(Avx2Pack a) noexcept { return _mm256_andnot_pd(_mm256_set1_pd(-0.0), a.v); }
DEMPACK_PACK_INLINE Avx2Pack operator>(Avx2Pack a, Avx2Pack b) noexcept { return _mm256_cmp_pd(a.v, b.v, _CMP_GT_OQ); }
DEMPACK_PACK_INLINE Avx2Pack operator<(Avx2Pack a, Avx2Pack b) noexcept { return _mm256_cmp_pd(a.v, b.v, _CMP_LT_OQ); }
DEMPACK_PACK_INLINE Avx2Pack operator>=(Avx2Pack a, Avx2Pack b) noexcept { return _mm256_cmp_pd(a.v, b.v, _CMP_GE_OQ); }
DEMPACK_PACK_INLINE Avx2Pack operator&(Avx2Pack a, Avx2Pack b) noexcept { return _mm256_and_pd(a.v, b.v); }
DEMPACK_PACK_INLINE Avx2Pack operator|(Avx2Pack a, Avx2Pack b) noexcept { return _mm256_or_pd(a.v, b.v); }
DEMPACK_PACK_INLINE Avx2Pack max(Avx2Pack a, Avx2Pack b) noexcept { return _mm256_max_pd(a.v, b.v); }
DEMPACK_PACK_INLINE Avx2Pack min(Avx2Pack a, Avx2Pack b) noexcept { return _mm256_min_pd(a.v, b.v); }
DEMPACK_PACK_INLINE Avx2Pack select(Avx2Pack m, Avx2Pack a, Avx2Pack b) noexcept { return _mm256_blendv_pd(b.v, a.v, m.v); }

#pragma GCC pop_options

/// Whether this CPU (and its operating system) runs AVX2 code; checked once.
inline bool cpu_has_avx2() noexcept {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}

}  // namespace dempack::detail

#endif  // DEMPACK_HAVE_SIMD_PACK
