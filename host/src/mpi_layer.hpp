// Optional MPI: Monte Carlo sample blocks are claimed by the ranks' threads from one shared counter and merged
// back in sample order, so a run on N ranks is bit-identical to a run on one. Without MPI (not built, or not
// started under mpirun) this is a single rank.
#pragma once

#include <atomic>
#include <cstddef>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "drillsim/status.hpp"

namespace drillsim::host {

class MpiLayer {
 public:
  MpiLayer() = default;               // a single process
  MpiLayer(int* argc, char*** argv);  // initialises MPI when built with it and started by mpirun
  ~MpiLayer();
  MpiLayer(const MpiLayer&) = delete;
  MpiLayer& operator=(const MpiLayer&) = delete;

  [[nodiscard]] static bool available() noexcept;  // built with MPI
  [[nodiscard]] std::size_t rank() const noexcept { return rank_; }
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] bool is_root() const noexcept { return rank_ == 0; }

  /// Makes `data` (blocks of `block_values` doubles) complete on every rank, bit for bit: each rank passes the
  /// blocks it filled (in any order; every block filled on one rank at most, the rest equal everywhere).
  Status gather_blocks(std::vector<double>& data, const std::vector<std::size_t>& filled,
                       std::size_t block_values) const;
  /// Whether several threads of a rank may call MPI, one at a time (MPI_THREAD_SERIALIZED or better).
  [[nodiscard]] bool serialized_calls() const noexcept { return serialized_; }
  /// True on every rank if any rank passes true (used to stop or fail all ranks together).
  [[nodiscard]] bool any(bool flag) const;
  /// Rank 0 receives every rank's bytes, in rank order; other ranks receive nothing.
  [[nodiscard]] std::vector<std::string> gather_to_root(const std::string& mine) const;

 private:
  std::size_t rank_ = 0, size_ = 1;
  bool initialised_here_ = false;
  bool serialized_ = true;
};

/// Hands out the indices [0, count) one at a time to the threads of every rank, so a rank that runs faster
/// (a quieter core, less other work) takes more of them: static shares left the slower of two ranks' cores
/// setting the pace. Every rank constructs and destroys it at the same point (both are collective).
class SharedCounter {
 public:
  SharedCounter(const MpiLayer& mpi, std::size_t count);
  ~SharedCounter();
  SharedCounter(const SharedCounter&) = delete;
  SharedCounter& operator=(const SharedCounter&) = delete;

  /// The next index no thread of any rank has claimed, or count() when none is left; safe from any thread.
  [[nodiscard]] std::size_t claim();
  [[nodiscard]] std::size_t count() const noexcept { return count_; }

 private:
  struct Window;
  const MpiLayer& mpi_;
  std::size_t count_;
  std::atomic<std::size_t> next_{0};  // one rank, or round-robin shares when MPI cannot take calls from threads
  std::mutex mutex_;                  // MPI calls one at a time
  std::unique_ptr<Window> window_;
};

}  // namespace drillsim::host
