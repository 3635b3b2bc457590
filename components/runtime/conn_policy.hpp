// How a connection between an output and an input port behaves: one small value type, as in RTT.
#pragma once
#include <cstddef>
#include <string>

namespace safedoor {

enum class ConnType { Data = 0, Buffer = 1, CircularBuffer = 2 };

struct ConnPolicy {
  ConnType type = ConnType::Data;
  std::size_t size = 1;  // buffer capacity in samples; ignored for Data

  static ConnPolicy data() { return {ConnType::Data, 1}; }
  static ConnPolicy buffer(std::size_t n) { return {ConnType::Buffer, n}; }
  static ConnPolicy circular(std::size_t n) { return {ConnType::CircularBuffer, n}; }
};

inline constexpr const char* kConnTypeNames[] = {"DATA", "BUFFER", "CIRCULAR_BUFFER"};
inline const char* to_string(ConnType t) { return kConnTypeNames[static_cast<int>(t)]; }

// Result of InputPort::read(), as RTT's FlowStatus.
enum class FlowStatus { NoData = 0, OldData = 1, NewData = 2 };

inline constexpr const char* kFlowStatusNames[] = {"NoData", "OldData", "NewData"};
inline const char* to_string(FlowStatus s) { return kFlowStatusNames[static_cast<int>(s)]; }

}  // namespace safedoor
