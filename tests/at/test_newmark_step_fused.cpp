// The fused passes of NewmarkStep (right_side_sweep.hpp: products, updates and forward sweep in one pass; the
// backward sweep, Woodbury rows and close in another; the transposed output of the SN covariance) against the
// separate passes they replaced, which advance() still takes when given an impulse: with a zero impulse both paths
// must give the same values bit for bit (r + 0 changes no finite value but -0), for every band kernel: half widths
// 1, 2 (with and without the odd offsets that the even-offset kernel skips), 3 and 4 (explicit bounds), with the
// rank-one stiffness update, the damping update, both, and none.
#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cstdint>
#include <vector>

#include "engines/axial_torsional/newmark_step.hpp"

namespace {

using drillsim::at::DampingUpdate;
using drillsim::at::NewmarkStep;
using drillsim::at::StiffnessUpdate;

/// A symmetric positive definite band matrix: diagonal `diagonal`, off-diagonals of size ~1 within the band,
/// the odd offsets zero if `even_only`. Deterministic (a fixed linear congruential sequence).
Eigen::MatrixXd band_matrix(std::size_t n, std::size_t p, bool even_only, double diagonal, std::uint64_t seed) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  std::uint64_t state = seed;
  const auto next = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 9007199254740992.0 - 0.5;  // [-0.5, 0.5)
  };
  for (std::size_t i = 0; i < n; ++i) {
    a(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)) = diagonal * (1.0 + 0.2 * next());
    for (std::size_t d = 1; d <= p && i + d < n; ++d) {
      const double value = even_only && d % 2 == 1 ? 0.0 : next();
      a(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i + d)) = value;
      a(static_cast<Eigen::Index>(i + d), static_cast<Eigen::Index>(i)) = value;
    }
  }
  return a;
}

}  // namespace

TEST_CASE("NewmarkStep: the fused free-response passes give the separate passes' bits", "[at]") {
  const std::size_t n = 13, columns = 24;
  const double dt = 1e-2;
  struct Band {
    std::size_t p;
    bool even_only;
  };
  for (const Band band : {Band{1, false}, Band{2, true}, Band{2, false}, Band{3, false}, Band{4, true}}) {
    const Eigen::MatrixXd M = band_matrix(n, band.p, band.even_only, 40.0, 1 + band.p);
    const Eigen::MatrixXd C = band_matrix(n, band.p, band.even_only, 8.0, 11 + band.p);
    const Eigen::MatrixXd K = band_matrix(n, band.p, band.even_only, 900.0, 21 + band.p);
    NewmarkStep step(M, C, K, band.p, dt);
    StiffnessUpdate stiffness{n - 2, {{n - 2, 35.0}, {n - 1, -4.0}, {n - 5, 2.5}}};
    DampingUpdate damping{n - 1, 0.75};
    for (int variant = 0; variant < 4; ++variant) {
      CAPTURE(band.p, band.even_only, variant);
      REQUIRE(step.set_update(variant & 1 ? stiffness : StiffnessUpdate{}, variant & 2 ? damping : DampingUpdate{}));
      std::vector<double> q(n * columns), v(n * columns);
      std::uint64_t state = 99 + static_cast<std::uint64_t>(variant);
      for (std::size_t k = 0; k < n * columns; ++k) {  // full-mantissa values, so that a reordered sum shows
        state = state * 6364136223846793005ULL + 1442695040888963407ULL;
        q[k] = 0.1 * (static_cast<double>(state >> 11) / 9007199254740992.0 - 0.5);
        state = state * 6364136223846793005ULL + 1442695040888963407ULL;
        v[k] = static_cast<double>(state >> 11) / 9007199254740992.0 - 0.5;
      }
      std::vector<double> q_fused = q, v_fused = v, q_separate = q, v_separate = v;
      const std::vector<double> zero(n * columns, 0.0);
      NewmarkStep::Workspace work;
      step.advance(q_fused.data(), v_fused.data(), columns, nullptr, nullptr, work);
      step.advance(q_separate.data(), v_separate.data(), columns, zero.data(), nullptr, work);
      std::vector<double> transposed(2 * n * columns);
      step.advance_transposed(q.data(), v.data(), columns, transposed.data(), work);
      std::size_t differ = 0, transposed_differ = 0, moved = 0;
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t k = 0; k < columns; ++k) {
          const std::size_t at = i * columns + k;
          differ += q_fused[at] != q_separate[at] || v_fused[at] != v_separate[at];
          transposed_differ += transposed[k * 2 * n + i] != q_fused[at] || transposed[k * 2 * n + n + i] != v_fused[at];
          moved += v_fused[at] != v[at];
        }
      CHECK(differ == 0);
      CHECK(transposed_differ == 0);
      CHECK(moved == n * columns);  // the step did something to every value
    }
  }
}
