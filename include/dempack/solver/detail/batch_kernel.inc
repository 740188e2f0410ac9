// The lane-parallel kernel (private): the twins of the laws, the batch geometry and the batched
// pair and wall loops, written for a pack type `KernelPack` and included by contact_batch.hpp in a
// region compiled for AVX2 (picked at run time). No include guard and no includes of its own:
// contact_batch.hpp includes what it needs first, then this file inside its namespace.
//
// Every expression quotes the scalar one it mirrors: a lane performs the same IEEE operations in
// the same order, so it gives the same bits.

/// Lanes of a parameter: field(q[l]) for each lane l (q: one parameter set per lane).
template <class P, class T, class F>
DEMPACK_KERNEL_INLINE P lanes_of(const T* const* q, F field) noexcept {
  alignas(64) double v[P::width];
  for (int l = 0; l < P::width; ++l) v[l] = field(*q[l]);
  return P::load(v);
}

/// All-ones lanes where flag(q[l]) is true.
template <class P, class T, class F>
DEMPACK_KERNEL_INLINE P mask_of(const T* const* q, F flag) noexcept {
  alignas(64) double v[P::width];
  const double ones = std::bit_cast<double>(~std::uint64_t{0});
  for (int l = 0; l < P::width; ++l) v[l] = flag(*q[l]) ? ones : 0.0;
  return P::load(v);
}

/// ContactGeometry, one pack of lanes.
template <class P>
struct BatchGeometry {
  P nx, ny, nz;          // normal, from j (the wall) to i
  P distance, overlap;
  P radius_i, radius_j;  // radius_j = 0 at a wall
  P radius_eff, mass_eff;
  P arm_i, arm_j;
  P v_normal;
  P sx, sy, sz;          // v_slip
  P wx, wy, wz;          // w_rel
  P touching;            // mask
  double dt;
  bool wall;
};

/// NormalResult, one pack of lanes.
template <class P>
struct BatchNormal {
  P fn_elastic, fn_damping, kn, kt, gamma_t;
};

/// The twin of a law; defined below for the laws that have one.
template <class Law>
struct Twin;

template <class Law>
concept HasTwin = requires { Twin<Law>::available; };

// ---- normal laws --------------------------------------------------------------------------

template <>
struct Twin<Hertz> {
  static constexpr bool available = true;
  template <class P>
  struct Lanes {
    P young_eff, shear_eff, damping_factor, tangential_root_factor, limit_force;
  };
  template <class P>
  DEMPACK_KERNEL_INLINE static Lanes<P> load(const Hertz::Params* const* q) noexcept {
    return {lanes_of<P>(q, [](const auto& x) { return x.young_eff; }),
            lanes_of<P>(q, [](const auto& x) { return x.shear_eff; }),
            lanes_of<P>(q, [](const auto& x) { return x.damping_factor; }),
            lanes_of<P>(q, [](const auto& x) { return x.tangential_root_factor; }),
            mask_of<P>(q, [](const auto& x) { return x.limit_force; })};
  }
  template <class P>
  DEMPACK_KERNEL_INLINE static BatchNormal<P> evaluate(const Lanes<P>& p, const BatchGeometry<P>& g) noexcept {
    const P s = sqrt(g.radius_eff * g.overlap);          // sqrt(R* delta)
    const P sn = P(2.0) * p.young_eff * s;               // 2.0 * Y* * s
    const P st = P(8.0) * p.shear_eff * s;               // 8.0 * G* * s
    BatchNormal<P> r;
    r.kn = P(4.0 / 3.0) * p.young_eff * s;               // (4.0 / 3.0) * Y* * s
    r.kt = st;
    const P root = sqrt(sn * g.mass_eff);                // sqrt(S_n m*)
    r.gamma_t = p.tangential_root_factor * root;
    const P gamma_n = p.damping_factor * root;
    r.fn_elastic = r.kn * g.overlap;
    r.fn_damping = -gamma_n * g.v_normal;                // -gamma_n * v_n
    const P clamp = p.limit_force & (r.fn_elastic + r.fn_damping < P(0.0));
    r.fn_damping = select(clamp, -r.fn_elastic, r.fn_damping);
    return r;
  }
};

template <>
struct Twin<Hooke> {
  static constexpr bool available = true;
  template <class P>
  struct Lanes {
    P damping_factor, tangential_factor, limit_force;
  };
  template <class P>
  DEMPACK_KERNEL_INLINE static Lanes<P> load(const Hooke::Params* const* q) noexcept {
    return {lanes_of<P>(q, [](const auto& x) { return x.damping_factor; }),
            lanes_of<P>(q, [](const auto& x) { return x.tangential_factor; }),
            mask_of<P>(q, [](const auto& x) { return x.limit_force; })};
  }
  /// k_n per lane is Hooke::stiffness(params, R*, m*), which depends on the pair only: the caller
  /// computes it once per pair with that function (normal_pair_constant) and passes it in.
  template <class P>
  DEMPACK_KERNEL_INLINE static BatchNormal<P> evaluate(const Lanes<P>& p, const BatchGeometry<P>& g,
                                                     const P& kn) noexcept {
    BatchNormal<P> r;
    r.kn = kn;
    r.kt = r.kn;
    const P root = sqrt(g.mass_eff * r.kn);
    r.gamma_t = p.tangential_factor * root;
    r.fn_elastic = r.kn * g.overlap;
    r.fn_damping = -p.damping_factor * root * g.v_normal;   // -damping_factor * root * v_n
    const P clamp = p.limit_force & (r.fn_elastic + r.fn_damping < P(0.0));
    r.fn_damping = select(clamp, -r.fn_elastic, r.fn_damping);
    return r;
  }
};

// ---- tangential laws ----------------------------------------------------------------------

template <>
struct Twin<TangentialHistory> {
  static constexpr bool available = true;
  static constexpr bool has_state = true;
  /// Updates the displacement (x, y, z) and returns the force (fx, fy, fz), as evaluate().
  template <class P>
  DEMPACK_KERNEL_INLINE static void evaluate(const BatchGeometry<P>& g, const BatchNormal<P>& nr, const P& limit,
                                           P& x, P& y, P& z, P& fx, P& fy, P& fz) noexcept {
    const P dt(g.dt);
    x = x + g.sx * dt;                                     // xi += v_slip * dt
    y = y + g.sy * dt;
    z = z + g.sz * dt;
    const P t = x * g.nx + y * g.ny + z * g.nz;            // xi . n
    x = x - t * g.nx;                                      // xi -= (xi . n) n
    y = y - t * g.ny;
    z = z - t * g.nz;
    const P kt2 = nr.kt * nr.kt;
    const P spring2 = kt2 * (x * x + y * y + z * z);       // kt2 * xi.squaredNorm()
    const P slide = spring2 > limit * limit;
    const P stick_x = -nr.kt * x - nr.gamma_t * g.sx;      // -kt xi - gamma_t v_slip
    const P stick_y = -nr.kt * y - nr.gamma_t * g.sy;
    const P stick_z = -nr.kt * z - nr.gamma_t * g.sz;
    fx = stick_x;
    fy = stick_y;
    fz = stick_z;
    if (slide.bits() != 0) {   // a lane slides (rare once a bed is settled): root and division
      const P scale = limit / sqrt(spring2);               // coulomb_limit / spring
      x = select(slide, x * scale, x);                     // xi *= scale
      y = select(slide, y * scale, y);
      z = select(slide, z * scale, z);
      fx = select(slide, -nr.kt * x, fx);                  // -kt xi
      fy = select(slide, -nr.kt * y, fy);
      fz = select(slide, -nr.kt * z, fz);
    }
  }
};

template <>
struct Twin<NoTangential> {
  static constexpr bool available = true;
  static constexpr bool has_state = false;
  template <class P>
  DEMPACK_KERNEL_INLINE static void evaluate(const BatchGeometry<P>&, const BatchNormal<P>&, const P&, P&, P&, P&,
                                           P& fx, P& fy, P& fz) noexcept {
    fx = fy = fz = P(0.0);
  }
};

// ---- rolling laws -------------------------------------------------------------------------

template <>
struct Twin<RollingCdt> {
  static constexpr bool available = true;
  template <class P>
  using Lanes = P;   // mu_r
  template <class P>
  DEMPACK_KERNEL_INLINE static P load(const RollingCdt::Params* const* q) noexcept {
    return lanes_of<P>(q, [](const auto& x) { return x.rolling_friction; });
  }
  template <class P>
  DEMPACK_KERNEL_INLINE static void torque(const P& mu_r, const BatchGeometry<P>& g, const BatchNormal<P>& nr, P& mx,
                                         P& my, P& mz) noexcept {
    const P w = sqrt(g.wx * g.wx + g.wy * g.wy + g.wz * g.wz);    // |w_rel|
    const P s = mu_r * nr.fn_elastic * g.radius_eff / w;           // mu_r * fn_elastic * R* / w
    mx = s * g.wx;
    my = s * g.wy;
    mz = s * g.wz;
    const P t = mx * g.nx + my * g.ny + mz * g.nz;                 // m -= (m . n) n
    mx = mx - t * g.nx;
    my = my - t * g.ny;
    mz = mz - t * g.nz;
    const P nonzero = w > P(0.0);                                  // w == 0 (or NaN): no torque
    mx = select(nonzero, mx, P(0.0));
    my = select(nonzero, my, P(0.0));
    mz = select(nonzero, mz, P(0.0));
  }
};

template <>
struct Twin<NoRolling> {
  static constexpr bool available = true;
  template <class P>
  using Lanes = int;
  template <class P>
  DEMPACK_KERNEL_INLINE static int load(const NoRolling::Params* const*) noexcept {
    return 0;
  }
  template <class P>
  DEMPACK_KERNEL_INLINE static void torque(int, const BatchGeometry<P>&, const BatchNormal<P>&, P& mx, P& my,
                                         P& mz) noexcept {
    mx = my = mz = P(0.0);
  }
};

// ---- cohesion laws ------------------------------------------------------------------------

template <>
struct Twin<NoCohesion> {
  static constexpr bool available = true;
  template <class P>
  using Lanes = int;
  template <class P>
  DEMPACK_KERNEL_INLINE static int load(const NoCohesion::Params* const*) noexcept {
    return 0;
  }
  template <class P>
  DEMPACK_KERNEL_INLINE static P force(int, const BatchGeometry<P>&) noexcept {
    return P(0.0);
  }
};

template <>
struct Twin<SimplifiedJkr> {
  static constexpr bool available = true;
  template <class P>
  struct Lanes {
    P energy_density, sjkr2_area;
  };
  template <class P>
  DEMPACK_KERNEL_INLINE static Lanes<P> load(const SimplifiedJkr::Params* const* q) noexcept {
    return {lanes_of<P>(q, [](const auto& x) { return x.energy_density; }),
            mask_of<P>(q, [](const auto& x) { return x.sjkr2_area; })};
  }
  template <class P>
  DEMPACK_KERNEL_INLINE static P force(const Lanes<P>& p, const BatchGeometry<P>& g) noexcept {
    const P d = g.overlap;
    P area;
    if (g.wall) {
      // sjkr2 ? 2 * pi * R_i * d : pi * (2 * R_i * d - d * d)
      area = select(p.sjkr2_area, P(2 * pi) * g.radius_i * d, P(pi) * (P(2.0) * g.radius_i * d - d * d));
    } else {
      const P r = g.distance, ri = g.radius_i, rj = g.radius_j;
      // sjkr2 ? 4 * pi * R* * d : -0.25 * pi * (r - ri - rj) * (r + ri - rj) * (r - ri + rj) * (r + ri + rj) / (r * r)
      const P geometric = P(-0.25 * pi) * (r - ri - rj) * (r + ri - rj) * (r - ri + rj) * (r + ri + rj) / (r * r);
      area = select(p.sjkr2_area, P(4 * pi) * g.radius_eff * d, geometric);
    }
    area = select(g.touching, area, P(0.0));
    return -p.energy_density * area;   // -k * A
  }
};

template <>
struct Twin<VanDerWaals> {
  static constexpr bool available = true;
  template <class P>
  struct Lanes {
    P hamaker_constant, min_separation, cutoff_gap;
  };
  template <class P>
  DEMPACK_KERNEL_INLINE static Lanes<P> load(const VanDerWaals::Params* const* q) noexcept {
    return {lanes_of<P>(q, [](const auto& x) { return x.hamaker_constant; }),
            lanes_of<P>(q, [](const auto& x) { return x.min_separation; }),
            lanes_of<P>(q, [](const auto& x) { return x.cutoff_gap; })};
  }
  template <class P>
  DEMPACK_KERNEL_INLINE static P force(const Lanes<P>& p, const BatchGeometry<P>& g) noexcept {
    const P gap = -g.overlap;                                             // h = gap()
    const P h = select(gap < p.min_separation, p.min_separation, gap);   // std::max(h, h_min)
    const P a = p.hamaker_constant, ri = g.radius_i;
    P f;
    if (g.wall) {
      const P q = h * (h + P(2.0) * ri);                                  // h (h + 2 R_i)
      f = P(-2.0) * a * ri * ri * ri / (P(3.0) * q * q);                  // -2 A R^3 / (3 q q)
    } else {
      const P rj = g.radius_j;
      const P s1 = h * (h + P(2.0) * (ri + rj));                          // h (h + 2 (ri + rj))
      const P s2 = s1 + P(4.0) * ri * rj;
      const P rr = ri * rj;
      // -(A / 6.0) * 64.0 * rr * rr * rr * (h + ri + rj) / (s1 * s1 * s2 * s2)
      f = -(a / P(6.0)) * P(64.0) * rr * rr * rr * (h + ri + rj) / (s1 * s1 * s2 * s2);
    }
    return select(gap > p.cutoff_gap, P(0.0), f);                         // beyond h_max: 0
  }
};

// Only when every part has a twin: a sum with a user's own law takes the scalar path.
template <class... Laws>
  requires(HasTwin<Laws> && ...)
struct Twin<CohesionSum<Laws...>> {
  static constexpr bool available = true;
  template <class P>
  using Lanes = std::tuple<typename Twin<Laws>::template Lanes<P>...>;
  template <class P>
  DEMPACK_KERNEL_INLINE static Lanes<P> load(const typename CohesionSum<Laws...>::Params* const* q) noexcept {
    return load_parts<P>(q, std::index_sequence_for<Laws...>{});
  }
  /// Forces add as the scalar fold does: F1 + (F2 + (... + 0.0)).
  template <class P>
  DEMPACK_KERNEL_INLINE static P force(const Lanes<P>& p, const BatchGeometry<P>& g) noexcept {
    return sum_from<0, P>(p, g);
  }

 private:
  template <class P, std::size_t... I>
  DEMPACK_KERNEL_INLINE static Lanes<P> load_parts(const typename CohesionSum<Laws...>::Params* const* q,
                                                 std::index_sequence<I...>) noexcept {
    return Lanes<P>{load_part<P, I>(q)...};
  }
  template <class P, std::size_t I>
  DEMPACK_KERNEL_INLINE static auto load_part(const typename CohesionSum<Laws...>::Params* const* q) noexcept {
    using Law = std::tuple_element_t<I, std::tuple<Laws...>>;
    const typename Law::Params* part[P::width];
    for (int l = 0; l < P::width; ++l) part[l] = &std::get<I>(q[l]->parts);
    return Twin<Law>::template load<P>(part);
  }
  template <std::size_t I, class P>
  DEMPACK_KERNEL_INLINE static P sum_from(const Lanes<P>& p, const BatchGeometry<P>& g) noexcept {
    if constexpr (I == sizeof...(Laws)) {
      return P(0.0);
    } else {
      using Law = std::tuple_element_t<I, std::tuple<Laws...>>;
      return Twin<Law>::force(std::get<I>(p), g) + sum_from<I + 1, P>(p, g);
    }
  }
};

// ---- the composed model -------------------------------------------------------------------

template <class Model>
struct ModelTwin {
  static constexpr bool available = false;
};

template <class N, class T, class C, class R>
  requires(HasTwin<N> && HasTwin<T> && HasTwin<C> && HasTwin<R>)
struct ModelTwin<ContactModel<N, T, C, R>> {
  using Model = ContactModel<N, T, C, R>;
  static constexpr bool available = true;   // the requires clause: every law has a twin
  static constexpr bool has_state = Twin<T>::has_state;
  static constexpr bool needs_constant = std::is_same_v<N, Hooke>;   // k_n cached per pair

  /// PairForce and history of a pack of contacts.
  template <class P>
  struct Out {
    P fx, fy, fz, tix, tiy, tiz, tjx, tjy, tjz, normal_force;
    P xx, xy, xz;   // tangential displacement after the contact (the state to keep)
  };

  /// The parameters of a pack of lanes (or of one material pair, broadcast).
  template <class P>
  struct Lanes {
    typename Twin<N>::template Lanes<P> normal;
    typename Twin<C>::template Lanes<P> cohesion;
    typename Twin<R>::template Lanes<P> rolling;
    P friction, keep;
  };
  template <class P>
  DEMPACK_KERNEL_INLINE static Lanes<P> load(const typename Model::Params* const* q) noexcept {
    const typename N::Params* np[P::width];
    const typename C::Params* cp[P::width];
    const typename R::Params* rp[P::width];
    for (int l = 0; l < P::width; ++l) {
      np[l] = &q[l]->normal;
      cp[l] = &q[l]->cohesion;
      rp[l] = &q[l]->rolling;
    }
    return {Twin<N>::template load<P>(np), Twin<C>::template load<P>(cp), Twin<R>::template load<P>(rp),
            lanes_of<P>(q, [](const auto& x) { return x.friction; }),
            mask_of<P>(q, [](const auto& x) { return x.keep_history_until_rebuild; })};
  }

  /// ContactModel::evaluate on a pack of lanes; (xx, xy, xz) is the tangential state going in.
  /// `kn_cache` is the Hooke k_n of each lane (ignored for Hertz).
  template <class P>
  DEMPACK_KERNEL_INLINE static Out<P> evaluate(const Lanes<P>& lp, const BatchGeometry<P>& g, const P& xx,
                                             const P& xy, const P& xz, const P& kn_cache) noexcept {
    const P& friction = lp.friction;
    const P& keep = lp.keep;
    const P f_coh = Twin<C>::force(lp.cohesion, g);
    BatchNormal<P> nr;
    if constexpr (std::is_same_v<N, Hooke>) {
      nr = Twin<Hooke>::evaluate(lp.normal, g, kn_cache);
    } else {
      (void)kn_cache;
      nr = Twin<N>::evaluate(lp.normal, g);
    }
    const P fn_law = nr.fn_elastic + nr.fn_damping;                       // nr.total()
    const P fn_for_limit = C::adds_to_coulomb_limit ? fn_law + f_coh : fn_law;
    const P coulomb_limit = friction * abs(fn_for_limit);
    Out<P> o;
    P x = xx, y = xy, z = xz, ftx, fty, ftz;
    Twin<T>::evaluate(g, nr, coulomb_limit, x, y, z, ftx, fty, ftz);
    P mx, my, mz;
    Twin<R>::torque(lp.rolling, g, nr, mx, my, mz);

    const P fn = fn_law + f_coh;                                          // normal_force
    const P ncx = g.ny * ftz - g.nz * fty;                                // n x ft
    const P ncy = g.nz * ftx - g.nx * ftz;
    const P ncz = g.nx * fty - g.ny * ftx;
    const P& t = g.touching;
    // Touching: fn n + ft, -c_i (n x ft) - M, -c_j (n x ft) + M. Not: f_coh n, no torque.
    o.fx = select(t, fn * g.nx + ftx, f_coh * g.nx);
    o.fy = select(t, fn * g.ny + fty, f_coh * g.ny);
    o.fz = select(t, fn * g.nz + ftz, f_coh * g.nz);
    o.normal_force = select(t, fn, f_coh);
    o.tix = select(t, -g.arm_i * ncx - mx, P(0.0));
    o.tiy = select(t, -g.arm_i * ncy - my, P(0.0));
    o.tiz = select(t, -g.arm_i * ncz - mz, P(0.0));
    o.tjx = select(t, -g.arm_j * ncx + mx, P(0.0));
    o.tjy = select(t, -g.arm_j * ncy + my, P(0.0));
    o.tjz = select(t, -g.arm_j * ncz + mz, P(0.0));
    // History: updated while touching; otherwise reset, or kept (LIGGGHTS 3.8 mode).
    o.xx = select(t, x, select(keep, xx, P(0.0)));
    o.xy = select(t, y, select(keep, xy, P(0.0)));
    o.xz = select(t, z, select(keep, xz, P(0.0)));
    return o;
  }
};

/// Pair geometry of a pack of lanes, as pair_geometry(): d = x_i - x_j, r2 = |d|^2 (the same bits the
/// caller tested), the pair's R* and m* (computed as pair_geometry computes them).
template <class P>
DEMPACK_KERNEL_INLINE BatchGeometry<P> batch_pair_geometry(const P& dx, const P& dy, const P& dz, const P& r2,
                                                         const P& ri, const P& rj, const P& r_eff, const P& m_eff,
                                                         const P* vi, const P* vj, const P* wi, const P* wj,
                                                         double dt) noexcept {
  BatchGeometry<P> g;
  const P r = sqrt(r2);
  const P inv_r = P(1.0) / r;                     // normal = d * (1.0 / r)
  g.nx = dx * inv_r;
  g.ny = dy * inv_r;
  g.nz = dz * inv_r;
  g.distance = r;
  g.overlap = ri + rj - r;
  g.radius_i = ri;
  g.radius_j = rj;
  g.radius_eff = r_eff;
  g.mass_eff = m_eff;
  g.arm_i = ri - P(0.5) * g.overlap;
  g.arm_j = rj - P(0.5) * g.overlap;
  const P vrx = vi[0] - vj[0], vry = vi[1] - vj[1], vrz = vi[2] - vj[2];
  g.v_normal = vrx * g.nx + vry * g.ny + vrz * g.nz;
  const P vtx = vrx - g.v_normal * g.nx, vty = vry - g.v_normal * g.ny, vtz = vrz - g.v_normal * g.nz;
  const P cx = g.arm_i * wi[0] + g.arm_j * wj[0];   // (c_i w_i + c_j w_j) x n
  const P cy = g.arm_i * wi[1] + g.arm_j * wj[1];
  const P cz = g.arm_i * wi[2] + g.arm_j * wj[2];
  g.sx = vtx - (cy * g.nz - cz * g.ny);
  g.sy = vty - (cz * g.nx - cx * g.nz);
  g.sz = vtz - (cx * g.ny - cy * g.nx);
  g.wx = wi[0] - wj[0];
  g.wy = wi[1] - wj[1];
  g.wz = wi[2] - wj[2];
  g.touching = g.overlap > P(0.0);
  g.dt = dt;
  g.wall = false;
  return g;
}

/// Wall geometry of a pack of lanes, as wall_geometry(): normal n (from the wall to the particle),
/// centre-wall distance r.
template <class P>
DEMPACK_KERNEL_INLINE BatchGeometry<P> batch_wall_geometry(const P* n, const P& r, const P& ri, const P& mi,
                                                         const P* vi, const P* wi, double dt) noexcept {
  BatchGeometry<P> g;
  g.nx = n[0];
  g.ny = n[1];
  g.nz = n[2];
  g.distance = r;
  g.overlap = ri - r;
  g.radius_i = ri;
  g.radius_j = P(0.0);
  g.radius_eff = ri;
  g.mass_eff = mi;
  g.arm_i = ri - P(0.5) * g.overlap;
  g.arm_j = P(0.0);
  g.v_normal = vi[0] * g.nx + vi[1] * g.ny + vi[2] * g.nz;
  const P vtx = vi[0] - g.v_normal * g.nx, vty = vi[1] - g.v_normal * g.ny, vtz = vi[2] - g.v_normal * g.nz;
  const P cx = g.arm_i * wi[0], cy = g.arm_i * wi[1], cz = g.arm_i * wi[2];   // (c_i w_i) x n
  g.sx = vtx - (cy * g.nz - cz * g.ny);
  g.sy = vty - (cz * g.nx - cx * g.nz);
  g.sz = vtz - (cx * g.ny - cy * g.nx);
  g.wx = wi[0];
  g.wy = wi[1];
  g.wz = wi[2];
  g.touching = g.overlap >= P(0.0);
  g.dt = dt;
  g.wall = true;
  return g;
}


/// Lane numbers of the set bits of a 4-bit mask, in order (the rest is padding).
DEMPACK_KERNEL_INLINE __m128i compress_lanes(unsigned mask) noexcept {
  alignas(16) static constexpr std::int32_t table[16][4] = {
      {0, 0, 0, 0}, {0, 0, 0, 0}, {1, 0, 0, 0}, {0, 1, 0, 0}, {2, 0, 0, 0}, {0, 2, 0, 0},
      {1, 2, 0, 0}, {0, 1, 2, 0}, {3, 0, 0, 0}, {0, 3, 0, 0}, {1, 3, 0, 0}, {0, 1, 3, 0},
      {2, 3, 0, 0}, {0, 2, 3, 0}, {1, 2, 3, 0}, {0, 1, 2, 3}};
  return _mm_load_si128(reinterpret_cast<const __m128i*>(table[mask]));
}

/// Four flag bytes (0 or 1) from a 4-bit mask, and back.
inline constexpr std::uint32_t lane_bytes[16] = {
    0x00000000, 0x00000001, 0x00000100, 0x00000101, 0x00010000, 0x00010001, 0x00010100, 0x00010101,
    0x01000000, 0x01000001, 0x01000100, 0x01000101, 0x01010000, 0x01010001, 0x01010100, 0x01010101};
DEMPACK_KERNEL_INLINE unsigned active_bits(std::uint32_t bytes) noexcept {
  // Little endian: byte l holds lane l's flag (0 or 1).
  return (bytes & 1u) | ((bytes >> 7) & 2u) | ((bytes >> 14) & 4u) | ((bytes >> 21) & 8u);
}

/// Phase (a), a pack of contacts at a time. Per block of the list: (1) the pairs within reach are
/// picked without branches; (2) pack by pack, their inputs are
/// loaded straight into lanes, the model's twin evaluates them and the results go back to the
/// pairs' slots and history. Each pair gets exactly what the scalar loop
/// (compute_pair_forces_scalar) gives it.
template <ContactLaw Model, bool UpdateHistory>
ContactTally pair_forces_batched(const ParticleSystem& p,
                                                        const PairInputs<typename Model::Params>& in,
                                                        typename Model::History* history, ForceSlot* out,
                                                        std::uint8_t* active, bool reset_when_out_of_reach, double dt,
                                                        std::size_t begin, std::size_t end) noexcept {
  using History = typename Model::History;
  using Twin = ModelTwin<Model>;
  using P = KernelPack;
  constexpr int W = P::width;
  constexpr int block = 64, slots = block + W;
  ContactTally tally;
  if (begin >= end) return tally;
  std::uint32_t lane_k[slots], idle[block];
  typename Twin::template Lanes<P> uniform_lanes{};
  if (in.uniform) {
    const typename Model::Params* q[W];
    for (int l = 0; l < W; ++l) q[l] = &in.table[0];
    uniform_lanes = Twin::template load<P>(q);
  }
  const double* const position = p.position.front().data();
  const double* const velocity = p.velocity.front().data();
  const double* const omega = p.omega.front().data();
  double* const slot = out[0].force.data();   // ForceSlot = 6 doubles: force, torque
  static_assert(sizeof(ForceSlot) == 6 * sizeof(double) && sizeof(Vec3) == 3 * sizeof(double));
  constexpr std::size_t history_stride = sizeof(History) / sizeof(double);
  P max_ratio(0.0);

  for (std::size_t k0 = begin; k0 < end; k0 += block) {
    const std::size_t k1 = std::min(end, k0 + block);
    // (1) Pick: only the indices of the pairs in reach are kept (the evaluation recomputes their
    // separation, with the same operations).
    int n = 0, m = 0;
    std::size_t k = k0;
    for (; k + W <= k1; k += W) {   // a pack of distances at a time (same operations as below)
      std::uint32_t i[W], j[W];
      for (int l = 0; l < W; ++l) {
        i[l] = in.i[k + static_cast<std::size_t>(l)];
        j[l] = in.j[k + static_cast<std::size_t>(l)];
      }
      P xi[3], xj[3];
      P::gather3(position, i, 3, xi[0], xi[1], xi[2]);
      P::gather3(position, j, 3, xj[0], xj[1], xj[2]);
      const P dx = xi[0] - xj[0], dy = xi[1] - xj[1], dz = xi[2] - xj[2];
      const unsigned reach = static_cast<unsigned>((dx * dx + dy * dy + dz * dz < P::load(in.reach_squared + k)).bits());
      // Compress without branches: the lanes in reach, then those that just left it.
      std::uint32_t was;
      std::memcpy(&was, active + k, sizeof was);
      const unsigned left = active_bits(was) & ~reach;
      const __m128i base = _mm_set1_epi32(static_cast<int>(k));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(lane_k + n), _mm_add_epi32(base, compress_lanes(reach)));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(idle + m), _mm_add_epi32(base, compress_lanes(left)));
      n += std::popcount(reach);
      m += std::popcount(left);
      const std::uint32_t now = lane_bytes[reach];
      std::memcpy(active + k, &now, sizeof now);
    }
    for (; k < k1; ++k) {
      const std::uint32_t i = in.i[k], j = in.j[k];
      const double dist2 = (p.position[i] - p.position[j]).squaredNorm();   // (dx dx + dy dy) + dz dz
      const bool reach = dist2 < in.reach_squared[k];
      lane_k[n] = idle[m] = static_cast<std::uint32_t>(k);
      n += reach;
      m += active[k] & !reach;   // just left reach (or a fresh list)
      active[k] = reach;
    }
    for (int s = 0; s < m; ++s) {
      out[in.slot_i[idle[s]]] = ForceSlot{Vec3::Zero(), Vec3::Zero()};
      out[in.slot_j[idle[s]]] = ForceSlot{Vec3::Zero(), Vec3::Zero()};
      if constexpr (UpdateHistory) {
        if (reset_when_out_of_reach) history[idle[s]] = History{};
      }
    }
    // Idle lanes of the last pack repeat the first pair; their results are not written.
    const int padded = (n + W - 1) / W * W;
    for (int s = n; s < padded; ++s) lane_k[s] = lane_k[0];
    // (2) Evaluate, pack by pack.
    for (int s = 0; s < padded; s += W) {
      const std::uint32_t* k = &lane_k[s];
      const int valid = std::min(W, n - s);
      std::uint32_t i[W], j[W], si[W], sj[W];
      for (int l = 0; l < W; ++l) {
        i[l] = in.i[k[l]];
        j[l] = in.j[k[l]];
        si[l] = in.slot_i[k[l]];
        sj[l] = in.slot_j[k[l]];
      }
      P xi[3], xj[3], vi[3], vj[3], wi[3], wj[3];
      P::gather3(position, i, 3, xi[0], xi[1], xi[2]);
      P::gather3(position, j, 3, xj[0], xj[1], xj[2]);
      P::gather3(velocity, i, 3, vi[0], vi[1], vi[2]);
      P::gather3(velocity, j, 3, vj[0], vj[1], vj[2]);
      P::gather3(omega, i, 3, wi[0], wi[1], wi[2]);
      P::gather3(omega, j, 3, wj[0], wj[1], wj[2]);
      const P dx = xi[0] - xj[0], dy = xi[1] - xj[1], dz = xi[2] - xj[2];   // x_i - x_j
      const P r2 = dx * dx + dy * dy + dz * dz;                              // |d|^2
      const P ri = P::gather(p.radius.data(), i), rj = P::gather(p.radius.data(), j);
      const BatchGeometry<P> g = batch_pair_geometry(dx, dy, dz, r2, ri, rj, P::gather(in.radius_eff, k),
                                                     P::gather(in.mass_eff, k), vi, vj, wi, wj, dt);
      P hx0(0.0), hy0(0.0), hz0(0.0);
      if constexpr (Twin::has_state) P::gather3(displacement_of(history[0]).data(), k, history_stride, hx0, hy0, hz0);
      const P kn = Twin::needs_constant ? P::gather(in.constant, k) : P(0.0);
      typename Twin::template Out<P> o;
      if (in.uniform) {
        o = Twin::evaluate(uniform_lanes, g, hx0, hy0, hz0, kn);
      } else {
        const typename Model::Params* q[W];
        for (int l = 0; l < W; ++l) q[l] = &in.table[in.param[k[l]]];
        o = Twin::evaluate(Twin::template load<P>(q), g, hx0, hy0, hz0, kn);
      }
      // Slots: (force, torque_i) for i, (-force, torque_j) for j.
      P::scatter3(o.fx, o.fy, o.fz, slot, si, 6, valid);
      P::scatter3(o.tix, o.tiy, o.tiz, slot + 3, si, 6, valid);
      P::scatter3(-o.fx, -o.fy, -o.fz, slot, sj, 6, valid);
      P::scatter3(o.tjx, o.tjy, o.tjz, slot + 3, sj, 6, valid);
      if constexpr (UpdateHistory && Twin::has_state)
        P::scatter3(o.xx, o.xy, o.xz, history[0].tangential.displacement.data(), k, history_stride, valid);
      // Diagnostics: touching pairs and max overlap / smaller radius (a max is exact in any order).
      const P counted = g.touching & P::first_lanes(valid);
      tally.pairs += static_cast<std::uint64_t>(std::popcount(static_cast<unsigned>(counted.bits())));
      max_ratio = select(counted, max(max_ratio, g.overlap / min(ri, rj)), max_ratio);
    }
  }
  alignas(64) double lanes[W];
  max_ratio.store(lanes);
  for (int l = 0; l < W; ++l) tally.max_overlap_ratio = std::max(tally.max_overlap_ratio, lanes[l]);
  return tally;
}

/// Walls and gravity for particles [begin, end), a pack of wall contacts at a time, with the bits of
/// add_wall_forces_scalar: per block of particles, the (particle, wall) contacts within reach are
/// listed in (particle, wall) order, evaluated, and added in that order; then gravity.
template <ContactLaw Model, bool UpdateHistory>
ContactTally wall_forces_batched(ParticleSystem& p, const Box& box,
                                                        const WallInputs<typename Model::Params>& in,
                                                        typename Model::History* history, std::uint8_t* touched,
                                                        const Vec3& gravity, double dt, std::size_t begin,
                                                        std::size_t end) noexcept {
  using History = typename Model::History;
  using Twin = ModelTwin<Model>;
  using P = KernelPack;
  constexpr int W = P::width;
  constexpr std::size_t block = 64;
  constexpr int slots = 6 * static_cast<int>(block) + W;   // six walls per particle, padded to whole packs
  ContactTally tally;
  enum Res { fx, fy, fz, tx, ty, tz, hx, hy, hz, overlap, outputs };
  alignas(64) double lane_dist[slots];
  alignas(64) double res[outputs][slots];
  std::uint32_t lane_q[slots], lane_w[slots];
  int touch_bits[slots / W + 1];
  if (begin >= end) return tally;
  // The six wall normals, as Box::wall_normal gives them.
  double normals[18];
  for (int w = 0; w < 6; ++w)
    for (int c = 0; c < 3; ++c) normals[3 * w + c] = Box::wall_normal(w)[c];
  const double* const velocity = p.velocity.front().data();
  const double* const omega = p.omega.front().data();
  const std::uint32_t stride = static_cast<std::uint32_t>(in.stride);
  constexpr std::size_t history_stride = sizeof(History) / sizeof(double);
  typename Twin::template Lanes<P> uniform_lanes{};
  if (in.uniform) {
    const typename Model::Params* q[W];
    for (int l = 0; l < W; ++l) q[l] = &in.table[in.param[begin]];
    uniform_lanes = Twin::template load<P>(q);
  }

  for (std::size_t q0 = begin; q0 < end; q0 += block) {
    const std::size_t q1 = std::min(end, q0 + block);
    int n = 0;
    for (std::size_t q = q0; q < q1; ++q) {
      const unsigned candidates = in.candidates[q];
      if ((candidates | touched[q]) == 0) continue;   // no wall near, no wall history
      const Vec3 x = p.position[q];
      const double reach = in.reach[q];
      // Centre-wall distances in wall order, as Box::wall_distance computes them.
      const double distance[6] = {x.x() - box.lo.x(), box.hi.x() - x.x(), x.y() - box.lo.y(),
                                  box.hi.y() - x.y(), x.z() - box.lo.z(), box.hi.z() - x.z()};
      unsigned within = 0;
      for (int w = 0; w < 6; ++w) within |= static_cast<unsigned>(!(distance[w] > reach)) << w;
      within &= candidates;
      if constexpr (UpdateHistory) {
        // A wall left behind: its history goes (rare; the bits say which).
        if (const unsigned stale = touched[q] & ~within) {
          for (int w = 0; w < 6; ++w)
            if (stale & (1u << w)) history[static_cast<std::size_t>(w) * in.stride + q] = History{};
          touched[q] = static_cast<std::uint8_t>(touched[q] & within);
        }
      }
      // Queue the walls within reach, in wall order.
      for (unsigned left = within; left != 0; left &= left - 1) {
        const int w = std::countr_zero(left);
        lane_q[n] = static_cast<std::uint32_t>(q);
        lane_w[n] = static_cast<std::uint32_t>(w);
        lane_dist[n] = distance[w];
        ++n;
      }
    }
    if (n > 0) {
      const int padded = (n + W - 1) / W * W;
      for (int s = n; s < padded; ++s) {
        lane_q[s] = lane_q[0];
        lane_w[s] = lane_w[0];
        lane_dist[s] = lane_dist[0];
      }
      for (int s = 0; s < padded; s += W) {
        const std::uint32_t* q = &lane_q[s];
        std::uint32_t slot[W];
        for (int l = 0; l < W; ++l) slot[l] = static_cast<std::uint32_t>(lane_w[s + l]) * stride + q[l];
        P normal[3], vi[3], wi[3];
        P::gather3(normals, &lane_w[s], 3, normal[0], normal[1], normal[2]);
        P::gather3(velocity, q, 3, vi[0], vi[1], vi[2]);
        P::gather3(omega, q, 3, wi[0], wi[1], wi[2]);
        const BatchGeometry<P> g = batch_wall_geometry(normal, P::load(&lane_dist[s]), P::gather(p.radius.data(), q),
                                                       P::gather(p.mass.data(), q), vi, wi, dt);
        P hx0(0.0), hy0(0.0), hz0(0.0);
        if constexpr (Twin::has_state) P::gather3(displacement_of(history[0]).data(), slot, history_stride, hx0, hy0, hz0);
        const P kn = Twin::needs_constant ? P::gather(in.constant, q) : P(0.0);
        typename Twin::template Out<P> o;
        if (in.uniform) {
          o = Twin::evaluate(uniform_lanes, g, hx0, hy0, hz0, kn);
        } else {
          const typename Model::Params* qp[W];
          for (int l = 0; l < W; ++l) qp[l] = &in.table[in.param[q[l]]];
          o = Twin::evaluate(Twin::template load<P>(qp), g, hx0, hy0, hz0, kn);
        }
        o.fx.store(&res[fx][s]), o.fy.store(&res[fy][s]), o.fz.store(&res[fz][s]);
        o.tix.store(&res[tx][s]), o.tiy.store(&res[ty][s]), o.tiz.store(&res[tz][s]);
        o.xx.store(&res[hx][s]), o.xy.store(&res[hy][s]), o.xz.store(&res[hz][s]);
        g.overlap.store(&res[overlap][s]);
        touch_bits[s / W] = g.touching.bits();
      }
      for (int s = 0; s < n; ++s) {
        const std::uint32_t q = lane_q[s];
        p.force[q] += Vec3(res[fx][s], res[fy][s], res[fz][s]);
        p.torque[q] += Vec3(res[tx][s], res[ty][s], res[tz][s]);
        const bool touch = touch_bits[s / W] & (1 << (s % W));
        if constexpr (UpdateHistory) {
          // As the scalar loop: updated while touching, else reset (walls never keep stale history).
          History& h = history[static_cast<std::size_t>(lane_w[s]) * in.stride + q];
          const std::uint8_t bit = static_cast<std::uint8_t>(1u << lane_w[s]);
          if (touch) {
            if constexpr (Twin::has_state) h.tangential.displacement = Vec3(res[hx][s], res[hy][s], res[hz][s]);
            touched[q] = static_cast<std::uint8_t>(touched[q] | bit);
          } else {
            h = History{};
            touched[q] = static_cast<std::uint8_t>(touched[q] & ~bit);
          }
        }
        if (touch) {
          ++tally.walls;
          tally.max_overlap_ratio = std::max(tally.max_overlap_ratio, res[overlap][s] / p.radius[q]);
        }
      }
    }
    for (std::size_t q = q0; q < q1; ++q) p.force[q] += p.mass[q] * gravity;
  }
  return tally;
}
