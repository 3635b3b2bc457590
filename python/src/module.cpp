// safedoor._core: the runtime for Python. Thin: numpy conversion at the boundary, the GIL released while
// C++ runs, C++ messages carried into Python exceptions. Real-time threads never call into Python.
#include "binding.hpp"
#include "door_keys_py.hpp"
#include "register_all.hpp"

namespace py = pybind11;

void bind_door_dynamics(py::module_& m);  // door_dynamics.cpp
void bind_body_regions(py::module_& m);  // body_regions.cpp

PYBIND11_MODULE(_core, m) {
  m.doc() = "safedoor runtime: deployments, components, ports, properties and operations";
  safedoor::register_all_components();
  using namespace safedoor::binding;
  bind_errors(m);
  bind_constants(m);
  bind_component_types(m);
  bind_port(m);        // before the classes whose methods return one, so that their signatures name it
  bind_component(m);
  bind_deployment(m);
  bind_kinematics(m);
  bind_door_dynamics(m);
  bind_door_keys(m);
  bind_body_regions(m);
}
