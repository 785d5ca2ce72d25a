// [bulk_buffer]: the Monte Carlo output array is reused when it is big enough, and a new large one is marked for
// transparent huge pages (what took the per-call page-fault cost from 58 ms to ~5 ms, docs/performance.md).
#include <catch2/catch.hpp>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bulk_buffer.hpp"

namespace {

// The THPeligible field of the /proc/self/smaps mapping that holds `address`; -1 when not found.
int huge_page_eligible(const void* address) {
  const auto target = reinterpret_cast<std::uintptr_t>(address);
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    std::uintptr_t begin = 0, end = 0;
    char dash = 0;
    std::istringstream header(line);
    if (header >> std::hex >> begin >> dash >> end && dash == '-') {
      inside = begin <= target && target < end;
    } else if (inside && line.rfind("THPeligible:", 0) == 0) {
      return std::stoi(line.substr(12));
    }
  }
  return -1;
}

bool transparent_huge_pages_enabled() {
  std::ifstream mode("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string text;
  std::getline(mode, text);
  return !text.empty() && text.find("[never]") == std::string::npos;
}

}  // namespace

TEST_CASE("reserve_bulk keeps a buffer that is already big enough", "[bulk_buffer]") {
  std::vector<double> buffer(1000, 1.5);
  const double* before = buffer.data();
  drillsim::host::reserve_bulk(buffer, 600);
  CHECK(buffer.data() == before);
  CHECK(buffer.size() == 1000);  // untouched: the caller assigns
  drillsim::host::reserve_bulk(buffer, 5000);
  CHECK(buffer.capacity() >= 5000);
}

TEST_CASE("reserve_bulk marks a large new buffer for transparent huge pages", "[bulk_buffer]") {
  std::vector<double> buffer;
  const std::size_t count = std::size_t{3} << 20;  // 24 MiB, ch4's output size
  drillsim::host::reserve_bulk(buffer, count);
  REQUIRE(buffer.capacity() >= count);
  buffer.assign(count, 0.0);
  // A 2 MiB-aligned address well inside the array lies in the advised range. Where the kernel has huge pages
  // off ("[never]") the mapping must still be found and say it is not eligible, so the check never passes empty.
  const auto middle = reinterpret_cast<std::uintptr_t>(buffer.data() + count / 2) & ~std::uintptr_t{(2u << 20) - 1};
  const int eligible = huge_page_eligible(reinterpret_cast<const void*>(middle));
  CHECK(eligible == (transparent_huge_pages_enabled() ? 1 : 0));
}
