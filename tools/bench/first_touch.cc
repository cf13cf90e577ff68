// Benchmark of what a page costs the first time a process writes it, against writing it
// again: anonymous memory mapped, each page written once (the kernel zeroes it at the
// fault, and a virtual machine's host may have to back it first), unmapped, then the
// same size mapped and written again at once (the kernel hands back the pages just
// freed), and the mapped memory written a second time (no fault at all). With huge pages
// (madvise, as kron's heap asks for them) and without. A run of kron pays the first
// figure for every MB of its peak memory: docs/performance.md.
//
//   build/bin/kron_bench_first_touch [MB]     (default 512)
#include <sys/mman.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace {

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Milliseconds per MB to map and write `bytes`, and (again_ms not null) to write them once
// more.
void Touch(size_t bytes, bool huge, double* first_ms, double* again_ms) {
  const auto t0 = std::chrono::steady_clock::now();
  auto* p = static_cast<char*>(
      mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0));
  if (p == MAP_FAILED) {
    std::perror("mmap");
    std::exit(1);
  }
  if (huge) madvise(p, bytes, MADV_HUGEPAGE);
  for (size_t i = 0; i < bytes; i += 4096) p[i] = 1;
  const double mb = double(bytes) / 1e6;
  *first_ms = 1e3 * Seconds(t0) / mb;
  if (again_ms) {
    const auto t1 = std::chrono::steady_clock::now();
    std::memset(p, 2, bytes);
    *again_ms = 1e3 * Seconds(t1) / mb;
  }
  munmap(p, bytes);
}

}  // namespace

int main(int argc, char** argv) {
  const size_t mb = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 512;
  const size_t bytes = mb << 20;
  std::printf("%-12s %16s %16s %16s   (ms per MB, %zu MiB)\n", "pages", "first touch",
              "freed, touched", "written again", mb);
  for (bool huge : {true, false}) {
    double first = 0, again = 0, refault = 0;
    Touch(bytes, huge, &first, &again);
    Touch(bytes, huge, &refault, nullptr);
    std::printf("%-12s %16.3f %16.3f %16.3f\n", huge ? "huge (2 MB)" : "4 KB", first, refault,
                again);
  }
  return 0;
}
