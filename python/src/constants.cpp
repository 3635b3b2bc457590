// safedoor._core's constants: the enums' values and labels and the numbers that Python would otherwise copy
// by hand, each read from the C++ declaration that the components use.
#include <iterator>

#include "binding.hpp"
#include "diagnostics/diagnostics_record.hpp"
#include "fri/fri_types.hpp"
#include "lwr_sim/door_scene.hpp"

namespace safedoor::binding {

namespace {

template <std::size_t N>
py::tuple names(const char* const (&labels)[N]) {
  py::tuple out(N);
  for (std::size_t i = 0; i < N; ++i) out[i] = py::str(labels[i]);
  return out;
}

}  // namespace

void bind_constants(py::module_& m) {
  m.attr("FRI_STATE_NAMES") = names(fri::kFriStateNames);      // value 0 first: OFF, MONITOR, COMMAND
  m.attr("FRI_QUALITY_NAMES") = names(fri::kFriQualityNames);  // UNACCEPTABLE, BAD, OK, PERFECT
  m.attr("DIAGNOSTICS_LEVEL_NAMES") = names(diag::kLevelNames);  // OK, WARN, ERROR
  m.attr("FRI_COMMAND_STATE") = static_cast<int>(fri::FriState::Command);
  m.attr("FRI_QUALITY_OK") = static_cast<int>(fri::FriQuality::Ok);  // the lowest that allows commanding
  m.attr("DIAGNOSTICS_ERROR") = static_cast<int>(diag::Level::Error);  // the level that ends a run
  m.attr("SAMPLE_TIME_S") = fri::kSampleTimeS;  // the FRI cycle: the controller's sample time
  // The closed door's outward normal in the base frame, the grasp frame's z axis (the same for either hinge).
  const Eigen::Vector3d normal = sim::door_layout(sim::DoorSceneParams{}).handle_closed.linear().col(2);
  m.attr("DOOR_CLOSED_NORMAL") = py::make_tuple(normal.x(), normal.y(), normal.z());
}

}  // namespace safedoor::binding
