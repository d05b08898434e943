#pragma once
// Shared helpers of the Python bindings (docs/python.md): numpy <-> Eigen conversions with
// shape checks that name the field, pickle states (def_pickle), and the bind_* functions of
// the other files, one per concept (model, solvers, io, walking), called by module.cpp.
//
// Conventions: per-sample data is an (N, d) C-ordered float64 array, row k-1 for sample k,
// which is exactly the memory of the library's d x N column-major Eigen matrices. Inputs
// accept anything numpy converts to float64 (lists too). A wrong shape raises ValueError;
// std::invalid_argument from the library becomes ValueError with the library's message.

#include <array>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "zmpc/solvers/dense.hpp"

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

/// KktResiduals' pickle state (model.cpp), nested in SolveInfo's (solvers.cpp).
py::tuple kkt_residuals_state(const KktResiduals& r);
KktResiduals kkt_residuals_from_state(const py::handle& state, const std::string& label);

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
  // Only booleans, integers and reals: numpy would turn None into NaN and drop the
  // imaginary part of complex numbers without a word.
  py::object raw;
  try {
    raw = py::module_::import("numpy").attr("asarray")(h);
  } catch (py::error_already_set& e) {  // e.g. a ragged list
    throw py::value_error(std::string(field) + ": expected an array of numbers (" +
                          std::string(py::str(e.value())) + ")");
  }
  const std::string kind = py::str(raw.attr("dtype").attr("kind"));
  if (kind == "O" || kind == "c" || kind == "V" || kind == "M" || kind == "m")
    throw py::type_error(std::string(field) + ": expected an array of numbers, got dtype " +
                         std::string(py::str(raw.attr("dtype"))));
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

/// The most samples a Python-side object may be sized for (ProblemLimits::max_samples), so
/// that a huge N is a ValueError, not a giant allocation.
inline constexpr long long kMaxSamples = 100000;
/// The documented maximum for the dense solver (4 (2N)^2 doubles: 490 MiB at N = 2000;
/// docs/robustness.md, Sec. 1).
inline constexpr long long kMaxDenseSamples = DenseSolver::kMaxSamples;

/// repr() of a Python value for a message, one line and at most about 60 characters.
inline std::string value_string(const py::handle& v) {
  std::string s;
  try {
    s = py::repr(v);
  } catch (py::error_already_set&) {
    s = "<" + std::string(py::str(py::type::handle_of(v).attr("__name__"))) + ">";
  }
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

inline std::string type_name(const py::handle& v) {
  return py::str(py::type::handle_of(v).attr("__name__"));
}

/// A Python integer (int, numpy integer: anything with __index__, not bool or float) in
/// [lo, hi]; TypeError or ValueError with one line naming the field and the value.
inline long long to_integer(const py::handle& v, const char* field, long long lo,
                            long long hi) {
  if (PyBool_Check(v.ptr()) || PyFloat_Check(v.ptr()) || !PyIndex_Check(v.ptr()))
    throw py::type_error(std::string(field) + " = " + value_string(v) +
                         ": expected an integer, got " + type_name(v));
  py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(v.ptr()));
  if (!index) throw py::error_already_set();
  int overflow = 0;
  const long long x = PyLong_AsLongLongAndOverflow(index.ptr(), &overflow);
  if (x == -1 && PyErr_Occurred()) throw py::error_already_set();
  if (overflow != 0 || x < lo || x > hi)
    throw py::value_error(std::string(field) + " = " + value_string(v) + ": must be in [" +
                          std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return x;
}

/// A Python real number (int, float, numpy scalar; not bool, str or complex): NaN and
/// infinities pass (the library's checks name them where they are not allowed).
inline double to_real(const py::handle& v, const char* field) {
  const bool number = PyFloat_Check(v.ptr()) || PyLong_Check(v.ptr()) ||
                      (PyNumber_Check(v.ptr()) && !PyComplex_Check(v.ptr()) &&
                       py::hasattr(v, "__float__") &&
                       !py::isinstance(v, py::module_::import("numpy").attr("complexfloating")));
  if (!number || PyBool_Check(v.ptr()))
    throw py::type_error(std::string(field) + " = " + value_string(v) +
                         ": expected a real number, got " + type_name(v));
  const double x = PyFloat_AsDouble(v.ptr());
  if (x == -1.0 && PyErr_Occurred()) {
    PyErr_Clear();
    throw py::value_error(std::string(field) + " = " + value_string(v) +
                          ": not representable as a float");
  }
  return x;
}

/// copy.copy and copy.deepcopy of a value type: its C++ copy (it holds no Python objects).
template <class T, class... Options>
void def_copy(py::class_<T, Options...>& c) {
  c.def("__copy__", [](const T& v) { return T(v); });
  c.def("__deepcopy__", [](const T& v, const py::dict&) { return T(v); });
}

/// Fixed-size column vectors of doubles (Vector2, Vector3, ...).
template <class T>
struct FixedVector : std::false_type {};
template <int N, int Options, int MaxRows, int MaxCols>
struct FixedVector<Eigen::Matrix<double, N, 1, Options, MaxRows, MaxCols>>
    : std::bool_constant<(N > 0)> {
  static constexpr int size = N;
};

/// Converts a value assigned to a field (attribute setters, keyword arguments) with one-line
/// TypeError / ValueError messages naming "Class.field" and the value, where pybind11's own
/// would list every overload over several lines.
template <class D>
D field_value(const py::handle& v, const char* field) {
  if constexpr (std::is_same_v<D, bool>) {
    if (!PyBool_Check(v.ptr()) &&
        !py::isinstance(v, py::module_::import("numpy").attr("bool_")))
      throw py::type_error(std::string(field) + " = " + value_string(v) +
                           ": expected True or False, got " + type_name(v));
    return PyObject_IsTrue(v.ptr()) == 1;
  } else if constexpr (std::is_integral_v<D>) {
    return static_cast<D>(to_integer(v, field, std::numeric_limits<D>::min(),
                                     std::numeric_limits<D>::max()));
  } else if constexpr (std::is_floating_point_v<D>) {
    return static_cast<D>(to_real(v, field));
  } else if constexpr (FixedVector<D>::value) {
    constexpr int n = FixedVector<D>::size;
    if (PyUnicode_Check(v.ptr()) || PyBytes_Check(v.ptr()))
      throw py::type_error(std::string(field) + " = " + value_string(v) + ": expected " +
                           std::to_string(n) + " numbers, got " + type_name(v));
    InArray a;
    try {
      a = py::cast<InArray>(v);
    } catch (const py::cast_error&) {
      throw py::type_error(std::string(field) + " = " + value_string(v) + ": expected " +
                           std::to_string(n) + " numbers, got " + type_name(v));
    } catch (py::error_already_set&) {
      throw py::type_error(std::string(field) + " = " + value_string(v) + ": expected " +
                           std::to_string(n) + " numbers");
    }
    if (a.ndim() != 1 || a.shape(0) != n)
      throw py::value_error(std::string(field) + " = " + value_string(v) +
                            ": expected an array of shape (" + std::to_string(n) +
                            ",), got shape " + shape_string(a));
    D out;
    for (int i = 0; i < n; ++i) out(i) = a.data()[i];
    return out;
  } else {
    try {
      if (v.is_none()) throw py::cast_error("None");  // else a reference_cast_error
      return py::cast<D>(v);
    } catch (const py::cast_error&) {
      throw py::type_error(std::string(field) + " = " + value_string(v) +
                           ": wrong type " + type_name(v));
    }
  }
}

/// A file name from a str, bytes or os.PathLike: TypeError for anything else, ValueError
/// for an embedded NUL (which would silently cut the name short).
inline std::string path_string(const py::handle& v, const char* field) {
  const py::module_ os = py::module_::import("os");
  if (!py::isinstance<py::str>(v) && !py::isinstance<py::bytes>(v) &&
      !py::isinstance(v, os.attr("PathLike")))
    throw py::type_error(std::string(field) + " = " + value_string(v) +
                         ": expected a str or os.PathLike, got " + type_name(v));
  const std::string s = py::str(os.attr("fsdecode")(v));
  if (s.find('\0') != std::string::npos)
    throw py::value_error(std::string(field) + " = " + value_string(v) +
                          ": contains a NUL character");
  return s;
}

/// The getter and setter of a read-write property of a struct member, in place of
/// def_readwrite: the getter returns a reference (with def_property's reference_internal,
/// arrays stay views as before), the setter converts with field_value's messages.
template <class C, class D>
auto field_get(D C::*pm) {
  return [pm](const C& self) -> const D& { return self.*pm; };
}
template <class C, class D>
auto field_set(D C::*pm, const char* label) {
  return [pm, label](C& self, const py::handle& v) { self.*pm = field_value<D>(v, label); };
}

// ---- pickle -------------------------------------------------------------------------------
// A value type's pickle state is the tuple (format, field, ...) of plain Python data: float,
// int, bool, str (enum names), tuples and numpy arrays. Restoring converts each field as its
// setter does (field_value), so a wrong type or shape gives the setter's one-line message.

/// The format leading every state; a type whose state changes bumps it, and an unknown
/// format is refused.
inline constexpr int kPickleFormat = 1;

/// A tuple or list of exactly n items; TypeError / ValueError naming the label otherwise.
inline py::sequence state_sequence(const py::handle& v, std::size_t n, const std::string& label) {
  if (!py::isinstance<py::tuple>(v) && !py::isinstance<py::list>(v))
    throw py::type_error(label + " = " + value_string(v) + ": expected a tuple of " +
                         std::to_string(n) + " items, got " + type_name(v));
  const auto s = py::reinterpret_borrow<py::sequence>(v);
  if (s.size() != n)
    throw py::value_error(label + ": expected " + std::to_string(n) + " items, got " +
                          std::to_string(s.size()));
  return s;
}

/// The items of a state: (format, names...) with format kPickleFormat, else a one-line
/// TypeError / ValueError starting "LABEL state: " and showing the layout.
inline py::sequence state_items(const py::handle& state, const std::string& label,
                                const std::vector<const char*>& names) {
  std::string layout = "(format";
  for (const char* n : names) layout += std::string(", ") + n;
  layout += ")";
  if (!py::isinstance<py::tuple>(state) && !py::isinstance<py::list>(state))
    throw py::type_error(label + " state: expected a tuple " + layout + ", got " +
                         type_name(state));
  const auto items = py::reinterpret_borrow<py::sequence>(state);
  if (items.size() != names.size() + 1)
    throw py::value_error(label + " state: " + std::to_string(items.size()) +
                          " items, expected " + std::to_string(names.size() + 1) + " " + layout);
  const long long format =
      to_integer(items[0], (label + " state: format").c_str(),
                 std::numeric_limits<long long>::min(), std::numeric_limits<long long>::max());
  if (format != kPickleFormat)
    throw py::value_error(label + " state: format " + std::to_string(format) +
                          " is not supported (this zmpc reads format " +
                          std::to_string(kPickleFormat) + ")");
  return items;
}

template <class T>
struct StdArray : std::false_type {};
template <class T, std::size_t N>
struct StdArray<std::array<T, N>> : std::true_type {};

/// A field's value as plain data: enums by name, fixed vectors and arrays as tuples.
template <class D>
py::object to_state(const D& v) {
  if constexpr (std::is_enum_v<D>) {
    return py::cast(v).attr("name");
  } else if constexpr (FixedVector<D>::value) {
    py::tuple t(FixedVector<D>::size);
    for (int i = 0; i < FixedVector<D>::size; ++i)
      t[static_cast<std::size_t>(i)] = py::float_(v(i));
    return t;
  } else if constexpr (std::is_same_v<D, FootstepShare>) {
    return py::make_tuple(v.index, v.share);
  } else if constexpr (StdArray<D>::value) {
    py::tuple t(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) t[i] = to_state(v[i]);
    return t;
  } else {
    return py::cast(v);
  }
}

/// The inverse of to_state, with field_value's conversions and messages.
template <class D>
D from_state(const py::handle& v, const std::string& label) {
  if constexpr (std::is_enum_v<D>) {
    const py::dict members = py::type::of<D>().attr("__members__");
    std::string names;
    for (const auto& item : members)
      names += (names.empty() ? "" : ", ") + std::string(py::str(item.first));
    if (!py::isinstance<py::str>(v))
      throw py::type_error(label + " = " + value_string(v) + ": expected a name (" + names +
                           "), got " + type_name(v));
    if (!members.contains(v))
      throw py::value_error(label + " = " + value_string(v) + ": expected one of " + names);
    return members[v].template cast<D>();
  } else if constexpr (std::is_same_v<D, FootstepShare>) {
    const py::sequence s = state_sequence(v, 2, label);
    return {field_value<int>(s[0], (label + ".index").c_str()),
            field_value<double>(s[1], (label + ".share").c_str())};
  } else if constexpr (StdArray<D>::value) {
    const py::sequence s = state_sequence(v, std::tuple_size_v<D>, label);
    D out;
    for (std::size_t i = 0; i < out.size(); ++i)
      out[i] = from_state<typename D::value_type>(s[i], label + "[" + std::to_string(i) + "]");
    return out;
  } else {
    return field_value<D>(v, label.c_str());
  }
}

/// A struct member in a pickle state, named as its Python property.
template <class C, class D>
struct StateField {
  const char* name;
  D C::*member;
};
template <class C, class D>
StateField<C, D> state_field(const char* name, D C::*member) {
  return {name, member};
}

/// The state of a struct of plain fields: (format, field...) in the order given.
template <class C, class... D>
struct FieldState {
  std::tuple<StateField<C, D>...> fields;

  py::tuple get(const C& v) const {
    return std::apply(
        [&v](const auto&... f) { return py::make_tuple(kPickleFormat, to_state(v.*f.member)...); },
        fields);
  }
  /// `label` names the value in messages ("Weights", "Problem.weights").
  C set(const py::handle& state, const std::string& label) const {
    const auto names =
        std::apply([](const auto&... f) { return std::vector<const char*>{f.name...}; }, fields);
    const py::sequence items = state_items(state, label, names);
    C v{};
    std::size_t i = 1;
    std::apply(
        [&](const auto&... f) {
          ((v.*f.member = from_state<std::decay_t<decltype(v.*f.member)>>(
                items[i++], label + "." + f.name)),
           ...);
        },
        fields);
    return v;
  }
};
template <class C, class... D>
FieldState<C, D...> field_state(StateField<C, D>... fields) {
  return {{fields...}};
}

template <class T, class = void>
struct HasValidate : std::false_type {};
template <class T>
struct HasValidate<T, std::void_t<decltype(std::declval<const T&>().validate())>>
    : std::true_type {};

/// An already bound class, to add methods to it.
template <class T>
py::class_<T> bound_class(const py::module_& m, const char* name) {
  return py::reinterpret_borrow<py::class_<T>>(m.attr(name));
}

/// pickle support from C++ functions get(const C&) -> py::tuple and set(handle) -> C.
/// __reduce__ makes every protocol go through cls.__new__ and __setstate__ (protocols 0 and
/// 1 would otherwise make pybind11 abort in copyreg._reduce_ex).
template <class C, class... Options, class Get, class Set>
void def_pickle(py::class_<C, Options...> c, Get get, Set set) {
  c.def(py::pickle([get](const C& v) -> py::object { return get(v); },
                   [set](const py::object& state) { return set(state); }));
  c.def("__reduce__", [](const py::object& self) {
    return py::make_tuple(py::module_::import("copyreg").attr("__newobj__"),
                          py::make_tuple(self.get_type()), self.attr("__getstate__")());
  });
}

/// pickle support of a struct of plain fields. A type with validate() (the settings) pickles
/// only valid values, checked before pickling and after unpickling: a solver would refuse
/// it anyway, and a worker process that fails to unpickle its task never answers.
template <class C, class... Options, class... D>
void def_pickle(py::class_<C, Options...> c, const char* label, FieldState<C, D...> state) {
  def_pickle(
      c,
      [state, label](const C& v) {
        if constexpr (HasValidate<C>::value) {
          try {
            v.validate();
          } catch (const std::invalid_argument& e) {
            throw py::value_error(std::string("cannot pickle ") + label + ": " + e.what());
          }
        }
        return state.get(v);
      },
      [state, label](const py::handle& h) {
        C v = state.set(h, label);
        if constexpr (HasValidate<C>::value) v.validate();
        return v;
      });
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
