// safedoor._core.Deployment: load a deployment file, run its lifecycle, step it; the registered types.
#include "runtime/factory.hpp"

#include "binding.hpp"

namespace safedoor::binding {

namespace {

std::shared_ptr<Deployment> load(const std::string& path, const py::dict& overrides, bool lockstep) {
  std::vector<Override> ov;
  for (auto item : overrides) {
    std::string value;
    py::handle v = item.second;
    if (py::isinstance<py::bool_>(v)) value = v.cast<bool>() ? "1" : "0";
    else if (py::isinstance<py::str>(v)) value = v.cast<std::string>();
    else if (py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v)) value = py::str(v).cast<std::string>();
    else value = value_to_text(to_value(v));
    ov.emplace_back(py::str(item.first).cast<std::string>(), value);
  }
  std::unique_ptr<Deployment> d;
  {
    py::gil_scoped_release release;
    d = Deployment::load(path, ov, lockstep ? RunMode::Lockstep : RunMode::RealTime);
  }
  return std::shared_ptr<Deployment>(std::move(d));
}

}  // namespace

void bind_component_types(py::module_& m) {
  m.def("component_types", [] { return ComponentFactory::instance().types(); }, "Registered component type names.");
  m.def("describe_component_types", &describe_component_types,
        "Every registered type with its properties, ports and operations (as safedoor-deploy --list prints).");
}

void bind_deployment(py::module_& m) {
  py::class_<Deployment, std::shared_ptr<Deployment>>(m, "Deployment")
      .def_static("load", &load, py::arg("path"), py::arg("overrides") = py::dict(), py::arg("lockstep") = true,
                  "Read, validate and build a deployment file; raises DeploymentError listing every problem.")
      .def("configure", [](Deployment& d) { check(d.configure()); }, release_gil)
      .def("start", [](Deployment& d) { check(d.start()); }, release_gil)
      .def("stop", [](Deployment& d) { check(d.stop()); }, release_gil)
      .def("cleanup", [](Deployment& d) { check(d.cleanup()); }, release_gil)
      .def("apply_auto", [](Deployment& d) { check(d.apply_auto()); }, release_gil,
           "Configure the AutoConf components and start the AutoStart ones, as the deployer does.")
      .def("step", [](Deployment& d, double s) { check(d.step(s)); }, release_gil, py::arg("seconds"),
           "Lockstep: advance simulated time.")
      .def_property_readonly("time", &Deployment::time_s, "Simulated time in lockstep, monotonic seconds in real time.")
      .def_property_readonly("lockstep", [](const Deployment& d) { return d.mode() == RunMode::Lockstep; })
      .def_property_readonly("path", &Deployment::path)
      .def_property_readonly("component_names", [](const Deployment& d) {
        std::vector<std::string> out;
        for (auto& c : d.components()) out.push_back(c->name());
        return out;
      })
      .def_property_readonly("connections", [](const Deployment& d) {
        py::list out;
        for (auto& c : d.connections()) {
          py::dict x;
          x["name"] = c.name;
          x["policy"] = to_string(c.policy.type);
          x["size"] = c.policy.size;
          x["writer"] = c.writer;
          x["readers"] = c.readers;
          out.append(x);
        }
        return out;
      })
      .def("__contains__", [](const Deployment& d, const std::string& n) { return d.find(n) != nullptr; })
      .def("__getitem__", [](std::shared_ptr<Deployment> d, const std::string& n) {
        Component* c = d->find(n);
        if (!c) throw py::key_error("no component '" + n + "' in " + d->path());
        return ComponentHandle{d, c};
      });
}

}  // namespace safedoor::binding
