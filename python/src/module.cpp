// The extension module zmpc._zmpc; the package zmpc (python/zmpc/__init__.py) re-exports it
// with the Python-level helpers. docs/python.md.

#include "bindings.hpp"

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
  m.attr("HAVE_INTERIOR_POINT") = bool(ZMPC_PYTHON_HAVE_INTERIOR_POINT);
  m.attr("HAVE_BENCH") = bool(ZMPC_PYTHON_HAVE_BENCH);
#ifdef ZMPC_VERSION
  m.attr("__version__") = ZMPC_VERSION;
#endif
}
