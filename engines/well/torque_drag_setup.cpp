#include "torque_drag_setup.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "survey.hpp"

namespace drillsim::torque_drag {
namespace {

const OperationInfo operations_table[] = {
    {DragOperation::hoisting, "hoisting", "Hoisting (pick-up)", "hookload_surface_N", nullptr},
    {DragOperation::lowering, "lowering", "Lowering (slack-off)", "slackoff_surface_N", nullptr},
    {DragOperation::rotating_off_bottom, "rotating_off_bottom", "Rotating off bottom", "hookload_rotating_surface_N",
     "torque_rotating_surface_Nm"},
    {DragOperation::rotating_on_bottom, "rotating_on_bottom", "Rotating on bottom (drilling)",
     "hookload_drilling_surface_N", "torque_drilling_surface_Nm"},
    {DragOperation::ream_out, "ream_out", "Reaming out", "hookload_ream_out_surface_N", "torque_ream_out_surface_Nm"},
    {DragOperation::ream_in, "ream_in", "Reaming in", "hookload_ream_in_surface_N", "torque_ream_in_surface_Nm"},
};

std::string number(double v) {
  std::ostringstream out;
  out.precision(12);
  out << v;
  return out.str();
}

}  // namespace

const OperationInfo& operation_info(DragOperation operation) noexcept {
  for (const OperationInfo& info : operations_table)
    if (info.operation == operation) return info;
  return operations_table[0];
}

DragOperation operation_from(const std::string& name) {
  for (const OperationInfo& info : operations_table)
    if (name == info.name) return info.operation;
  throw std::invalid_argument("solver.operations: '" + name +
                              "' is not one of: hoisting, lowering, rotating_off_bottom, rotating_on_bottom, "
                              "ream_out, ream_in");
}

Schema torque_drag_schema() {
  const Schema well_fields = {
      choice("type", {"vertical", "hold", "build", "drop", "turn"}, "section type"),
      real("length", "m", "length of a vertical or hold section").optional_without_default(),
      real("rate", "deg/30m", "dogleg severity of a build, drop or turn (or give radius)").optional_without_default(),
      real("radius", "m", "radius of curvature of a build, drop or turn (or give rate)").optional_without_default(),
      real("to_inclination", "deg", "inclination at the end of a build or drop (turn: default unchanged)")
          .optional_without_default(),
      real("to_azimuth", "deg", "azimuth at the end of a turn").optional_without_default(),
      real("azimuth", "deg", "direction of a build that starts from vertical").optional_without_default(),
  };
  const Schema string_fields = {
      text("component", "name of the section, e.g. drill_collar, heavy_weight, drill_pipe").otherwise(std::string()),
      real("outer_diameter", "m", "outer diameter (also the torque arm)"),
      real("inner_diameter", "m", "inner diameter (or give unit_weight; both: weight from unit_weight)")
          .optional_without_default(),
      real("unit_weight", "N/m", "weight per length in air, tool joints included").optional_without_default(),
      real("length", "m", "length; the top section may omit it to reach the surface").optional_without_default(),
  };
  return {
      integer("samples", "Monte Carlo samples (ignored by strategy = deterministic)")
          .otherwise(std::int64_t{20000})
          .at_least(1),
      choice("strategy", {"deterministic", "random_friction", "random_contact", "random_friction_and_contact"},
             "random strategy (seed 6.4.2): friction from [random.friction] per element (gaussian: strategy 1; "
             "ornstein_uhlenbeck: correlated field along MD), contact from [random.contact] (strategy 2), or both")
          .otherwise(std::string("deterministic")),
      real("friction", "1", "friction coefficient mu of the deterministic profile and of strategy 2").at_least(0.0),
      real("contact_probability_curved", "1", "strategy 2: probability of contact in curved elements (seed: p)")
          .within(0.0, 1.0)
          .otherwise(1.0),
      real("contact_probability_hold", "1",
           "strategy 2: probability of contact in straight inclined elements (seed: 1)")
          .within(0.0, 1.0)
          .otherwise(1.0),
      real("contact_probability_vertical", "1", "strategy 2: probability of contact in vertical elements (seed: 0)")
          .within(0.0, 1.0)
          .otherwise(0.0),
      texts("operations",
            "operations to compute: hoisting, lowering, rotating_off_bottom, rotating_on_bottom, "
            "ream_out, ream_in")
          .otherwise(std::vector<std::string>{"hoisting", "lowering", "rotating_off_bottom"}),
      real("weight_on_bit", "N", "rotating on bottom: weight on bit").at_least(0.0).otherwise(0.0),
      real("torque_on_bit", "N m", "rotating on bottom: torque at the bit").at_least(0.0).otherwise(0.0),
      real("ream_axial_speed", "m/s", "reaming: axial speed of the string").at_least(0.0).otherwise(0.3),
      real("ream_rotary_speed", "rad/s", "reaming: rotary speed of the string")
          .at_least(0.0)
          .otherwise(6.283185307179586),
      choice(
          "trajectory", {"sections", "s_well", "survey"},
          "how the well is given: [[solver.well]] sections, the seed's parametric S-well (s_well_*), or a survey file")
          .otherwise(std::string("sections")),
      tables("well", well_fields, "trajectory = sections: the planned sections from the surface down")
          .optional_without_default(),
      file("survey", "trajectory = survey: CSV file (MD m, inclination deg, azimuth deg), relative to the config file")
          .optional_without_default(),
      real("s_well_top_vertical_length", "m", "S-well part A, vertical (seed 6.5.1: 300)")
          .at_least(0.0)
          .otherwise(300.0),
      real("s_well_build_rate", "deg/30m", "S-well part B, build rate (seed: 3)").above(0.0).otherwise(3.0),
      real("s_well_hold_inclination", "deg", "S-well part C, hold inclination (seed: 45)")
          .above(0.0)
          .below(180.0)
          .otherwise(45.0),
      real("s_well_hold_length", "m", "S-well part C, hold length (seed: 300)").at_least(0.0).otherwise(300.0),
      real("s_well_drop_rate", "deg/30m", "S-well part D, drop rate back to vertical (seed: 3)")
          .above(0.0)
          .otherwise(3.0),
      real("s_well_bottom_vertical_length", "m", "S-well part E, vertical (seed: 200)").at_least(0.0).otherwise(200.0),
      real("s_well_azimuth", "deg", "S-well: azimuth of its plane").otherwise(0.0),
      tables("string", string_fields, "drillstring sections from the bit up"),
      real("bit_depth", "m",
           "measured depth of the bit when the top string section omits its length "
           "(default: the well's total depth)")
          .optional_without_default(),
      real("mud_density", "kg/m^3", "drilling mud density, inside and outside the string").at_least(0.0),
      real("steel_density", "kg/m^3", "density of the string's steel").above(0.0).otherwise(7850.0),
      real("gravity", "m/s^2", "acceleration of gravity").above(0.0).otherwise(9.80665),
      real("element_length", "m", "longest element in curved intervals (seed 6.5.2: 30)").above(0.0).otherwise(30.0),
      boolean("split_straight_sections",
              "cut straight intervals into element_length pieces too (seed: one element "
              "per straight section)")
          .otherwise(false),
      tables("hole",
             {text("label", "name of the section, e.g. casing_13_3_8").otherwise(std::string()),
              real("bottom_md", "m", "measured depth of the section's bottom, e.g. the casing shoe"),
              real("friction", "1", "friction coefficient in this section (e.g. cased hole)")},
             "hole sections from the surface down, each with its own friction (e.g. the casing to its shoe); below "
             "the last one the hole has solver.friction (open hole). Deterministic profile and strategy 2 only")
          .optional_without_default(),
      boolean("buckling", "check compressive operations for sinusoidal and helical buckling").otherwise(true),
      real("hole_diameter", "m", "hole diameter for the buckling clearance (not in the seed; 12 1/4 in)")
          .above(0.0)
          .otherwise(0.31115),
      real("youngs_modulus", "Pa", "Young's modulus of the string (buckling)").above(0.0).otherwise(207e9),
      integer("profile_points", "most nodes kept per Monte Carlo profile (envelope, percentiles)")
          .at_least(2)
          .otherwise(std::int64_t{400}),
      boolean("profile_statistics",
              "Monte Carlo: mean, envelope and P5/P50/P95 at every profile node (false: surface "
              "values only, for sweeps)")
          .otherwise(true),
      boolean("diagnostics",
              "also report the buoyancy factor, depths, element count and the drawn friction / contact "
              "statistics (seed Figs 6.6, 6.10); sweeps may switch them off")
          .otherwise(true),
      boolean("write_survey", "also write the trajectory as a survey table (survey.csv)").otherwise(false),
  };
}

std::vector<std::size_t> hole_of_elements(const well::Elements& elements, const std::vector<HoleSection>& hole) {
  std::vector<std::size_t> out(elements.count, hole.size());
  for (std::size_t i = 0; i < elements.count; ++i) {
    const double mid = 0.5 * (elements.md_lower[i] + elements.md_upper[i]);
    for (std::size_t k = 0; k < hole.size(); ++k)
      if (mid < hole[k].bottom_md) {
        out[i] = k;
        break;
      }
  }
  return out;
}

std::vector<well::SectionSpec> section_specs(const std::vector<ParameterSet>& tables) {
  std::vector<well::SectionSpec> out;
  for (std::size_t i = 0; i < tables.size(); ++i) {
    const ParameterSet& p = tables[i];
    well::SectionSpec s;
    s.label = "solver.well[" + std::to_string(i) + "]";
    try {
      s.type = well::section_type_from(p.text("type"));
    } catch (const std::invalid_argument& error) {
      throw std::invalid_argument(s.label + ".type: " + error.what());
    }
    s.length = p.real("length");
    s.rate = p.real("rate");
    s.radius = p.real("radius");
    s.to_inclination = p.real("to_inclination");
    s.to_azimuth = p.real("to_azimuth");
    s.azimuth = p.real("azimuth");
    out.push_back(s);
  }
  return out;
}

std::vector<well::StringSectionSpec> string_specs(const std::vector<ParameterSet>& tables) {
  std::vector<well::StringSectionSpec> out;
  for (std::size_t i = 0; i < tables.size(); ++i) {
    const ParameterSet& p = tables[i];
    well::StringSectionSpec s;
    s.label = "solver.string[" + std::to_string(i) + "]";
    s.component = p.text("component");
    s.outer_diameter = p.real("outer_diameter");
    s.inner_diameter = p.real("inner_diameter");
    s.unit_weight = p.real("unit_weight");
    s.length = p.real("length");
    out.push_back(s);
  }
  return out;
}

TorqueDragSetup make_setup(const ParameterSet& p) {
  TorqueDragSetup setup;
  const std::string& trajectory = p.text("trajectory");
  std::vector<well::Station> stations;
  std::string source;
  if (trajectory == "survey") {
    if (!p.has("survey")) throw std::invalid_argument("solver.survey: required when trajectory = \"survey\"");
    if (p.has("well")) throw std::invalid_argument("solver.well: given with trajectory = \"survey\"; give one of them");
    try {
      stations = well::read_survey_csv(p.text("survey"));
    } catch (const std::invalid_argument& error) {
      throw ParameterError("survey", error.what());  // reported at the config's `survey` line
    }
    source = p.text("survey");
  } else if (trajectory == "s_well") {
    if (p.has("well") || p.has("survey"))
      throw std::invalid_argument(
          "solver.trajectory = \"s_well\" takes the s_well_* keys; remove solver.well / solver.survey");
    stations = well::build_sections(well::s_well_sections(
        p.real("s_well_top_vertical_length"), p.real("s_well_build_rate"), p.real("s_well_hold_inclination"),
        p.real("s_well_hold_length"), p.real("s_well_drop_rate"), p.real("s_well_bottom_vertical_length"),
        p.real("s_well_azimuth")));
    source = "solver (s_well)";
    // Seed 6.5.2 (Figs 6.15-6.17): the length of the hold section over that of all the other sections.
    setup.hold_length_ratio =
        p.real("s_well_hold_length") / (stations.back().measured_depth - p.real("s_well_hold_length"));
  } else {
    if (!p.has("well") || p.tables("well").empty())
      throw std::invalid_argument(
          "solver.well: required when trajectory = \"sections\" (list [[solver.well]] sections "
          "from the surface down)");
    if (p.has("survey"))
      throw std::invalid_argument("solver.survey: given with trajectory = \"sections\"; give one of them");
    stations = well::build_sections(section_specs(p.tables("well")));
    source = "solver.well";
  }
  setup.trajectory = std::make_unique<well::Trajectory>(std::move(stations), source);

  well::Fluids fluids;
  fluids.mud_density = p.real("mud_density");
  fluids.steel_density = p.real("steel_density");
  fluids.gravity = p.real("gravity");
  setup.string = std::make_unique<well::Drillstring>(string_specs(p.tables("string")), fluids,
                                                     setup.trajectory->total_depth(), p.real("bit_depth"));
  std::vector<double> hole_breaks;
  if (p.has("hole")) {
    const std::vector<ParameterSet>& hole = p.tables("hole");
    for (std::size_t i = 0; i < hole.size(); ++i) {
      HoleSection h;
      const std::string key = "solver.hole[" + std::to_string(i) + "]";
      h.label = hole[i].text("label").empty() ? key : hole[i].text("label");
      h.bottom_md = hole[i].real("bottom_md");
      h.friction = hole[i].real("friction");
      const double above = setup.hole.empty() ? 0.0 : setup.hole.back().bottom_md;
      if (!std::isfinite(h.bottom_md) || !(h.bottom_md > above))
        throw std::invalid_argument(key + ".bottom_md = " + number(h.bottom_md) +
                                    ": the rule is deeper than the section above (" + number(above) + " m)");
      if (!std::isfinite(h.friction) || h.friction < 0.0)
        throw std::invalid_argument(key + ".friction = " + number(h.friction) + ": the rule is a finite value >= 0");
      setup.hole.push_back(h);
      hole_breaks.push_back(h.bottom_md);
    }
  }
  // A hole-section boundary is an element end, so each element has one friction coefficient.
  setup.elements = well::discretise(*setup.trajectory, *setup.string, p.real("element_length"),
                                    p.boolean("split_straight_sections"), hole_breaks);

  for (const std::string& name : p.texts("operations")) {
    const DragOperation op = operation_from(name);
    for (DragOperation seen : setup.operations)
      if (seen == op) throw std::invalid_argument("solver.operations: '" + name + "' is listed twice");
    setup.operations.push_back(op);
  }
  if (setup.operations.empty()) throw std::invalid_argument("solver.operations: the list is empty");

  const std::string& strategy = p.text("strategy");
  setup.strategy = strategy == "random_friction"               ? Strategy::random_friction
                   : strategy == "random_contact"              ? Strategy::random_contact
                   : strategy == "random_friction_and_contact" ? Strategy::random_friction_and_contact
                                                               : Strategy::deterministic;
  setup.samples = static_cast<std::uint64_t>(p.integer("samples"));
  setup.friction = p.real("friction");
  setup.element_hole = hole_of_elements(setup.elements, setup.hole);
  for (std::size_t i = 0; i < setup.elements.count; ++i)
    setup.element_friction.push_back(
        setup.element_hole[i] < setup.hole.size() ? setup.hole[setup.element_hole[i]].friction : setup.friction);
  if (!setup.hole.empty() &&
      (setup.strategy == Strategy::random_friction || setup.strategy == Strategy::random_friction_and_contact))
    throw std::invalid_argument(
        "solver.hole: friction per hole section applies to the deterministic profile and strategy 2; strategy = \"" +
        strategy + "\" draws every element's friction from [random.friction]");
  setup.contact_probability[static_cast<int>(well::ElementKind::vertical)] = p.real("contact_probability_vertical");
  setup.contact_probability[static_cast<int>(well::ElementKind::hold)] = p.real("contact_probability_hold");
  setup.contact_probability[static_cast<int>(well::ElementKind::curved)] = p.real("contact_probability_curved");
  for (const char* key : {"friction", "contact_probability_vertical", "contact_probability_hold",
                          "contact_probability_curved", "weight_on_bit", "torque_on_bit"}) {
    const double v = p.real(key);
    const bool probability = std::string(key).rfind("contact", 0) == 0;
    if (!std::isfinite(v) || v < 0.0 || (probability && v > 1.0))
      throw std::invalid_argument(std::string("solver.") + key + " = " + number(v) + ": the rule is " +
                                  (probability ? "0 <= p <= 1" : "a finite value >= 0"));
  }
  setup.load.weight_on_bit = p.real("weight_on_bit");
  setup.load.torque_on_bit = p.real("torque_on_bit");
  setup.load.axial_speed = p.real("ream_axial_speed");
  setup.load.rotary_speed = p.real("ream_rotary_speed");
  for (DragOperation op : setup.operations)
    if ((op == DragOperation::ream_out || op == DragOperation::ream_in) &&
        !(setup.load.axial_speed > 0.0 || setup.load.rotary_speed > 0.0))
      throw std::invalid_argument(
          "solver.ream_axial_speed and solver.ream_rotary_speed are both 0: reaming needs one "
          "of them > 0");
  setup.buckling = p.boolean("buckling");
  setup.hole_diameter = p.real("hole_diameter");
  setup.youngs_modulus = p.real("youngs_modulus");
  if (setup.buckling)
    for (const well::StringSection& s : setup.string->sections())
      if (!(s.outer_diameter < setup.hole_diameter))
        throw std::invalid_argument("solver.hole_diameter = " + number(setup.hole_diameter) +
                                    ": the rule is "
                                    "hole_diameter > the outer diameter of every string section (" +
                                    s.label + ".outer_diameter = " + number(s.outer_diameter) + " m)");
  setup.write_survey = p.boolean("write_survey");
  setup.profile_statistics = p.boolean("profile_statistics");
  setup.diagnostics = p.boolean("diagnostics");
  setup.profile_points = static_cast<std::size_t>(p.integer("profile_points"));
  if (setup.profile_points < 2)
    throw std::invalid_argument("solver.profile_points = " + std::to_string(setup.profile_points) +
                                ": the rule is >= 2");
  return setup;
}

}  // namespace drillsim::torque_drag
