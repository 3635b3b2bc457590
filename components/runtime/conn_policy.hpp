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

inline const char* to_string(ConnType t) {
  switch (t) {
    case ConnType::Data: return "DATA";
    case ConnType::Buffer: return "BUFFER";
    case ConnType::CircularBuffer: return "CIRCULAR_BUFFER";
  }
  return "?";
}

// Result of InputPort::read(), as RTT's FlowStatus.
enum class FlowStatus { NoData = 0, OldData = 1, NewData = 2 };

inline const char* to_string(FlowStatus s) {
  switch (s) {
    case FlowStatus::NoData: return "NoData";
    case FlowStatus::OldData: return "OldData";
    case FlowStatus::NewData: return "NewData";
  }
  return "?";
}

}  // namespace safedoor
