#include "heap_counter.hpp"

#include <atomic>
#include <cstddef>
#include <cstdlib>

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_count{0};
void* volatile g_probe = nullptr;
}  // namespace

#if !defined(__SANITIZE_ADDRESS__)
// glibc's own allocator underneath; this definition interposes malloc for the test binary only.
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* malloc(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
#endif

namespace safedoor::heap {

void begin() {
  g_count.store(0);
  g_counting.store(true);
}

long end() {
  g_counting.store(false);
  return g_count.load();
}

bool self_check() {
  begin();
  g_probe = std::malloc(64);  // volatile: not elided
  long n = end();
  std::free(g_probe);
  return kAvailable && n > 0;
}

}  // namespace safedoor::heap
