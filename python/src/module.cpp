// The quadctl Python module (quadctl._quadctl): the library's double-precision API, bound with
// pybind11 from the same headers. Package: python/quadctl; reference: docs/python.md.
#include "common.hpp"

#include <string>

PYBIND11_MODULE(_quadctl, m) {
  m.doc() =
      "quadctl: quadrotor control with the state transformation technique (the C++17 header "
      "library, double precision). See docs/python.md.";
  quadctl_py::bind_core(m);
  quadctl_py::bind_types(m);
  quadctl_py::bind_control(m);
  quadctl_py::bind_simulate(m);
  // Everything presents itself as quadctl.X (the package re-exports it; pickle finds it there).
  for (const auto& item : m.attr("__dict__").cast<pybind11::dict>()) {
    const pybind11::handle value = item.second;
    if (pybind11::hasattr(value, "__module__") &&
        pybind11::str(value.attr("__module__")).cast<std::string>() == "quadctl._quadctl") {
      try {
        value.attr("__module__") = "quadctl";
      } catch (const pybind11::error_already_set&) {
      }
    }
  }
}
