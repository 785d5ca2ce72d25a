// Element model `torsional_bar`: the drillstring as two-node torsional bar elements (seed section 3.4.1),
//   K_e = G J / l_e [1 -1; -1 1]            (eq 3.1)
//   M_e = rho J l_e / 6 [2 1; 1 2]          (eq 3.2, consistent; lumped: rho J l_e / 2 on each node)
//   C = alpha M + beta K                    (eq 3.4, Rayleigh)
// assembled from sections listed from the top down (seed: 1000 m of pipe in 20 elements, 200 m of collars in 10,
// Table 3.1), J = pi (D^4 - d^4) / 32 the polar moment of each section. The top node is clamped and removed, so
// the free DOFs are the nodes below it, top to bottom; the last is the bit ("bit_torsional").
//
// Frames (seed 3.4.1: "the top is clamped, while the ground rotates with a constant speed. This does not change
// the nature of the problem in terms of the relative motion"):
//   seed  q = rotation relative to the top (q = top_speed t - theta for an absolute rotation theta): top fixed,
//         rock turning at top_speed, M q'' + C q' + K q = T at the bit (eq 3.3);
//   real  theta absolute: top driven at top_speed, rock fixed. The damping acts on the rates relative to the
//         rigid rotation of the string at top_speed, as in the seed's frame, so both frames describe one model
//         and give the same relative motion (tests/fem). The solver adds the drive C top_speed 1 + K 1 top_speed t
//         (from the constrained top) and applies the bit torque with the opposite sign.
// The frame, the top speed and the weight on bit (a given load here, eq 3.6) reach the solver through the typed
// operating_point(); derived_quantities() repeats them (real_frame, top_speed_rad_s, weight_on_bit_N) for
// summary.json.
//
// Top drive (beyond the seed, docs/control.md "Top drive on the FEM strings"): top_drive = "speed" is the seed's
// prescribed top speed above. top_drive = "controller" keeps the top node as a free DOF (DOF 0, role "top", the
// nodes below it follow as DOFs 1..n) carrying the drive inertia J_t on top of the string's own share of M; the
// solver's [controller] sets the motor torque on it each step (BoundaryDrive::Kind::controller_torque) and
// top_speed is the set speed. It needs the real frame (a free top has no frame turning with it). The Rayleigh
// damping (eq 3.4) is the string's: C = alpha M_string + beta K, the drive inertia carries none (its losses are
// the motor's), so C 1 = alpha M_string 1 and, as in the prescribed case, the damping acts on the rates relative
// to the rigid rotation at the set speed.
#include <cmath>
#include <cstdint>
#include <drillsim/parameter_checks.hpp>
#include <drillsim/sdk.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using drillsim::law_checks::number;

constexpr double pi = 3.14159265358979323846;

struct Section {
  std::string name;
  double length = 0.0, outer_diameter = 0.0, inner_diameter = 0.0, density = 0.0, shear_modulus = 0.0;
  std::int64_t elements = 0;
  [[nodiscard]] double polar_moment() const {  // J = pi (D^4 - d^4) / 32
    return pi / 32.0 * (std::pow(outer_diameter, 4) - std::pow(inner_diameter, 4));
  }
};

drillsim::Schema section_fields() {
  using drillsim::real;
  return {
      drillsim::text("name", "label of the section (pipe, collar, ...)").otherwise(std::string("section")),
      real("length", "m", "section length (Table 3.1)").above(0.0),
      real("outer_diameter", "m", "outer diameter (Table 3.1)").above(0.0),
      real("inner_diameter", "m", "inner diameter (Table 3.1); below the outer one").at_least(0.0).otherwise(0.0),
      drillsim::integer("elements", "number of equal elements in the section (seed: 20 pipe, 10 collar)").at_least(1),
      real("density", "kg/m^3", "rho, material density (Table 3.1)").above(0.0).otherwise(7850.0),
      real("shear_modulus", "Pa", "G, shear modulus (Table 3.1)").above(0.0).otherwise(7.6923e10),
  };
}

drillsim::ParameterSet section_set(const std::string& name, double length, double outer, double inner,
                                   std::int64_t elements) {
  drillsim::ParameterSet s;
  s.set("name", name);
  s.set("length", length);
  s.set("outer_diameter", outer);
  s.set("inner_diameter", inner);
  s.set("elements", elements);
  s.set("density", 7850.0);
  s.set("shear_modulus", 7.6923e10);
  return s;
}

/// Range checks of one section (the host checks the schema ranges first; a model built directly, as in the
/// tests, gets the same rules here).
Section read_section(const drillsim::ParameterSet& p, std::size_t index) {
  const std::string key = "sections[" + std::to_string(index) + "].";
  Section s;
  s.name = p.has("name") ? p.text("name") : std::string("section");
  s.length = p.real("length");
  s.outer_diameter = p.real("outer_diameter");
  s.inner_diameter = p.has("inner_diameter") ? p.real("inner_diameter") : 0.0;
  s.density = p.has("density") ? p.real("density") : 7850.0;
  s.shear_modulus = p.has("shear_modulus") ? p.real("shear_modulus") : 7.6923e10;
  s.elements = p.integer("elements");
  const auto positive = [&](const char* field, double value, const char* unit) {
    if (!(value > 0.0) || !std::isfinite(value))
      throw std::invalid_argument("parameter '" + key + field + "' = " + number(value) + " " + unit +
                                  " is out of range (rule: " + field + " > 0)");
  };
  positive("length", s.length, "m");
  positive("outer_diameter", s.outer_diameter, "m");
  positive("density", s.density, "kg/m^3");
  positive("shear_modulus", s.shear_modulus, "Pa");
  if (!(s.inner_diameter >= 0.0 && s.inner_diameter < s.outer_diameter))
    throw std::invalid_argument(
        "parameter '" + key + "inner_diameter' = " + number(s.inner_diameter) +
        " m is out of range (rule: 0 <= inner_diameter < outer_diameter = " + number(s.outer_diameter) + " m)");
  if (s.elements < 1)
    throw std::invalid_argument("parameter '" + key + "elements' = " + std::to_string(s.elements) +
                                " is out of range (rule: elements >= 1)");
  return s;
}

class TorsionalBar final : public drillsim::ElementModel {
 public:
  static drillsim::Schema schema() {
    using drillsim::real;
    return {
        drillsim::tables("sections", section_fields(), "string sections from the top down (Table 3.1)")
            .otherwise(std::vector<drillsim::ParameterSet>{section_set("pipe", 1000.0, 0.127, 0.095, 20),
                                                           section_set("collar", 200.0, 0.2286, 0.0762, 10)}),
        drillsim::choice("mass", {"consistent", "lumped"},
                         "element mass matrix: consistent (eq 3.2) or lumped (rho J l_e / 2 on each node)")
            .otherwise(std::string("consistent")),
        real("rayleigh_alpha", "1/s", "alpha of C = alpha M + beta K (eq 3.4; Table 3.2: 0.03)")
            .at_least(0.0)
            .otherwise(0.03),
        real("rayleigh_beta", "s", "beta of C = alpha M + beta K (eq 3.4; Table 3.2: 0.03)")
            .at_least(0.0)
            .otherwise(0.03),
        drillsim::choice("frame", {"seed", "real"},
                         "seed: top clamped, rock turning at top_speed (eq 3.3); real: top driven at top_speed, "
                         "rock fixed (same relative motion)")
            .otherwise(std::string("seed")),
        real("top_speed", "rad/s",
             "omega, the rotary speed (seed 3.6.1: 10 and 35); the set speed with top_drive = controller")
            .above(0.0)
            .otherwise(10.0),
        drillsim::choice("top_drive", {"speed", "controller"},
                         "speed: the top turns at top_speed (the seed); controller: the top node is free with the "
                         "drive inertia, driven by the solver's [controller] (needs frame = real)")
            .otherwise(std::string("speed")),
        real("drive_inertia", "kg m^2", "J_t, the top drive's inertia on the top node (top_drive = controller)")
            .above(0.0)
            .optional_without_default(),
        real("weight_on_bit", "N", "W of eqs 3.6, 3.7 (Table 3.2: 4e5)").above(0.0).otherwise(4.0e5),
    };
  }

  explicit TorsionalBar(const drillsim::ParameterSet& p)
      : lumped_(p.text("mass") == "lumped"),
        alpha_(p.real("rayleigh_alpha")),
        beta_(p.real("rayleigh_beta")),
        real_frame_(p.text("frame") == "real"),
        top_speed_(p.real("top_speed")),
        weight_on_bit_(p.real("weight_on_bit")),
        controlled_(p.has("top_drive") && p.text("top_drive") == "controller"),
        drive_inertia_(p.has("drive_inertia") ? p.real("drive_inertia") : 0.0) {
    drillsim::law_checks::enforce_ranges(schema(), p);
    if (controlled_ && !real_frame_)
      throw std::invalid_argument(
          "parameter 'top_drive' = controller needs frame = \"real\" (rule: a free top drive turns in the real "
          "frame; the seed's frame turns with a prescribed top)");
    if (controlled_ && !(drive_inertia_ > 0.0))
      throw std::invalid_argument(
          "parameter 'drive_inertia' is missing (rule: top_drive = controller needs the top drive's inertia J_t > 0, "
          "kg m^2)");
    if (!controlled_ && p.has("drive_inertia"))
      throw std::invalid_argument(
          "parameter 'drive_inertia' is written but top_drive = \"speed\" prescribes the top (rule: write "
          "top_drive = \"controller\" to use it)");
    const auto& tables = p.tables("sections");
    if (tables.empty())
      throw std::invalid_argument("parameter 'sections' is empty (rule: at least one section, from the top down)");
    for (std::size_t i = 0; i < tables.size(); ++i) sections_.push_back(read_section(tables[i], i));
    for (const Section& s : sections_) elements_ += static_cast<std::size_t>(s.elements);
  }

  // With a controlled top the top node is DOF 0; `top_` shifts the nodes below it.
  std::size_t dof_count() const noexcept override { return elements_ + top_offset(); }
  std::size_t half_bandwidth() const noexcept override { return 1; }

  drillsim::Status assemble(double* mass, double* damping, double* stiffness) const noexcept override {
    const std::size_t n = dof_count();
    for (std::size_t k = 0; k < n * n; ++k) mass[k] = damping[k] = stiffness[k] = 0.0;
    // Node a (0 = the top) of the full string is DOF a - 1 with the top clamped (its entries are dropped), DOF a
    // with a controlled top.
    const std::size_t shift = top_offset();
    const auto add = [n, shift](double* matrix, std::size_t a, std::size_t b, double value) {
      if (shift == 0 && (a == 0 || b == 0)) return;
      matrix[(b + shift - 1) * n + (a + shift - 1)] += value;  // column-major
    };
    std::size_t node = 0;
    for (const Section& s : sections_) {
      const double l = s.length / static_cast<double>(s.elements);
      const double J = s.polar_moment();
      const double k = s.shear_modulus * J / l;  // eq 3.1
      const double m = s.density * J * l;        // eq 3.2: m/3 and m/6, or m/2 lumped
      for (std::int64_t e = 0; e < s.elements; ++e, ++node) {
        const std::size_t a = node, b = node + 1;
        add(stiffness, a, a, k);
        add(stiffness, b, b, k);
        add(stiffness, a, b, -k);
        add(stiffness, b, a, -k);
        if (lumped_) {
          add(mass, a, a, m / 2.0);
          add(mass, b, b, m / 2.0);
        } else {
          add(mass, a, a, m / 3.0);
          add(mass, b, b, m / 3.0);
          add(mass, a, b, m / 6.0);
          add(mass, b, a, m / 6.0);
        }
      }
    }
    for (std::size_t k = 0; k < n * n; ++k) damping[k] = alpha_ * mass[k] + beta_ * stiffness[k];  // eq 3.4
    if (controlled_) mass[0] += drive_inertia_;  // the drive's inertia: no Rayleigh damping (see the header)
    return drillsim::Status::ok();
  }

  std::ptrdiff_t dof(const std::string& role) const noexcept override {
    const auto bit = static_cast<std::ptrdiff_t>(dof_count()) - 1;
    if (role == "bit_torsional" || role == "excitation" || role == "response") return bit;
    if (role == "top" && controlled_) return 0;
    return -1;
  }

  std::vector<drillsim::DofInfo> dofs() const override {
    // Node i + 1 below the clamped top (seed frame: rotation relative to the top; real frame: absolute).
    std::vector<drillsim::DofInfo> out(dof_count());
    for (std::size_t i = 0; i < out.size(); ++i)
      out[i] = {"node_" + std::to_string(i + 1 - top_offset()) + "_rotation", "rad", {}};
    if (controlled_) out.front() = {"top_rotation", "rad", {"top"}};
    out.back().roles = {"bit_torsional", "excitation", "response"};
    return out;
  }

  std::vector<drillsim::BoundaryDrive> drives() const override {
    if (!controlled_) return {};  // the seed's prescribed top is the solver's drive load (see the header)
    return {{drillsim::BoundaryDrive::Kind::controller_torque, 0, top_speed_}};
  }

  std::vector<drillsim::ContactPoint> contacts() const override {
    drillsim::ContactPoint bit;
    bit.law = drillsim::ContactPoint::Law::bit_rock;
    bit.dof = dof_count() - 1;
    bit.slot = "bit_rock";
    bit.normal_force = weight_on_bit_;
    bit.ground_speed = real_frame_ ? 0.0 : top_speed_;
    return {bit};
  }

  // The real frame drives the top at top_speed (the constrained top enters the load, see the header).
  drillsim::OperatingPoint operating_point() const noexcept override {
    drillsim::OperatingPoint point;
    point.top_speed = top_speed_;
    point.weight_on_bit = weight_on_bit_;
    point.frame =
        real_frame_ ? drillsim::OperatingPoint::Frame::fixed_ground : drillsim::OperatingPoint::Frame::rotating_ground;
    return point;
  }

  std::vector<drillsim::NamedValue> derived_quantities() const override {
    double length = 0.0, inertia = 0.0, compliance = 0.0;
    for (const Section& s : sections_) {
      length += s.length;
      inertia += s.density * s.polar_moment() * s.length;
      compliance += s.length / (s.shear_modulus * s.polar_moment());
    }
    std::vector<drillsim::NamedValue> out{
        {"top_speed_rad_s", top_speed_},
        {"weight_on_bit_N", weight_on_bit_},
        {"real_frame", real_frame_ ? 1.0 : 0.0},
        {"lumped_mass", lumped_ ? 1.0 : 0.0},
        {"elements", static_cast<double>(elements_)},
        {"length_m", length},
        {"rotational_inertia_kg_m2", inertia},                  // sum rho J L
        {"torsional_stiffness_N_m_per_rad", 1.0 / compliance},  // static: 1 / sum L / (G J)
    };
    if (controlled_) out.emplace_back("drive_inertia_kg_m2", drive_inertia_);  // only then: old outputs unchanged
    for (std::size_t i = 0; i < sections_.size(); ++i) {
      const Section& s = sections_[i];
      const std::string key = "section_" + std::to_string(i) + "_" + s.name;
      out.emplace_back(key + ".polar_moment_m4", s.polar_moment());
      out.emplace_back(key + ".wave_speed_m_s", std::sqrt(s.shear_modulus / s.density));
      out.emplace_back(key + ".element_length_m", s.length / static_cast<double>(s.elements));
    }
    return out;
  }

 private:
  std::vector<Section> sections_;
  std::size_t elements_ = 0;
  bool lumped_;
  double alpha_, beta_;
  bool real_frame_;
  double top_speed_, weight_on_bit_;
  bool controlled_;
  double drive_inertia_;
  [[nodiscard]] std::size_t top_offset() const noexcept { return controlled_ ? 1 : 0; }
};

}  // namespace

DRILLSIM_EXPORT_PLUGIN(TorsionalBar, "torsional_bar", "1.0.0",
                       "torsional bar elements (eqs 3.1, 3.2), pipe/collar sections, Rayleigh damping (eq 3.4)")
