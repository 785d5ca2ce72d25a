#include "mpi_layer.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <utility>

#include "bulk_buffer.hpp"

#ifdef DRILLSIM_HAVE_MPI
#include <mpi.h>
#endif

namespace drillsim::host {

bool MpiLayer::available() noexcept {
#ifdef DRILLSIM_HAVE_MPI
  return true;
#else
  return false;
#endif
}

MpiLayer::MpiLayer([[maybe_unused]] int* argc, [[maybe_unused]] char*** argv) {
#ifdef DRILLSIM_HAVE_MPI
  // Only join MPI when a launcher started us: a plain `drillsim run` stays a single, MPI-free process.
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr ||
                        std::getenv("PMIX_RANK") != nullptr;
  if (!launched) return;
  // Serialized: the pool's threads claim sample blocks through MPI, one at a time (SharedCounter).
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &provided);
  initialised_here_ = true;
  serialized_ = provided >= MPI_THREAD_SERIALIZED;
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  rank_ = static_cast<std::size_t>(rank);
  size_ = static_cast<std::size_t>(size);
#endif
}

MpiLayer::~MpiLayer() {
#ifdef DRILLSIM_HAVE_MPI
  if (initialised_here_) MPI_Finalize();
#endif
}

Status MpiLayer::gather_blocks([[maybe_unused]] std::vector<double>& data,
                               [[maybe_unused]] const std::vector<std::size_t>& filled,
                               [[maybe_unused]] std::size_t block_values) const {
  if (size_ == 1) return Status::ok();
#ifdef DRILLSIM_HAVE_MPI
  // Every rank learns which blocks each rank filled; then each rank in turn broadcasts those blocks packed end to
  // end and the others copy them into place. Only computed values travel, and copies keep every bit (-0.0 and
  // NaN payloads included).
  const int count_here = static_cast<int>(filled.size());
  std::vector<int> counts(size_), offsets(size_);
  if (MPI_Allgather(&count_here, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD) != MPI_SUCCESS)
    return Status::failure("MPI_Allgather failed while merging sample blocks");
  int total = 0;
  for (std::size_t r = 0; r < size_; ++r) {
    offsets[r] = total;
    total += counts[r];
  }
  std::vector<std::uint64_t> mine(filled.begin(), filled.end()), all(static_cast<std::size_t>(total));
  if (MPI_Allgatherv(mine.data(), count_here, MPI_UINT64_T, all.data(), counts.data(), offsets.data(), MPI_UINT64_T,
                     MPI_COMM_WORLD) != MPI_SUCCESS)
    return Status::failure("MPI_Allgatherv failed while merging sample blocks");
  const auto block_range = [&](std::uint64_t b) {
    const std::size_t begin = std::min(data.size(), static_cast<std::size_t>(b) * block_values);
    return std::pair{begin, std::min(data.size(), begin + block_values)};
  };
  std::vector<double> packed;
  for (std::size_t root = 0; root < size_; ++root) {
    const auto first = all.begin() + offsets[root], last = first + counts[root];
    std::size_t length = 0;
    for (auto b = first; b != last; ++b) {
      const auto [begin, end] = block_range(*b);
      length += end - begin;
    }
    reserve_bulk(packed, length);
    packed.resize(length);
    if (root == rank_) {
      std::size_t at = 0;
      for (auto b = first; b != last; ++b) {
        const auto [begin, end] = block_range(*b);
        std::copy(data.begin() + static_cast<std::ptrdiff_t>(begin), data.begin() + static_cast<std::ptrdiff_t>(end),
                  packed.begin() + static_cast<std::ptrdiff_t>(at));
        at += end - begin;
      }
    }
    // MPI counts are int: large shares go in pieces.
    constexpr std::size_t piece = std::size_t{1} << 27;
    for (std::size_t at = 0; at < length; at += piece) {
      const int rc = MPI_Bcast(packed.data() + at, static_cast<int>(std::min(piece, length - at)), MPI_DOUBLE,
                               static_cast<int>(root), MPI_COMM_WORLD);
      if (rc != MPI_SUCCESS) return Status::failure("MPI_Bcast failed while merging sample blocks");
    }
    if (root != rank_) {
      std::size_t at = 0;
      for (auto b = first; b != last; ++b) {
        const auto [begin, end] = block_range(*b);
        std::copy(packed.begin() + static_cast<std::ptrdiff_t>(at),
                  packed.begin() + static_cast<std::ptrdiff_t>(at + end - begin),
                  data.begin() + static_cast<std::ptrdiff_t>(begin));
        at += end - begin;
      }
    }
  }
#endif
  return Status::ok();
}

bool MpiLayer::any(bool flag) const {
  if (size_ == 1) return flag;
#ifdef DRILLSIM_HAVE_MPI
  int local = flag ? 1 : 0, global = 0;
  MPI_Allreduce(&local, &global, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return global != 0;
#else
  return flag;
#endif
}

std::vector<std::string> MpiLayer::gather_to_root(const std::string& mine) const {
  if (size_ == 1) return {mine};
  std::vector<std::string> out;
#ifdef DRILLSIM_HAVE_MPI
  const auto length = static_cast<long long>(mine.size());
  std::vector<long long> lengths(is_root() ? size_ : 0);
  MPI_Gather(&length, 1, MPI_LONG_LONG, lengths.data(), 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  // Large results go point-to-point in pieces below 2^31 bytes, which MPI's int counts cannot exceed.
  constexpr std::size_t piece = std::size_t{1} << 30;
  if (is_root()) {
    out.resize(size_);
    out[0] = mine;
    for (std::size_t r = 1; r < size_; ++r) {
      out[r].resize(static_cast<std::size_t>(lengths[r]));
      for (std::size_t at = 0; at < out[r].size(); at += piece)
        MPI_Recv(out[r].data() + at, static_cast<int>(std::min(piece, out[r].size() - at)), MPI_CHAR,
                 static_cast<int>(r), 7, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    }
  } else {
    for (std::size_t at = 0; at < mine.size(); at += piece)
      MPI_Send(mine.data() + at, static_cast<int>(std::min(piece, mine.size() - at)), MPI_CHAR, 0, 7, MPI_COMM_WORLD);
  }
#endif
  return out;
}

struct SharedCounter::Window {
#ifdef DRILLSIM_HAVE_MPI
  MPI_Win handle = MPI_WIN_NULL;
#endif
};

SharedCounter::SharedCounter(const MpiLayer& mpi, std::size_t count) : mpi_(mpi), count_(count) {
#ifdef DRILLSIM_HAVE_MPI
  if (mpi_.size() == 1 || !mpi_.serialized_calls()) return;
  // One 64-bit counter on rank 0; every claim is an atomic fetch-and-add on it (passive target: rank 0 need not
  // take part, and on one node it is a plain atomic in shared memory).
  window_ = std::make_unique<Window>();
  std::uint64_t* base = nullptr;
  const MPI_Aint bytes = mpi_.is_root() ? static_cast<MPI_Aint>(sizeof(std::uint64_t)) : 0;
  MPI_Win_allocate(bytes, sizeof(std::uint64_t), MPI_INFO_NULL, MPI_COMM_WORLD, &base, &window_->handle);
  MPI_Win_lock_all(0, window_->handle);
  if (mpi_.is_root()) {
    *base = 0;
    MPI_Win_sync(window_->handle);
  }
  MPI_Barrier(MPI_COMM_WORLD);
#endif
}

SharedCounter::~SharedCounter() {
#ifdef DRILLSIM_HAVE_MPI
  if (window_ == nullptr) return;
  MPI_Win_unlock_all(window_->handle);
  MPI_Win_free(&window_->handle);
#endif
}

std::size_t SharedCounter::claim() {
#ifdef DRILLSIM_HAVE_MPI
  if (window_ != nullptr) {
    std::lock_guard lock(mutex_);
    const std::uint64_t one = 1;
    std::uint64_t index = 0;
    MPI_Fetch_and_op(&one, &index, MPI_UINT64_T, 0, 0, MPI_SUM, window_->handle);
    MPI_Win_flush(0, window_->handle);
    return static_cast<std::size_t>(std::min<std::uint64_t>(index, count_));
  }
#endif
  // One rank: a local counter. Several ranks whose MPI cannot take calls from threads: round-robin shares.
  const std::size_t k = next_.fetch_add(1);
  const std::size_t index = mpi_.rank() + k * mpi_.size();
  return std::min(index, count_);
}

}  // namespace drillsim::host
