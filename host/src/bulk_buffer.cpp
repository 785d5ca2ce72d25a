#include "bulk_buffer.hpp"

#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace drillsim::host {

namespace {

constexpr std::size_t huge_page_bytes = std::size_t{2} << 20;

void advise_huge_pages([[maybe_unused]] double* data, [[maybe_unused]] std::size_t count) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  // Only whole 2 MiB pages inside the allocation can be huge; the ragged ends stay 4 KiB pages.
  const auto begin = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t first = (begin + huge_page_bytes - 1) & ~(huge_page_bytes - 1);
  const std::uintptr_t last = (begin + count * sizeof(double)) & ~(huge_page_bytes - 1);
  // A refusal (THP disabled, an old kernel) only means 4 KiB pages, which is what we would have had.
  if (last > first) (void)madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#endif
}

}  // namespace

void reserve_bulk(std::vector<double>& buffer, std::size_t count) {
  if (buffer.capacity() >= count) return;  // pages already touched by the previous use
  std::vector<double>().swap(buffer);      // free first, so the peak is one array, not two
  buffer.reserve(count);                   // large: fresh mmap pages, none touched yet
  if (count * sizeof(double) >= 2 * huge_page_bytes) advise_huge_pages(buffer.data(), count);
}

}  // namespace drillsim::host
