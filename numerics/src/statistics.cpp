// Sample statistics (see drillsim/statistics.hpp for the definitions and the standard-error formulas).
#include "drillsim/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace drillsim::stats {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

std::string number(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

void require_samples(const char* function, const double* x, std::size_t n) {
  if (n == 0) throw std::invalid_argument(std::string(function) + ": needs at least one sample, got 0");
  if (x == nullptr) throw std::invalid_argument(std::string(function) + ": data pointer is null");
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i])) {
      throw std::invalid_argument(std::string(function) + ": every sample must be finite, sample " + std::to_string(i) +
                                  " is " + number(x[i]));
    }
  }
}

void require_level(const char* function, double q) {
  if (!(q >= 0.0 && q <= 1.0)) {
    throw std::invalid_argument(std::string(function) + ": level must satisfy 0 <= q <= 1, got " + number(q));
  }
}

double sorted_percentile(const double* sorted, std::size_t n, double q) {
  const double h = static_cast<double>(n - 1) * q;
  const auto below = static_cast<std::size_t>(std::floor(h));
  if (below + 1 >= n) return sorted[n - 1];
  return sorted[below] + (h - static_cast<double>(below)) * (sorted[below + 1] - sorted[below]);
}

void require_sorted(const char* function, const double* sorted, std::size_t n) {
  if (n == 0) throw std::invalid_argument(std::string(function) + ": needs at least one sample, got 0");
  if (sorted == nullptr) throw std::invalid_argument(std::string(function) + ": data pointer is null");
  if (!std::is_sorted(sorted, sorted + n)) {
    throw std::invalid_argument(std::string(function) + ": data must be sorted in ascending order");
  }
}

std::vector<double> sorted_copy(const double* x, std::size_t n) {
  std::vector<double> sorted(x, x + n);
  std::sort(sorted.begin(), sorted.end());
  return sorted;
}

// Freedman-Diaconis: width 2 IQR n^(-1/3), clamped to [10, 200] bins so a heavy tie (IQR = 0) or a few
// outliers cannot produce a useless histogram.
std::size_t freedman_diaconis_bins(const std::vector<double>& sorted, double span) {
  constexpr std::size_t fewest = 10, most = 200;
  const std::size_t n = sorted.size();
  const double iqr = sorted_percentile(sorted.data(), n, 0.75) - sorted_percentile(sorted.data(), n, 0.25);
  const double width = 2.0 * iqr / std::cbrt(static_cast<double>(n));
  if (!(width > 0.0)) return most;
  const double bins = std::ceil(span / width);
  if (!(bins < static_cast<double>(most))) return most;
  return std::max(fewest, static_cast<std::size_t>(bins));
}

double sorted_kernel_density(const double* sorted, std::size_t n, double at, double bandwidth) {
  // Terms beyond 9 bandwidths are below 1e-17 of the peak: skip them using the sort order.
  const double reach = 9.0 * bandwidth;
  const double* begin = std::lower_bound(sorted, sorted + n, at - reach);
  const double* end = std::upper_bound(begin, sorted + n, at + reach);
  double sum = 0.0;
  for (const double* p = begin; p != end; ++p) {
    const double u = (*p - at) / bandwidth;
    sum += std::exp(-0.5 * u * u);
  }
  constexpr double inv_sqrt_two_pi = 0.39894228040143267793994605993438;
  return sum * inv_sqrt_two_pi / (static_cast<double>(n) * bandwidth);
}

struct Axis {
  double low, high, width;
  std::size_t bins;
};

Axis resolve_axis(const char* function, const double* x, std::size_t n, const Binning& binning) {
  const bool has_low = !std::isnan(binning.low), has_high = !std::isnan(binning.high);
  if (has_low != has_high) {
    throw std::invalid_argument(std::string(function) + ": give both range limits or neither, got low = " +
                                number(binning.low) + ", high = " + number(binning.high));
  }
  if (has_low && !(std::isfinite(binning.low) && std::isfinite(binning.high) && binning.low < binning.high)) {
    throw std::invalid_argument(std::string(function) + ": range must satisfy low < high (both finite), got [" +
                                number(binning.low) + ", " + number(binning.high) + "]");
  }
  const auto [min_it, max_it] = std::minmax_element(x, x + n);
  double span = has_low ? binning.high - binning.low : *max_it - *min_it;
  if (!(span > 0.0)) span = *min_it == 0.0 ? 1e-6 : 1e-6 * std::fabs(*min_it);

  std::size_t bins = binning.bins;
  if (bins == 0) bins = freedman_diaconis_bins(sorted_copy(x, n), span);

  Axis axis{};
  axis.bins = bins;
  if (has_low) {
    axis.low = binning.low;
    axis.high = binning.high;
    axis.width = span / static_cast<double>(bins);
  } else if (bins == 1) {
    axis.width = 2.0 * span;
    axis.low = 0.5 * (*min_it + *max_it) - span;
    axis.high = axis.low + axis.width;
  } else {
    // Half-bin margin: the first and last centres sit on the sample minimum and maximum.
    axis.width = span / static_cast<double>(bins - 1);
    axis.low = (*max_it > *min_it ? *min_it : *min_it - 0.5 * span) - 0.5 * axis.width;
    axis.high = axis.low + static_cast<double>(bins) * axis.width;
  }
  return axis;
}

// Bin of value v, or bins if it is outside [low, high]; high itself belongs to the last bin.
std::size_t bin_of(const Axis& axis, double v) {
  if (v < axis.low || v > axis.high) return axis.bins;
  const auto i = static_cast<std::size_t>((v - axis.low) / axis.width);
  return std::min(i, axis.bins - 1);
}

Histogram empty_histogram(const Axis& axis, std::size_t n) {
  Histogram h;
  h.low = axis.low;
  h.high = axis.high;
  h.width = axis.width;
  h.total = n;
  h.centres.resize(axis.bins);
  for (std::size_t i = 0; i < axis.bins; ++i) h.centres[i] = axis.low + (static_cast<double>(i) + 0.5) * axis.width;
  h.counts.assign(axis.bins, 0.0);
  return h;
}

void normalise(const std::vector<double>& counts, double n_times_area, std::vector<double>& density,
               std::vector<double>& stderr_out) {
  density.resize(counts.size());
  stderr_out.resize(counts.size());
  for (std::size_t i = 0; i < counts.size(); ++i) {
    density[i] = counts[i] / n_times_area;
    stderr_out[i] = std::sqrt(counts[i]) / n_times_area;
  }
}

Histogram histogram_on(const Axis& axis, const double* x, std::size_t n) {
  Histogram h = empty_histogram(axis, n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t b = bin_of(axis, x[i]);
    if (b == axis.bins)
      ++h.outside;
    else
      h.counts[b] += 1.0;
  }
  normalise(h.counts, static_cast<double>(n) * axis.width, h.density, h.density_stderr);
  return h;
}

}  // namespace

Moments moments(const double* x, std::size_t n) {
  require_samples("moments", x, n);
  Moments m;
  m.count = n;
  const double count = static_cast<double>(n);

  double sum = 0.0;
  double lowest = x[0], highest = x[0];
  for (std::size_t i = 0; i < n; ++i) {
    sum += x[i];
    lowest = std::min(lowest, x[i]);
    highest = std::max(highest, x[i]);
  }
  const double mean = sum / count;
  m.mean = mean;
  m.minimum = lowest;
  m.maximum = highest;
  if (n < 2) return m;

  double s1 = 0.0, s2 = 0.0, s3 = 0.0, s4 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = x[i] - mean;
    const double d2 = d * d;
    s1 += d;
    s2 += d2;
    s3 += d2 * d;
    s4 += d2 * d2;
  }
  // s1 is the rounding error of the mean; removing it is the "corrected two-pass" variance (Chan, Golub,
  // LeVeque 1983), exact in exact arithmetic and more accurate when |mean| >> std.
  const double ss = std::max(0.0, s2 - s1 * s1 / count);
  const double m2 = ss / count, m3 = s3 / count, m4 = s4 / count;
  m.std = std::sqrt(ss / (count - 1.0));
  m.mean_stderr = m.std / std::sqrt(count);
  if (m2 > 0.0) {
    m.skewness = m3 / (m2 * std::sqrt(m2));
    m.kurtosis = m4 / (m2 * m2);
    m.std_stderr = std::sqrt(std::max(0.0, m4 - m2 * m2) / (4.0 * m2 * count));
  } else {
    m.std_stderr = 0.0;
  }
  if (n >= 3) {
    const double var_skew = 6.0 * count * (count - 1.0) / ((count - 2.0) * (count + 1.0) * (count + 3.0));
    m.skewness_stderr = std::sqrt(var_skew);
    if (n >= 4) {
      m.kurtosis_stderr = std::sqrt(4.0 * (count * count - 1.0) * var_skew / ((count - 3.0) * (count + 5.0)));
    }
  }
  return m;
}

double percentile(const double* sorted, std::size_t n, double q) {
  require_sorted("percentile", sorted, n);
  require_level("percentile", q);
  return sorted_percentile(sorted, n, q);
}

double silverman_bandwidth(const double* sorted, std::size_t n) {
  require_sorted("silverman_bandwidth", sorted, n);
  if (n < 2) return 0.0;
  const Moments m = moments(sorted, n);
  const double iqr = sorted_percentile(sorted, n, 0.75) - sorted_percentile(sorted, n, 0.25);
  double spread = m.std;
  if (iqr > 0.0) spread = std::min(spread, iqr / 1.34);
  return 0.9 * spread * std::pow(static_cast<double>(n), -0.2);
}

double kernel_density(const double* sorted, std::size_t n, double at, double bandwidth) {
  require_sorted("kernel_density", sorted, n);
  if (!(bandwidth > 0.0)) {
    throw std::invalid_argument("kernel_density: bandwidth must be > 0, got " + number(bandwidth));
  }
  return sorted_kernel_density(sorted, n, at, bandwidth);
}

Percentiles percentiles(const double* x, std::size_t n, const std::vector<double>& levels) {
  require_samples("percentiles", x, n);
  for (double q : levels) require_level("percentiles", q);
  const std::vector<double> sorted = sorted_copy(x, n);
  Percentiles result;
  result.levels = levels;
  result.bandwidth = silverman_bandwidth(sorted.data(), n);
  const bool constant = sorted.front() == sorted.back();
  for (double q : levels) {
    const double value = sorted_percentile(sorted.data(), n, q);
    result.values.push_back(value);
    double error = nan;
    if (constant) {
      error = 0.0;
    } else if (q > 0.0 && q < 1.0 && result.bandwidth > 0.0) {
      const double f = sorted_kernel_density(sorted.data(), n, value, result.bandwidth);
      error = std::sqrt(q * (1.0 - q) / static_cast<double>(n)) / f;
    }
    result.standard_errors.push_back(error);
  }
  return result;
}

Histogram histogram_density(const double* x, std::size_t n, std::size_t bins, double low, double high) {
  return histogram_density(x, n, Binning{bins, low, high});
}

Histogram histogram_density(const double* x, std::size_t n, const Binning& binning) {
  require_samples("histogram_density", x, n);
  return histogram_on(resolve_axis("histogram_density", x, n, binning), x, n);
}

Histogram2D histogram_density_2d(const double* x, const double* y, std::size_t n, const Binning& x_binning,
                                 const Binning& y_binning) {
  require_samples("histogram_density_2d (x)", x, n);
  require_samples("histogram_density_2d (y)", y, n);
  const Axis ax = resolve_axis("histogram_density_2d (x)", x, n, x_binning);
  const Axis ay = resolve_axis("histogram_density_2d (y)", y, n, y_binning);
  Histogram2D h;
  h.x_axis = histogram_on(ax, x, n);
  h.y_axis = histogram_on(ay, y, n);
  h.nx = ax.bins;
  h.ny = ay.bins;
  h.total = n;
  h.counts.assign(h.nx * h.ny, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t bx = bin_of(ax, x[i]), by = bin_of(ay, y[i]);
    if (bx == ax.bins || by == ay.bins)
      ++h.outside;
    else
      h.counts[by * h.nx + bx] += 1.0;
  }
  // Seed eq 3.18: p = n_cell / (N dq dq').
  normalise(h.counts, static_cast<double>(n) * ax.width * ay.width, h.density, h.density_stderr);
  return h;
}

ProfileEnvelope envelope(const double* data, std::size_t samples, std::size_t points) {
  if (samples == 0) throw std::invalid_argument("envelope: needs at least one sample, got 0");
  ProfileEnvelope e;
  e.points = points;
  if (points == 0) return e;
  require_samples("envelope", data, samples * points);
  for (auto* v : {&e.mean, &e.minimum, &e.maximum, &e.p5, &e.p50, &e.p95}) v->resize(points);
  std::vector<double> column(samples);
  for (std::size_t p = 0; p < points; ++p) {
    double sum = 0.0;
    for (std::size_t s = 0; s < samples; ++s) {
      column[s] = data[s * points + p];
      sum += column[s];
    }
    e.mean[p] = sum / static_cast<double>(samples);
    std::sort(column.begin(), column.end());
    e.minimum[p] = column.front();
    e.maximum[p] = column.back();
    e.p5[p] = sorted_percentile(column.data(), samples, 0.05);
    e.p50[p] = sorted_percentile(column.data(), samples, 0.50);
    e.p95[p] = sorted_percentile(column.data(), samples, 0.95);
  }
  return e;
}

}  // namespace drillsim::stats
