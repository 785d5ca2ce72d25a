// Gauss-Hermite quadrature of expectations under a Gaussian, and the fallback every statistical-linearisation
// solver uses for a bit-rock law without closed-form expectations (seed eqs 5.19-5.21, issue 6).
#pragma once

#include <cstddef>
#include <vector>

#include "drillsim/bit_rock_law.hpp"
#include "drillsim/friction_law.hpp"
#include "drillsim/status.hpp"

namespace drillsim::quadrature {

/// Probabilists' Gauss-Hermite rule: E[f(Z)], Z ~ N(0, 1), is approximated by sum_i weights[i] f(nodes[i]),
/// exactly for polynomials of degree < 2 order. Nodes ascend; the weights sum to 1.
struct GaussHermiteRule {
  std::vector<double> nodes, weights;
};

/// Golub-Welsch: nodes are the eigenvalues of the Jacobi matrix of He_k (off-diagonal sqrt(k)), weights the
/// squared first components of its eigenvectors. Throws std::invalid_argument unless 1 <= order <= 200.
GaussHermiteRule gauss_hermite(std::size_t order);

/// Gauss-Legendre rule on [-1, 1] (weights sum to 2), exact for polynomials of degree < 2 order; for smooth
/// integrands on a finite interval, e.g. a folded normal density. Throws unless 1 <= order <= 200.
struct GaussLegendreRule {
  std::vector<double> nodes, weights;
};
GaussLegendreRule gauss_legendre(std::size_t order);

/// Expectations of a bit-rock law under a Gaussian state (depth of cut and bit speed independent) by product
/// Gauss-Hermite quadrature of evaluate(): E[WOB], E[TOB], and the equivalent slopes by eq 5.19,
/// E[(d - mu) f(d, omega)] / sigma^2, which for a Gaussian equals E[df/dd] (eq 5.21) and needs only values.
/// With sigma_d = 0 the slopes are the law's own at the mean (weight_on_bit_slope, torque_on_bit_slope).
/// The rule converges slowly for laws with kinks (error of a few 1e-4 relative at order 48 for the drag bit,
/// see tests/at/test_drag_bit_expectations.cpp); the stiffness ratios and friction_coefficient stay NaN.
Status expectation_by_quadrature(const BitRockLaw& law, const GaussianBitState& state, const FrictionLaw* friction,
                                 BitRockExpectation& out, std::size_t order = 48) noexcept;

/// The law's closed forms when it provides them (BitRockLaw::expectation), otherwise the quadrature above.
/// `closed_form`, if given, tells which was used.
Status bit_rock_expectation(const BitRockLaw& law, const GaussianBitState& state, const FrictionLaw* friction,
                            BitRockExpectation& out, std::size_t order = 48, bool* closed_form = nullptr) noexcept;

}  // namespace drillsim::quadrature
