// The record Diagnostics publishes every period (port `record`): plain data, a flat vector on the host
// in the order of SAFEDOOR_DIAGNOSTICS_FIELDS (kDiagnosticsFieldNames gives the names).
#pragma once
#include <cstdint>

#include "runtime/host_value.hpp"
#include "runtime/type_name.hpp"

namespace safedoor::diag {

enum class Level : int { Ok = 0, Warn = 1, Error = 2 };
inline const char* to_string(Level l) { return l == Level::Ok ? "OK" : l == Level::Warn ? "WARN" : "ERROR"; }

#define SAFEDOOR_DIAGNOSTICS_FIELDS(X)                                                             \
  X(level) X(fri_state) X(fri_quality) X(min_quality) X(answer_rate) X(latency_s) X(jitter_s)      \
  X(miss_rate) X(miss_counter) X(rejected_packets) X(force_z_n) X(peak_force_z_n) X(peak_force_n)  \
  X(speed_z_mps) X(peak_speed_z_mps) X(peak_speed_mps) X(saturated_cycles) X(watchdog_tripped)     \
  X(components_in_error) X(overruns) X(wrench_samples)

struct DiagnosticsRecord {
#define SAFEDOOR_DIAG_MEMBER(f) double f = 0.0;
  SAFEDOOR_DIAGNOSTICS_FIELDS(SAFEDOOR_DIAG_MEMBER)
#undef SAFEDOOR_DIAG_MEMBER
};

#define SAFEDOOR_DIAG_NAME(f) #f,
inline constexpr const char* kDiagnosticsFieldNames[] = {SAFEDOOR_DIAGNOSTICS_FIELDS(SAFEDOOR_DIAG_NAME)};
#undef SAFEDOOR_DIAG_NAME
inline constexpr int kDiagnosticsFieldCount =
    static_cast<int>(sizeof kDiagnosticsFieldNames / sizeof kDiagnosticsFieldNames[0]);

}  // namespace safedoor::diag

namespace safedoor {

template <>
struct HostCodec<diag::DiagnosticsRecord> {
  static constexpr bool supported = true;
  static HostMatrix to_host(const diag::DiagnosticsRecord& r) {
    HostMatrix m(diag::kDiagnosticsFieldCount, 1);
    int i = 0;
#define SAFEDOOR_DIAG_OUT(f) m(i++, 0) = r.f;
    SAFEDOOR_DIAGNOSTICS_FIELDS(SAFEDOOR_DIAG_OUT)
#undef SAFEDOOR_DIAG_OUT
    return m;
  }
  static bool from_host(const HostMatrix& m, diag::DiagnosticsRecord& r, std::string& err) {
    if (m.size() != diag::kDiagnosticsFieldCount)
      return (err = "expected " + std::to_string(diag::kDiagnosticsFieldCount) + " values"), false;
    int i = 0;
#define SAFEDOOR_DIAG_IN(f) r.f = m(i++);
    SAFEDOOR_DIAGNOSTICS_FIELDS(SAFEDOOR_DIAG_IN)
#undef SAFEDOOR_DIAG_IN
    return true;
  }
};

template <>
struct TypeName<diag::DiagnosticsRecord> {
  static std::string get() { return "DiagnosticsRecord"; }
};

}  // namespace safedoor
