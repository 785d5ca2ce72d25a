#include "checkpoint.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace drillsim::host {

namespace fs = std::filesystem;

namespace {

// Record, all 64-bit words: magic, study fingerprint, case, point, call, block index, first sample, count, values
// per sample, the values, a checksum of everything before it, and the magic again. A record cut short by a kill
// is recognised and dropped; a damaged one fails its checksum.
constexpr std::uint64_t record_magic = 0x326b70636d69736cULL;  // "lsimcpk2"; the unchecked format used "dlsimcpk"
constexpr std::size_t header_words = 9;

// splitmix64's finaliser: a bijection of 64-bit words with full avalanche. Folding each word in as
// h = mix(h ^ w) keeps every step a bijection of h, so a change confined to one word (any single bit flip
// among them) always changes the checksum.
std::uint64_t mix(std::uint64_t z) noexcept {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

class Hash {
 public:
  void words(const void* data, std::size_t count) noexcept {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < count; ++i) {
      std::uint64_t w;
      std::memcpy(&w, bytes + 8 * i, 8);
      h_ = mix(h_ ^ w);
    }
  }
  void word(std::uint64_t w) noexcept { h_ = mix(h_ ^ w); }
  void text(const std::string& s) noexcept {
    word(s.size());
    for (std::size_t i = 0; i < s.size(); i += 8) {
      std::uint64_t w = 0;
      std::memcpy(&w, s.data() + i, std::min<std::size_t>(8, s.size() - i));
      word(w);
    }
  }
  [[nodiscard]] std::uint64_t value() const noexcept { return h_; }

 private:
  std::uint64_t h_ = 0x6a09e667f3bcc909ULL;
};

}  // namespace

std::uint64_t study_fingerprint(const std::string& resolved_config, std::uint64_t seed, std::size_t sample_block,
                                const std::vector<std::pair<std::string, std::string>>& plugins) {
  Hash hash;
  hash.text(resolved_config);
  hash.word(seed);
  hash.word(sample_block);
  for (const auto& [name, version] : plugins) {
    hash.text(name);
    hash.text(version);
  }
  return hash.value();
}

CheckpointStore::CheckpointStore(fs::path directory, std::size_t rank, std::uint64_t every_samples,
                                 std::uint64_t fingerprint)
    : directory_(std::move(directory)), rank_(rank), every_(every_samples), fingerprint_(fingerprint) {}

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

std::vector<std::string> CheckpointStore::warnings() const {
  std::lock_guard lock(mutex_);
  return warnings_;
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
  std::vector<std::string> problems;
  for (const auto& entry : fs::directory_iterator(directory_, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(stem, 0) != 0 || name.size() < 7 || name.substr(name.size() - 7) != ".blocks") continue;
    const std::uint64_t size = fs::file_size(entry.path(), ec);
    if (ec) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::uint64_t header[header_words];
    std::uint64_t at = 0, foreign = 0;
    const std::string where = "checkpoint '" + entry.path().string() + "'";
    while (in.read(reinterpret_cast<char*>(header), sizeof header)) {
      const std::uint64_t count = header[7], per = header[8];
      const std::uint64_t room = (size - at - sizeof header) / 8;  // words left after the header
      // A damaged count must not make us allocate (or skip) what the file cannot hold.
      if (header[0] != record_magic || per > room || count > room || (per > 0 && count * per + 2 > room)) {
        problems.push_back(where + ": unreadable record at byte " + std::to_string(at) +
                           " (damaged, or written by another drillsim version): it and the rest of the file are "
                           "recomputed");
        break;
      }
      std::vector<double> values(static_cast<std::size_t>(count * per));
      std::uint64_t trailer[2];
      if (!in.read(reinterpret_cast<char*>(values.data()), static_cast<std::streamsize>(values.size() * 8)) ||
          !in.read(reinterpret_cast<char*>(trailer), sizeof trailer))
        break;  // cut short by a kill: the last record is simply not there
      Hash checksum;
      checksum.words(header, header_words);
      checksum.words(values.data(), values.size());
      if (trailer[0] != checksum.value() || trailer[1] != record_magic) {
        problems.push_back(where + ": the record at byte " + std::to_string(at) +
                           " fails its checksum (the file is damaged): it and the rest of the file are recomputed");
        break;
      }
      at += sizeof header + values.size() * 8 + sizeof trailer;
      const std::uint64_t b = header[5], first = header[6];
      const bool ours = header[1] == fingerprint_ && header[2] == key.case_index && header[3] == key.point_index &&
                        header[4] == key.call_index;
      const bool matches = b < blocks && per == values_per_sample && first == b * block &&
                           count == std::min<std::uint64_t>(block, sample_count - first);
      if (!ours || !matches) {  // another run's, or another call's: recomputed, never mixed in
        ++foreign;
        continue;
      }
      std::memcpy(out.data() + first * per, values.data(), values.size() * sizeof(double));
      found[b] = true;
    }
    if (foreign > 0)
      problems.push_back(where + ": " + std::to_string(foreign) +
                         " record(s) belong to another run (another config, seed, block size or plugin version) "
                         "or another Monte Carlo call: recomputed, not merged");
  }
  if (!problems.empty()) {
    std::lock_guard lock(mutex_);
    warnings_.insert(warnings_.end(), problems.begin(), problems.end());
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
    const std::uint64_t header[header_words] = {record_magic,      fingerprint_,     p.key.case_index,
                                                p.key.point_index, p.key.call_index, p.block_index,
                                                p.first_sample,    p.count,          p.values_per_sample};
    Hash checksum;
    checksum.words(header, header_words);
    checksum.words(p.values.data(), p.values.size());
    const std::uint64_t trailer[2] = {checksum.value(), record_magic};
    bool ok = std::fwrite(header, sizeof header, 1, f) == 1;
    ok = ok && (p.values.empty() || std::fwrite(p.values.data(), p.values.size() * 8, 1, f) == 1);
    ok = ok && std::fwrite(trailer, sizeof trailer, 1, f) == 1;
    ok = (std::fclose(f) == 0) && ok;
    if (!ok) throw std::runtime_error("cannot write checkpoint '" + path.string() + "' (disk full?)");
  }
  pending_.clear();
  pending_samples_ = 0;
}

}  // namespace drillsim::host
