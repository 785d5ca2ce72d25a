#include "transition.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

namespace drillsim::path_integration {

Eigen::Matrix2d van_loan_covariance(const Eigen::Matrix2d& A, double G, double tau) {
  // exp([[-A, Q], [0, A^T]] tau) = [[., F12], [0, F22]]: Phi = F22^T and Sigma = Phi F12 (Van Loan 1978).
  Eigen::Matrix4d block = Eigen::Matrix4d::Zero();
  block.topLeftCorner<2, 2>() = -A * tau;
  block(1, 3) = G * tau;
  block.bottomRightCorner<2, 2>() = A.transpose() * tau;
  const Eigen::Matrix4d E = block.exp();
  const Eigen::Matrix2d phi = E.bottomRightCorner<2, 2>().transpose();
  const Eigen::Matrix2d sigma = phi * E.topRightCorner<2, 2>();
  return 0.5 * (sigma + sigma.transpose());
}

Gaussian oscillator_covariance(double G0, double xi, double wn, double t) {
  const double wd = wn * std::sqrt(1.0 - xi * xi);                          // eq 4.38
  const double A = xi * wn / wd * std::sin(2.0 * wd * t);                   // eq 4.33
  const double B = xi * xi * wn * wn / (wd * wd) * std::cos(2.0 * wd * t);  // eq 4.34
  const double decay = std::exp(-2.0 * xi * wn * t);
  const double ratio = wn * wn / (wd * wd);
  Gaussian g;
  g.var_x = G0 / (4.0 * xi * wn * wn * wn) * (1.0 - decay * (ratio + A - B));  // eq 4.30
  g.var_v = G0 / (4.0 * xi * wn) * (1.0 - decay * (ratio - A - B));            // eq 4.31
  const double s = std::sin(wd * t);
  g.cov_xv = G0 / (2.0 * wd * wd) * decay * s * s;  // eq 4.32
  return g;
}

Gaussian oscillator_stationary(double G0, double xi, double wn) {
  Gaussian g;
  g.var_x = G0 / (4.0 * xi * wn * wn * wn);
  g.var_v = G0 / (4.0 * xi * wn);
  return g;
}

namespace {

void evaluate(const System& system, std::size_t count, double time, const double* x, const double* v, double* a,
              double* dx = nullptr, double* dv = nullptr) {
  DriftBlock block;
  block.count = count;
  block.time = time;
  block.x = x;
  block.v = v;
  block.acceleration = a;
  block.d_dx = dx;
  block.d_dv = dv;
  system.drift(block);
}

}  // namespace

void rk4_mean(const System& system, std::size_t count, double* x, double* v, double t, double tau,
              std::size_t substeps) {
  if (count == 0) return;
  const std::size_t n = std::max<std::size_t>(substeps, 1);
  const double h = tau / static_cast<double>(n);
  std::vector<double> xs(count), vs(count), a(count), kx(count), kv(count);
  for (std::size_t s = 0; s < n; ++s) {
    const double t0 = t + static_cast<double>(s) * h;
    // Stage 1
    evaluate(system, count, t0, x, v, a.data());
    for (std::size_t k = 0; k < count; ++k) {
      kx[k] = v[k];
      kv[k] = a[k];
      xs[k] = x[k] + 0.5 * h * v[k];
      vs[k] = v[k] + 0.5 * h * a[k];
    }
    // Stage 2
    evaluate(system, count, t0 + 0.5 * h, xs.data(), vs.data(), a.data());
    for (std::size_t k = 0; k < count; ++k) {
      kx[k] += 2.0 * vs[k];
      kv[k] += 2.0 * a[k];
      const double v2 = vs[k];
      xs[k] = x[k] + 0.5 * h * v2;
      vs[k] = v[k] + 0.5 * h * a[k];
    }
    // Stage 3
    evaluate(system, count, t0 + 0.5 * h, xs.data(), vs.data(), a.data());
    for (std::size_t k = 0; k < count; ++k) {
      kx[k] += 2.0 * vs[k];
      kv[k] += 2.0 * a[k];
      const double v3 = vs[k];
      xs[k] = x[k] + h * v3;
      vs[k] = v[k] + h * a[k];
    }
    // Stage 4
    evaluate(system, count, t0 + h, xs.data(), vs.data(), a.data());
    for (std::size_t k = 0; k < count; ++k) {
      kx[k] += vs[k];
      kv[k] += a[k];
      x[k] += h / 6.0 * kx[k];
      v[k] += h / 6.0 * kv[k];
    }
  }
}

LinearFit detect_linearity(const System& system, double x_low, double x_high, double v_low, double v_high, double t0,
                           double t1) {
  constexpr std::size_t n = 7;
  std::vector<double> xs, vs;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      xs.push_back(x_low + (x_high - x_low) * static_cast<double>(i) / (n - 1));
      vs.push_back(v_low + (v_high - v_low) * static_cast<double>(j) / (n - 1));
    }
  const std::size_t m = xs.size();
  std::vector<double> a(m), dadx(m), dadv(m);
  LinearFit fit;
  fit.linear = true;
  bool first = true;
  for (const double t : {t0, 0.5 * (t0 + t1), t1}) {
    evaluate(system, m, t, xs.data(), vs.data(), a.data(), dadx.data(), dadv.data());
    // Fit from the values (corners of the lattice), so a wrong Jacobian cannot fake linearity.
    const std::size_t c00 = 0, c10 = (n - 1) * n, c01 = n - 1;
    const double k_x = (a[c10] - a[c00]) / (x_high - x_low);
    const double k_v = (a[c01] - a[c00]) / (v_high - v_low);
    const double offset = a[c00] - k_x * xs[c00] - k_v * vs[c00];
    double scale = 0.0;
    for (std::size_t k = 0; k < m; ++k)
      scale = std::max(scale, std::abs(a[k]) + std::abs(k_x * xs[k]) + std::abs(k_v * vs[k]));
    scale = std::max(scale, 1e-300);
    for (std::size_t k = 0; k < m; ++k) {
      const double residual = std::abs(a[k] - (k_x * xs[k] + k_v * vs[k] + offset)) / scale;
      fit.worst_mismatch = std::max(fit.worst_mismatch, residual);
    }
    if (first) {
      fit.k_x = k_x;
      fit.k_v = k_v;
      first = false;
    } else {
      const double dk =
          (std::abs(k_x - fit.k_x) * (x_high - x_low) + std::abs(k_v - fit.k_v) * (v_high - v_low)) / scale;
      fit.worst_mismatch = std::max(fit.worst_mismatch, dk);
    }
  }
  fit.linear = fit.worst_mismatch <= 1e-10;
  fit.x_ref = 0.5 * (x_low + x_high);
  fit.v_ref = 0.5 * (v_low + v_high);
  if (fit.linear) {
    // A linear drift with a Jacobian that disagrees is a bug in the system adapter; say so rather than
    // integrate a covariance from the wrong matrix.
    for (std::size_t k = 0; k < m; ++k) {
      const double scale = std::abs(fit.k_x) + std::abs(fit.k_v) + 1e-300;
      if (std::abs(dadx[k] - fit.k_x) + std::abs(dadv[k] - fit.k_v) > 1e-6 * scale) {
        throw std::runtime_error("path integration: the system's drift is linear but its Jacobian (" +
                                 std::to_string(dadx[k]) + ", " + std::to_string(dadv[k]) +
                                 ") disagrees with the slopes of the drift (" + std::to_string(fit.k_x) + ", " +
                                 std::to_string(fit.k_v) + ")");
      }
    }
  }
  return fit;
}

namespace {
/// The fitted affine drift, with the forcing sampled from the system at the reference point.
class FittedAffine final : public System {
 public:
  FittedAffine(const System& system, const LinearFit& fit) : system_(system), fit_(fit) {}
  void drift(const DriftBlock& block) const override {
    double a = 0.0;
    evaluate(system_, 1, block.time, &fit_.x_ref, &fit_.v_ref, &a);
    const double forcing = a - fit_.k_x * fit_.x_ref - fit_.k_v * fit_.v_ref;
    for (std::size_t i = 0; i < block.count; ++i)
      block.acceleration[i] = fit_.k_x * block.x[i] + fit_.k_v * block.v[i] + forcing;
  }
  double noise_intensity() const override { return system_.noise_intensity(); }

 private:
  const System& system_;
  const LinearFit& fit_;
};
}  // namespace

AffineStep linear_step(const System& system, const LinearFit& fit, double t, double tau, std::size_t substeps) {
  // RK4 of an affine ODE is itself affine in the start, so three starts give it exactly.
  const FittedAffine affine(system, fit);
  std::array<double, 3> x = {0.0, 1.0, 0.0}, v = {0.0, 0.0, 1.0};
  rk4_mean(affine, 3, x.data(), v.data(), t, tau, substeps);
  AffineStep step;
  step.tau = tau;
  step.offset << x[0], v[0];
  step.M << x[1] - x[0], x[2] - x[0], v[1] - v[0], v[2] - v[0];
  Eigen::Matrix2d A;
  A << 0.0, 1.0, fit.k_x, fit.k_v;
  step.covariance = van_loan_covariance(A, system.noise_intensity(), tau);
  return step;
}

void linearised_step(const System& system, std::size_t count, const double* x, const double* v, double t, double tau,
                     std::size_t substeps, Gaussian* out) {
  if (count == 0) return;
  const std::size_t n = std::max<std::size_t>(substeps, 1);
  const double h = tau / static_cast<double>(n);
  const double G = system.noise_intensity();
  // State y = (x, v, Sxx, Sxv, Svv); the Lyapunov part S' = A S + S A^T + diag(0, G) with A = [[0, 1], [ax, av]].
  constexpr std::size_t dim = 5;
  std::vector<std::array<double, dim>> y(count), stage(count), sum(count);
  std::vector<double> sx(count), sv(count), a(count), ax(count), av(count);
  for (std::size_t k = 0; k < count; ++k) y[k] = {x[k], v[k], 0.0, 0.0, 0.0};
  auto rate = [&](std::size_t k, const std::array<double, dim>& s) {
    const double sxx = s[2], sxv = s[3], svv = s[4];
    return std::array<double, dim>{s[1], a[k], 2.0 * sxv, svv + ax[k] * sxx + av[k] * sxv,
                                   2.0 * (ax[k] * sxv + av[k] * svv) + G};
  };
  for (std::size_t s = 0; s < n; ++s) {
    const double t0 = t + static_cast<double>(s) * h;
    const double times[4] = {t0, t0 + 0.5 * h, t0 + 0.5 * h, t0 + h};
    const double weights[4] = {1.0, 2.0, 2.0, 1.0};
    const double advance[4] = {0.5 * h, 0.5 * h, h, 0.0};
    for (std::size_t k = 0; k < count; ++k) {
      stage[k] = y[k];
      sum[k].fill(0.0);
    }
    for (int r = 0; r < 4; ++r) {
      for (std::size_t k = 0; k < count; ++k) {
        sx[k] = stage[k][0];
        sv[k] = stage[k][1];
      }
      evaluate(system, count, times[r], sx.data(), sv.data(), a.data(), ax.data(), av.data());
      for (std::size_t k = 0; k < count; ++k) {
        const auto f = rate(k, stage[k]);
        for (std::size_t d = 0; d < dim; ++d) {
          sum[k][d] += weights[r] * f[d];
          stage[k][d] = y[k][d] + advance[r] * f[d];
        }
      }
    }
    for (std::size_t k = 0; k < count; ++k)
      for (std::size_t d = 0; d < dim; ++d) y[k][d] += h / 6.0 * sum[k][d];
  }
  for (std::size_t k = 0; k < count; ++k) {
    out[k].mean_x = y[k][0];
    out[k].mean_v = y[k][1];
    out[k].var_x = y[k][2];
    out[k].cov_xv = y[k][3];
    out[k].var_v = y[k][4];
  }
}

}  // namespace drillsim::path_integration
