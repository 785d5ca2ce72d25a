// `file` parameters are resolved against the config file's folder, so a study runs the same from anywhere.
#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

#include "host/config_fixture.hpp"

TEST_CASE("a file parameter is taken relative to the config file", "[host][config]") {
  std::ifstream in(std::string(DRILLSIM_SOURCE_DIR) + "/configs/ch6_hoisting_drag.toml");
  std::stringstream text;
  text << in.rdbuf();
  const std::string survey = drillsim::test::edit(text.str(), "trajectory = \"s_well\"",
                                                  "trajectory = \"survey\"\nsurvey = \"wells/s_well.csv\"");
  drillsim::test::TempConfig config(survey);
  const auto plan = drillsim::host::load_study(config.path(), drillsim::test::builtin_registry(), {}, std::nullopt);
  const std::string expected = (config.dir() / "wells" / "s_well.csv").lexically_normal().string();
  for (const auto& case_plan : plan.cases)
    CHECK(case_plan.points.front().study.solver.parameters.text("survey") == expected);
}
