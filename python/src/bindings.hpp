#pragma once
// Shared helpers of the Python bindings (docs/python.md): numpy <-> Eigen conversions with
// shape checks that name the field, and the bind_* functions of the other files, one per
// concept (model, solvers, io, walking), called by module.cpp.
//
// Conventions: per-sample data is an (N, d) C-ordered float64 array, row k-1 for sample k,
// which is exactly the memory of the library's d x N column-major Eigen matrices. Inputs
// accept anything numpy converts to float64 (lists too). A wrong shape raises ValueError;
// std::invalid_argument from the library becomes ValueError with the library's message.

#include <cstring>
#include <string>

#include <Eigen/Core>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

namespace zmpc::python {

namespace py = pybind11;

/// A float64 C-ordered array converted from any array-like input.
using InArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

void bind_model(py::module_& m);
void bind_solvers(py::module_& m);
void bind_interior_point(py::module_& m);  // interior_point.cpp, when the solver is built
void bind_io(py::module_& m);
void bind_walking(py::module_& m);
void bind_bench(py::module_& m);           // bench.cpp, when the bench runner is built

/// "(a, b)" of an array's shape, for messages.
inline std::string shape_string(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i)
    s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

[[noreturn]] inline void shape_error(const char* field, const std::string& expected,
                                     const py::array& got) {
  throw py::value_error(std::string(field) + ": expected an array of shape " + expected +
                        ", got shape " + shape_string(got));
}

inline InArray to_array(const py::handle& h, const char* field) {
  try {
    return py::cast<InArray>(h);
  } catch (const py::cast_error&) {
    throw py::type_error(std::string(field) + ": expected an array of numbers, got " +
                         std::string(py::str(py::type::handle_of(h).attr("__name__"))));
  } catch (py::error_already_set& e) {  // numpy refused to convert, e.g. a non-numeric str
    const std::string message = std::string(field) + ": expected an array of numbers (" +
                                std::string(py::str(e.value())) + ")";
    if (e.matches(PyExc_ValueError)) throw py::value_error(message);
    throw py::type_error(message);
  }
}

/// A d x N matrix (column k-1: sample k) as an (N, d) array (a copy).
template <int D, typename Matrix>
py::array_t<double> samples_to_numpy(const Matrix& m) {
  py::array_t<double> out({static_cast<py::ssize_t>(m.cols()), static_cast<py::ssize_t>(D)});
  if (m.size() > 0)
    std::memcpy(out.mutable_data(), m.data(), sizeof(double) * static_cast<std::size_t>(m.size()));
  return out;
}

/// An (n, d) array into a d x n matrix; n < 0 takes the array's row count.
template <int D, typename Matrix>
void numpy_to_samples(const py::handle& h, int n, const char* field, Matrix& out) {
  const InArray a = to_array(h, field);
  const std::string expected =
      "(" + (n < 0 ? std::string("N") : std::to_string(n)) + ", " + std::to_string(D) + ")";
  if (a.ndim() != 2 || a.shape(1) != D || (n >= 0 && a.shape(0) != n))
    shape_error(field, expected, a);
  out.resize(D, static_cast<Eigen::Index>(a.shape(0)));
  if (out.size() > 0)
    std::memcpy(out.data(), a.data(), sizeof(double) * static_cast<std::size_t>(out.size()));
}

/// A vector as a 1-D array (a copy).
inline py::array_t<double> vector_to_numpy(const double* data, std::size_t n) {
  py::array_t<double> out(static_cast<py::ssize_t>(n));
  if (n > 0) std::memcpy(out.mutable_data(), data, sizeof(double) * n);
  return out;
}

/// Sets attributes of `self` from keyword arguments; an unknown name raises TypeError, as
/// an unexpected keyword argument does in Python.
inline void set_from_kwargs(py::object self, const py::kwargs& kwargs) {
  for (const auto& item : kwargs) {
    const std::string key = py::str(item.first);
    if (key.empty() || key[0] == '_' || !py::hasattr(self, key.c_str()))
      throw py::type_error(std::string(py::str(self.get_type().attr("__name__"))) +
                           "() got an unexpected keyword argument '" + key + "'");
    self.attr(key.c_str()) = item.second;
  }
}

/// "Name(field=value, ...)" for __repr__ of plain structs.
inline std::string repr_fields(py::handle self, std::initializer_list<const char*> fields) {
  std::string s = std::string(py::str(self.get_type().attr("__name__"))) + "(";
  bool first = true;
  for (const char* f : fields) {
    s += (first ? "" : ", ") + std::string(f) + "=" + std::string(py::repr(self.attr(f)));
    first = false;
  }
  return s + ")";
}

}  // namespace zmpc::python
