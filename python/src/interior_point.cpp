// Python bindings of the interior-point solvers (include/zmpc/solvers/interior_point.hpp,
// docs/interior_point.md). Compiled only when the library builds src/solvers/
// interior_point.cpp (python/CMakeLists.txt sets ZMPC_PYTHON_HAVE_INTERIOR_POINT).

#include <string>

#include "solvers.hpp"
#include "zmpc/solvers/interior_point.hpp"

namespace zmpc::python {

void bind_interior_point(py::module_& m) {
  using Settings = InteriorPointSettings;
  py::class_<Settings> settings(
      m, "InteriorPointSettings",
      "Settings of InteriorPointSolver (the C++ fields; InteriorPointSettings(**fields)). "
      "Presets: tight() (the defaults), fast(), paper_barrier().");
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
      .def_readwrite("method", &Settings::method)
      .def_readwrite("max_iterations", &Settings::max_iterations)
      .def_readwrite("stationarity_tolerance", &Settings::stationarity_tolerance)
      .def_readwrite("dynamics_tolerance", &Settings::dynamics_tolerance)
      .def_readwrite("complementarity_tolerance", &Settings::complementarity_tolerance)
      .def_readwrite("bound_tolerance", &Settings::bound_tolerance)
      .def_readwrite("step_fraction", &Settings::step_fraction)
      .def_readwrite("initial_complementarity", &Settings::initial_complementarity)
      .def_readwrite("barrier_initial", &Settings::barrier_initial)
      .def_readwrite("barrier_decrease", &Settings::barrier_decrease)
      .def_readwrite("centering_tolerance", &Settings::centering_tolerance)
      .def_readwrite("barrier_final", &Settings::barrier_final)
      .def_readwrite("armijo", &Settings::armijo)
      .def_readwrite("backtracking", &Settings::backtracking)
      .def_readwrite("max_backtracking", &Settings::max_backtracking)
      .def_readwrite("warm_start_margin", &Settings::warm_start_margin)
      .def_readwrite("warm_start_complementarity", &Settings::warm_start_complementarity)
      .def_readwrite("check_kkt", &Settings::check_kkt)
      .def_readwrite("kkt_tolerance", &Settings::kkt_tolerance)
      .def_readwrite("regularization", &Settings::regularization)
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
      .def(py::init([](int max_samples, const Settings& s, int max_footsteps) {
             return new Solver(max_samples, s, max_footsteps);
           }),
           py::arg("max_samples"), py::arg("settings") = Settings{},
           py::arg("max_footsteps") = 4)
      .def(
          "solve",
          [](Solver& s, Problem problem) {
            py::gil_scoped_release release;
            std::lock_guard<std::mutex> lock(s.mutex);
            return s.solver.solve(problem);
          },
          py::arg("problem"), "Cold start; returns the SolveStatus.")
      .def(
          "solve",
          [](Solver& s, Problem problem, Solution guess) {
            py::gil_scoped_release release;
            std::lock_guard<std::mutex> lock(s.mutex);
            return s.solver.solve(problem, guess);
          },
          py::arg("problem"), py::arg("guess"),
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
}

}  // namespace zmpc::python
