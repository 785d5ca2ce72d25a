// The sample-inner kernels of the axial-torsional Monte Carlo step (newmark_sampler.cpp, eqs 5.33, 5.34 with the
// implicit bit solve): the block's state is structure of arrays, DOF i of sample s at [i * count + s], so every
// loop below runs over the samples of a block in vector lanes. One copy per instruction-set level, picked by the
// caller's SimdLevel (SamplerSettings::simd_level: active_simd_level() unless a test forces one; the environment
// variable DRILLSIM_ISA forces it for a run); every copy does the same IEEE operations in the same order
// (sampler_kernels.cpp is compiled with -ffp-contract=off), so the bits do not depend on the level.
#pragma once

#include <cstddef>
#include <drillsim/banded.hpp>
#include <drillsim/random_block.hpp>

namespace drillsim::at::kernels {

/// The terms of eq 5.33's right side beyond the two band products, per sample (SoA) where they vary.
struct RowTerms {
  const double* load = nullptr;  // F0 (n)
  double dt = 0.0, half = 0.0;
  const double* bridge_force = nullptr;   // (C + dt/2 K) b (n), or null without the bridge term
  const double* bridge_normal = nullptr;  // P (B)
  std::size_t noise_dof = 0, axial = 0, torsional = 0, top = 0;
  const double* noise = nullptr;  // w (B): dt w at the noise DOF
  const double* wob = nullptr;    // the previous step's bit forces (B): -dt/2 WOB, -dt/2 TOB
  const double* tob = nullptr;
  const double* motor_torque = nullptr;  // (B), or null without a controlled top: dt T_m at the top
};

/// r = -dt [C v + K (q + dt/2 v)] + dt F0 (- c P) + dt w e_noise - dt/2 (WOB e_a + TOB e_t) (+ dt T_m e_top), then
/// the forward sweep of the E0 solve, in one pass over the DOFs (right_side_sweep.hpp).
void right_side_forward(SimdLevel level, const banded::BandMatrix& damping, const banded::BandMatrix& stiffness,
                        const banded::SymmetricBandFactor& factor, const double* q, const double* v,
                        const RowTerms& terms, double* r, std::size_t count) noexcept;

/// The predictor and corrector of every DOF once r = E0^-1 (right side) is known:
///   q += dt/2 (2 v + r) + b_i P,  v += r   (b null: no bridge term), then with the end-of-step bit forces
///   v -= dt/2 (g_a W + g_t T),    q -= dt^2/4 (g_a W + g_t T)    (g_a, g_t: the fixed columns E0^-1 e_a, E0^-1 e_t)
struct Advance {
  double* q = nullptr;
  double* v = nullptr;
  double* r = nullptr;  // in: the forward-swept right side; out: E0^-1 of it (backward_rows_and_advance)
  const double* bridge = nullptr;
  const double* bridge_normal = nullptr;
  const double* g_axial = nullptr;
  const double* g_torsional = nullptr;
  const double* wob = nullptr;
  const double* tob = nullptr;
  double half = 0.0, quarter = 0.0;
  std::size_t count = 0;
};

/// The backward sweep of the E0 solve (SymmetricBandFactor::backward's operations) for rows end - 1 down to
/// `begin`, nothing else: rows end .. n - 1 must be final already.
void backward_rows(SimdLevel level, const banded::SymmetricBandFactor& factor, double* r, std::size_t count,
                   std::size_t begin, std::size_t end) noexcept;
/// The same sweep with each row's predictor and corrector right after it (the row is still in L1): the bit
/// forces of the step (wob, tob) must be final.
void backward_rows_and_advance(SimdLevel level, const banded::SymmetricBandFactor& factor, const Advance& step,
                               std::size_t begin, std::size_t end) noexcept;
/// The predictor and corrector alone, rows begin .. end - 1 (their r final).
void advance_rows(SimdLevel level, const Advance& step, std::size_t begin, std::size_t end) noexcept;

/// One Newton pass of the implicit bit solve (newmark_sampler.hpp) over a block, after a law call at
/// (d_try, w_try): the residual, its norm in units of 1 nm and 1 micro-rad/s, acceptance or a halved step,
/// convergence, and the next trial point. phase per sample: 0 first evaluation, 1 searching, 2 converged
/// (stored as doubles so that the masks stay in the lanes of the values).
struct NewtonBlock {
  std::size_t count = 0;
  double a_aa = 0.0, a_at = 0.0, b_ta = 0.0, b_tt = 0.0;
  const double* d_pred = nullptr;
  const double* w_pred = nullptr;
  const double* W = nullptr;  // the law at the trial point: WOB, TOB and their slopes
  const double* T = nullptr;
  const double* Wd = nullptr;
  const double* Td = nullptr;
  const double* Tw = nullptr;
  double* d_try = nullptr;
  double* w_try = nullptr;
  double* d_acc = nullptr;
  double* w_acc = nullptr;
  double* norm = nullptr;        // the accepted point's residual norm, sqrt(x^2 + y^2) in the lanes
  double* accepted_x = nullptr;  // and its scaled residual (x, y), for the exact hypot of a near tie
  double* accepted_y = nullptr;
  double* dir_d = nullptr;
  double* dir_w = nullptr;
  double* lambda = nullptr;
  double* wob = nullptr;  // out: the accepted point's forces
  double* tob = nullptr;
  double* phase = nullptr;
  double* scratch = nullptr;  // 7 count values
};

struct NewtonPass {
  bool all_converged = false;
  std::size_t failed = 0;  // the first sample whose line search fell below a step of 1e-12, or count
};

NewtonPass newton_pass(SimdLevel level, const NewtonBlock& block) noexcept;

}  // namespace drillsim::at::kernels
