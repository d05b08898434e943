// The extension module zmpc._zmpc; the package zmpc (python/zmpc/__init__.py) re-exports it
// with the Python-level helpers. docs/python.md.

#include <set>

#include "bindings.hpp"

namespace {

namespace py = pybind11;

// pickle's protocols 0 and 1 make pybind11 abort (copyreg._reduce_ex allocates an instance
// without its C++ type) on any class without __reduce__: enums get one (by value), classes
// that do not pickle (the solvers, the walking types) a __reduce_ex__ that refuses at every
// protocol, as pickle refuses them at 2 and up. Nested classes (ActiveSetSettings.Mode) too.
void guard_pickle(const py::handle& scope, std::set<PyObject*>& seen) {
  const py::object items = py::dict(scope.attr("__dict__")).attr("items")();
  for (const py::handle item : items) {
    const py::handle cls = item.cast<py::tuple>()[1];
    if (!PyType_Check(cls.ptr()) || !seen.insert(cls.ptr()).second) continue;
    if (!py::hasattr(cls, "__module__") ||
        py::str(cls.attr("__module__")).cast<std::string>().rfind("zmpc", 0) != 0)
      continue;
    const py::dict own(cls.attr("__dict__"));
    if (py::hasattr(cls, "__members__")) {
      cls.attr("__reduce__") = py::cpp_function(
          [](const py::object& self) {
            return py::make_tuple(self.get_type(), py::make_tuple(py::int_(self)));
          },
          py::is_method(cls));
    } else if (!own.contains("__getstate__")) {
      cls.attr("__reduce_ex__") = py::cpp_function(
          [](const py::object& self, const py::object&) -> py::object {
            throw py::type_error("cannot pickle '" +
                                 py::str(self.get_type().attr("__qualname__")).cast<std::string>() +
                                 "' object");
          },
          py::is_method(cls));
    }
    guard_pickle(cls, seen);
  }
}

}  // namespace

PYBIND11_MODULE(_zmpc, m) {
  m.doc() = "zmpc: sparse MPC walking motion generation (Dimitrov, Sherikov, Wieber 2011)";
  zmpc::python::bind_model(m);
  zmpc::python::bind_solvers(m);
#if ZMPC_PYTHON_HAVE_INTERIOR_POINT
  zmpc::python::bind_interior_point(m);
#endif
  zmpc::python::bind_io(m);
  zmpc::python::bind_walking(m);
#if ZMPC_PYTHON_HAVE_BENCH
  zmpc::python::bind_bench(m);
#endif
  std::set<PyObject*> seen;
  guard_pickle(m, seen);
  m.attr("HAVE_INTERIOR_POINT") = bool(ZMPC_PYTHON_HAVE_INTERIOR_POINT);
  m.attr("HAVE_BENCH") = bool(ZMPC_PYTHON_HAVE_BENCH);
#ifdef ZMPC_VERSION
  m.attr("__version__") = ZMPC_VERSION;
#endif
}
