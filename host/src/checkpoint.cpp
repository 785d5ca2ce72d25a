#include "checkpoint.hpp"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace drillsim::host {

namespace fs = std::filesystem;

namespace {

// Record: magic, block index, first sample, count, values per sample, the values, then the magic again,
// so a record cut short by a kill is recognised and dropped.
constexpr std::uint64_t record_magic = 0x6b70636d69736c64ULL;  // "dlsimcpk"
constexpr std::size_t header_words = 5;

}  // namespace

CheckpointStore::CheckpointStore(fs::path directory, std::size_t rank, std::uint64_t every_samples)
    : directory_(std::move(directory)), rank_(rank), every_(every_samples) {}

CheckpointStore::~CheckpointStore() {
  try {
    flush();
  } catch (...) {  // a destructor must not throw; flush() reported the failure when it was called explicitly
  }
}

fs::path CheckpointStore::file(const CheckpointKey& key, std::size_t rank) const {
  return directory_ / ("case" + std::to_string(key.case_index) + "-point" + std::to_string(key.point_index) + "-call" +
                       std::to_string(key.call_index) + "-rank" + std::to_string(rank) + ".blocks");
}

std::vector<bool> CheckpointStore::load(const CheckpointKey& key, std::uint64_t sample_count,
                                        std::size_t values_per_sample, std::size_t block,
                                        std::vector<double>& out) const {
  const std::size_t blocks = static_cast<std::size_t>((sample_count + block - 1) / block);
  std::vector<bool> found(blocks, false);
  std::error_code ec;
  if (!fs::is_directory(directory_, ec)) return found;
  const std::string prefix = file(key, 0).filename().string();
  const std::string stem = prefix.substr(0, prefix.size() - std::string("0.blocks").size());
  for (const auto& entry : fs::directory_iterator(directory_, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(stem, 0) != 0 || name.size() < 7 || name.substr(name.size() - 7) != ".blocks") continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::uint64_t header[header_words];
    while (in.read(reinterpret_cast<char*>(header), sizeof header)) {
      if (header[0] != record_magic) break;
      const std::uint64_t b = header[1], first = header[2], count = header[3], per = header[4];
      std::vector<double> values(static_cast<std::size_t>(count * per));
      std::uint64_t tail = 0;
      if (!in.read(reinterpret_cast<char*>(values.data()), static_cast<std::streamsize>(values.size() * 8)) ||
          !in.read(reinterpret_cast<char*>(&tail), sizeof tail) || tail != record_magic)
        break;
      const bool matches = b < blocks && per == values_per_sample && first == b * block &&
                           count == std::min<std::uint64_t>(block, sample_count - first);
      if (!matches) continue;  // written with another block size: recomputed, never mixed in
      std::memcpy(out.data() + first * per, values.data(), values.size() * sizeof(double));
      found[b] = true;
    }
  }
  return found;
}

void CheckpointStore::add(const CheckpointKey& key, std::size_t block_index, std::uint64_t first_sample,
                          std::size_t count, std::size_t values_per_sample, const double* values) {
  if (every_ == 0) return;
  std::lock_guard lock(mutex_);
  pending_.push_back({key, block_index, first_sample, count, values_per_sample,
                      std::vector<double>(values, values + count * values_per_sample)});
  pending_samples_ += count;
  if (pending_samples_ >= every_) write_locked();
}

void CheckpointStore::flush() {
  std::lock_guard lock(mutex_);
  write_locked();
}

void CheckpointStore::write_locked() {
  if (pending_.empty()) return;
  std::error_code ec;
  fs::create_directories(directory_, ec);
  for (const auto& p : pending_) {
    const fs::path path = file(p.key, rank_);
    std::FILE* f = std::fopen(path.c_str(), "ab");
    if (f == nullptr) throw std::runtime_error("cannot write checkpoint '" + path.string() + "'");
    const std::uint64_t header[header_words] = {record_magic, p.block_index, p.first_sample, p.count,
                                                p.values_per_sample};
    bool ok = std::fwrite(header, sizeof header, 1, f) == 1;
    ok = ok && (p.values.empty() || std::fwrite(p.values.data(), p.values.size() * 8, 1, f) == 1);
    ok = ok && std::fwrite(&record_magic, sizeof record_magic, 1, f) == 1;
    ok = (std::fclose(f) == 0) && ok;
    if (!ok) throw std::runtime_error("cannot write checkpoint '" + path.string() + "' (disk full?)");
  }
  pending_.clear();
  pending_samples_ = 0;
}

}  // namespace drillsim::host
