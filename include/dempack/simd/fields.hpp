#pragma once
// A law's parameters and per-contact state, moved between their scalar form (X<double>: one
// contact, as stored) and their lane form (X<P>: one field per lane) without the law writing a
// loader. A law declares
//   template <class T> struct ParamsOf { T young_eff; ...; bool limit_force; };
//   template <class T> struct StateOf  { vec3_t<T> displacement; ... };
// as plain aggregates; these functions walk their fields in order (C++20 has no reflection: the
// fields are counted by aggregate initialisation and bound with a structured binding):
//   double  <-> P             a value per lane
//   bool    <-> bool          an option (ContactOptions), the same in every lane: taken from lane 0
//   bool    <-> mask          a per-contact flag
//   Vec3    <-> PackVec3<P>   a vector per lane
//   nested aggregates and std::tuple, field by field.
#include <cstddef>
#include <cstring>
#include <tuple>
#include <type_traits>
#include <utility>

#include <dempack/simd/pack.hpp>

#if defined(DEMPACK_HAVE_PACKS)

namespace dempack::simd {

namespace fields {

struct AnyField {
  template <class T>
  operator T() const noexcept;   // NOLINT: converts to any field type (never defined: unevaluated only)
};

template <class T, class... A>
constexpr std::size_t count() {
  if constexpr (requires { T{A{}..., AnyField{}}; })
    return count<T, A..., AnyField>();
  else
    return sizeof...(A);
}

/// The fields of aggregate `t`, as a tuple of references (up to 10 fields).
template <class T>
DEMPACK_LANES_INLINE constexpr auto tie(T& t) {
  constexpr std::size_t n = count<std::remove_cv_t<T>>();
  static_assert(n <= 10, "a law's ParamsOf / StateOf may have at most 10 fields (group them in structs)");
  if constexpr (n == 0) {
    return std::tuple<>{};
  } else if constexpr (n == 1) {
    auto& [a] = t;
    return std::tie(a);
  } else if constexpr (n == 2) {
    auto& [a, b] = t;
    return std::tie(a, b);
  } else if constexpr (n == 3) {
    auto& [a, b, c] = t;
    return std::tie(a, b, c);
  } else if constexpr (n == 4) {
    auto& [a, b, c, d] = t;
    return std::tie(a, b, c, d);
  } else if constexpr (n == 5) {
    auto& [a, b, c, d, e] = t;
    return std::tie(a, b, c, d, e);
  } else if constexpr (n == 6) {
    auto& [a, b, c, d, e, f] = t;
    return std::tie(a, b, c, d, e, f);
  } else if constexpr (n == 7) {
    auto& [a, b, c, d, e, f, g] = t;
    return std::tie(a, b, c, d, e, f, g);
  } else if constexpr (n == 8) {
    auto& [a, b, c, d, e, f, g, h] = t;
    return std::tie(a, b, c, d, e, f, g, h);
  } else if constexpr (n == 9) {
    auto& [a, b, c, d, e, f, g, h, i] = t;
    return std::tie(a, b, c, d, e, f, g, h, i);
  } else {
    auto& [a, b, c, d, e, f, g, h, i, j] = t;
    return std::tie(a, b, c, d, e, f, g, h, i, j);
  }
}

template <class T>
struct is_tuple : std::false_type {};
template <class... A>
struct is_tuple<std::tuple<A...>> : std::true_type {};

template <class T>
struct is_pack_vec3 : std::false_type {};
template <class P>
struct is_pack_vec3<PackVec3<P>> : std::true_type {};

template <class Tuple, std::size_t... K>
DEMPACK_LANES_INLINE auto tie_tuple(Tuple& t, std::index_sequence<K...>) {
  return std::tie(std::get<K>(t)...);
}

/// The fields of an aggregate or the elements of a std::tuple, as a tuple of references.
template <class T>
DEMPACK_LANES_INLINE auto as_tuple(T& t) {
  if constexpr (is_tuple<std::remove_cv_t<T>>::value) {
    return tie_tuple(t, std::make_index_sequence<std::tuple_size_v<std::remove_cv_t<T>>>{});
  } else {
    return tie(t);
  }
}

}  // namespace fields

template <class P, class Out, class In>
DEMPACK_LANES_INLINE void load_lanes(Out& out, const In* const* q) noexcept;
template <class P, class Out, class In>
DEMPACK_LANES_INLINE void store_lanes(const In& in, Out* const* out, int n) noexcept;

// Field K of every lane, then the next field (helpers of load_lanes and store_lanes; plain
// functions rather than lambdas, so that they are forced inline too).
template <class P, std::size_t K, class OutTuple, class In>
DEMPACK_LANES_INLINE void load_field(OutTuple& o, const In* const* q) noexcept {
  using Field = std::remove_cvref_t<decltype(std::get<K>(fields::as_tuple(*q[0])))>;
  const Field* f[P::width];
  for (int l = 0; l < P::width; ++l) f[l] = &std::get<K>(fields::as_tuple(*q[l]));
  load_lanes<P>(std::get<K>(o), f);
}
template <class P, class OutTuple, class In, std::size_t... K>
DEMPACK_LANES_INLINE void load_fields(OutTuple& o, const In* const* q, std::index_sequence<K...>) noexcept {
  (void)o, (void)q;   // a struct without fields (an empty state)
  (load_field<P, K>(o, q), ...);
}
template <class P, std::size_t K, class InTuple, class Out>
DEMPACK_LANES_INLINE void store_field(const InTuple& i, Out* const* out, int n) noexcept {
  using Field = std::remove_cvref_t<decltype(std::get<K>(fields::as_tuple(*out[0])))>;
  Field* f[P::width];
  for (int l = 0; l < P::width; ++l) f[l] = &std::get<K>(fields::as_tuple(*out[l]));
  store_lanes<P>(std::get<K>(i), f, n);
}
template <class P, class InTuple, class Out, std::size_t... K>
DEMPACK_LANES_INLINE void store_fields(const InTuple& i, Out* const* out, int n, std::index_sequence<K...>) noexcept {
  (void)i, (void)out, (void)n;   // a struct without fields (an empty state)
  (store_field<P, K>(i, out, n), ...);
}

/// out (lane form) from the scalar forms q[0..W) of the lanes.
template <class P, class Out, class In>
DEMPACK_LANES_INLINE void load_lanes(Out& out, const In* const* q) noexcept {
  constexpr int W = P::width;
  static_assert(W == 4, "lane loaders are written for 4 lanes");
  if constexpr (std::is_same_v<Out, P>) {
    static_assert(std::is_same_v<In, double>);
    // Through memory: `out = P::lanes(...)` here makes GCC 12 fail (internal error in
    // convert_move) in the AVX2 loops. The compiler emits the same inserts.
    const double v[W] = {*q[0], *q[1], *q[2], *q[3]};
    std::memcpy(&out.v, v, sizeof v);
  } else if constexpr (std::is_same_v<Out, typename P::mask_type>) {
    static_assert(std::is_same_v<In, bool>);
    out = P::mask_type::lanes(*q[0], *q[1], *q[2], *q[3]);
  } else if constexpr (fields::is_pack_vec3<Out>::value) {
    static_assert(std::is_same_v<In, Vec3>);
    const double* a[W] = {q[0]->data(), q[1]->data(), q[2]->data(), q[3]->data()};
    P::gather3(a, out.x, out.y, out.z);
  } else if constexpr (std::is_same_v<Out, In>) {   // an option (bool, or any non-lane value): lane 0's
    out = *q[0];
  } else {
    auto o = fields::as_tuple(out);
    static_assert(std::tuple_size_v<decltype(o)> == std::tuple_size_v<decltype(fields::as_tuple(*q[0]))>,
                  "the lane form and the scalar form of a law's struct must have the same fields");
    load_fields<P>(o, q, std::make_index_sequence<std::tuple_size_v<decltype(o)>>{});
  }
}

/// Lanes [0, n) of `in` (lane form) to their scalar forms out[l].
template <class P, class Out, class In>
DEMPACK_LANES_INLINE void store_lanes(const In& in, Out* const* out, int n) noexcept {
  constexpr int W = P::width;
  if constexpr (std::is_same_v<In, P>) {
    for (int l = 0; l < W && l < n; ++l) *out[l] = in.lane(l);
  } else if constexpr (std::is_same_v<In, typename P::mask_type>) {
    for (int l = 0; l < W && l < n; ++l) *out[l] = in.lane(l);
  } else if constexpr (fields::is_pack_vec3<In>::value) {
    double* a[W] = {out[0]->data(), out[1]->data(), out[2]->data(), out[3]->data()};
    P::scatter3(in.x, in.y, in.z, a, n);
  } else if constexpr (std::is_same_v<Out, In>) {
    for (int l = 0; l < W && l < n; ++l) *out[l] = in;
  } else {
    const auto i = fields::as_tuple(in);
    store_fields<P>(i, out, n, std::make_index_sequence<std::tuple_size_v<decltype(i)>>{});
  }
}

}  // namespace dempack::simd

#endif  // DEMPACK_HAVE_PACKS

namespace dempack::lanes {

template <class M, class S>
DEMPACK_LANES_INLINE S select_fields(const M& m, const S& a, const S& b) noexcept;

template <class M, class O, class X, std::size_t... K>
DEMPACK_LANES_INLINE void select_each(const M& m, O& o, const X& x, const X& y, std::index_sequence<K...>) noexcept {
  (void)m, (void)o, (void)x, (void)y;   // a struct without fields (an empty state)
  ((std::get<K>(o) = select_fields(m, std::get<K>(x), std::get<K>(y))), ...);
}

/// select(m, a, b) field by field, for a law's state: a where m, else b.
template <class M, class S>
DEMPACK_LANES_INLINE S select_fields(const M& m, const S& a, const S& b) noexcept {
  if constexpr (std::is_same_v<M, bool>) {
    return m ? a : b;
  } else {
#if defined(DEMPACK_HAVE_PACKS)
    if constexpr (requires { select(m, a, b); }) {
      return select(m, a, b);
    } else {
      S out = a;
      auto o = simd::fields::as_tuple(out);
      const auto x = simd::fields::as_tuple(a), y = simd::fields::as_tuple(b);
      select_each(m, o, x, y, std::make_index_sequence<std::tuple_size_v<decltype(o)>>{});
      return out;
    }
#else
    static_assert(std::is_same_v<M, bool>);
    return a;
#endif
  }
}

}  // namespace dempack::lanes
