// Optional MPI: Monte Carlo sample blocks are dealt round-robin to ranks and merged back in sample order,
// so a run on N ranks is bit-identical to a run on one. Without MPI (not built, or not started under
// mpirun) this is a single rank.
#pragma once

#include <cstddef>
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

  /// This rank's share of `work` (block indices): entries rank(), rank() + size(), ...
  [[nodiscard]] std::vector<std::size_t> deal(const std::vector<std::size_t>& work) const;
  /// Makes `data` (blocks of `block_values` doubles; the blocks of `work` filled on the rank deal() gave them
  /// to, the others already equal on every rank) complete on every rank, bit for bit.
  Status gather_blocks(std::vector<double>& data, const std::vector<std::size_t>& work, std::size_t block_values) const;
  /// True on every rank if any rank passes true (used to stop or fail all ranks together).
  [[nodiscard]] bool any(bool flag) const;
  /// Rank 0 receives every rank's bytes, in rank order; other ranks receive nothing.
  [[nodiscard]] std::vector<std::string> gather_to_root(const std::string& mine) const;

 private:
  std::size_t rank_ = 0, size_ = 1;
  bool initialised_here_ = false;
};

}  // namespace drillsim::host
