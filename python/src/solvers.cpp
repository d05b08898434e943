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
      .def(py::init([](int n, int footsteps) {
             if (n < 0) throw py::value_error("n = " + std::to_string(n) + ": must be >= 0");
             if (footsteps < 0)
               throw py::value_error("footsteps = " + std::to_string(footsteps) +
                                     ": must be >= 0");
             ActiveSet s;
             s.reset(n, footsteps);
             return s;
           }),
           py::arg("n") = 0, py::arg("footsteps") = 0)
      .def(py::init([](const py::array& a) { return to_active_set(a, "active_set"); }),
           py::arg("states"))
      .def_property(
          "states", &active_set_array,
          [](ActiveSet& s, const py::object& v) { s = to_active_set(v, "states"); },
          "(N, 2) int8: 0 free, 1 lower, 2 upper")
      .def_property("footstep_states", &footstep_state_array, &set_footstep_states,
                    "(m, 2) int8: the shift bounds, 0 free, 1 lower, 2 upper")
      .def_property_readonly("footsteps", &ActiveSet::footsteps, "m")
      .def(
          "drop_footsteps",
          [](ActiveSet& s, int count, int footsteps) {
            if (count < 0 || footsteps < 0)
              throw py::value_error("count = " + std::to_string(count) + ", footsteps = " +
                                    std::to_string(footsteps) + ": must be >= 0");
            s.drop_footsteps(count, footsteps);
          },
          py::arg("count"), py::arg("footsteps"),
          "In place: the first `count` footstep variables are gone (landed); footstep i takes "
          "the state of i + count; keeps `footsteps` entries, new ones free.")
      .def_property_readonly("samples", &ActiveSet::samples)
      .def("__len__", &ActiveSet::samples)
      .def("count", &ActiveSet::count, "The number of fixed bounds.")
      .def(
          "shift",
          [](ActiveSet& s, int shift, const py::object& n) {
            const int size = n.is_none() ? s.samples() : n.cast<int>();
            if (size < 0) throw py::value_error("n = " + std::to_string(size) + ": must be >= 0");
            s.shift(shift, size);
          },
          py::arg("shift"), py::arg("n") = py::none(),
          "In place: the active set of the next control step; sample k takes the state of "
          "sample k + shift, the last samples become free; keeps n samples (default: as now).")
      .def("__eq__",
           [](const ActiveSet& a, const ActiveSet& b) {
             return a.state == b.state && a.footstep_state == b.footstep_state;
           })
      .def("copy", [](const ActiveSet& s) { return ActiveSet(s); })
      .def("__copy__", [](const ActiveSet& s) { return ActiveSet(s); })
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
  py::enum_<ActiveSetSettings::Mode>(as_settings, "Mode")
      .value("exact", ActiveSetSettings::Mode::exact,
             "remove constraints with wrong-signed multipliers until the KKT conditions hold")
      .value("approximate", ActiveSetSettings::Mode::approximate,
             "the paper's Algorithm 1: only adds constraints, stops at the first full step");
  as_settings.def(py::init(&settings_from_kwargs<ActiveSetSettings>))
      .def_static("exact", &ActiveSetSettings::exact)
      .def_static("paper_approximate", &ActiveSetSettings::paper_approximate)
      .def_readwrite("mode", &ActiveSetSettings::mode)
      .def_readwrite("max_iterations", &ActiveSetSettings::max_iterations)
      .def_readwrite("multiplier_tolerance", &ActiveSetSettings::multiplier_tolerance)
      .def_readwrite("step_tolerance", &ActiveSetSettings::step_tolerance)
      .def_readwrite("refinement_steps", &ActiveSetSettings::refinement_steps)
      .def_readwrite("refinement_tolerance", &ActiveSetSettings::refinement_tolerance)
      .def_readwrite("accuracy_tolerance", &ActiveSetSettings::accuracy_tolerance)
      .def_readwrite("check_kkt", &ActiveSetSettings::check_kkt)
      .def_readwrite("kkt_tolerance", &ActiveSetSettings::kkt_tolerance)
      .def_readwrite("regularization", &ActiveSetSettings::regularization)
      .def("validate", &ActiveSetSettings::validate,
           "Raises ValueError naming the field and its value.")
      .def("__repr__", [](py::handle self) {
        return repr_fields(self, {"mode", "max_iterations", "multiplier_tolerance",
                                  "step_tolerance", "refinement_steps", "refinement_tolerance",
                                  "accuracy_tolerance", "check_kkt", "kkt_tolerance",
                                  "regularization"});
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
      .def(py::init([](int max_samples, const ActiveSetSettings& settings, int max_footsteps) {
             return new AsSolver(max_samples, settings, max_footsteps);
           }),
           py::arg("max_samples"), py::arg("settings") = ActiveSetSettings{},
           py::arg("max_footsteps") = 4)
      .def(
          "solve",
          [](AsSolver& s, Problem problem) {  // a copy: the Python object may change meanwhile
            py::gil_scoped_release release;
            std::lock_guard<std::mutex> lock(s.mutex);
            return s.solver.solve(problem);
          },
          py::arg("problem"), "Cold start; returns the SolveStatus.")
      .def(
          "solve",
          [](AsSolver& s, Problem problem, const py::object& active_set,
             const py::object& previous_solution) {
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
          py::arg("problem"), py::arg("active_set"), py::arg("previous_solution") = py::none(),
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
  py::class_<DenseSettings>(m, "DenseSettings",
                            "Settings of DenseSolver (the C++ fields; DenseSettings(**fields)).")
      .def(py::init(&settings_from_kwargs<DenseSettings>))
      .def_readwrite("max_iterations", &DenseSettings::max_iterations)
      .def_readwrite("feasibility_tolerance", &DenseSettings::feasibility_tolerance)
      .def_readwrite("dependence_tolerance", &DenseSettings::dependence_tolerance)
      .def_readwrite("refinement_steps", &DenseSettings::refinement_steps)
      .def("validate", &DenseSettings::validate,
           "Raises ValueError naming the field and its value.")
      .def("__repr__", [](py::handle self) {
        return repr_fields(self, {"max_iterations", "feasibility_tolerance",
                                  "dependence_tolerance", "refinement_steps"});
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
      .def(py::init([](int max_samples, const DenseSettings& settings, int max_footsteps) {
             return new Dense(max_samples, settings, max_footsteps);
           }),
           py::arg("max_samples"), py::arg("settings") = DenseSettings{},
           py::arg("max_footsteps") = int{DenseSolver::kDefaultFootsteps})
      .def_property_readonly("footstep_capacity",
                             [](Dense& s) {
                               std::lock_guard<std::mutex> lock(s.mutex);
                               return s.solver.footstep_capacity();
                             },
                             "The most footstep variables this solver accepts.")
      .def(
          "solve",
          [](Dense& s, Problem problem) {
            py::gil_scoped_release release;
            std::lock_guard<std::mutex> lock(s.mutex);
            return s.solver.solve(problem);
          },
          py::arg("problem"), "Forms the condensed QP and solves it; returns the SolveStatus.")
      .def(
          "form",
          [](Dense& s, Problem problem) {
            py::gil_scoped_release release;
            std::lock_guard<std::mutex> lock(s.mutex);
            return s.solver.form(problem);
          },
          py::arg("problem"), "Forms the condensed QP only; returns solved or invalid_problem.")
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
}

}  // namespace zmpc::python
