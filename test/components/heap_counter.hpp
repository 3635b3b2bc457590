// Counts heap allocations (calls to malloc, where operator new and Eigen both end up), in every thread,
// between begin() and end(): the tests' proof that a real-time path does not allocate.
// Link the target safedoor_heap_counter. Under AddressSanitizer, which owns malloc, nothing is counted.
#pragma once

namespace safedoor::heap {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAvailable = false;
#else
constexpr bool kAvailable = true;
#endif

void begin();
long end();  // allocations since begin()
// True when a deliberate allocation is seen: the counter is really in the path.
bool self_check();

}  // namespace safedoor::heap

// In a test: skip with the reason when the counter cannot work.
#define SAFEDOOR_REQUIRE_HEAP_COUNTER()                                          \
  do {                                                                           \
    if (!safedoor::heap::kAvailable) GTEST_SKIP() << "AddressSanitizer owns malloc"; \
    ASSERT_TRUE(safedoor::heap::self_check());                                   \
  } while (0)
