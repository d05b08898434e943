// Python bindings of the interior-point solvers (include/zmpc/solvers/interior_point.hpp,
// docs/interior_point.md). Compiled only when the library builds src/solvers/
// interior_point.cpp (python/CMakeLists.txt sets ZMPC_PYTHON_HAVE_INTERIOR_POINT).

#include <string>

#include "solvers.hpp"
#include "zmpc/solvers/interior_point.hpp"

namespace zmpc::python {

namespace {

using Settings = InteriorPointSettings;
const auto settings_state = field_state(
    state_field("method", &Settings::method),
    state_field("max_iterations", &Settings::max_iterations),
    state_field("stationarity_tolerance", &Settings::stationarity_tolerance),
    state_field("dynamics_tolerance", &Settings::dynamics_tolerance),
    state_field("complementarity_tolerance", &Settings::complementarity_tolerance),
    state_field("bound_tolerance", &Settings::bound_tolerance),
    state_field("refinement_steps", &Settings::refinement_steps),
    state_field("step_fraction", &Settings::step_fraction),
    state_field("initial_complementarity", &Settings::initial_complementarity),
    state_field("barrier_initial", &Settings::barrier_initial),
    state_field("barrier_decrease", &Settings::barrier_decrease),
    state_field("centering_tolerance", &Settings::centering_tolerance),
    state_field("barrier_final", &Settings::barrier_final),
    state_field("armijo", &Settings::armijo), state_field("backtracking", &Settings::backtracking),
    state_field("max_backtracking", &Settings::max_backtracking),
    state_field("warm_start_margin", &Settings::warm_start_margin),
    state_field("warm_start_complementarity", &Settings::warm_start_complementarity),
    state_field("check_kkt", &Settings::check_kkt),
    state_field("kkt_tolerance", &Settings::kkt_tolerance),
    state_field("regularization", &Settings::regularization));

}  // namespace

void bind_interior_point(py::module_& m) {
  py::class_<Settings> settings(
      m, "InteriorPointSettings",
      "Settings of InteriorPointSolver (the C++ fields; InteriorPointSettings(**fields)). "
      "Presets: tight() (the defaults), fast(), paper_barrier().");
  def_copy(settings);
  py::enum_<Settings::Method>(settings, "Method")
      .value("primal_dual", Settings::Method::primal_dual,
             "Mehrotra predictor-corrector on the KKT conditions (the default)")
      .value("barrier", Settings::Method::barrier,
             "the paper's log-barrier method (Sec. V-C, eq. 12-13)");
  settings
      .def(py::init([](const py::kwargs& kw) {
        py::object s = py::cast(Settings{});
        set_from_kwargs(s, kw);
        return s.cast<Settings>();
      }))
      .def_static("tight", &Settings::tight)
      .def_static("fast", &Settings::fast)
      .def_static("paper_barrier", &Settings::paper_barrier)
      .def_property("method", field_get(&Settings::method),
                    field_set(&Settings::method, "InteriorPointSettings.method"))
      .def_property("max_iterations", field_get(&Settings::max_iterations),
                    field_set(&Settings::max_iterations, "InteriorPointSettings.max_iterations"))
      .def_property("stationarity_tolerance", field_get(&Settings::stationarity_tolerance),
                    field_set(&Settings::stationarity_tolerance,
                              "InteriorPointSettings.stationarity_tolerance"))
      .def_property(
          "dynamics_tolerance", field_get(&Settings::dynamics_tolerance),
          field_set(&Settings::dynamics_tolerance, "InteriorPointSettings.dynamics_tolerance"))
      .def_property("complementarity_tolerance", field_get(&Settings::complementarity_tolerance),
                    field_set(&Settings::complementarity_tolerance,
                              "InteriorPointSettings.complementarity_tolerance"))
      .def_property("bound_tolerance", field_get(&Settings::bound_tolerance),
                    field_set(&Settings::bound_tolerance, "InteriorPointSettings.bound_tolerance"))
      .def_property(
          "refinement_steps", field_get(&Settings::refinement_steps),
          field_set(&Settings::refinement_steps, "InteriorPointSettings.refinement_steps"))
      .def_property("step_fraction", field_get(&Settings::step_fraction),
                    field_set(&Settings::step_fraction, "InteriorPointSettings.step_fraction"))
      .def_property("initial_complementarity", field_get(&Settings::initial_complementarity),
                    field_set(&Settings::initial_complementarity,
                              "InteriorPointSettings.initial_complementarity"))
      .def_property("barrier_initial", field_get(&Settings::barrier_initial),
                    field_set(&Settings::barrier_initial, "InteriorPointSettings.barrier_initial"))
      .def_property(
          "barrier_decrease", field_get(&Settings::barrier_decrease),
          field_set(&Settings::barrier_decrease, "InteriorPointSettings.barrier_decrease"))
      .def_property(
          "centering_tolerance", field_get(&Settings::centering_tolerance),
          field_set(&Settings::centering_tolerance, "InteriorPointSettings.centering_tolerance"))
      .def_property("barrier_final", field_get(&Settings::barrier_final),
                    field_set(&Settings::barrier_final, "InteriorPointSettings.barrier_final"))
      .def_property("armijo", field_get(&Settings::armijo),
                    field_set(&Settings::armijo, "InteriorPointSettings.armijo"))
      .def_property("backtracking", field_get(&Settings::backtracking),
                    field_set(&Settings::backtracking, "InteriorPointSettings.backtracking"))
      .def_property(
          "max_backtracking", field_get(&Settings::max_backtracking),
          field_set(&Settings::max_backtracking, "InteriorPointSettings.max_backtracking"))
      .def_property(
          "warm_start_margin", field_get(&Settings::warm_start_margin),
          field_set(&Settings::warm_start_margin, "InteriorPointSettings.warm_start_margin"))
      .def_property("warm_start_complementarity", field_get(&Settings::warm_start_complementarity),
                    field_set(&Settings::warm_start_complementarity,
                              "InteriorPointSettings.warm_start_complementarity"))
      .def_property("check_kkt", field_get(&Settings::check_kkt),
                    field_set(&Settings::check_kkt, "InteriorPointSettings.check_kkt"))
      .def_property("kkt_tolerance", field_get(&Settings::kkt_tolerance),
                    field_set(&Settings::kkt_tolerance, "InteriorPointSettings.kkt_tolerance"))
      .def_property("regularization", field_get(&Settings::regularization),
                    field_set(&Settings::regularization, "InteriorPointSettings.regularization"))
      .def("validate", &Settings::validate, "Raises ValueError naming the field and its value.")
      .def("__repr__", [](py::handle self) {
        return repr_fields(self, {"method", "max_iterations", "stationarity_tolerance",
                                  "dynamics_tolerance", "complementarity_tolerance",
                                  "bound_tolerance", "kkt_tolerance"});
      });

  using Solver = Locked<InteriorPointSolver>;
  py::class_<Solver> solver(m, "InteriorPointSolver", R"doc(
Interior-point solvers of the sparse QP (paper Sec. V-C): primal-dual (default) or the
paper's log barrier.

InteriorPointSolver(max_samples, settings=InteriorPointSettings(), max_footsteps=4): memory
for up to max_samples samples and max_footsteps footstep variables.
solve(problem) cold-starts; solve(problem, guess) warm-starts from a Solution (row k-1 for
sample k, e.g. the previous step's, shifted). Both return a SolveStatus and release the
GIL. active_set is the solver's guess of the active bounds (to hot-start
ActiveSetSolver); info.iterations counts Newton steps.)doc");
  solver
      .def(py::init([](const py::object& max_samples, const py::object& settings_obj,
                       const py::object& max_footsteps) {
             return new Solver(
                 static_cast<int>(to_integer(max_samples, "max_samples", 1, kMaxSamples)),
                 field_value<Settings>(settings_obj, "settings"),
                 static_cast<int>(
                     to_integer(max_footsteps, "max_footsteps", 0, kMaxInteriorPointFootsteps)));
           }),
           py::arg("max_samples").none(true), py::arg("settings").none(true) = Settings{},
           py::arg("max_footsteps").none(true) = 4)
      .def(
          "solve",
          [](Solver& s, const py::object& problem_obj) {
            const Problem problem = field_value<Problem>(problem_obj, "problem");
            py::gil_scoped_release release;
            std::lock_guard<std::mutex> lock(s.mutex);
            return s.solver.solve(problem);
          },
          py::arg("problem").none(true), "Cold start; returns the SolveStatus.")
      .def(
          "solve",
          [](Solver& s, const py::object& problem_obj, const py::object& guess_obj) {
            const Problem problem = field_value<Problem>(problem_obj, "problem");
            const Solution guess = field_value<Solution>(guess_obj, "guess");
            py::gil_scoped_release release;
            std::lock_guard<std::mutex> lock(s.mutex);
            return s.solver.solve(problem, guess);
          },
          py::arg("problem").none(true), py::arg("guess").none(true),
          "Warm start from a guessed Solution; returns the SolveStatus.")
      .def_property_readonly("final_barrier",
                             [](Solver& s) {
                               std::lock_guard<std::mutex> lock(s.mutex);
                               return s.solver.final_barrier();
                             })
      .def_property_readonly("settings", [](Solver& s) {
        std::lock_guard<std::mutex> lock(s.mutex);
        return s.solver.settings();
      });
  def_solver_common<InteriorPointSolver>(solver);
  def_pickle(settings, "InteriorPointSettings", settings_state);
}

}  // namespace zmpc::python
