// The chapter-4 base case as a study for the stick_slip_monte_carlo solver: the model, bit-rock and friction
// plugins of `c` and the kinetic friction's white noise of intensity S0 = 2e-4 (eq 4.22).
#pragma once

#include "sdof/fake_study.hpp"
#include "sdof/sdof_test_support.hpp"

namespace drillsim::test::sdof {

inline void fill_base_case_study(FakeStudy& study, const Components& c) {
  study.single["model"] = c.model;
  study.single["bit_rock"] = c.bit;
  study.single["friction"] = c.friction;
  study.random.emplace_back("kinetic_friction",
                            drillsim::test::make_plugin<drillsim::RandomInput>("white_noise", {{"S0", 2e-4}}));
}

}  // namespace drillsim::test::sdof
