#include "scalar_transition.hpp"

namespace drillsim::path_integration {

void scalar_transition_moments(const ScalarSystem& system, double tau, std::size_t substeps, std::vector<double>& m,
                               std::vector<double>& s) {
  const std::size_t n = m.size();
  const double G = system.noise_intensity(), h = tau / static_cast<double>(substeps);
  std::vector<double> a(n), da(n), km[4], ks[4], mt(n), st(n);
  for (auto& k : km) k.resize(n);
  for (auto& k : ks) k.resize(n);
  auto rates = [&](const std::vector<double>& mm, const std::vector<double>& ss, std::vector<double>& dm,
                   std::vector<double>& ds) {
    ScalarDriftBlock block;
    block.count = n;
    block.w = mm.data();
    block.drift = a.data();
    block.slope = da.data();
    system.drift(block);
    for (std::size_t k = 0; k < n; ++k) {
      dm[k] = a[k];
      ds[k] = 2.0 * da[k] * ss[k] + G;
    }
  };
  for (std::size_t step = 0; step < substeps; ++step) {
    rates(m, s, km[0], ks[0]);
    for (std::size_t k = 0; k < n; ++k) mt[k] = m[k] + 0.5 * h * km[0][k], st[k] = s[k] + 0.5 * h * ks[0][k];
    rates(mt, st, km[1], ks[1]);
    for (std::size_t k = 0; k < n; ++k) mt[k] = m[k] + 0.5 * h * km[1][k], st[k] = s[k] + 0.5 * h * ks[1][k];
    rates(mt, st, km[2], ks[2]);
    for (std::size_t k = 0; k < n; ++k) mt[k] = m[k] + h * km[2][k], st[k] = s[k] + h * ks[2][k];
    rates(mt, st, km[3], ks[3]);
    for (std::size_t k = 0; k < n; ++k) {
      m[k] += h / 6.0 * (km[0][k] + 2.0 * km[1][k] + 2.0 * km[2][k] + km[3][k]);
      s[k] += h / 6.0 * (ks[0][k] + 2.0 * ks[1][k] + 2.0 * ks[2][k] + ks[3][k]);
    }
  }
}

}  // namespace drillsim::path_integration
