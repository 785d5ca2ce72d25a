// Sweep outputs (host/src/sweep_outputs.cpp, issue 17 item 4): units on sweep.csv, axis labels from the
// quantity's name and unit, a 95 % band from the standard error, one series per secondary swept value, a
// colour map for two swept ranges, constant and all-NaN quantities skipped.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "sweep_outputs.hpp"

using namespace drillsim;
using namespace drillsim::host;

namespace {

const Table* sweep_table_named(const ResultStore& store, const std::string& name) {
  for (const Table& t : store.tables)
    if (t.name == name) return &t;
  return nullptr;
}

const Plot* sweep_plot_named(const ResultStore& store, const std::string& name) {
  for (const Plot& p : store.plots)
    if (p.name == name) return &p;
  return nullptr;
}

}  // namespace

TEST_CASE("sweep outputs: a quantity's label and unit come from its summary key", "[post][sweep]") {
  CHECK(describe_quantity("hookload_surface_N").label == "hookload surface");
  CHECK(describe_quantity("hookload_surface_N").unit == "N");
  CHECK(describe_quantity("hookload_surface_N.mean").label == "hookload surface, mean");
  CHECK(describe_quantity("hookload_surface_N.mean").unit == "N");
  CHECK(describe_quantity("hookload_surface_N.skewness").unit == "1");
  CHECK(describe_quantity("torque_rotating_surface_Nm.p95").unit == "N m");
  CHECK(describe_quantity("hookload_surface_N.mean_stderr").label == "hookload surface, mean, standard error");
  CHECK(describe_quantity("buckling.lowering.sinusoidal_length_m").label == "buckling, lowering, sinusoidal length");
  CHECK(describe_quantity("buckling.lowering.sinusoidal_length_m").unit == "m");
  CHECK(describe_quantity("bit_speed_rad_s").unit == "rad/s");
  // "per" divides (the ch4 solver's stiffness and damping keys); the name keeps at least one token.
  CHECK(describe_quantity("K_N_m_per_rad").unit == "N m/rad");
  CHECK(describe_quantity("K_N_m_per_rad").label == "K");
  CHECK(describe_quantity("C_N_m_s_per_rad").unit == "N m s/rad");
  CHECK(describe_quantity("bit_speed_rad_per_s").unit == "rad/s");
  CHECK(describe_quantity("J_kg_m2").unit == "kg m^2");
  CHECK(describe_quantity("samples_per_s").unit.empty());
  CHECK(describe_quantity("samples").unit == "1");  // counts, fractions and ratios are dimensionless
  CHECK(describe_quantity("leave_stick_count").unit == "1");
  CHECK(describe_quantity("stick_fraction").label == "stick fraction");
  CHECK(axis_label(describe_quantity("S0")) == "S0");
  CHECK(axis_label(describe_quantity("stick_ratio_1")) == "stick ratio (1)");
}

TEST_CASE("sweep outputs: a key that names no unit is dimensionless; one with an unreadable unit gets none",
          "[post][sweep]") {
  // ch4's dimensionless variables (eqs 4.12-4.19: x = phi / 2 pi, t~ = omega_n t), its probability masses and
  // flags: no unit token anywhere in the key, so unit 1 by the naming rule (docs/config.md).
  for (const char* key : {"leave_x", "time_step", "omega_tilde", "f_cutting", "deterministic.period",
                          "deterministic.strobe_x_07", "deterministic.has_stick", "mc.stick_mass.point_03",
                          "mc.outside.point_13", "stick_entry_x.mean", "pi.leave_time", "model.lumped_mass"})
    CHECK(describe_quantity(key).unit == "1");
  // Counts, indices, coefficients and flags by what they are.
  CHECK(describe_quantity("stick_slip.severity_index").unit == "1");
  CHECK(describe_quantity("random_friction.static_coefficient_variance").unit == "1");
  CHECK(describe_quantity("closure.iterations").unit == "1");
  // A spectral density S0 and keys with a unit word the table cannot read: no unit claimed, never 1.
  CHECK(describe_quantity("S0").unit.empty());
  CHECK(describe_quantity("excitation_S0").unit.empty());
  CHECK(describe_quantity("samples_per_s").unit.empty());
  CHECK(describe_quantity("mean_m_per_furlong").unit.empty());
  // Words after the unit: standard errors, exact values and errors keep it; z-scores and relative errors are 1.
  CHECK(describe_quantity("controller.top_speed_error_max_rad_s_stderr").unit == "rad/s");
  CHECK(describe_quantity("displacement.mean_m_exact").unit == "m");
  CHECK(describe_quantity("rate.mean_m_per_s_error").unit == "m/s");
  CHECK(describe_quantity("displacement.mean_m_z").unit == "1");
  CHECK(describe_quantity("rate.second_moment_m2_per_s2_relative_error").unit == "1");
  CHECK(describe_quantity("rate.second_moment_rad2_per_s2").unit == "rad^2/s^2");
  CHECK(describe_quantity("model.section_0_pipe.polar_moment_m4").unit == "m^4");
  // "_N_m" is a torque in every key that has it (N m, not N/m); summary.json's display block in field units.
  CHECK(describe_quantity("controller.max_torque_N_m").unit == "N m");
  CHECK(describe_quantity("deterministic.hookload_surface_klbf").unit == "klbf");
  CHECK(describe_quantity("deterministic.torque_rotating_surface_kftlbf").unit == "kft lbf");
  CHECK(describe_quantity("deterministic.well_depth_ft").unit == "ft");
}

TEST_CASE("sweep outputs: two swept ranges give one series per secondary value, bands and a map", "[post][sweep]") {
  CasePlan plan;
  plan.name = "base";
  // 3 x 2 grid: p (first axis) 0.2, 0.5, 0.8; sigma 0.01, 0.02.
  std::vector<std::vector<std::pair<std::string, double>>> scalars;
  for (double sigma : {0.01, 0.02})
    for (double p : {0.2, 0.5, 0.8}) {
      SweepPoint point;
      point.numeric = {{"solver.p", p}, {"solver.sigma", sigma}};
      plan.points.push_back(point);
      scalars.push_back({{"load_N.mean", 1000.0 * p + sigma},
                         {"load_N.mean_stderr", 10.0},
                         {"elements_1", 33.0},
                         {"nothing_N", std::nan("")}});
    }
  const std::vector<std::string> names = {"load_N.mean", "load_N.mean_stderr", "elements_1", "nothing_N"};
  ResultStore store;
  add_sweep_outputs(plan, "", names, scalars, store);
  const Table* sweep = sweep_table_named(store, "sweep");
  REQUIRE(sweep != nullptr);
  REQUIRE(sweep->columns.size() == 7);
  CHECK(sweep->columns[0].name == "point");  // point_KK, the sweep point's one number in every file
  CHECK(sweep->columns[0].values == std::vector<double>{0, 1, 2, 3, 4, 5});
  CHECK(sweep->columns[3].unit == "N");  // units filled from the keys
  CHECK(sweep->columns[5].unit == "1");
  CHECK(sweep_point_name(3) == "point_03");
  CHECK(sweep_point_name(123) == "point_123");
  // Constant (elements) and all-NaN quantities and standard errors get no plot.
  CHECK(sweep_plot_named(store, "sweep_elements_1") == nullptr);
  CHECK(sweep_plot_named(store, "sweep_nothing_N") == nullptr);
  CHECK(sweep_plot_named(store, "sweep_load_N.mean_stderr") == nullptr);
  const Plot* plot = sweep_plot_named(store, "sweep_load_N.mean");
  REQUIRE(plot != nullptr);
  CHECK(plot->x_label == "solver.p");
  CHECK(plot->y_label == "load, mean (N)");
  // Per sigma: a band and a labelled line.
  REQUIRE(plot->series.size() == 4);
  CHECK(plot->series[0].style == SeriesStyle::band);
  CHECK(plot->series[1].label == "solver.sigma = 0.01");
  CHECK(plot->series[3].label == "solver.sigma = 0.02");
  const Table* second = sweep_table_named(store, plot->series[3].table);
  REQUIRE(second != nullptr);
  CHECK(second->columns[0].values == std::vector<double>{0.2, 0.5, 0.8});
  CHECK(second->columns[1].values[1] == 500.02);
  CHECK(second->columns[2].values[1] == Approx(500.02 - 19.6).epsilon(1e-15));  // 1.96 standard errors
  CHECK(second->columns[3].values[1] == Approx(500.02 + 19.6).epsilon(1e-15));
  // The map: {ny, nx} = {2, 3}, row-major over (sigma, p).
  const Plot* heat = sweep_plot_named(store, "sweep_map_load_N.mean");
  REQUIRE(heat != nullptr);
  const Array* map = nullptr;
  for (const Array& a : store.arrays)
    if (a.name == heat->map_array) map = &a;
  REQUIRE(map != nullptr);
  CHECK(map->shape == std::vector<std::size_t>{2, 3});
  CHECK(map->data[0] == 200.01);
  CHECK(map->data[5] == 800.02);
  CHECK(heat->colour_label == "load, mean (N)");
}

TEST_CASE("sweep outputs: one swept value gives points, no map", "[post][sweep]") {
  CasePlan plan;
  std::vector<std::vector<std::pair<std::string, double>>> scalars;
  for (double f : {0.1, 0.2, 0.3}) {
    SweepPoint point;
    point.numeric = {{"solver.friction", f}};
    plan.points.push_back(point);
    scalars.push_back({{"hookload_surface_N", 1e6 * (1 + f)}});
  }
  ResultStore store;
  add_sweep_outputs(plan, "case/", {"hookload_surface_N"}, scalars, store);
  const Plot* plot = sweep_plot_named(store, "case/sweep_hookload_surface_N");
  REQUIRE(plot != nullptr);
  REQUIRE(plot->series.size() == 1);
  CHECK(plot->series[0].style == SeriesStyle::points);
  CHECK(plot->series[0].label == "hookload surface");
  CHECK(plot->y_label == "hookload surface (N)");
  CHECK(store.arrays.empty());
  CHECK(sweep_table_named(store, "case/sweep") != nullptr);
}

TEST_CASE("sweep outputs: secondary values that differ in the 7th digit get labels of their own", "[post][sweep]") {
  // 6 significant digits printed 0.1000001 as 0.1: two series with one label. Shortest round trip keeps every
  // value apart and reads back as the same double.
  CHECK(shortest_number(0.1) == "0.1");
  CHECK(shortest_number(0.1000001) == "0.1000001");
  CHECK(shortest_number(2e-7) == "2e-07");
  CHECK(shortest_number(20000) == "20000");
  for (double v : {0.1, 0.1000001, 1.0 / 3.0, 2e-7, 123456.789012345, -4.5e-300})
    CHECK(std::stod(shortest_number(v)) == v);
  CasePlan plan;
  plan.name = "base";
  std::vector<std::vector<std::pair<std::string, double>>> scalars;
  for (double sigma : {0.1, 0.1000001})
    for (double p : {0.2, 0.5}) {
      SweepPoint point;
      point.numeric = {{"solver.p", p}, {"solver.sigma", sigma}};
      plan.points.push_back(point);
      scalars.push_back({{"load_N", 1000.0 * p + sigma}});
    }
  ResultStore store;
  add_sweep_outputs(plan, "", {"load_N"}, scalars, store);
  const Plot* plot = sweep_plot_named(store, "sweep_load_N");
  REQUIRE(plot != nullptr);
  REQUIRE(plot->series.size() == 2);
  CHECK(plot->series[0].label == "solver.sigma = 0.1");
  CHECK(plot->series[1].label == "solver.sigma = 0.1000001");
}
