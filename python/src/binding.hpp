// What the binding files of safedoor._core share: the GIL guard, the refusal check, Python <-> Value
// conversion and the handles that keep a deployment alive while Python holds one of its parts.
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "runtime/deployment.hpp"

namespace safedoor::binding {

namespace py = pybind11;

// C++ that may run for a while (a lifecycle call waits for a cycle to end, step() runs many) runs without the
// GIL; check() needs none, its exception is translated once the GIL is taken back.
inline const py::call_guard<py::gil_scoped_release> release_gil{};

// A Result that failed, on its way to Python as safedoor.errors.RefusedError with the runtime's own message.
struct Refusal : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A file its reader refused (a URDF model), on its way to Python as safedoor.errors.FileFormatError.
struct FileProblem : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws a Refusal when r failed.
void check(const Result& r);

Value to_value(const py::handle& o);            // a Python value as the runtime's Value
py::object from_value(const Value& v);          // and back
py::object matrix_to_py(const Eigen::MatrixXd& m);

struct ComponentHandle {
  std::shared_ptr<Deployment> owner;
  Component* c;
};

// A port of a component, with the deployment that owns it; reads and writes samples and records.
struct PortHandle {
  std::shared_ptr<Deployment> owner;
  PortBase* port;
  // The port's record schema, built once: a task reads and writes the same ports every period.
  std::shared_ptr<const std::vector<HostField>> schema;

  const std::vector<HostField>& host_fields();
  std::string where() const;
  py::list fields() const;
  py::tuple read_status();
  py::object read_field(const std::string& name);
  void write(const py::handle& o);

 private:
  static bool copy_plain(const py::handle& item, const HostField& f, double* out);
  HostMatrix record_from_py(const py::handle& o, const std::vector<HostField>& fields) const;
};

// The module's parts, by subject (module.cpp calls each once).
void bind_errors(py::module_& m);           // errors.cpp: C++ exceptions -> safedoor.errors
void bind_component_types(py::module_& m);  // deployment.cpp: the factory's types
void bind_deployment(py::module_& m);       // deployment.cpp: Deployment
void bind_component(py::module_& m);        // component.cpp: Component
void bind_kinematics(py::module_& m);       // kinematics.cpp: fixed_frame
void bind_port(py::module_& m);             // port.cpp: Port
void bind_constants(py::module_& m);        // constants.cpp: enum values and labels, constants

}  // namespace safedoor::binding
