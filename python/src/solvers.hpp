#pragma once
// What the solver bindings share (solvers.cpp, interior_point.cpp): a solver object with a
// lock, the copy of SolveInfo handed to Python, and the ActiveSet <-> numpy conversion.

#include <mutex>
#include <string>
#include <utility>

#include "bindings.hpp"
#include "zmpc/model/problem.hpp"
#include "zmpc/model/solution.hpp"
#include "zmpc/solvers/common.hpp"

namespace zmpc::python {

/// A solver and the lock that serialises its use: solve() runs without the GIL, so another
/// Python thread could otherwise call into the same solver at the same time. The lock is
/// always taken after the GIL is released (solve) or with the GIL held for a copy that does
/// not call Python (accessors), so the two cannot deadlock.
template <class Solver>
struct Locked {
  template <class... Args>
  explicit Locked(Args&&... args) : solver(std::forward<Args>(args)...) {}
  Solver solver;
  std::mutex mutex;
};

/// SolveInfo with its message copied (SolveInfo::message points into the solver).
struct Info {
  SolveInfo info;
  std::string message;
  Info() = default;
  explicit Info(const SolveInfo& i) : info(i), message(i.message != nullptr ? i.message : "") {
    info.message = "";
  }
};

/// Copies what a solver leaves under its lock.
template <class Solver>
Solution solution_of(Locked<Solver>& s) {
  std::lock_guard<std::mutex> lock(s.mutex);
  return s.solver.solution();
}
template <class Solver>
ActiveSet active_set_of(Locked<Solver>& s) {
  std::lock_guard<std::mutex> lock(s.mutex);
  return s.solver.active_set();
}
template <class Solver>
Info info_of(Locked<Solver>& s) {
  std::lock_guard<std::mutex> lock(s.mutex);
  return Info(s.solver.info());
}

/// An ActiveSet from an ActiveSet object or an (N, 2) array of 0 (free), 1 (lower),
/// 2 (upper); ValueError naming the entry otherwise.
ActiveSet to_active_set(const py::handle& h, const char* field);

/// Adds the members every solver class has: solution, active_set, info, status, capacity.
template <class Solver, class PyClass>
void def_solver_common(PyClass& c) {
  c.def_property_readonly("solution", &solution_of<Solver>,
                          "The Solution of the last solve (a copy).")
      .def_property_readonly("active_set", &active_set_of<Solver>,
                             "The ActiveSet of the last solve (a copy).")
      .def_property_readonly("info", &info_of<Solver>, "The SolveInfo of the last solve.")
      .def_property_readonly(
          "status", [](Locked<Solver>& s) { return info_of(s).info.status; },
          "info.status")
      .def_property_readonly("capacity", [](Locked<Solver>& s) {
        std::lock_guard<std::mutex> lock(s.mutex);
        return s.solver.capacity();
      }, "The largest N this solver accepts (its max_samples).");
}

}  // namespace zmpc::python
