#include "results_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "resume_manifest.hpp"
#include "study_runner.hpp"

namespace drillsim::host {

namespace fs = std::filesystem;

namespace {

// Inside the temporary folder: the run that made it holds an flock on it while it lives, so a second run can tell
// a folder being written (refused) from the leftover of a killed run (removed), and a folder drillsim never made
// (no lock file: refused) from both.
constexpr const char* lock_name = ".drillsim.lock";

bool is_within(const fs::path& inner, const fs::path& outer) {
  const auto [o, i] = std::mismatch(outer.begin(), outer.end(), inner.begin(), inner.end());
  return o == outer.end();
}

enum class Lock { taken, held_elsewhere, missing };

Lock try_lock(const fs::path& file, bool create, int& fd) {
  for (;;) {
    fd = ::open(file.c_str(), O_RDWR | O_CLOEXEC | (create ? O_CREAT : 0), 0644);
    if (fd < 0) return Lock::missing;
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd);
      fd = -1;
      return Lock::held_elsewhere;
    }
    // The previous holder may have removed the folder between our open and our lock: a lock on a file that is no
    // longer there guards nothing.
    struct stat held {};
    struct stat there {};
    if (::fstat(fd, &held) == 0 && ::stat(file.c_str(), &there) == 0 && held.st_ino == there.st_ino &&
        held.st_dev == there.st_dev)
      return Lock::taken;
    ::close(fd);
    fd = -1;
    if (!create) return Lock::missing;
  }
}

std::string errno_text(int e) { return std::strerror(e); }

bool rename_failed_unsupported(int e) { return e == EINVAL || e == ENOSYS || e == ENOTSUP; }

}  // namespace

OutputStamp OutputStamp::now() {
  OutputStamp stamp;
  stamp.microseconds =
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count();
  std::random_device device;
  stamp.suffix = device() & 0xffffffu;
  return stamp;
}

fs::path default_output_directory(const std::string& study_name, const OutputStamp& stamp) {
  const std::time_t seconds = static_cast<std::time_t>(stamp.microseconds / 1000000);
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char date[32];
  std::strftime(date, sizeof date, "%Y%m%dT%H%M%S", &tm);
  char name[64];
  std::snprintf(name, sizeof name, "%s.%06lldZ-%06x", date, static_cast<long long>(stamp.microseconds % 1000000),
                static_cast<unsigned>(stamp.suffix & 0xffffffu));
  return fs::path("results") / (study_name + "-" + name);
}

std::string why_not_replaceable(const fs::path& dir, const fs::path& config_file) {
  std::error_code ec;
  const fs::path target = fs::canonical(dir, ec);
  if (ec) return "it cannot be resolved (" + ec.message() + ")";
  if (!fs::is_directory(target, ec)) return "it is not a folder";
  const fs::path cwd = fs::canonical(fs::current_path(), ec);
  if (!ec && is_within(cwd, target))
    return target == cwd ? "it is the working folder" : "it holds the working folder '" + cwd.string() + "'";
  if (!config_file.empty()) {
    const fs::path config = fs::canonical(config_file, ec);
    if (!ec && is_within(config, target)) return "it holds the study config '" + config.string() + "'";
  }
  std::ifstream in(target / "run.json");
  std::stringstream text;
  text << in.rdbuf();
  if (!in || text.str().find("\"drillsim_version\"") == std::string::npos)
    return "it holds no run.json written by drillsim, so it is not a results folder of a drillsim run";
  return {};
}

ResultsFolder::ResultsFolder(fs::path final_dir)
    : final_(std::move(final_dir)), partial_(resume_folders(final_).second) {}

ResultsFolder::~ResultsFolder() {
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

bool ResultsFolder::holds_checkpoint() const {
  std::error_code ec;
  return fs::exists(partial_ / "checkpoint" / "resume.toml", ec);
}

void ResultsFolder::create(bool force, const fs::path& config_file) {
  std::error_code ec;
  if (fs::exists(fs::symlink_status(final_, ec))) {
    if (!force)
      throw std::invalid_argument("results folder '" + final_.string() +
                                  "' already exists (use --force to replace it, or --out to choose another)");
    const std::string reason = why_not_replaceable(final_, config_file);
    if (!reason.empty()) throw std::invalid_argument("--force will not replace '" + final_.string() + "': " + reason);
  }
  if (fs::exists(fs::symlink_status(partial_, ec))) {
    int fd = -1;
    const Lock lock = try_lock(partial_ / lock_name, false, fd);
    if (lock == Lock::held_elsewhere)
      throw std::invalid_argument("another drillsim run is writing '" + final_.string() + "' (its temporary folder '" +
                                  partial_.string() + "' is in use): choose another --out");
    // Checkpoints written before the lock file existed still show the folder is drillsim's.
    if (lock == Lock::missing && !holds_checkpoint())
      throw std::invalid_argument("'" + partial_.string() +
                                  "' exists and was not made by a drillsim run: remove or rename it, or choose "
                                  "another --out");
    if (holds_checkpoint() && !force) {
      if (fd >= 0) ::close(fd);
      throw std::invalid_argument("an interrupted run with a checkpoint is in '" + partial_.string() +
                                  "': continue it with `drillsim run --resume " + partial_.string() +
                                  "`, or use --force to start over");
    }
    // The leftover of a run that was killed (nobody holds its lock): drillsim's own, incomplete, so removed.
    fs::remove_all(partial_, ec);
    if (fd >= 0) ::close(fd);
    if (ec) throw RunError("cannot remove the leftover temporary folder '" + partial_.string() + "': " + ec.message());
  }
  if (!partial_.parent_path().empty()) fs::create_directories(partial_.parent_path(), ec);
  // Made under a name of its own with its lock already held, then renamed into place without replacing: the
  // folder appears locked, and of two runs with the same --out the second is refused here instead of sharing it.
  char suffix[16];
  std::snprintf(suffix, sizeof suffix, ".%06x", static_cast<unsigned>(OutputStamp::now().suffix));
  const fs::path staging = partial_.string() + suffix;
  if (!fs::create_directory(staging, ec))
    throw RunError("cannot create results folder '" + staging.string() +
                   "': " + (ec ? ec.message() : std::string("it exists")));
  if (try_lock(staging / lock_name, true, lock_fd_) != Lock::taken) {
    fs::remove_all(staging, ec);
    throw RunError("cannot lock '" + (staging / lock_name).string() + "'");
  }
  if (::renameat2(AT_FDCWD, staging.c_str(), AT_FDCWD, partial_.c_str(), RENAME_NOREPLACE) != 0) {
    int e = errno;
    if (rename_failed_unsupported(e)) e = ::rename(staging.c_str(), partial_.c_str()) == 0 ? 0 : errno;
    if (e != 0) {
      fs::remove_all(staging, ec);
      ::close(lock_fd_);
      lock_fd_ = -1;
      if (e == EEXIST || e == ENOTEMPTY)
        throw std::invalid_argument("another drillsim run is writing '" + final_.string() + "' (it has just created '" +
                                    partial_.string() + "'): choose another --out");
      throw RunError("cannot create results folder '" + partial_.string() + "': " + errno_text(e));
    }
  }
  owned_ = true;
}

void ResultsFolder::adopt() {
  std::error_code ec;
  if (fs::exists(fs::symlink_status(final_, ec)))
    throw std::invalid_argument("cannot resume into '" + final_.string() +
                                "': a folder of that name exists now; move it away first");
  const Lock lock = try_lock(partial_ / lock_name, true, lock_fd_);
  if (lock == Lock::held_elsewhere)
    throw std::invalid_argument("another drillsim run is writing '" + partial_.string() + "' (resuming it already?)");
  if (lock == Lock::missing)
    throw std::invalid_argument("cannot lock '" + (partial_ / lock_name).string() + "': " + errno_text(errno));
  owned_ = true;
  // What the interrupted attempt wrote besides its checkpoints goes: a file the resumed run does not write again
  // (a plot, when gnuplot is now missing) must not be published beside this run's results.
  std::vector<fs::path> stale;
  for (const auto& entry : fs::directory_iterator(partial_, ec))
    if (const std::string name = entry.path().filename().string(); name != "checkpoint" && name != lock_name)
      stale.push_back(entry.path());
  for (const auto& path : stale) fs::remove_all(path, ec);
}

void ResultsFolder::publish(bool force, const fs::path& config_file) {
  std::error_code ec;
  fs::remove_all(partial_ / "checkpoint", ec);
  fs::remove(partial_ / lock_name, ec);  // the lock itself holds until the descriptor is closed
  auto rename_failure = [&](int e) {
    if (e == EEXIST || e == ENOTEMPTY)
      return RunError("results folder '" + final_.string() +
                      "' appeared while this run was writing (another run with the same --out?): nothing was "
                      "published, so the two runs' files are not mixed; run again with another --out");
    return RunError("cannot rename '" + partial_.string() + "' to '" + final_.string() + "': " + errno_text(e));
  };
  if (force && fs::exists(fs::symlink_status(final_, ec))) {
    const std::string reason = why_not_replaceable(final_, config_file);
    if (!reason.empty())
      throw RunError("'" + final_.string() +
                     "' changed while the run was writing; --force will not replace it: " + reason);
    // Swapped in one step, so the name always holds one complete run; the old run then leaves under ours.
    if (::renameat2(AT_FDCWD, partial_.c_str(), AT_FDCWD, final_.c_str(), RENAME_EXCHANGE) == 0) {
      owned_ = false;
      fs::remove_all(partial_, ec);
      return;
    }
    if (!rename_failed_unsupported(errno)) throw rename_failure(errno);
    // A file system without the exchange: the old folder moves aside first, then ours takes the name exclusively.
    const fs::path aside = partial_.string() + ".replaced";
    fs::remove_all(aside, ec);
    if (::rename(final_.c_str(), aside.c_str()) != 0) throw rename_failure(errno);
    fs::remove_all(aside, ec);
  }
  if (::renameat2(AT_FDCWD, partial_.c_str(), AT_FDCWD, final_.c_str(), RENAME_NOREPLACE) != 0) {
    int e = errno;
    // Without RENAME_NOREPLACE, rename(2) still never merges: onto a folder with anything in it, it fails.
    if (rename_failed_unsupported(e)) e = ::rename(partial_.c_str(), final_.c_str()) == 0 ? 0 : errno;
    if (e != 0) throw rename_failure(e);
  }
  owned_ = false;
}

bool ResultsFolder::discard() noexcept {
  if (!owned_) return false;
  if (holds_checkpoint()) return true;
  std::error_code ec;
  fs::remove_all(partial_, ec);
  owned_ = false;
  return false;
}

}  // namespace drillsim::host
