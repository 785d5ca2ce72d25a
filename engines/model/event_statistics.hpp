// Seed chapter 4's per-sample stick-slip event statistics (Figs 4.12-4.14, 4.17-4.24) for any model with a friction
// contact, from one contact's transition log (drillsim/stick_slip.hpp's ContactBlock), under the names, definitions
// and units of the chapter solver stick_slip_monte_carlo, so that `[post.moments]` and the density tables give the same
// keys and files for both (monte_carlo's event_statistics = true; docs/architecture.md, "monte_carlo's event
// statistics").
//
// A cycle is leave_k -> enter_k -> leave_{k+1} of stick_slip::summarize_cycles over the window [begin, end]:
//   period_s          leave_1 -> leave_2, the first complete cycle (Fig 4.12), s;
//   slip_duration_s   leave_1 -> enter_1, the first-passage time of the first slip phase that starts in the window by
//                     a leave (Fig 4.13; a slip phase the window starts in is not counted), s;
//   stick_duration_s  enter_1 -> leave_2, the first complete cycle's stick phase, s;
//   mean_period_s     (leave_last - leave_1) / complete cycles, s;
//   stick_ratio       R = stick time / elapsed time over the complete cycles (eq 4.40), 1; without a complete
//                     cycle the stick fraction of the window (0 for a contact that never sticks), as the chapter;
//   stick_entry_x     x = q / 2 pi at the first entry into stick after the first leave (Fig 4.14d), revolutions of
//                     the contact DOF's rotation q: the seed's dimensionless x = phi / 2 pi of eq 4.15 for
//                     sdof_torsional; written only for a rotation DOF (unit rad);
//   stick_slip_severity_1  (max - min) / (2 mean) of the sliding speed per cycle, mean over the sample's cycles
//                     (stick_slip::severity_index; not from the seed), 1, sampled at every step.
// Each is undefined (NaN, left out of the sample set, as the chapter leaves it out) for a sample without the events.
#pragma once

#include <cstddef>
#include <cstdint>
#include <drillsim/sdk.hpp>
#include <string>
#include <vector>

namespace drillsim::model_mc {

/// Values per sample in a monte_carlo row, in this order (SampleEvents::write).
inline constexpr std::size_t event_values = 9;

struct SampleEvents {
  double first_period = 0.0, first_slip_duration = 0.0, first_stick_duration = 0.0, mean_period = 0.0;  // s
  double stick_ratio = 0.0;                                                                             // 1
  double stick_entry_x = 0.0;  // revolutions (q / 2 pi), NaN where undefined or the DOF is no rotation
  double severity = 0.0;       // 1
  bool stick_slip = false;     // a complete cycle in the window
  bool never_stuck = false;    // no stick time in the window
  /// Into `row[0 .. event_values)`.
  void write(double* row) const noexcept;
};

/// The events of one sample's log: `times` (s), `kinds` (+1 leave, -1 entry), `positions` (the contact DOF's q at the
/// transition, rad on a rotation), `n` entries inside [begin, end] in time order, `sticking_at_start` the contact's
/// state at `begin`; `rotation`: the DOF is a rotation (else stick_entry_x is NaN). `severity` is the sample's index.
[[nodiscard]] SampleEvents sample_events(const double* times, const std::int8_t* kinds, const double* positions,
                                         std::size_t n, bool sticking_at_start, double begin, double end, bool rotation,
                                         double severity) noexcept;

struct EventReport {
  bool rotation = true;  // stick_entry_x is written (the contact DOF is a rotation)
  /// omega_n = sqrt(K / M) of a one-DOF model, rad/s: the density tables of the times get the chapter's columns in
  /// its dimensionless time t~ = omega_n t (eq 4.15); 0: none (a model with more DOFs has no single omega_n).
  double natural_frequency = 0.0;
};

/// The chapter's mc.* keys from `samples` rows of `width` values whose events sit at `base`: mc.samples,
/// mc.fraction_with_stick_slip, mc.fraction_never_stuck, mc.event_limit_hits and mc.log_overflow_samples (both 0 by
/// construction: contact_events.hpp locates one transition per contact and step, and its log grows), and per
/// quantity mc.<q>.count / mean / mean_stderr / std, the table and plot mc/<stem>_density and the sample set <q>
/// (what [post.moments] reads), and mc.stick_slip_severity_undefined_samples_1 when some samples have no index.
void report_events(ResultSink& sink, const double* rows, std::size_t samples, std::size_t width, std::size_t base,
                   const EventReport& report);

}  // namespace drillsim::model_mc
