// Checkpoints of long Monte Carlo runs. Every finished block of samples is a record keyed by
// (case, sweep point, map_samples call of that point, block) — all fixed by the config alone — appended to
// one file per rank in the results' temporary folder. A resumed run loads the records of every rank, skips
// the blocks it has and computes the rest, so it gives the uninterrupted run's bits, for any rank count.
// Each record carries the study's fingerprint and a checksum: a record of another run (a file copied from
// elsewhere) or a damaged one is recomputed with a warning, never merged.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

namespace drillsim::host {

struct CheckpointKey {
  std::size_t case_index = 0, point_index = 0, call_index = 0;
};

/// The study's identity for its checkpoints: a hash of the resolved config (the seed included), the seed, the
/// block size and every plugin's name and version (pairs), so a record of any other run never matches.
std::uint64_t study_fingerprint(const std::string& resolved_config, std::uint64_t seed, std::size_t sample_block,
                                const std::vector<std::pair<std::string, std::string>>& plugins);

class CheckpointStore {
 public:
  /// `directory` is <partial>/checkpoint; `every_samples` = 0 never writes (resume-only or off); `fingerprint`
  /// is study_fingerprint() of the run: only records that carry it are loaded.
  CheckpointStore(std::filesystem::path directory, std::size_t rank, std::uint64_t every_samples,
                  std::uint64_t fingerprint);
  ~CheckpointStore();
  CheckpointStore(const CheckpointStore&) = delete;
  CheckpointStore& operator=(const CheckpointStore&) = delete;

  [[nodiscard]] bool writing() const noexcept { return every_ > 0; }

  /// Reads every rank's records of `key` whose blocks match the partition (block, sample_count,
  /// values_per_sample) into `out`; returns which blocks were found. A truncated last record (a kill in
  /// the middle of a write) is ignored; a record whose checksum fails ends the reading of its file, and one
  /// of another study or key is skipped, each with a warning (warnings()).
  std::vector<bool> load(const CheckpointKey& key, std::uint64_t sample_count, std::size_t values_per_sample,
                         std::size_t block, std::vector<double>& out) const;
  /// What load() found wrong so far, one line per file and problem.
  [[nodiscard]] std::vector<std::string> warnings() const;

  /// Queues a finished block (called from worker threads); writes the queue once it holds
  /// `every_samples` samples. Throws std::runtime_error if the file cannot be written.
  void add(const CheckpointKey& key, std::size_t block_index, std::uint64_t first_sample, std::size_t count,
           std::size_t values_per_sample, const double* values);
  /// Writes whatever is queued (at the end of a call and when stopping on Ctrl-C).
  void flush();

 private:
  struct Pending {
    CheckpointKey key;
    std::size_t block_index;
    std::uint64_t first_sample;
    std::size_t count, values_per_sample;
    std::vector<double> values;
  };
  [[nodiscard]] std::filesystem::path file(const CheckpointKey& key, std::size_t rank) const;
  void write_locked();

  std::filesystem::path directory_;
  std::size_t rank_;
  std::uint64_t every_;
  std::uint64_t fingerprint_;
  mutable std::mutex mutex_;
  mutable std::vector<std::string> warnings_;
  std::vector<Pending> pending_;
  std::uint64_t pending_samples_ = 0;
};

}  // namespace drillsim::host
