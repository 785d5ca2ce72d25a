// The life of a results folder: a default name no two runs share, a temporary folder one run alone writes
// (created exclusively and locked while the run lives), what --force may replace, and a publish that is one
// atomic rename which never merges into, nor silently replaces, a folder that appeared meanwhile.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace drillsim::host {

/// What makes a default folder name unique: the start time in microseconds and a random suffix. Every MPI rank
/// must use rank 0's stamp, so they name the same folder.
struct OutputStamp {
  std::int64_t microseconds = 0;  // since the Unix epoch, UTC
  std::uint32_t suffix = 0;       // 24 random bits
  static OutputStamp now();
};

/// results/<study>-<UTC date and time, to the microsecond>Z-<6 hex digits>.
std::filesystem::path default_output_directory(const std::string& study_name, const OutputStamp& stamp);

/// Why --force may not replace the existing `dir`, or empty if it may: only a folder drillsim wrote (a run.json
/// naming a drillsim version), never the working folder, the config's folder or a folder holding either.
std::string why_not_replaceable(const std::filesystem::path& dir, const std::filesystem::path& config_file);

class ResultsFolder {
 public:
  explicit ResultsFolder(std::filesystem::path final_dir);
  ~ResultsFolder();
  ResultsFolder(const ResultsFolder&) = delete;
  ResultsFolder& operator=(const ResultsFolder&) = delete;

  [[nodiscard]] const std::filesystem::path& final_dir() const noexcept { return final_; }
  [[nodiscard]] const std::filesystem::path& partial() const noexcept { return partial_; }

  /// A fresh run: checks the --force rules and creates the temporary folder, exclusively, holding its lock.
  /// Throws std::invalid_argument (exit 2) naming the reason when it may not.
  void create(bool force, const std::filesystem::path& config_file);
  /// --resume: takes the lock of the interrupted run's temporary folder (refused if another run holds it) and
  /// clears everything in it but the checkpoints.
  void adopt();
  /// Renames the complete temporary folder to the final name, atomically; throws RunError (exit 3) if the final
  /// name appeared meanwhile (unless --force may replace it) instead of merging into it.
  void publish(bool force, const std::filesystem::path& config_file);
  /// After a failure: removes the temporary folder if this run made it, unless it holds a checkpoint the user can
  /// resume. Returns true when it was kept for that reason.
  bool discard() noexcept;
  [[nodiscard]] bool holds_checkpoint() const;

 private:
  void lock_existing();
  std::filesystem::path final_, partial_;
  int lock_fd_ = -1;
  bool owned_ = false;
};

}  // namespace drillsim::host
