#include "mpi_layer.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <utility>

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
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  initialised_here_ = true;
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

std::vector<std::size_t> MpiLayer::deal(const std::vector<std::size_t>& work) const {
  std::vector<std::size_t> out;
  for (std::size_t i = rank_; i < work.size(); i += size_) out.push_back(work[i]);
  return out;
}

Status MpiLayer::gather_blocks([[maybe_unused]] std::vector<double>& data,
                               [[maybe_unused]] const std::vector<std::size_t>& work,
                               [[maybe_unused]] std::size_t block_values) const {
  if (size_ == 1) return Status::ok();
#ifdef DRILLSIM_HAVE_MPI
  // Each rank in turn broadcasts its blocks packed end to end; the others copy them into place. Only the
  // computed values travel (an all-reduce of the whole array moved and combined every rank's zeros too), and
  // copies keep every bit, -0.0 and NaN payloads included.
  const auto block_range = [&](std::size_t b) {
    const std::size_t begin = std::min(data.size(), b * block_values);
    return std::pair{begin, std::min(data.size(), begin + block_values)};
  };
  std::vector<double> packed;
  for (std::size_t root = 0; root < size_; ++root) {
    std::size_t length = 0;
    for (std::size_t i = root; i < work.size(); i += size_) {
      const auto [begin, end] = block_range(work[i]);
      length += end - begin;
    }
    packed.resize(length);
    if (root == rank_) {
      std::size_t at = 0;
      for (std::size_t i = root; i < work.size(); i += size_) {
        const auto [begin, end] = block_range(work[i]);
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
      for (std::size_t i = root; i < work.size(); i += size_) {
        const auto [begin, end] = block_range(work[i]);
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

}  // namespace drillsim::host
