// Each law alone, evaluated at one contact, against its formula in formulas.md (recomputed here).
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <variant>

#include <dempack/contact/dispatch.hpp>
#include <dempack/contact/rolling/none.hpp>
#include <dempack/contact/tangential/none.hpp>

#include "contact/theory.hpp"

using namespace dempack;
using namespace dempack::test;

namespace {

const Material iron = Material::table1_iron();
constexpr double ri = 75e-6, rj = 120e-6;

/// An oblique, spinning, touching pair along n = (2, -1, 2)/3 with overlap delta.
ContactGeometry touching_pair(double delta, const Vec3& vi = Vec3(-0.03, 0.02, -0.05)) {
  const Vec3 n = Vec3(2, -1, 2) / 3.0;
  const double r = ri + rj - delta;
  return pair_geometry(r * n, r, ri, rj, sphere_mass(iron.density, ri), sphere_mass(iron.density, rj), vi,
                       Vec3(0.01, 0, 0.02), Vec3(100, -300, 50), Vec3(-20, 40, 10), 1e-8);
}

}  // namespace

TEST_CASE("Geometry follows LIGGGHTS: n from j to i, v_n < 0 on approach, slip at arms R - delta/2 (formulas.md 0)") {
  const double delta = 2e-8;
  const ContactGeometry g = touching_pair(delta);
  const Vec3 n = Vec3(2, -1, 2) / 3.0;
  CHECK((g.normal - n).norm() < 1e-15);
  CHECK(relative_error(g.overlap, delta) < 1e-7);
  CHECK(relative_error(g.radius_eff, ri * rj / (ri + rj)) < 1e-15);
  const double mi = sphere_mass(iron.density, ri), mj = sphere_mass(iron.density, rj);
  CHECK(relative_error(g.mass_eff, mi * mj / (mi + mj)) < 1e-15);
  const Vec3 vr = Vec3(-0.03, 0.02, -0.05) - Vec3(0.01, 0, 0.02);
  CHECK(g.v_normal < 0);
  CHECK(relative_error(g.v_normal, vr.dot(n)) < 1e-14);
  // Velocity of i's surface at the contact point minus j's: the point lies c_i from i towards j.
  const Vec3 wi(100, -300, 50), wj(-20, 40, 10);
  const Vec3 xc_i = -(ri - 0.5 * g.overlap) * n, xc_j = (rj - 0.5 * g.overlap) * n;
  Vec3 slip = (Vec3(-0.03, 0.02, -0.05) + wi.cross(xc_i)) - (Vec3(0.01, 0, 0.02) + wj.cross(xc_j));
  slip -= slip.dot(n) * n;
  CHECK((g.v_slip - slip).norm() < 1e-14 * slip.norm());
  CHECK(g.w_rel == wi - wj);   // the spin of i relative to j, which rolling friction resists
  const ContactGeometry w = wall_geometry(Vec3(0, 0, 1), ri - delta, ri, mi, Vec3(0, 0, -0.1), wi, 1e-8);
  CHECK(w.radius_eff == ri);
  CHECK(w.mass_eff == mi);
  CHECK(w.touching());
  CHECK_FALSE(wall_geometry(Vec3(0, 0, 1), ri + 1e-12, ri, mi, Vec3::Zero(), wi, 1e-8).touching());
  CHECK(wall_geometry(Vec3(0, 0, 1), ri, ri, mi, Vec3::Zero(), wi, 1e-8).touching());   // gap <= 0 at a wall
  CHECK_FALSE(pair_geometry(Vec3(ri + rj, 0, 0), ri + rj, ri, rj, mi, mj, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(),
                            Vec3::Zero(), 1e-8).touching());                      // strict for pairs
}

TEST_CASE("Hertz coefficients: k_n = 4/3 Y* s, k_t = 8 G* s, gamma_n = -2 sqrt(5/6) beta sqrt(2 Y* s m*) (formulas.md 2)") {
  const PairProperties pp = PairProperties::make(iron, iron);
  const auto p = Hertz::make(pp, ContactOptions{});
  for (const double delta : {1e-9, 1e-8, 5e-8}) {
    const ContactGeometry g = touching_pair(delta);
    const NormalResult r = Hertz::evaluate(p, g);
    const double s = std::sqrt(g.radius_eff * g.overlap);
    const double beta = std::log(0.75) / std::sqrt(std::log(0.75) * std::log(0.75) + pi_ * pi_);
    const double gamma_n = -2 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(2 * pp.young_eff * s * g.mass_eff);
    const double gamma_t = -2 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(8 * pp.shear_eff * s * g.mass_eff);
    CAPTURE(delta);
    CHECK(relative_error(r.kn, 4.0 / 3.0 * pp.young_eff * s) < 1e-14);
    CHECK(relative_error(r.kt, 8 * pp.shear_eff * s) < 1e-14);
    CHECK(relative_error(r.fn_elastic, 4.0 / 3.0 * pp.young_eff * std::sqrt(g.radius_eff) * std::pow(g.overlap, 1.5)) < 1e-13);
    CHECK(relative_error(r.fn_damping, -gamma_n * g.v_normal) < 1e-14);
    CHECK(r.fn_damping > 0);   // repulsive on approach: the paper's +sign (Eq. 5) would attract
    CHECK(relative_error(r.gamma_t, gamma_t) < 1e-14);
  }
  ContactOptions no_td;
  no_td.tangential_damping = false;
  CHECK(Hertz::evaluate(Hertz::make(pp, no_td), touching_pair(1e-8)).gamma_t == 0.0);
}

TEST_CASE("limitForce clamps elastic + damping at zero, off by default (formulas.md 2)") {
  const PairProperties pp = PairProperties::make(iron, iron);
  // A rebounding contact at small overlap: the damping pull exceeds the elastic push.
  const ContactGeometry g = touching_pair(1e-11, Vec3(0.5, -0.25, 0.5));
  REQUIRE(g.v_normal > 0);
  const NormalResult off = Hertz::evaluate(Hertz::make(pp, ContactOptions{}), g);
  CHECK(off.total() < 0);
  ContactOptions on;
  on.limit_force = true;
  CHECK(Hertz::evaluate(Hertz::make(pp, on), g).total() == 0.0);
  CHECK(Hooke::evaluate(Hooke::make(pp, on), g).total() == 0.0);
  CHECK(Hooke::evaluate(Hooke::make(pp, ContactOptions{}), g).total() < 0);
}

TEST_CASE("Hooke coefficients: k_n = 16/15 sqrt(R*) Y* (15 m* V^2 / (16 sqrt(R*) Y*))^(1/5), gamma_n = -2 beta sqrt(m* k_n)") {
  const PairProperties pp = PairProperties::make(iron, iron);
  const auto p = Hooke::make(pp, ContactOptions{});
  const ContactGeometry g = touching_pair(1e-8);
  const NormalResult r = Hooke::evaluate(p, g);
  const double k = hooke_stiffness(g.radius_eff, g.mass_eff, pp.young_eff, 1.0);
  CHECK(relative_error(r.kn, k) < 1e-13);
  CHECK(r.kt == r.kn);
  CHECK(relative_error(r.fn_damping, -2 * damping_ratio_for(0.75) * std::sqrt(g.mass_eff * k) * g.v_normal) < 1e-13);
  CHECK(relative_error(r.gamma_t, 2 * damping_ratio_for(0.75) * std::sqrt(g.mass_eff * k)) < 1e-13);
}

TEST_CASE("Tangential history: stick = -k_t xi - gamma_t v_slip (uncapped damping), slide = Coulomb mu |F_n| without damping") {
  // formulas.md 4: xi += v_slip dt, projected on the tangent plane; the Coulomb test uses the
  // spring alone; while sliding xi is rescaled so that k_t |xi| = mu |F_n|.
  const PairProperties pp = PairProperties::make(iron, iron);
  const auto hp = Hertz::make(pp, ContactOptions{});
  const ContactGeometry g = touching_pair(1e-8);
  const NormalResult nr = Hertz::evaluate(hp, g);
  const double limit = 0.42 * std::abs(nr.total());

  TangentialHistory::State s;
  s.displacement = Vec3(1e-12, 2e-12, 0);
  const Vec3 xi_expected = [&] {
    Vec3 x = s.displacement + g.v_slip * g.dt;
    return Vec3(x - x.dot(g.normal) * g.normal);
  }();
  const Vec3 f_stick = TangentialHistory::evaluate({}, g, nr, limit, s);
  REQUIRE(nr.kt * xi_expected.norm() < limit);
  CHECK((s.displacement - xi_expected).norm() < 1e-14 * xi_expected.norm());
  CHECK((f_stick - (-nr.kt * xi_expected - nr.gamma_t * g.v_slip)).norm() < 1e-13 * f_stick.norm());
  CHECK(std::abs(s.displacement.dot(g.normal)) < 1e-14 * s.displacement.norm());

  // A history with a part along the normal (the contact has rolled since it was stored): that part
  // is dropped, and what is left is not rescaled to the old length (LIGGGHTS projects; LAMMPS'
  // gran/hertz/history rotates and rescales).
  TangentialHistory::State tilted;
  tilted.displacement = Vec3(1e-10, 2e-10, 0) + 4e-10 * g.normal;
  const Vec3 advanced = tilted.displacement + g.v_slip * g.dt;
  const Vec3 projected = advanced - advanced.dot(g.normal) * g.normal;
  REQUIRE(std::abs(advanced.dot(g.normal)) > 0.5 * advanced.norm());   // a large normal part
  REQUIRE(nr.kt * projected.norm() < limit);                             // sticking: no Coulomb rescale
  TangentialHistory::evaluate({}, g, nr, limit, tilted);
  CHECK((tilted.displacement - projected).norm() < 1e-14 * projected.norm());
  const Vec3 rescaled = projected * (advanced.norm() / projected.norm());
  CHECK((tilted.displacement - rescaled).norm() > 0.1 * projected.norm());

  TangentialHistory::State big;
  big.displacement = Vec3(0, 1e-6, 0);
  const Vec3 f_slide = TangentialHistory::evaluate({}, g, nr, limit, big);
  CHECK(relative_error(f_slide.norm(), limit) < 1e-13);
  CHECK(relative_error(nr.kt * big.displacement.norm(), limit) < 1e-13);
  CHECK((f_slide + nr.kt * big.displacement).norm() < 1e-13 * f_slide.norm());   // F = -k_t xi after rescale
  CHECK(std::abs(f_slide.dot(g.normal)) < 1e-13 * f_slide.norm());
}

TEST_CASE("The tangential force's torques: tau_i = -(R_i - delta/2) n x F_t, tau_j = -(R_j - delta/2) n x F_t (Eq. 11)") {
  // Unequal spheres, so that a split by any other arms (R_i and R_j, or the swap-symmetric
  // R_i - delta R_i / (R_i + R_j)) differs; no rolling friction, so the torques are the tangential
  // force's alone.
  using Model = ContactModel<Hertz, TangentialHistory, NoCohesion, NoRolling>;
  const double delta = 2e-8;
  const ContactGeometry g = touching_pair(delta);
  const auto p = Model::make(iron, iron);
  Model::History h;
  h.tangential.displacement = Vec3(1e-10, 2e-10, 0);   // sticking: a force across the plane
  const PairForce f = Model::evaluate(p, g, h);
  const Vec3 ft = f.force - f.force.dot(g.normal) * g.normal;
  REQUIRE(ft.norm() > 1e-3 * std::abs(f.normal_force));
  CHECK(relative_error(g.arm_i, ri - 0.5 * g.overlap) < 1e-15);
  CHECK(relative_error(g.arm_j, rj - 0.5 * g.overlap) < 1e-15);
  const Vec3 n_cross_ft = g.normal.cross(ft);
  CHECK((f.torque_i + (ri - 0.5 * delta) * n_cross_ft).norm() < 1e-6 * f.torque_i.norm());
  CHECK((f.torque_j + (rj - 0.5 * delta) * n_cross_ft).norm() < 1e-6 * f.torque_j.norm());
  // The arms R_i, R_j would differ by delta / 2 / R (1.3e-4 here), well above the tolerance.
  CHECK((f.torque_i + ri * n_cross_ft).norm() > 1e-5 * f.torque_i.norm());
}

TEST_CASE("ContactModel: the Coulomb limit is mu |F_n| of the normal law, without sJKR (tangential_reduce off)") {
  Material m = iron;
  m.cohesion_energy_density = 1e9;   // J/m^3: a strong sJKR
  const auto p = HertzSjkrModel::make(m, m);
  const ContactGeometry g = touching_pair(1e-9);
  HertzSjkrModel::History h;
  h.tangential.displacement = Vec3(0, 1e-6, 0);   // far past the limit: sliding
  const PairForce f = HertzSjkrModel::evaluate(p, g, h);
  const NormalResult nr = Hertz::evaluate(p.normal, g);
  const double f_coh = SimplifiedJkr::force(p.cohesion, g);
  REQUIRE(std::abs(f_coh) > 0.05 * nr.total());   // including it would move the limit by >5%
  const Vec3 ft = f.force - f.normal_force * g.normal;
  CHECK(relative_error(ft.norm(), 0.42 * std::abs(nr.total())) < 1e-12);
  CHECK(relative_error(f.normal_force, nr.total() + f_coh) < 1e-14);
}

TEST_CASE("CDT rolling torque: M = mu_r (k_n delta) R* w_r/|w_r|, tangential part, tau_i -= M, tau_j += M (formulas.md 6)") {
  Material m = iron;
  m.rolling_friction = 0.05;
  const auto p = ContactModel<Hertz, NoTangential, NoCohesion, RollingCdt>::make(m, m);
  const ContactGeometry g = touching_pair(1e-8);
  ContactModel<Hertz, NoTangential, NoCohesion, RollingCdt>::History h;
  const PairForce f = ContactModel<Hertz, NoTangential, NoCohesion, RollingCdt>::evaluate(p, g, h);
  const NormalResult nr = Hertz::evaluate(p.normal, g);
  // w_r = w_i - w_j of touching_pair's spins (Eq. 12's omega_ij), written out: the torque opposes
  // the spin of i relative to j.
  const Vec3 w = Vec3(100, -300, 50) - Vec3(-20, 40, 10);
  Vec3 M = 0.05 * nr.fn_elastic * g.radius_eff * w / w.norm();   // elastic force only, no damping
  M -= M.dot(g.normal) * g.normal;                                // magnitude fixed before projection
  CHECK((f.torque_i + M).norm() < 1e-13 * M.norm());
  CHECK((f.torque_j - M).norm() < 1e-13 * M.norm());
  // At a wall the direction is that of w_i and R* = R_i.
  const double mi = sphere_mass(m.density, ri);
  const ContactGeometry gw = wall_geometry(Vec3(0, 0, 1), ri - 1e-8, ri, mi, Vec3(0.01, 0, 0), Vec3(0, 200, 30), 1e-8);
  const PairForce fw = ContactModel<Hertz, NoTangential, NoCohesion, RollingCdt>::evaluate(p, gw, h);
  const NormalResult nw = Hertz::evaluate(p.normal, gw);
  Vec3 Mw = 0.05 * nw.fn_elastic * ri * Vec3(0, 200, 30).normalized();
  Mw -= Mw.dot(gw.normal) * gw.normal;
  CHECK((fw.torque_i + Mw).norm() < 1e-13 * Mw.norm());
}

TEST_CASE("History reset on separation (default) or kept until rebuild (LIGGGHTS 3.8 option, formulas.md 4.7)") {
  const ContactGeometry apart = [] {
    const double r = ri + rj + 1e-9;
    return pair_geometry(Vec3(r, 0, 0), r, ri, rj, 1e-8, 1e-8, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(),
                         Vec3::Zero(), 1e-8);
  }();
  HertzModel::History h;
  h.tangential.displacement = Vec3(0, 1e-9, 0);
  HertzModel::evaluate(HertzModel::make(iron, iron), apart, h);
  CHECK(h.tangential.displacement.norm() == 0.0);
  ContactOptions keep;
  keep.keep_history_until_rebuild = true;
  h.tangential.displacement = Vec3(0, 1e-9, 0);
  HertzModel::evaluate(HertzModel::make(iron, iron, keep), apart, h);
  CHECK(h.tangential.displacement == Vec3(0, 1e-9, 0));
}

TEST_CASE("Model names join the law names, and select_model rejects unknown names with InputError") {
  CHECK(HertzSjkrVdwModel::name() == "hertz/history/sjkr+vdw/cdt");
  CHECK(HookeSjkrModel::name() == "hooke/history/sjkr/cdt");
  CHECK(std::holds_alternative<ModelTag<HertzSjkrVdwModel>>(select_model("hertz", "sjkr+vdw")));
  CHECK(std::holds_alternative<ModelTag<HookeModel>>(select_model("hooke", "none")));
  CHECK_THROWS_AS(select_model("hertzz", "none"), InputError);
  CHECK_THROWS_AS(select_model("hertz", "dmt"), InputError);
  try {
    select_model("hertz", "dmt");
    FAIL("no throw");
  } catch (const InputError& e) {
    CHECK(e.field() == "cohesion");
    CHECK(e.value() == "dmt");
    CHECK(std::string(e.what()).find("valid: none, sjkr, vdw, sjkr+vdw, jkr") != std::string::npos);
  }
  try {
    select_model("hertzz", "none", "model.normal", "model.cohesion");
    FAIL("no throw");
  } catch (const InputError& e) {
    CHECK(e.field() == "model.normal");
    CHECK(e.value() == "hertzz");
    CHECK(std::string(e.what()).find("valid: hertz, hooke") != std::string::npos);
  }
}

TEST_CASE("the model table generates the names, the variant and select_model") {
  // The names: distinct, in table order.
  CHECK(normal_model_names.size() == 2);
  CHECK(normal_model_names[0] == "hertz");
  CHECK(normal_model_names[1] == "hooke");
  CHECK(join_names(cohesion_names) == "none, sjkr, vdw, sjkr+vdw, jkr");
  CHECK(join_names(normal_model_names, "|") == "hertz|hooke");
  static_assert(std::variant_size_v<AnyModel> == ModelTable::size);
  static_assert(std::is_same_v<ModelTable::Apply<std::tuple>,
                               std::tuple<HertzModel, HertzSjkrModel, HertzVdwModel, HertzSjkrVdwModel, HertzJkrModel, HookeModel,
                                          HookeSjkrModel, HookeVdwModel, HookeSjkrVdwModel>>);
  // Every row is selectable by its names, gives its own model, and its laws carry the row's normal
  // name (the cohesion names are the program's: "none" is NoCohesion, whose law name differs).
  std::size_t rows = 0;
  for_each_model([&]<class M>(std::string_view normal, std::string_view cohesion) {
    CAPTURE(normal);
    CAPTURE(cohesion);
    ++rows;
    CHECK(std::holds_alternative<ModelTag<M>>(select_model(normal, cohesion)));
    CHECK(model_row(normal, cohesion) == rows - 1);
    CHECK(M::Normal::name == normal);
    CHECK_NOTHROW(check_model_names(normal, cohesion));
  });
  CHECK(rows == ModelTable::size);
  CHECK(cohesion_names_for("hooke").size() == 4);
  CHECK(cohesion_names_for("jkr").empty());   // a cohesion name, not a normal one
  CHECK(model_row("hertz", "jkr") == 4u);
  CHECK_FALSE(model_row("hooke", "jkr"));
}
