// What `drillsim run --resume DIR` needs to restart an interrupted, checkpointed run exactly as it was
// started: the config, the overrides, the seed and the block size (checkpoints are stored per block).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace drillsim::host {

struct StudyPlan;
struct RunOptions;

struct ResumeManifest {
  std::filesystem::path config_file;
  std::vector<std::string> overrides;  // the --set arguments, as given
  std::vector<std::string> cases;      // the --case arguments
  std::optional<std::uint64_t> seed;   // --seed, if given
  std::size_t sample_block = 64;
  std::uint64_t checkpoint_every = 0;
  std::filesystem::path output;  // the results folder's final name
};

/// Writes <partial>/checkpoint/resume.toml and the resolved config the resumed run must match.
void write_resume_manifest(const std::filesystem::path& partial, const StudyPlan& plan, const RunOptions& options);
/// Reads it back; throws std::invalid_argument naming the file if it is missing or malformed.
ResumeManifest read_resume_manifest(const std::filesystem::path& partial);
/// The results folder and its temporary folder for a --resume argument naming either of them.
std::pair<std::filesystem::path, std::filesystem::path> resume_folders(const std::filesystem::path& given);

}  // namespace drillsim::host
