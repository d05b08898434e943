// Python bindings of the solvers layer: SolveStatus, BoundState, ActiveSet, SolveInfo, the
// active-set solver and the dense baseline with their settings
// (include/zmpc/solvers/{common,active_set,dense}.hpp; docs/python.md).

#include <cmath>
#include <cstring>
#include <string>

#include "solvers.hpp"
#include "zmpc/solvers/active_set.hpp"
#include "zmpc/solvers/dense.hpp"

namespace zmpc::python {

ActiveSet to_active_set(const py::handle& h, const char* field) {
  if (py::isinstance<ActiveSet>(h)) return h.cast<ActiveSet>();
  const InArray a = to_array(h, field);
  if (a.ndim() != 2 || a.shape(1) != 2) shape_error(field, "(N, 2)", a);
  ActiveSet s;
  s.reset(static_cast<int>(a.shape(0)));
  for (std::size_t i = 0; i < s.state.size(); ++i) {
    const double v = a.data()[i];
    if (v != 0.0 && v != 1.0 && v != 2.0) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s[%zu, %zu] = %.17g: must be 0 (free), 1 (lower) or 2 "
                    "(upper)", field, i / 2, i % 2, v);
      throw py::value_error(buf);
    }
    s.state[i] = static_cast<BoundState>(static_cast<int>(v));
  }
  return s;
}

namespace {

py::array_t<std::int8_t> active_set_array(const ActiveSet& s) {
  py::array_t<std::int8_t> out({static_cast<py::ssize_t>(s.samples()), py::ssize_t{2}});
  static_assert(sizeof(BoundState) == 1, "BoundState is one byte");
  if (!s.state.empty()) std::memcpy(out.mutable_data(), s.state.data(), s.state.size());
  return out;
}

/// The footstep states as an (m, 2) int8 array (row i: footstep i, column: its axis).
py::array_t<std::int8_t> footstep_state_array(const ActiveSet& s) {
  py::array_t<std::int8_t> out({static_cast<py::ssize_t>(s.footsteps()), py::ssize_t{2}});
  const std::size_t n = 2 * static_cast<std::size_t>(s.footsteps());
  if (n > 0) std::memcpy(out.mutable_data(), s.footstep_state.data(), n);
  return out;
}

void set_footstep_states(ActiveSet& s, const py::object& v) {
  const ActiveSet parsed = to_active_set(v, "footstep_states");  // the same (m, 2) checks
  s.footstep_state = parsed.state;
}

// ---- pickle states (bindings.hpp) ---------------------------------------------------------

/// (format, states, footstep_states): the two int8 arrays, restored through their setters.
py::tuple active_set_state(const ActiveSet& s) {
  return py::make_tuple(kPickleFormat, active_set_array(s), footstep_state_array(s));
}

ActiveSet active_set_from_state(const py::handle& state) {
  const py::sequence t = state_items(state, "ActiveSet", {"states", "footstep_states"});
  ActiveSet s = to_active_set(t[1], "ActiveSet.states");
  s.footstep_state = to_active_set(t[2], "ActiveSet.footstep_states").state;
  return s;
}

/// (format, status, iterations, added, removed, active_set_size, objective, solve_time_us,
/// kkt, message); status by name, kkt the KktResiduals state.
py::tuple info_state(const Info& i) {
  const SolveInfo& s = i.info;
  return py::make_tuple(kPickleFormat, to_state(s.status), s.iterations, s.added, s.removed,
                        s.active_set_size, s.objective, s.solve_time_us,
                        kkt_residuals_state(s.kkt), i.message);
}

Info info_from_state(const py::handle& state) {
  const py::sequence t =
      state_items(state, "SolveInfo",
                  {"status", "iterations", "added", "removed", "active_set_size", "objective",
                   "solve_time_us", "kkt", "message"});
  Info i;
  SolveInfo& s = i.info;
  s.status = from_state<SolveStatus>(t[1], "SolveInfo.status");
  s.iterations = from_state<int>(t[2], "SolveInfo.iterations");
  s.added = from_state<int>(t[3], "SolveInfo.added");
  s.removed = from_state<int>(t[4], "SolveInfo.removed");
  s.active_set_size = from_state<int>(t[5], "SolveInfo.active_set_size");
  s.objective = from_state<double>(t[6], "SolveInfo.objective");
  s.solve_time_us = from_state<double>(t[7], "SolveInfo.solve_time_us");
  s.kkt = kkt_residuals_from_state(t[8], "SolveInfo.kkt");
  if (!py::isinstance<py::str>(t[9]))
    throw py::type_error("SolveInfo.message = " + value_string(t[9]) + ": expected a str, got " +
                         type_name(t[9]));
  i.message = t[9].cast<std::string>();
  return i;
}

using AsSettings = ActiveSetSettings;
const auto as_settings_state = field_state(
    state_field("mode", &AsSettings::mode),
    state_field("max_iterations", &AsSettings::max_iterations),
    state_field("multiplier_tolerance", &AsSettings::multiplier_tolerance),
    state_field("step_tolerance", &AsSettings::step_tolerance),
    state_field("refinement_steps", &AsSettings::refinement_steps),
    state_field("refinement_tolerance", &AsSettings::refinement_tolerance),
    state_field("accuracy_tolerance", &AsSettings::accuracy_tolerance),
    state_field("guess_violation_peaks", &AsSettings::guess_violation_peaks),
    state_field("check_kkt", &AsSettings::check_kkt),
    state_field("kkt_tolerance", &AsSettings::kkt_tolerance),
    state_field("regularization", &AsSettings::regularization));
const auto dense_settings_state = field_state(
    state_field("max_iterations", &DenseSettings::max_iterations),
    state_field("feasibility_tolerance", &DenseSettings::feasibility_tolerance),
    state_field("dependence_tolerance", &DenseSettings::dependence_tolerance),
    state_field("refinement_steps", &DenseSettings::refinement_steps),
    state_field("check_kkt", &DenseSettings::check_kkt),
    state_field("kkt_tolerance", &DenseSettings::kkt_tolerance));
const auto dense_info_state =
    field_state(state_field("form_time_us", &DenseInfo::form_time_us),
                state_field("qp_time_us", &DenseInfo::qp_time_us),
                state_field("recover_time_us", &DenseInfo::recover_time_us));

template <class Settings>
Settings settings_from_kwargs(const py::kwargs& kw) {
  py::object s = py::cast(Settings{});
  set_from_kwargs(s, kw);
  return s.cast<Settings>();
}

}  // namespace

void bind_solvers(py::module_& m) {
  py::enum_<SolveStatus>(m, "SolveStatus", "How a solve ended (the C++ zmpc::SolveStatus).")
      .value("solved", SolveStatus::solved, "converged to the tolerances of the settings")
      .value("iteration_limit", SolveStatus::iteration_limit,
             "the iteration budget ran out; the solution is the best feasible point")
      .value("numerical_failure", SolveStatus::numerical_failure,
             "a factorisation broke down or a non-finite number appeared")
      .value("invalid_problem", SolveStatus::invalid_problem,
             "check_problem() failed or N exceeds the capacity (see info.message)")
      .value("not_run", SolveStatus::not_run, "no solve yet");
  m.def("to_string", [](SolveStatus s) { return std::string(to_string(s)); },
        "The C++ name of a status, e.g. 'iteration_limit'.");

  py::enum_<BoundState>(m, "BoundState", "Which bound of a sample's axis is active.")
      .value("free", BoundState::free)
      .value("lower", BoundState::lower)
      .value("upper", BoundState::upper);

  py::class_<ActiveSet>(m, "ActiveSet", R"doc(
A working set: which ZMP bound is fixed, per sample and rectangle axis.

ActiveSet(n=0, footsteps=0): n samples (and footstep variables), all free.  ActiveSet(array): from an (N, 2) array of
0 (free), 1 (lower), 2 (upper); row k-1 is sample k, column a the rectangle axis.
`states` is that (N, 2) int8 array (a copy; assign one to replace it);
`footstep_states` the (m, 2) array of the footstep variables' shift bounds (row i:
footstep i, column: the axis of its frame), empty without footstep variables.
Carried from one control step to the next to hot-start ActiveSetSolver.)doc")
      .def(py::init([](const py::array& a) { return to_active_set(a, "active_set"); }),
           py::arg("states"))
      .def(py::init([](const py::object& n, const py::object& footsteps) {
             // An array-like (a list of rows) is a states array, as the overload above.
             if (!PyIndex_Check(n.ptr()) && PySequence_Check(n.ptr()) &&
                 !PyUnicode_Check(n.ptr()) && !PyBytes_Check(n.ptr()))
               return to_active_set(n, "active_set");
             ActiveSet s;
             s.reset(
                 static_cast<int>(to_integer(n, "n", 0, kMaxSamples)),
                 static_cast<int>(to_integer(footsteps, "footsteps", 0, kMaxFootstepVariables)));
             return s;
           }),
           py::arg("n").none(true) = 0, py::arg("footsteps").none(true) = 0)
      .def_property(
          "states", &active_set_array,
          [](ActiveSet& s, const py::object& v) { s = to_active_set(v, "states"); },
          "(N, 2) int8: 0 free, 1 lower, 2 upper")
      .def_property("footstep_states", &footstep_state_array, &set_footstep_states,
                    "(m, 2) int8: the shift bounds, 0 free, 1 lower, 2 upper")
      .def_property_readonly("footsteps", &ActiveSet::footsteps, "m")
      .def(
          "drop_footsteps",
          [](ActiveSet& s, const py::object& count, const py::object& footsteps) {
            const auto c = static_cast<int>(to_integer(count, "count", 0, kMaxSamples));
            s.drop_footsteps(
                c, static_cast<int>(to_integer(footsteps, "footsteps", 0, kMaxFootstepVariables)));
          },
          py::arg("count").none(true), py::arg("footsteps").none(true),
          "In place: the first `count` footstep variables are gone (landed); footstep i takes "
          "the state of i + count; keeps `footsteps` entries, new ones free.")
      .def_property_readonly("samples", &ActiveSet::samples)
      .def("__len__", &ActiveSet::samples)
      .def("count", &ActiveSet::count, "The number of fixed bounds.")
      .def(
          "shift",
          [](ActiveSet& s, const py::object& shift, const py::object& n) {
            const auto by = static_cast<int>(to_integer(shift, "shift", -kMaxSamples, kMaxSamples));
            const int size =
                n.is_none() ? s.samples() : static_cast<int>(to_integer(n, "n", 0, kMaxSamples));
            s.shift(by, size);
          },
          py::arg("shift").none(true), py::arg("n") = py::none(),
          "In place: the active set of the next control step; sample k takes the state of "
          "sample k + shift, the last samples become free; keeps n samples (default: as now).")
      .def(
          "remap",
          [](ActiveSet& s, const py::sequence& from) {
            if (py::len(from) > static_cast<std::size_t>(kMaxSamples))
              throw py::value_error("from: " + std::to_string(py::len(from)) +
                                    " entries: at most " + std::to_string(kMaxSamples));
            std::vector<int> map;
            map.reserve(py::len(from));
            for (const py::handle& v : from)
              map.push_back(static_cast<int>(to_integer(v, "from", -1, kMaxSamples)));
            s.remap(map);
          },
          py::arg("from_"),
          "In place, by a sample map (walking::match_samples): sample k takes the state of "
          "sample from_[k-1] + 1 (0-based old index), free for -1 or an index before k-1; "
          "keeps len(from_) samples.")
      .def("__eq__",
           [](const ActiveSet& a, const ActiveSet& b) {
             return a.state == b.state && a.footstep_state == b.footstep_state;
           })
      .def("copy", [](const ActiveSet& s) { return ActiveSet(s); })
      .def("__copy__", [](const ActiveSet& s) { return ActiveSet(s); })
      .def("__deepcopy__", [](const ActiveSet& s, const py::dict&) { return ActiveSet(s); })
      .def("__repr__", [](const ActiveSet& s) {
        return "<zmpc.ActiveSet with " + std::to_string(s.samples()) + " samples, " +
               std::to_string(s.count()) + " active>";
      });

  py::class_<Info>(m, "SolveInfo", "Solver statistics of one solve (a copy).")
      .def(py::init<>())
      .def_property_readonly("status", [](const Info& i) { return i.info.status; })
      .def_property_readonly("iterations", [](const Info& i) { return i.info.iterations; },
                             "active set: EQP solves; interior point: Newton steps")
      .def_property_readonly("added", [](const Info& i) { return i.info.added; })
      .def_property_readonly("removed", [](const Info& i) { return i.info.removed; })
      .def_property_readonly("active_set_size",
                             [](const Info& i) { return i.info.active_set_size; })
      .def_property_readonly("objective", [](const Info& i) { return i.info.objective; },
                             "f of eq. (2.1), constant term included")
      .def_property_readonly("solve_time_us", [](const Info& i) { return i.info.solve_time_us; })
      .def_property_readonly("kkt", [](const Info& i) { return i.info.kkt; },
                             "KktResiduals of the returned point, when the solver checks them")
      .def_property_readonly("message", [](const Info& i) { return i.message; },
                             "why, when status is invalid_problem or numerical_failure")
      .def("__repr__", [](py::handle self) {
        return repr_fields(self, {"status", "iterations", "added", "removed",
                                  "active_set_size", "objective", "solve_time_us", "message"});
      });

  // --- ActiveSetSolver ---------------------------------------------------------------------
  py::class_<ActiveSetSettings> as_settings(
      m, "ActiveSetSettings",
      "Settings of ActiveSetSolver (the C++ fields; ActiveSetSettings(**fields)). Presets: "
      "ActiveSetSettings.exact(), ActiveSetSettings.paper_approximate().");
  def_copy(as_settings);
  py::enum_<ActiveSetSettings::Mode>(as_settings, "Mode")
      .value("exact", ActiveSetSettings::Mode::exact,
             "remove constraints with wrong-signed multipliers until the KKT conditions hold")
      .value("approximate", ActiveSetSettings::Mode::approximate,
             "the paper's Algorithm 1: only adds constraints, stops at the first full step");
  as_settings.def(py::init(&settings_from_kwargs<ActiveSetSettings>))
      .def_static("exact", &ActiveSetSettings::exact)
      .def_static("paper_approximate", &ActiveSetSettings::paper_approximate)
      .def_property("mode", field_get(&ActiveSetSettings::mode),
                    field_set(&ActiveSetSettings::mode, "ActiveSetSettings.mode"))
      .def_property(
          "max_iterations", field_get(&ActiveSetSettings::max_iterations),
          field_set(&ActiveSetSettings::max_iterations, "ActiveSetSettings.max_iterations"))
      .def_property("multiplier_tolerance", field_get(&ActiveSetSettings::multiplier_tolerance),
                    field_set(&ActiveSetSettings::multiplier_tolerance,
                              "ActiveSetSettings.multiplier_tolerance"))
      .def_property(
          "step_tolerance", field_get(&ActiveSetSettings::step_tolerance),
          field_set(&ActiveSetSettings::step_tolerance, "ActiveSetSettings.step_tolerance"))
      .def_property(
          "refinement_steps", field_get(&ActiveSetSettings::refinement_steps),
          field_set(&ActiveSetSettings::refinement_steps, "ActiveSetSettings.refinement_steps"))
      .def_property("refinement_tolerance", field_get(&ActiveSetSettings::refinement_tolerance),
                    field_set(&ActiveSetSettings::refinement_tolerance,
                              "ActiveSetSettings.refinement_tolerance"))
      .def_property(
          "accuracy_tolerance", field_get(&ActiveSetSettings::accuracy_tolerance),
          field_set(&ActiveSetSettings::accuracy_tolerance, "ActiveSetSettings.accuracy_tolerance"))
      .def_property("guess_violation_peaks", field_get(&ActiveSetSettings::guess_violation_peaks),
                    field_set(&ActiveSetSettings::guess_violation_peaks,
                              "ActiveSetSettings.guess_violation_peaks"))
      .def_property("check_kkt", field_get(&ActiveSetSettings::check_kkt),
                    field_set(&ActiveSetSettings::check_kkt, "ActiveSetSettings.check_kkt"))
      .def_property("kkt_tolerance", field_get(&ActiveSetSettings::kkt_tolerance),
                    field_set(&ActiveSetSettings::kkt_tolerance, "ActiveSetSettings.kkt_tolerance"))
      .def_property(
          "regularization", field_get(&ActiveSetSettings::regularization),
          field_set(&ActiveSetSettings::regularization, "ActiveSetSettings.regularization"))
      .def("validate", &ActiveSetSettings::validate,
           "Raises ValueError naming the field and its value.")
      .def("__repr__", [](py::handle self) {
        return repr_fields(self, {"mode", "max_iterations", "multiplier_tolerance",
                                  "step_tolerance", "refinement_steps", "refinement_tolerance",
                                  "accuracy_tolerance", "guess_violation_peaks", "check_kkt",
                                  "kkt_tolerance", "regularization"});
      });

  using AsSolver = Locked<ActiveSetSolver>;
  py::class_<AsSolver> as_solver(m, "ActiveSetSolver", R"doc(
The exact primal active-set method on the sparse QP (paper Sec. V-D), with hot start.

ActiveSetSolver(max_samples, settings=ActiveSetSettings(), max_footsteps=4): all memory for
problems of up to max_samples samples and max_footsteps footstep variables is allocated
here (ValueError for bad settings).
solve(problem) cold-starts; solve(problem, active_set, previous_solution=None) hot-starts
from a working set (ActiveSet or (N, 2) array) and optionally a previous Solution whose
ZMP path seeds the starting point. Both return a SolveStatus and release the GIL; a bad
problem is status invalid_problem with info.message, never an exception.)doc");
  as_solver
      .def(py::init([](const py::object& max_samples, const py::object& settings,
                       const py::object& max_footsteps) {
             return new AsSolver(
                 static_cast<int>(to_integer(max_samples, "max_samples", 1, kMaxSamples)),
                 field_value<ActiveSetSettings>(settings, "settings"),
                 static_cast<int>(
                     to_integer(max_footsteps, "max_footsteps", 0, kMaxActiveSetFootsteps)));
           }),
           py::arg("max_samples").none(true), py::arg("settings").none(true) = ActiveSetSettings{},
           py::arg("max_footsteps").none(true) = 4)
      .def(
          "solve",
          [](AsSolver& s, const py::object& problem_obj) {
            // A copy: the Python object may change meanwhile.
            const Problem problem = field_value<Problem>(problem_obj, "problem");
            py::gil_scoped_release release;
            std::lock_guard<std::mutex> lock(s.mutex);
            return s.solver.solve(problem);
          },
          py::arg("problem").none(true), "Cold start; returns the SolveStatus.")
      .def(
          "solve",
          [](AsSolver& s, const py::object& problem_obj, const py::object& active_set,
             const py::object& previous_solution) {
            const Problem problem = field_value<Problem>(problem_obj, "problem");
            const ActiveSet guess = to_active_set(active_set, "active_set");
            Solution previous;
            const bool have_previous = !previous_solution.is_none();
            if (have_previous) {
              if (!py::isinstance<Solution>(previous_solution))
                throw py::type_error("previous_solution: expected a zmpc.Solution or None, got " +
                                     std::string(py::str(
                                         previous_solution.get_type().attr("__name__"))));
              previous = previous_solution.cast<Solution>();
            }
            py::gil_scoped_release release;
            std::lock_guard<std::mutex> lock(s.mutex);
            return s.solver.solve(problem, guess, have_previous ? &previous : nullptr);
          },
          py::arg("problem").none(true), py::arg("active_set").none(true),
          py::arg("previous_solution") = py::none(),
          "Hot start from a working set and, optionally, a previous solution (row k-1 of "
          "its state seeds sample k); returns the SolveStatus.")
      .def_property_readonly(
          "settings",
          [](AsSolver& s) {
            std::lock_guard<std::mutex> lock(s.mutex);
            return s.solver.settings();
          },
          "The settings (a copy; fixed at construction).");
  def_solver_common<ActiveSetSolver>(as_solver);

  // --- DenseSolver -------------------------------------------------------------------------
  py::class_<DenseSettings> dense_settings(
      m, "DenseSettings", "Settings of DenseSolver (the C++ fields; DenseSettings(**fields)).");
  def_copy(dense_settings);
  dense_settings.def(py::init(&settings_from_kwargs<DenseSettings>))
      .def_property("max_iterations", field_get(&DenseSettings::max_iterations),
                    field_set(&DenseSettings::max_iterations, "DenseSettings.max_iterations"))
      .def_property(
          "feasibility_tolerance", field_get(&DenseSettings::feasibility_tolerance),
          field_set(&DenseSettings::feasibility_tolerance, "DenseSettings.feasibility_tolerance"))
      .def_property(
          "dependence_tolerance", field_get(&DenseSettings::dependence_tolerance),
          field_set(&DenseSettings::dependence_tolerance, "DenseSettings.dependence_tolerance"))
      .def_property("refinement_steps", field_get(&DenseSettings::refinement_steps),
                    field_set(&DenseSettings::refinement_steps, "DenseSettings.refinement_steps"))
      .def_property("check_kkt", field_get(&DenseSettings::check_kkt),
                    field_set(&DenseSettings::check_kkt, "DenseSettings.check_kkt"))
      .def_property("kkt_tolerance", field_get(&DenseSettings::kkt_tolerance),
                    field_set(&DenseSettings::kkt_tolerance, "DenseSettings.kkt_tolerance"))
      .def("validate", &DenseSettings::validate,
           "Raises ValueError naming the field and its value.")
      .def("__repr__", [](py::handle self) {
        return repr_fields(self, {"max_iterations", "feasibility_tolerance",
                                  "dependence_tolerance", "refinement_steps", "check_kkt",
                                  "kkt_tolerance"});
      });

  py::class_<DenseInfo>(m, "DenseInfo", "Per-phase wall times of the last DenseSolver.solve().")
      .def(py::init<>())
      .def_readonly("form_time_us", &DenseInfo::form_time_us)
      .def_readonly("qp_time_us", &DenseInfo::qp_time_us)
      .def_readonly("recover_time_us", &DenseInfo::recover_time_us)
      .def("__repr__", [](py::handle self) {
        return repr_fields(self, {"form_time_us", "qp_time_us", "recover_time_us"});
      });

  using Dense = Locked<DenseSolver>;
  py::class_<Dense> dense(m, "DenseSolver", R"doc(
The dense (condensed) formulation with a Goldfarb-Idnani dual active-set solver: the
paper's baseline (docs/dense.md).

DenseSolver(max_samples, settings=DenseSettings(), max_footsteps=8) allocates about
4 (2 max_samples + 2 max_footsteps)^2 doubles. solve(problem) returns a SolveStatus and
releases the GIL. The condensed QP of the last form()/solve() (variables
v = (u^x_0..u^x_{N-1}, u^y_0..u^y_{N-1}, s_0, .., s_{m-1}), eq. D.10, D.20; n = 2N + 2m):
hessian() (n, n), gradient() (n,), constant(), constraint_matrix() (n, n),
constraint_lower() and constraint_upper() (n,), all copies.)doc");
  dense
      .def(py::init([](const py::object& max_samples, const py::object& settings,
                       const py::object& max_footsteps) {
             return new Dense(
                 static_cast<int>(to_integer(max_samples, "max_samples", 1, kMaxDenseSamples)),
                 field_value<DenseSettings>(settings, "settings"),
                 static_cast<int>(
                     to_integer(max_footsteps, "max_footsteps", 0, kMaxFootstepVariables)));
           }),
           py::arg("max_samples").none(true), py::arg("settings").none(true) = DenseSettings{},
           py::arg("max_footsteps").none(true) = int{DenseSolver::kDefaultFootsteps})
      .def_property_readonly(
          "footstep_capacity",
          [](Dense& s) {
            std::lock_guard<std::mutex> lock(s.mutex);
            return s.solver.footstep_capacity();
          },
          "The most footstep variables this solver accepts.")
      .def(
          "solve",
          [](Dense& s, const py::object& problem_obj) {
            const Problem problem = field_value<Problem>(problem_obj, "problem");
            py::gil_scoped_release release;
            std::lock_guard<std::mutex> lock(s.mutex);
            return s.solver.solve(problem);
          },
          py::arg("problem").none(true),
          "Forms the condensed QP and solves it; returns the SolveStatus.")
      .def(
          "form",
          [](Dense& s, const py::object& problem_obj) {
            const Problem problem = field_value<Problem>(problem_obj, "problem");
            py::gil_scoped_release release;
            std::lock_guard<std::mutex> lock(s.mutex);
            return s.solver.form(problem);
          },
          py::arg("problem").none(true),
          "Forms the condensed QP only; returns solved or invalid_problem.")
      .def_property_readonly("dense_info",
                             [](Dense& s) {
                               std::lock_guard<std::mutex> lock(s.mutex);
                               return s.solver.dense_info();
                             })
      .def_property_readonly("settings",
                             [](Dense& s) {
                               std::lock_guard<std::mutex> lock(s.mutex);
                               return s.solver.settings();
                             })
      .def("hessian",
           [](Dense& s) {
             std::lock_guard<std::mutex> lock(s.mutex);
             return Eigen::MatrixXd(s.solver.hessian());
           })
      .def("gradient",
           [](Dense& s) {
             std::lock_guard<std::mutex> lock(s.mutex);
             return Eigen::VectorXd(s.solver.gradient());
           })
      .def("constant",
           [](Dense& s) {
             std::lock_guard<std::mutex> lock(s.mutex);
             return s.solver.constant();
           })
      .def("constraint_matrix",
           [](Dense& s) {
             std::lock_guard<std::mutex> lock(s.mutex);
             return Eigen::MatrixXd(s.solver.constraint_matrix());
           })
      .def("constraint_lower",
           [](Dense& s) {
             std::lock_guard<std::mutex> lock(s.mutex);
             return Eigen::VectorXd(s.solver.constraint_lower());
           })
      .def("constraint_upper", [](Dense& s) {
        std::lock_guard<std::mutex> lock(s.mutex);
        return Eigen::VectorXd(s.solver.constraint_upper());
      });
  def_solver_common<DenseSolver>(dense);

  // pickle: plain-data states (bindings.hpp); the solvers themselves own workspaces and are
  // not picklable.
  def_pickle(bound_class<ActiveSet>(m, "ActiveSet"), &active_set_state, &active_set_from_state);
  def_pickle(bound_class<Info>(m, "SolveInfo"), &info_state, &info_from_state);
  def_pickle(as_settings, "ActiveSetSettings", as_settings_state);
  def_pickle(dense_settings, "DenseSettings", dense_settings_state);
  def_pickle(bound_class<DenseInfo>(m, "DenseInfo"), "DenseInfo", dense_info_state);
}

}  // namespace zmpc::python
