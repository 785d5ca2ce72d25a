// Statistical linearisation of the bit-rock forces (seed section 5.5.1, eqs 5.15-5.31): from the previous
// step's Gaussian state, the depth of cut d ~ N(mu, sigma^2) (the bit's axial displacement) and the bit speed
// omega ~ N(Omega + E(v_t), var(v_t)), the law's expectations give
//   WOB^e = k_W d + f_W,  TOB^e = k_T d + f_T,   k = E[df/dd] (eq 5.21),  f = E[f] - k mu (eq 5.20),
// so K_eq = K + (k_W e_a + k_T e_t) e_a^T and the load gains -f_W e_a - f_T e_t (the bit forces oppose the
// displacement and rotation, eq A2). E(u) enters TOB through the law (eqs 5.24, 5.25). Beyond the seed, TOB's
// slope with the bit speed, c = E[dTOB/d omega], enters as C_eq = C + c e_t e_t^T (a velocity-weakening friction
// law makes it negative: the negative damping that lets stick-slip grow).
#pragma once

#include <cstddef>
#include <drillsim/sdk.hpp>

#include "bit_system.hpp"
#include "stochastic_newmark.hpp"

namespace drillsim::at {

struct BitLinearisationOptions {
  bool force_quadrature = false;  // ignore the law's closed forms (compare the Gauss-Hermite fallback)
  std::size_t quadrature_order = 48;
  bool speed_slope = true;  // TOB's slope with bit speed as an equivalent damping (false: the seed's eqs 5.20-5.29)
};

class BitLineariser {
 public:
  /// `constant_load` is the model's load plus the noise's mean force at its DOF.
  BitLineariser(const BitSystem& system, Eigen::VectorXd constant_load, BitLinearisationOptions options)
      : system_(system), load_(std::move(constant_load)), options_(options) {}

  Status operator()(const GaussianState& state, std::size_t step, EquivalentLinearSystem& out);

  /// The Gaussian bit state and expectations of the last call.
  [[nodiscard]] const GaussianBitState& bit_state() const noexcept { return bit_state_; }
  [[nodiscard]] const BitRockExpectation& expectation() const noexcept { return expectation_; }
  [[nodiscard]] bool closed_form() const noexcept { return closed_form_; }

  /// The Gaussian bit state read from a state of [q; v].
  [[nodiscard]] GaussianBitState bit_state_of(const GaussianState& state) const;

 private:
  const BitSystem& system_;
  Eigen::VectorXd load_;
  BitLinearisationOptions options_;
  GaussianBitState bit_state_;
  BitRockExpectation expectation_;
  bool closed_form_ = true;
};

}  // namespace drillsim::at
