// The component lifecycle of RTT's TaskCore.
#pragma once

namespace safedoor {

enum class TaskState { PreOperational, Stopped, Running, RunTimeError, Exception };

inline const char* to_string(TaskState s) {
  switch (s) {
    case TaskState::PreOperational: return "PreOperational";
    case TaskState::Stopped: return "Stopped";
    case TaskState::Running: return "Running";
    case TaskState::RunTimeError: return "RunTimeError";
    case TaskState::Exception: return "Exception";
  }
  return "?";
}

}  // namespace safedoor
