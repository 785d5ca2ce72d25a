// The release window's extent (engines/path_integration/release_window.hpp, docs/path-integration.md 6.4) is set
// by the main grid's extent, not its cell counts: issue 19, where the exponential ch4 PI's main grid went from
// 200 x 120 to 420 x 240 cells, the margins (then 0.08 and 1.5 main cells) halved and its t13 stick mass moved
// from 0.542843 to 0.542202. On the chapter's [1, 3.5] x [-0.8, 0.8] the margins are the pre-engine chapter
// code's 1e-3 (x, each side) and 0.02 (x' above the stick line) at any cell count.
#include <catch2/catch.hpp>

#include "engines/path_integration/grid.hpp"
#include "engines/path_integration/release_window.hpp"
#include "pi/pi_test_support.hpp"

namespace engine = drillsim::path_integration;
using drillsim::test::pi::BaseCase;
using drillsim::test::pi::BaseCaseSlip;

TEST_CASE("release window margins are 1e-3 and 0.02 on the chapter's extent at 200 x 120 and 420 x 240 cells", "[pi]") {
  const BaseCaseSlip system;
  const double tau = BaseCase::slip_duration / 12.0;
  // Leave points far outside the one-step state's +-8 sd, so the window's x bounds are theirs plus the margin.
  const double leave_low = BaseCase::leave_x - 0.1, leave_high = BaseCase::leave_x + 0.2;
  const engine::ReleaseWindowSpec spec;
  for (const auto& [x_cells, v_cells] : {std::pair<std::size_t, std::size_t>{200, 120}, {420, 240}}) {
    const engine::Grid grid(engine::GridSpec{1.0, 3.5, x_cells, -0.8, 0.8, v_cells, 4});
    engine::PathIntegrator main(system, grid, BaseCase::stick_line());
    main.start_on_line(BaseCase::leave_x, 0.0, BaseCase::leave_time);
    const engine::GridSpec window = engine::release_window_grid(main, 0, tau, leave_low, leave_high, spec);
    INFO(x_cells << " x " << v_cells << " main cells");
    CHECK(window.x_min == Approx(leave_low - 1e-3).margin(1e-12));
    CHECK(window.x_max == Approx(leave_high + 1e-3).margin(1e-12));
    CHECK(window.v_max == Approx(BaseCase::stick_speed + 0.02).margin(1e-12));
    CHECK(window.x_cells == spec.x_cells);
    CHECK(window.v_cells == spec.v_cells);
  }
}
