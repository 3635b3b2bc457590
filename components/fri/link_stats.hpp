// The KRC's statistics of the FRI link over its last 100 packets (friComm.h's tFriIntfState fields,
// computed by LinkQualityMonitor: docs/krc-rules.md, "Link statistics"). One record, carried as one
// wherever the statistics go; its field names are the wire's. Plain C++ (the wire layer needs no runtime):
// fri_status.hpp makes it a record (runtime/record.hpp) from the same list.
#pragma once

#include <cstdint>

namespace safedoor::fri {

#define SAFEDOOR_LINK_STATS_FIELDS(X)                                                                   \
  X(double, answer_rate, "", "answered cycles / cycles in the window (0..1)")                          \
  X(double, latency, "s", "mean answer delay of the answered cycles")                                   \
  X(double, jitter, "s", "mean absolute deviation of those delays from their mean")                     \
  X(double, miss_rate, "", "missed cycles / cycles in the window (0..1)")                               \
  X(std::uint32_t, miss_counter, "", "misses since the session began, never windowed")

struct LinkStats {
#define SAFEDOOR_LINK_STATS_MEMBER(type, name, unit, doc) type name{};
  SAFEDOOR_LINK_STATS_FIELDS(SAFEDOOR_LINK_STATS_MEMBER)
#undef SAFEDOOR_LINK_STATS_MEMBER
};

}  // namespace safedoor::fri
