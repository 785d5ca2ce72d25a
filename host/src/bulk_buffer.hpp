// Large result arrays (a Monte Carlo call's per-sample outputs, an MPI merge's packed blocks) are written once,
// end to end, right after they are allocated. On this project's 2-core VM the first touch of each fresh 4 KiB
// page costs ~11 us in the kernel, 58 ms for ch4's 21 MB output: a fixed cost per call, paid on one thread,
// that alone took rank scaling below 1.8x. Backing such arrays with transparent huge pages cuts it ~10x.
#pragma once

#include <cstddef>
#include <vector>

namespace drillsim::host {

/// Gives `buffer` room for `count` doubles without touching it; a new allocation of at least a few MiB is
/// marked for transparent huge pages (Linux madvise; a hint the kernel may ignore, the contents are the same).
/// Contents are unspecified afterwards: the caller assigns or resizes.
void reserve_bulk(std::vector<double>& buffer, std::size_t count);

}  // namespace drillsim::host
