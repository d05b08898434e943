// Python bindings of the model layer: Weights, InitialState, FootstepVariable,
// FootstepShare, PreviewSample, Problem, ProblemLimits, Solution, KktResiduals,
// compute_kkt_residuals and objective (include/zmpc/model/*; docs/python.md).

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "zmpc/model/kkt.hpp"
#include "zmpc/model/problem.hpp"
#include "zmpc/model/solution.hpp"

namespace zmpc::python {
namespace {

// The per-sample fields of a problem, as arrays: a scalar field (T, h, theta) is (N,), a
// vector field (zmp_ref, zmp_min, zmp_max) is (N, 2).
using ScalarField = double PreviewSample::*;
using VectorField = Vector2 PreviewSample::*;

/// The sample count an input implies: its first dimension when it has the sample axis
/// (1-D for a scalar field, 2-D for a vector field), else -1 (it is broadcast).
int implied_samples(const InArray& a, bool vector_field) {
  return a.ndim() == (vector_field ? 2 : 1) ? static_cast<int>(a.shape(0)) : -1;
}

void set_scalar(Problem& p, ScalarField f, const InArray& a, const char* name) {
  const int n = p.size();
  if (a.ndim() == 0) {
    for (PreviewSample& q : p.preview) q.*f = *a.data();
    return;
  }
  if (a.ndim() != 1 || a.shape(0) != n)
    shape_error(name, "(" + std::to_string(n) + ",) or a scalar", a);
  for (int k = 0; k < n; ++k) p.preview[static_cast<std::size_t>(k)].*f = a.data()[k];
}

void set_vector(Problem& p, VectorField f, const InArray& a, const char* name) {
  const int n = p.size();
  if (a.ndim() == 1 && a.shape(0) == 2) {
    for (PreviewSample& q : p.preview) q.*f = Vector2(a.data()[0], a.data()[1]);
    return;
  }
  if (a.ndim() != 2 || a.shape(0) != n || a.shape(1) != 2)
    shape_error(name, "(" + std::to_string(n) + ", 2) or (2,)", a);
  for (int k = 0; k < n; ++k)
    p.preview[static_cast<std::size_t>(k)].*f = Vector2(a.data()[2 * k], a.data()[2 * k + 1]);
}

py::array_t<double> get_scalar(const Problem& p, ScalarField f) {
  py::array_t<double> out(p.size());
  double* d = out.mutable_data();
  for (int k = 0; k < p.size(); ++k) d[k] = p.preview[static_cast<std::size_t>(k)].*f;
  return out;
}

py::array_t<double> get_vector(const Problem& p, VectorField f) {
  py::array_t<double> out({static_cast<py::ssize_t>(p.size()), py::ssize_t{2}});
  double* d = out.mutable_data();
  for (int k = 0; k < p.size(); ++k) {
    const Vector2& v = p.preview[static_cast<std::size_t>(k)].*f;
    d[2 * k] = v.x();
    d[2 * k + 1] = v.y();
  }
  return out;
}

// The per-sample footstep shares as two (N, 2) arrays: footstep_index (int, -1: none) and
// footstep_share (float), column j = share slot j (eq. 7.1).
py::array_t<int> get_footstep_index(const Problem& p) {
  py::array_t<int> out({static_cast<py::ssize_t>(p.size()), py::ssize_t{2}});
  int* d = out.mutable_data();
  for (int k = 0; k < p.size(); ++k)
    for (int j = 0; j < kMaxFootstepsPerSample; ++j)
      d[2 * k + j] = p.preview[static_cast<std::size_t>(k)].footsteps[j].index;
  return out;
}

py::array_t<double> get_footstep_share(const Problem& p) {
  py::array_t<double> out({static_cast<py::ssize_t>(p.size()), py::ssize_t{2}});
  double* d = out.mutable_data();
  for (int k = 0; k < p.size(); ++k)
    for (int j = 0; j < kMaxFootstepsPerSample; ++j)
      d[2 * k + j] = p.preview[static_cast<std::size_t>(k)].footsteps[j].share;
  return out;
}

/// An (N, 2) array (or (N,) for the first slot only); indices must be integers.
void set_footstep_field(Problem& p, const py::object& v, bool index) {
  const char* name = index ? "footstep_index" : "footstep_share";
  const InArray a = to_array(v, name);
  const int n = p.size();
  const bool one_slot = a.ndim() == 1 && a.shape(0) == n;
  if (!one_slot && (a.ndim() != 2 || a.shape(0) != n || a.shape(1) != 2))
    shape_error(name, "(" + std::to_string(n) + ", 2) or (" + std::to_string(n) + ",)", a);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < kMaxFootstepsPerSample; ++j) {
      FootstepShare& f = p.preview[static_cast<std::size_t>(k)].footsteps[j];
      const double x = one_slot ? (j == 0 ? a.data()[k] : (index ? -1.0 : 0.0))
                                : a.data()[2 * k + j];
      if (!index) {
        f.share = x;
        continue;
      }
      if (!(x == std::floor(x)) || x < -1.0 || x > 1e9) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "footstep_index[%d, %d] = %.17g: must be an integer "
                      ">= -1 (-1: none)", k, j, x);
        throw py::value_error(buf);
      }
      f.index = static_cast<int>(x);
    }
}

Problem make_problem(const py::object& T, const py::object& h, const py::object& theta,
                     const py::object& zmp_ref, const py::object& zmp_min,
                     const py::object& zmp_max, const Weights& weights,
                     const InitialState& initial,
                     const std::vector<FootstepVariable>& footsteps,
                     const py::object& footstep_index, const py::object& footstep_share) {
  struct Input {
    const char* name;
    InArray array;
    bool vector_field;
  };
  Input in[] = {{"T", to_array(T, "T"), false},
                {"h", to_array(h, "h"), false},
                {"theta", to_array(theta, "theta"), false},
                {"zmp_ref", to_array(zmp_ref, "zmp_ref"), true},
                {"zmp_min", to_array(zmp_min, "zmp_min"), true},
                {"zmp_max", to_array(zmp_max, "zmp_max"), true}};
  int n = -1;
  const char* n_from = nullptr;
  for (const Input& i : in) {
    const int m = implied_samples(i.array, i.vector_field);
    if (m < 0) continue;
    if (n >= 0 && m != n)
      throw py::value_error(std::string(i.name) + ": " + std::to_string(m) + " samples, but " +
                            n_from + " has " + std::to_string(n));
    n = m;
    n_from = i.name;
  }
  if (n < 0)
    throw py::value_error("cannot tell the number of samples N: give at least one of T, h, "
                          "theta as an (N,) array or one of zmp_ref, zmp_min, zmp_max as an "
                          "(N, 2) array");
  if (n > kMaxSamples)
    throw py::value_error(std::string(n_from) + ": " + std::to_string(n) +
                          " samples: more than max_samples = " + std::to_string(kMaxSamples));
  Problem p;
  p.weights = weights;
  p.initial = initial;
  p.preview.resize(static_cast<std::size_t>(n));
  set_scalar(p, &PreviewSample::T, in[0].array, "T");
  set_scalar(p, &PreviewSample::h, in[1].array, "h");
  set_scalar(p, &PreviewSample::theta, in[2].array, "theta");
  set_vector(p, &PreviewSample::zmp_ref, in[3].array, "zmp_ref");
  set_vector(p, &PreviewSample::zmp_min, in[4].array, "zmp_min");
  set_vector(p, &PreviewSample::zmp_max, in[5].array, "zmp_max");
  p.footsteps = footsteps;
  if (footstep_index.is_none() != footstep_share.is_none())
    throw py::value_error(std::string(footstep_index.is_none() ? "footstep_index"
                                                                : "footstep_share") +
                          ": required with " +
                          (footstep_index.is_none() ? "footstep_share" : "footstep_index"));
  if (!footstep_index.is_none()) {
    set_footstep_field(p, footstep_index, true);
    set_footstep_field(p, footstep_share, false);
  }
  return p;
}

/// The footstep variables each sample's shares name exist: the sums over them (support_shift,
/// eq. 7.1) would read past the variables otherwise. ValueError naming the entry.
void check_footstep_indices(const Problem& p) {
  const int m = p.footstep_count();
  for (int k = 0; k < p.size(); ++k)
    for (int j = 0; j < kMaxFootstepsPerSample; ++j) {
      const auto& shares = p.preview[static_cast<std::size_t>(k)].footsteps;
      const int i = shares[static_cast<std::size_t>(j)].index;
      if (i >= m)
        throw py::value_error("footstep_index[" + std::to_string(k) + ", " + std::to_string(j) +
                              "] = " + std::to_string(i) +
                              ": must be -1 (none) or index a footstep variable (the problem "
                              "has " + std::to_string(m) + ")");
    }
}

void check_sizes(const Problem& p, const Solution& s) {
  if (s.size() != p.size() || s.jerk.cols() != p.size() ||
      s.dynamics_multiplier.cols() != p.size() || s.bound_multiplier.cols() != p.size())
    throw py::value_error("solution: has " + std::to_string(s.size()) +
                          " samples, the problem has " + std::to_string(p.size()));
  if (s.footstep_shift.cols() != p.footstep_count() ||
      s.footstep_multiplier.cols() != p.footstep_count())
    throw py::value_error("solution: has " + std::to_string(s.footstep_shift.cols()) +
                          " footstep shifts, the problem has " +
                          std::to_string(p.footstep_count()) + " footstep variables");
  check_footstep_indices(p);
}

/// A 2 x m matrix of a Solution (column i: footstep i) as an (m, 2) array, and back.
void def_footsteps(py::class_<Solution>& c, const char* name,
                   FootstepColumns Solution::*field, const char* doc) {
  c.def_property(
      name, [field](const Solution& s) { return samples_to_numpy<2>(s.*field); },
      [field, name](Solution& s, const py::object& v) {
        numpy_to_samples<2>(v, s.footstep_count(), name, s.*field);
      },
      doc);
}

template <int D>
void def_samples(py::class_<Solution>& c, const char* name,
                 Eigen::Matrix<double, D, Eigen::Dynamic> Solution::*field, const char* doc) {
  c.def_property(
      name, [field](const Solution& s) { return samples_to_numpy<D>(s.*field); },
      [field, name](Solution& s, const py::object& v) {
        numpy_to_samples<D>(v, s.size(), name, s.*field);
      },
      doc);
}

// ---- pickle states (bindings.hpp) ---------------------------------------------------------

const auto weights_state = field_state(
    state_field("zmp", &Weights::zmp), state_field("velocity", &Weights::velocity),
    state_field("acceleration", &Weights::acceleration), state_field("jerk", &Weights::jerk));
const auto initial_state = field_state(
    state_field("h", &InitialState::h), state_field("zmp", &InitialState::zmp),
    state_field("velocity", &InitialState::velocity),
    state_field("acceleration", &InitialState::acceleration));
const auto footstep_variable_state = field_state(
    state_field("weight", &FootstepVariable::weight),
    state_field("theta", &FootstepVariable::theta),
    state_field("shift_min", &FootstepVariable::shift_min),
    state_field("shift_max", &FootstepVariable::shift_max));
const auto footstep_share_state = field_state(state_field("index", &FootstepShare::index),
                                              state_field("share", &FootstepShare::share));
const auto preview_sample_state = field_state(
    state_field("T", &PreviewSample::T), state_field("h", &PreviewSample::h),
    state_field("theta", &PreviewSample::theta), state_field("zmp_ref", &PreviewSample::zmp_ref),
    state_field("zmp_min", &PreviewSample::zmp_min),
    state_field("zmp_max", &PreviewSample::zmp_max),
    state_field("footsteps", &PreviewSample::footsteps));
const auto limits_state = field_state(
    state_field("max_samples", &ProblemLimits::max_samples),
    state_field("max_footsteps", &ProblemLimits::max_footsteps),
    state_field("min_T", &ProblemLimits::min_T), state_field("max_T", &ProblemLimits::max_T),
    state_field("min_h", &ProblemLimits::min_h), state_field("max_h", &ProblemLimits::max_h),
    state_field("min_relative_b1", &ProblemLimits::min_relative_b1),
    state_field("max_abs_coordinate", &ProblemLimits::max_abs_coordinate),
    state_field("max_weight", &ProblemLimits::max_weight));
const auto kkt_state = field_state(
    state_field("stationarity", &KktResiduals::stationarity),
    state_field("dynamics", &KktResiduals::dynamics),
    state_field("bound_violation", &KktResiduals::bound_violation),
    state_field("complementarity", &KktResiduals::complementarity),
    state_field("stationarity_relative", &KktResiduals::stationarity_relative),
    state_field("dynamics_relative", &KktResiduals::dynamics_relative),
    state_field("complementarity_relative", &KktResiduals::complementarity_relative));

/// A problem's state: (format, weights, initial, T, h, theta, zmp_ref, zmp_min, zmp_max,
/// footsteps, footstep_index, footstep_share), the arrays as the properties give them. Only
/// a valid problem (check_problem, default limits: what the solvers accept) pickles, and
/// only a valid one unpickles, through the constructor's checks.
py::tuple problem_state(const Problem& p) {
  const ProblemError e = check_problem(p);
  if (!e.ok)
    throw py::value_error(std::string("cannot pickle Problem: ") + e.message +
                          " (only a valid problem pickles; see Problem.check())");
  py::list footsteps;
  for (const FootstepVariable& f : p.footsteps) footsteps.append(footstep_variable_state.get(f));
  return py::make_tuple(
      kPickleFormat, weights_state.get(p.weights), initial_state.get(p.initial),
      get_scalar(p, &PreviewSample::T), get_scalar(p, &PreviewSample::h),
      get_scalar(p, &PreviewSample::theta), get_vector(p, &PreviewSample::zmp_ref),
      get_vector(p, &PreviewSample::zmp_min), get_vector(p, &PreviewSample::zmp_max), footsteps,
      get_footstep_index(p), get_footstep_share(p));
}

Problem problem_from_state(const py::handle& state) {
  const py::sequence t =
      state_items(state, "Problem",
                  {"weights", "initial", "T", "h", "theta", "zmp_ref", "zmp_min", "zmp_max",
                   "footsteps", "footstep_index", "footstep_share"});
  const Weights weights = weights_state.set(t[1], "Problem.weights");
  const InitialState initial = initial_state.set(t[2], "Problem.initial");
  const py::object list = t[9];
  if (!py::isinstance<py::list>(list) && !py::isinstance<py::tuple>(list))
    throw py::type_error("Problem.footsteps = " + value_string(list) +
                         ": expected a list of FootstepVariable states, got " + type_name(list));
  if (py::len(list) > static_cast<std::size_t>(kMaxFootstepVariables))
    throw py::value_error("Problem.footsteps: " + std::to_string(py::len(list)) +
                          " variables: more than " + std::to_string(kMaxFootstepVariables));
  std::vector<FootstepVariable> footsteps;
  std::size_t i = 0;
  for (const py::handle& f : list)
    footsteps.push_back(
        footstep_variable_state.set(f, "Problem.footsteps[" + std::to_string(i++) + "]"));
  Problem p;
  try {
    p = make_problem(t[3], t[4], t[5], t[6], t[7], t[8], weights, initial, footsteps, t[10],
                     t[11]);
  } catch (const py::type_error& e) {
    throw py::type_error(std::string("Problem state: ") + e.what());
  } catch (const py::value_error& e) {
    throw py::value_error(std::string("Problem state: ") + e.what());
  }
  const ProblemError e = check_problem(p);
  if (!e.ok) throw py::value_error(std::string("Problem state: ") + e.message);
  return p;
}

/// A solution's state: (format, jerk, state, dynamics_multiplier, bound_multiplier,
/// footstep_shift, footstep_multiplier), the arrays of the properties; N and m come from
/// jerk and footstep_shift, with Solution(n, footsteps)'s limits.
py::tuple solution_state(const Solution& s) {
  return py::make_tuple(kPickleFormat, samples_to_numpy<2>(s.jerk), samples_to_numpy<6>(s.state),
                        samples_to_numpy<6>(s.dynamics_multiplier),
                        samples_to_numpy<2>(s.bound_multiplier),
                        samples_to_numpy<2>(s.footstep_shift),
                        samples_to_numpy<2>(s.footstep_multiplier));
}

Solution solution_from_state(const py::handle& state) {
  const py::sequence t =
      state_items(state, "Solution",
                  {"jerk", "state", "dynamics_multiplier", "bound_multiplier", "footstep_shift",
                   "footstep_multiplier"});
  Eigen::Matrix<double, 2, Eigen::Dynamic> jerk, shift;
  numpy_to_samples<2>(t[1], -1, "Solution.jerk", jerk);
  numpy_to_samples<2>(t[5], -1, "Solution.footstep_shift", shift);
  if (jerk.cols() > kMaxSamples)
    throw py::value_error("Solution.jerk: " + std::to_string(jerk.cols()) +
                          " samples: more than max_samples = " + std::to_string(kMaxSamples));
  if (shift.cols() > kMaxFootstepVariables)
    throw py::value_error("Solution.footstep_shift: " + std::to_string(shift.cols()) +
                          " footstep variables: more than " +
                          std::to_string(kMaxFootstepVariables));
  const int n = static_cast<int>(jerk.cols()), m = static_cast<int>(shift.cols());
  Solution s;
  s.resize(n, m);
  s.jerk = jerk;
  s.footstep_shift = shift;
  numpy_to_samples<6>(t[2], n, "Solution.state", s.state);
  numpy_to_samples<6>(t[3], n, "Solution.dynamics_multiplier", s.dynamics_multiplier);
  numpy_to_samples<2>(t[4], n, "Solution.bound_multiplier", s.bound_multiplier);
  numpy_to_samples<2>(t[6], m, "Solution.footstep_multiplier", s.footstep_multiplier);
  return s;
}

/// Columns (rows of the state) r and r + 3 of the state as an (N, 2) array.
py::array_t<double> state_pair(const Solution& s, int r) {
  py::array_t<double> out({static_cast<py::ssize_t>(s.size()), py::ssize_t{2}});
  double* d = out.mutable_data();
  for (int k = 0; k < s.size(); ++k) {
    d[2 * k] = s.state(r, k);
    d[2 * k + 1] = s.state(r + 3, k);
  }
  return out;
}

}  // namespace

py::tuple kkt_residuals_state(const KktResiduals& r) { return kkt_state.get(r); }
KktResiduals kkt_residuals_from_state(const py::handle& state, const std::string& label) {
  return kkt_state.set(state, label);
}

void bind_model(py::module_& m) {
  m.attr("GRAVITY") = kGravity;

  py::class_<Weights> weights_class(
      m, "Weights",
      "The weights of the objective, eq. (2.1): zmp, velocity, acceleration, jerk.\n\n"
      "Weights(zmp=2000, velocity=150, acceleration=0.02, jerk=1).");
  def_copy(weights_class);
  weights_class
      .def(py::init([](const py::kwargs& kw) {
        auto w = py::cast(Weights{});
        set_from_kwargs(w, kw);
        return w.cast<Weights>();
      }))
      .def_property("zmp", field_get(&Weights::zmp), field_set(&Weights::zmp, "Weights.zmp"),
                    "w_zmp > 0, on |z - zref|^2")
      .def_property("velocity", field_get(&Weights::velocity),
                    field_set(&Weights::velocity, "Weights.velocity"),
                    "w_velocity > 0, on |cdot|^2")
      .def_property("acceleration", field_get(&Weights::acceleration),
                    field_set(&Weights::acceleration, "Weights.acceleration"),
                    "w_acceleration >= 0, on |cddot|^2 (0: the solvers regularise)")
      .def_property("jerk", field_get(&Weights::jerk), field_set(&Weights::jerk, "Weights.jerk"),
                    "w_jerk > 0, on |u|^2")
      .def("__repr__", [](py::handle self) {
        return repr_fields(self, {"zmp", "velocity", "acceleration", "jerk"});
      });

  py::class_<InitialState> initial_class(
      m, "InitialState",
      "The state at sample 0 in ZMP form and the height h = c^z / g [s^2] it is measured at."
      "\n\nInitialState(h=0, zmp=(0, 0), velocity=(0, 0), acceleration=(0, 0)); vectors are "
      "(2,) arrays (x, y).");
  def_copy(initial_class);
  initial_class
      .def(py::init([](const py::kwargs& kw) {
        auto s = py::cast(InitialState{});
        set_from_kwargs(s, kw);
        return s.cast<InitialState>();
      }))
      .def_static("from_com", &InitialState::from_com, py::arg("h"), py::arg("com"),
                  py::arg("velocity"), py::arg("acceleration"),
                  "From the CoM position instead of the ZMP: z = c - h * cddot (eq. 1.1).")
      .def_property("h", field_get(&InitialState::h), field_set(&InitialState::h, "InitialState.h"),
                    "h_0 = c^z_0 / g [s^2]")
      .def_property("zmp", field_get(&InitialState::zmp),
                    field_set(&InitialState::zmp, "InitialState.zmp"), "z_0, (2,) [m]")
      .def_property("velocity", field_get(&InitialState::velocity),
                    field_set(&InitialState::velocity, "InitialState.velocity"),
                    "cdot_0, (2,) [m/s]")
      .def_property("acceleration", field_get(&InitialState::acceleration),
                    field_set(&InitialState::acceleration, "InitialState.acceleration"),
                    "cddot_0, (2,) [m/s^2]")
      .def("com", &InitialState::com, "c_0 = z_0 + h_0 cddot_0, (2,)")
      .def("stacked", &InitialState::stacked, "The 6-vector (z_x, cd_x, cdd_x, z_y, cd_y, cdd_y).")
      .def("__repr__", [](py::handle self) {
        return repr_fields(self, {"h", "zmp", "velocity", "acceleration"});
      });

  py::class_<FootstepVariable>(
      m, "FootstepVariable",
      "One footstep whose position the QP may adapt (paper Sec. IV-C; docs/formulation.md "
      "Sec. 7): its shift s (own frame, angle theta) moves the rectangles and references of "
      "the samples that name it by their share of R(theta) s; the objective gains "
      "(weight/2)|s|^2, and shift_min <= s <= shift_max (each range contains 0)."
      "\n\nFootstepVariable(weight=1000, theta=0, shift_min=(-0.1, -0.1), "
      "shift_max=(0.1, 0.1)).")
      .def(py::init([](const py::kwargs& kw) {
        auto f = py::cast(FootstepVariable{});
        set_from_kwargs(f, kw);
        return f.cast<FootstepVariable>();
      }))
      .def_property("weight", field_get(&FootstepVariable::weight),
                    field_set(&FootstepVariable::weight, "FootstepVariable.weight"), "mu > 0")
      .def_property("theta", field_get(&FootstepVariable::theta),
                    field_set(&FootstepVariable::theta, "FootstepVariable.theta"),
                    "the footstep's angle [rad]")
      .def_property("shift_min", field_get(&FootstepVariable::shift_min),
                    field_set(&FootstepVariable::shift_min, "FootstepVariable.shift_min"),
                    "(2,) lower bounds on s, own frame (-inf: unbounded) [m]")
      .def_property("shift_max", field_get(&FootstepVariable::shift_max),
                    field_set(&FootstepVariable::shift_max, "FootstepVariable.shift_max"),
                    "(2,) upper bounds on s, own frame (+inf: unbounded) [m]")
      .def("world_shift", &FootstepVariable::world_shift, py::arg("shift"),
           "R(theta) s, the world-frame displacement of the footstep, (2,)")
      .def("__repr__", [](py::handle self) {
        return repr_fields(self, {"weight", "theta", "shift_min", "shift_max"});
      });

  py::class_<FootstepShare>(m, "FootstepShare",
                            "A footstep variable that moves a sample: index into "
                            "Problem.footsteps (-1: none) and its share in (0, 1].")
      .def(py::init([](int index, double share) {
             return FootstepShare{index, share};
           }),
           py::arg("index") = -1, py::arg("share") = 0.0)
      .def_property("index", field_get(&FootstepShare::index),
                    field_set(&FootstepShare::index, "FootstepShare.index"))
      .def_property("share", field_get(&FootstepShare::share),
                    field_set(&FootstepShare::share, "FootstepShare.share"))
      .def("__eq__",
           [](const FootstepShare& a, const FootstepShare& b) {
             return a.index == b.index && a.share == b.share;
           })
      .def("__repr__", [](py::handle self) {
        return repr_fields(self, {"index", "share"});
      });

  py::class_<PreviewSample>(
      m, "PreviewSample",
      "Sample k of a preview window: T (length of the interval ending here), h, theta, "
      "zmp_ref, and the bounds zmp_min <= R(theta)^T z <= zmp_max ((2,) each; -inf/+inf: "
      "unbounded); footsteps: the 2 FootstepShare slots (index -1: unused).")
      .def(py::init([](const py::kwargs& kw) {
        auto s = py::cast(PreviewSample{});
        set_from_kwargs(s, kw);
        return s.cast<PreviewSample>();
      }))
      .def_property("T", field_get(&PreviewSample::T),
                    field_set(&PreviewSample::T, "PreviewSample.T"))
      .def_property("h", field_get(&PreviewSample::h),
                    field_set(&PreviewSample::h, "PreviewSample.h"))
      .def_property("theta", field_get(&PreviewSample::theta),
                    field_set(&PreviewSample::theta, "PreviewSample.theta"))
      .def_property("zmp_ref", field_get(&PreviewSample::zmp_ref),
                    field_set(&PreviewSample::zmp_ref, "PreviewSample.zmp_ref"))
      .def_property("zmp_min", field_get(&PreviewSample::zmp_min),
                    field_set(&PreviewSample::zmp_min, "PreviewSample.zmp_min"))
      .def_property("zmp_max", field_get(&PreviewSample::zmp_max),
                    field_set(&PreviewSample::zmp_max, "PreviewSample.zmp_max"))
      .def_property("footsteps", field_get(&PreviewSample::footsteps),
                    field_set(&PreviewSample::footsteps, "PreviewSample.footsteps"),
                    "The 2 FootstepShare slots (a copy; assign a list of 2 to replace them).")
      .def("__repr__", [](py::handle self) {
        return repr_fields(self,
                           {"T", "h", "theta", "zmp_ref", "zmp_min", "zmp_max", "footsteps"});
      });

  py::class_<ProblemLimits>(m, "ProblemLimits",
                            "The limits that validate() enforces besides finiteness and signs.")
      .def(py::init([](const py::kwargs& kw) {
        auto s = py::cast(ProblemLimits{});
        set_from_kwargs(s, kw);
        return s.cast<ProblemLimits>();
      }))
      .def_property("max_samples", field_get(&ProblemLimits::max_samples),
                    field_set(&ProblemLimits::max_samples, "ProblemLimits.max_samples"))
      .def_property("max_footsteps", field_get(&ProblemLimits::max_footsteps),
                    field_set(&ProblemLimits::max_footsteps, "ProblemLimits.max_footsteps"))
      .def_property("min_T", field_get(&ProblemLimits::min_T),
                    field_set(&ProblemLimits::min_T, "ProblemLimits.min_T"))
      .def_property("max_T", field_get(&ProblemLimits::max_T),
                    field_set(&ProblemLimits::max_T, "ProblemLimits.max_T"))
      .def_property("min_h", field_get(&ProblemLimits::min_h),
                    field_set(&ProblemLimits::min_h, "ProblemLimits.min_h"))
      .def_property("max_h", field_get(&ProblemLimits::max_h),
                    field_set(&ProblemLimits::max_h, "ProblemLimits.max_h"))
      .def_property("min_relative_b1", field_get(&ProblemLimits::min_relative_b1),
                    field_set(&ProblemLimits::min_relative_b1, "ProblemLimits.min_relative_b1"))
      .def_property(
          "max_abs_coordinate", field_get(&ProblemLimits::max_abs_coordinate),
          field_set(&ProblemLimits::max_abs_coordinate, "ProblemLimits.max_abs_coordinate"))
      .def_property("max_weight", field_get(&ProblemLimits::max_weight),
                    field_set(&ProblemLimits::max_weight, "ProblemLimits.max_weight"));

  py::class_<Problem>(m, "Problem", R"doc(
One preview window of the walking QP (docs/formulation.md, Sec. 2).

Problem(T, h, theta, zmp_ref, zmp_min, zmp_max, weights=Weights(), initial=InitialState(),
        footsteps=[], footstep_index=None, footstep_share=None)

Samples k = 1..N are rows k-1 of the arrays:
  T        (N,)   length of the interval from sample k-1 to k [s]
  h        (N,)   c^z / g at sample k [s^2]
  theta    (N,)   angle of the support rectangle [rad]
  zmp_ref  (N, 2) reference ZMP, world frame [m]
  zmp_min  (N, 2) lower bounds on R(theta)^T z (-inf: unbounded)
  zmp_max  (N, 2) upper bounds on R(theta)^T z (+inf: unbounded)
A scalar T, h or theta, or a (2,) zmp_* array, is used for every sample; N comes from the
other arguments. Optional footstep variables (paper Sec. IV-C, docs/formulation.md Sec. 7):
  footsteps       list of FootstepVariable (m of them)
  footstep_index  (N, 2) int: the variables that move sample k's support (-1: none)
  footstep_share  (N, 2) their shares in (0, 1] (0 where the index is -1)
((N,) arrays set the first slot only.) Construction checks shapes only; validate() checks
the values (the solvers report a bad problem as status invalid_problem).)doc")
      .def(py::init<>(), "An empty problem (N = 0).")
      .def(py::init(&make_problem), py::arg("T"), py::arg("h"), py::arg("theta"),
           py::arg("zmp_ref"), py::arg("zmp_min"), py::arg("zmp_max"),
           py::arg("weights") = Weights{}, py::arg("initial") = InitialState{},
           py::arg("footsteps") = std::vector<FootstepVariable>{},
           py::arg("footstep_index") = py::none(), py::arg("footstep_share") = py::none())
      .def_property("weights", field_get(&Problem::weights),
                    field_set(&Problem::weights, "Problem.weights"))
      .def_property("initial", field_get(&Problem::initial),
                    field_set(&Problem::initial, "Problem.initial"),
                    "The state at sample 0 (InitialState).")
      .def_property_readonly("samples", &Problem::size, "N")
      .def("__len__", &Problem::size)
      .def_property(
          "T", [](const Problem& p) { return get_scalar(p, &PreviewSample::T); },
          [](Problem& p, const py::object& v) {
            set_scalar(p, &PreviewSample::T, to_array(v, "T"), "T");
          },
          "(N,) sample lengths [s]")
      .def_property(
          "h", [](const Problem& p) { return get_scalar(p, &PreviewSample::h); },
          [](Problem& p, const py::object& v) {
            set_scalar(p, &PreviewSample::h, to_array(v, "h"), "h");
          },
          "(N,) c^z / g at each sample [s^2]")
      .def_property(
          "theta", [](const Problem& p) { return get_scalar(p, &PreviewSample::theta); },
          [](Problem& p, const py::object& v) {
            set_scalar(p, &PreviewSample::theta, to_array(v, "theta"), "theta");
          },
          "(N,) support rectangle angles [rad]")
      .def_property(
          "zmp_ref", [](const Problem& p) { return get_vector(p, &PreviewSample::zmp_ref); },
          [](Problem& p, const py::object& v) {
            set_vector(p, &PreviewSample::zmp_ref, to_array(v, "zmp_ref"), "zmp_ref");
          },
          "(N, 2) reference ZMP [m]")
      .def_property(
          "zmp_min", [](const Problem& p) { return get_vector(p, &PreviewSample::zmp_min); },
          [](Problem& p, const py::object& v) {
            set_vector(p, &PreviewSample::zmp_min, to_array(v, "zmp_min"), "zmp_min");
          },
          "(N, 2) lower bounds on R(theta)^T z [m]")
      .def_property(
          "zmp_max", [](const Problem& p) { return get_vector(p, &PreviewSample::zmp_max); },
          [](Problem& p, const py::object& v) {
            set_vector(p, &PreviewSample::zmp_max, to_array(v, "zmp_max"), "zmp_max");
          },
          "(N, 2) upper bounds on R(theta)^T z [m]")
      .def_property("footsteps", field_get(&Problem::footsteps),
                    field_set(&Problem::footsteps, "Problem.footsteps"),
                    "The footstep variables, a list of FootstepVariable (a copy; assign a "
                    "list to replace them).")
      .def_property_readonly("footstep_count", &Problem::footstep_count, "m")
      .def_property(
          "footstep_index", &get_footstep_index,
          [](Problem& p, const py::object& v) { set_footstep_field(p, v, true); },
          "(N, 2) int: the footstep variables moving each sample (-1: none)")
      .def_property(
          "footstep_share", &get_footstep_share,
          [](Problem& p, const py::object& v) { set_footstep_field(p, v, false); },
          "(N, 2) the shares of those variables, in (0, 1]")
      .def(
          "support_shift",
          [](const Problem& p, const py::object& shifts) {
            Eigen::Matrix<double, 2, Eigen::Dynamic> s;
            numpy_to_samples<2>(shifts, p.footstep_count(), "shifts", s);
            check_footstep_indices(p);
            py::array_t<double> out({static_cast<py::ssize_t>(p.size()), py::ssize_t{2}});
            double* d = out.mutable_data();
            for (int k = 1; k <= p.size(); ++k) {
              const Vector2 v = p.support_shift(k, s);
              d[2 * (k - 1)] = v.x();
              d[2 * (k - 1) + 1] = v.y();
            }
            return out;
          },
          py::arg("shifts"),
          "(N, 2): how far each sample's rectangle and reference move, sum_i a_ki R(theta_i) "
          "s_i, for shifts s (an (m, 2) array, row i: s_i, e.g. Solution.footstep_shift)")
      .def_property("preview", field_get(&Problem::preview),
                    field_set(&Problem::preview, "Problem.preview"),
                    "The samples as a list of PreviewSample (a copy; assign a list to "
                    "replace them, which may change N).")
      .def(
          "check",
          [](const Problem& p, const ProblemLimits& limits) -> py::object {
            const ProblemError e = check_problem(p, limits);
            if (e.ok) return py::none();
            return py::str(e.message);
          },
          py::arg("limits") = ProblemLimits{},
          "None if the problem is valid, else the one-line message validate() raises.")
      .def(
          "validate", [](const Problem& p, const ProblemLimits& limits) { validate(p, limits); },
          py::arg("limits") = ProblemLimits{},
          "Raises ValueError with a one-line message naming the field, the sample index and "
          "the value, e.g. 'preview[12].T = -0.01: must lie in [min_T, max_T] seconds'.")
      .def("__copy__", [](const Problem& p) { return Problem(p); })
      .def("__deepcopy__", [](const Problem& p, const py::dict&) { return Problem(p); })
      .def("copy", [](const Problem& p) { return Problem(p); })
      .def("__repr__", [](const Problem& p) {
        return "<zmpc.Problem with " + std::to_string(p.size()) + " samples" +
               (p.footstep_count() > 0
                    ? ", " + std::to_string(p.footstep_count()) + " footstep variables>"
                    : std::string(">"));
      });

  py::class_<Solution> solution(m, "Solution", R"doc(
A primal-dual solution of the walking QP, in the world frame.

Solution(n=0, footsteps=0): n samples, all zero. Row k-1 of each array belongs to sample k:
  jerk                (N, 2) u_{k-1}, applied from sample k-1 to k (row 0: u_0)
  state               (N, 6) x_k = (z_x, cd_x, cdd_x, z_y, cd_y, cdd_y)
  zmp, velocity, acceleration  (N, 2) the parts of state (read-only)
  dynamics_multiplier (N, 6) lambda_k of the dynamics, eq. (2.4)
  bound_multiplier    (N, 2) mu_k: > 0 lower bound active, < 0 upper, 0 neither
With footstep variables, row i belongs to footstep i:
  footstep_shift      (m, 2) s_i, in the footstep's own frame (eq. 7.1)
  footstep_multiplier (m, 2) nu_i of its shift bounds (signs as bound_multiplier)
com(problem) gives the (N, 2) CoM c = z + h cddot. Arrays are copies; assigning one
(same N) writes it back.)doc");
  solution
      .def(py::init([](const py::object& n, const py::object& footsteps) {
             Solution s;
             s.resize(
                 static_cast<int>(to_integer(n, "n", 0, kMaxSamples)),
                 static_cast<int>(to_integer(footsteps, "footsteps", 0, kMaxFootstepVariables)));
             return s;
           }),
           py::arg("n").none(true) = 0, py::arg("footsteps").none(true) = 0)
      .def_property_readonly("samples", &Solution::size, "N")
      .def_property_readonly("footstep_count", &Solution::footstep_count, "m")
      .def("__len__", &Solution::size)
      .def_property_readonly(
          "zmp", [](const Solution& s) { return state_pair(s, 0); }, "(N, 2) ZMP [m]")
      .def_property_readonly(
          "velocity", [](const Solution& s) { return state_pair(s, 1); },
          "(N, 2) CoM velocity [m/s]")
      .def_property_readonly(
          "acceleration", [](const Solution& s) { return state_pair(s, 2); },
          "(N, 2) CoM acceleration [m/s^2]")
      .def(
          "com",
          [](const Solution& s, const Problem& p) {
            if (s.size() != p.size())
              throw py::value_error("problem: has " + std::to_string(p.size()) +
                                    " samples, the solution has " + std::to_string(s.size()));
            py::array_t<double> out({static_cast<py::ssize_t>(s.size()), py::ssize_t{2}});
            double* d = out.mutable_data();
            for (int k = 1; k <= s.size(); ++k) {
              const Vector2 c = s.com(p, k);
              d[2 * (k - 1)] = c.x();
              d[2 * (k - 1) + 1] = c.y();
            }
            return out;
          },
          py::arg("problem"), "(N, 2) CoM c_k = z_k + h_k cddot_k (eq. 1.2) [m]")
      .def("copy", [](const Solution& s) { return Solution(s); })
      .def("__copy__", [](const Solution& s) { return Solution(s); })
      .def("__deepcopy__", [](const Solution& s, const py::dict&) { return Solution(s); })
      .def("__repr__", [](const Solution& s) {
        return "<zmpc.Solution with " + std::to_string(s.size()) + " samples>";
      });
  {
    py::class_<Solution>& c = solution;
    def_samples<2>(c, "jerk", &Solution::jerk, "(N, 2) jerk u_{k-1} [m/s^3]");
    def_samples<6>(c, "state", &Solution::state,
                   "(N, 6) state x_k = (z_x, cd_x, cdd_x, z_y, cd_y, cdd_y)");
    def_samples<6>(c, "dynamics_multiplier", &Solution::dynamics_multiplier,
                   "(N, 6) multipliers lambda_k of the dynamics, eq. (2.4)");
    def_samples<2>(c, "bound_multiplier", &Solution::bound_multiplier,
                   "(N, 2) multipliers mu_k of the ZMP bounds (> 0 lower, < 0 upper)");
    def_footsteps(c, "footstep_shift", &Solution::footstep_shift,
                  "(m, 2) shifts s_i of the footstep variables, own frame [m]");
    def_footsteps(c, "footstep_multiplier", &Solution::footstep_multiplier,
                  "(m, 2) multipliers nu_i of the shift bounds (> 0 lower, < 0 upper)");
  }

  py::class_<KktResiduals>(m, "KktResiduals",
                           "KKT residuals recomputed from the problem data (infinity norms; "
                           "docs/formulation.md, Sec. 2.4).")
      .def(py::init<>())
      .def_readonly("stationarity", &KktResiduals::stationarity)
      .def_readonly("dynamics", &KktResiduals::dynamics)
      .def_readonly("bound_violation", &KktResiduals::bound_violation, "[m]")
      .def_readonly("complementarity", &KktResiduals::complementarity)
      .def_readonly("stationarity_relative", &KktResiduals::stationarity_relative)
      .def_readonly("dynamics_relative", &KktResiduals::dynamics_relative)
      .def_readonly("complementarity_relative", &KktResiduals::complementarity_relative)
      .def("max_relative", &KktResiduals::max_relative,
           "The largest relative residual and the bound violation.")
      .def("as_dict",
           [](const KktResiduals& r) {
             py::dict d;
             d["stationarity"] = r.stationarity;
             d["dynamics"] = r.dynamics;
             d["bound_violation"] = r.bound_violation;
             d["complementarity"] = r.complementarity;
             d["stationarity_relative"] = r.stationarity_relative;
             d["dynamics_relative"] = r.dynamics_relative;
             d["complementarity_relative"] = r.complementarity_relative;
             d["max_relative"] = r.max_relative();
             return d;
           })
      .def("__repr__", [](py::handle self) {
        return repr_fields(self, {"stationarity_relative", "dynamics_relative",
                                  "bound_violation", "complementarity_relative"});
      });

  m.def(
      "compute_kkt_residuals",
      [](const Problem& p, const Solution& s, const std::optional<Weights>& weights) {
        check_sizes(p, s);
        return weights ? compute_kkt_residuals(p, s, *weights) : compute_kkt_residuals(p, s);
      },
      py::arg("problem"), py::arg("solution"), py::arg("weights") = py::none(),
      "The KKT residuals of any solution of any problem, from the problem data alone "
      "(with other weights than problem.weights if given). ValueError if the sizes differ or a "
      "footstep index names no variable.");
  m.def(
      "objective",
      [](const Problem& p, const Solution& s) {
        check_sizes(p, s);
        return objective(p, s);
      },
      py::arg("problem"), py::arg("solution"),
      "The objective f of eq. (2.1), constant term included.");

  // pickle: plain-data states (bindings.hpp), restored with the setters' and checks' messages.
  def_pickle(bound_class<Weights>(m, "Weights"), "Weights", weights_state);
  def_pickle(bound_class<InitialState>(m, "InitialState"), "InitialState", initial_state);
  def_pickle(bound_class<FootstepVariable>(m, "FootstepVariable"), "FootstepVariable",
             footstep_variable_state);
  def_pickle(bound_class<FootstepShare>(m, "FootstepShare"), "FootstepShare",
             footstep_share_state);
  def_pickle(bound_class<PreviewSample>(m, "PreviewSample"), "PreviewSample",
             preview_sample_state);
  def_pickle(bound_class<ProblemLimits>(m, "ProblemLimits"), "ProblemLimits", limits_state);
  def_pickle(bound_class<KktResiduals>(m, "KktResiduals"), "KktResiduals", kkt_state);
  def_pickle(bound_class<Problem>(m, "Problem"), &problem_state, &problem_from_state);
  def_pickle(bound_class<Solution>(m, "Solution"), &solution_state, &solution_from_state);
}

}  // namespace zmpc::python
