// Sample statistics for Monte Carlo results: moments, percentiles, density histograms, profile envelopes.
//
// Used by the analysis post-processors and by solvers directly (e.g. for a stopping rule on the standard
// error of a mean). Every function is a pure function of its input in the given order: sums run in sample
// order, so a result is bit-identical for any thread count as long as the samples arrive in sample order
// (which StudyContext::map_samples guarantees).
//
// Errors: invalid input (no samples, a non-finite value, a level outside [0, 1], an empty or reversed range)
// throws std::invalid_argument with a message stating the rule and the value found. A statistic that is
// undefined for valid data (the standard deviation of one sample, the skewness of constant data) is NaN.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

namespace drillsim::stats {

inline constexpr double not_given = std::numeric_limits<double>::quiet_NaN();

/// The first four moments of a sample and the standard error of each.
///
/// Definitions (m_k = (1/n) sum (x_i - mean)^k, the central sample moments):
///   mean, std = sqrt(sum (x_i - mean)^2 / (n - 1)),
///   skewness = m3 / m2^(3/2) and kurtosis = m4 / m2^2 (moment estimators as in the seed's Fig 6.7b;
///   kurtosis is the non-excess one: 3 for a normal distribution).
/// Standard errors:
///   mean_stderr = std / sqrt(n)                                  (any distribution with finite variance)
///   std_stderr = sqrt((m4 - m2^2) / (4 m2 n))                     (delta method; any distribution with
///                                                                 finite fourth moment; sigma/sqrt(2n) for
///                                                                 normal data)
///   skewness_stderr = sqrt(6n(n-1) / ((n-2)(n+1)(n+3)))           NORMAL THEORY
///   kurtosis_stderr = sqrt(4(n^2-1) skewness_stderr^2 / ((n-3)(n+5)))  NORMAL THEORY
/// The last two are the exact standard errors, for normal data, of the bias-adjusted estimators G1, G2
/// (the "SES"/"SEK" of common statistics packages). For the moment estimators reported here they are
/// slightly conservative: the exact normal-theory variances of m3/m2^1.5 and m4/m2^2 are smaller by the
/// factors (n-2)^2 / (n(n-1)) and (n-2)^2 (n-3)^2 / ((n-1)^2 (n+1)^2), i.e. 0.3 % and 1 % at n = 1000.
/// They say how far skewness and kurtosis of a normal population would scatter at this n, which is the
/// question the seed asks ("is the surface hoisting drag nearly Gaussian?"); for strongly non-normal data
/// they understate the scatter.
struct Moments {
  std::size_t count = 0;
  double mean = not_given, std = not_given, skewness = not_given, kurtosis = not_given;
  double mean_stderr = not_given, std_stderr = not_given;
  double skewness_stderr = not_given, kurtosis_stderr = not_given;  // normal theory, see above
  double minimum = not_given, maximum = not_given;
};

/// Two passes over x[0..n) in order (mean first, then the central sums). n >= 1; std needs n >= 2,
/// skewness/kurtosis need a non-zero spread, their standard errors need n >= 3 and n >= 4.
Moments moments(const double* x, std::size_t n);

/// Percentile of sorted data at level q in [0, 1] by linear interpolation between order statistics
/// (Hyndman and Fan type 7, the default of R, NumPy and MATLAB's prctile-compatible quantile):
/// h = (n - 1) q, value = x[floor h] + (h - floor h) (x[floor h + 1] - x[floor h]).
double percentile(const double* sorted, std::size_t n, double q);

/// Percentiles at several levels with asymptotic standard errors.
///
/// standard_errors[k] = sqrt(q (1 - q) / n) / f(x_q), the asymptotic standard deviation of a sample
/// quantile, with the density f at x_q estimated by a Gaussian kernel density estimate of bandwidth
/// h = 0.9 min(std, IQR / 1.34) n^(-1/5) (Silverman's rule of thumb). The kernel estimate smooths a peak
/// down by the factor (1 + h^2/sigma^2)^(-1/2) for normal data (2.5 % at n = 1000), so the error is slightly
/// conservative there. At q = 0 and q = 1 (sample minimum and maximum) the asymptotic formula does not
/// apply and the standard error is NaN; for constant data it is 0.
struct Percentiles {
  std::vector<double> levels;
  std::vector<double> values;
  std::vector<double> standard_errors;
  double bandwidth = not_given;  // of the kernel density estimate, in the unit of the data
};

/// Sorts a copy of x[0..n) and evaluates every level (each in [0, 1]).
Percentiles percentiles(const double* x, std::size_t n, const std::vector<double>& levels);

/// Gaussian kernel density estimate at `at` from sorted data with the given bandwidth (> 0).
double kernel_density(const double* sorted, std::size_t n, double at, double bandwidth);

/// Silverman's rule-of-thumb bandwidth 0.9 min(std, IQR / 1.34) n^(-1/5) of sorted data (0 if constant).
double silverman_bandwidth(const double* sorted, std::size_t n);

/// How one axis of a histogram is binned. bins = 0 and NaN limits ask for the automatic choice:
///   bin count: Freedman-Diaconis width 2 IQR n^(-1/3) over the sample span, clamped to [10, 200] bins;
///   range: sample minimum and maximum with a half-bin margin on each side, i.e. width = span / (bins - 1),
///   so the first and last bin centres sit on the minimum and maximum and every sample is inside.
///   Constant data get a span of 1e-6 |x| (1e-6 if x = 0) so the bins still have a width.
/// Both limits must be given together; a sample equal to `high` counts in the last bin.
struct Binning {
  std::size_t bins = 0;
  double low = not_given;
  double high = not_given;
};

/// Density histogram: density[i] = count[i] / (n width), standard error sqrt(count[i]) / (n width)
/// (Poisson counting error). n counts every sample, so the density estimates the probability density even
/// when a given range leaves some samples outside it: the integral is then 1 - outside / n, exactly 1 with
/// the automatic range.
struct Histogram {
  double low = not_given, high = not_given, width = not_given;
  std::size_t total = 0;    // samples given
  std::size_t outside = 0;  // samples outside [low, high]
  std::vector<double> centres;
  std::vector<double> counts;
  std::vector<double> density;
  std::vector<double> density_stderr;
};

Histogram histogram_density(const double* x, std::size_t n, std::size_t bins = 0, double low = not_given,
                            double high = not_given);
Histogram histogram_density(const double* x, std::size_t n, const Binning& binning);

/// Joint density of pairs (x_i, y_i) over rectangular cells (seed eq 3.18: p = n_cell / (N dx dy)),
/// stored row-major with shape {ny, nx}: density[iy * nx + ix]. Standard error sqrt(n_cell) / (N dx dy).
/// Eq 3.19 (the stick line, a 1-D density n / (N dq)) is histogram_density over the stuck samples only.
struct Histogram2D {
  Histogram x_axis, y_axis;  // binning of each axis; their counts/density are the marginals
  std::size_t nx = 0, ny = 0;
  std::size_t total = 0;
  std::size_t outside = 0;  // pairs with x or y outside its range
  std::vector<double> counts;
  std::vector<double> density;
  std::vector<double> density_stderr;
};

Histogram2D histogram_density_2d(const double* x, const double* y, std::size_t n, const Binning& x_binning = {},
                                 const Binning& y_binning = {});

/// Statistics across samples at each point of a profile (a depth, a time step), e.g. the hoisting drag of
/// every Monte Carlo sample at every depth (seed Fig 6.7a: the grey band of all samples and the mean).
struct ProfileEnvelope {
  std::size_t points = 0;
  std::vector<double> mean, minimum, maximum, p5, p50, p95;
};

/// `data` is sample-major (samples x points): data[s * points + p], the layout map_samples returns.
ProfileEnvelope envelope(const double* data, std::size_t samples, std::size_t points);

}  // namespace drillsim::stats
