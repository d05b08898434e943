"""The walking pattern generator (docs/walking.md) from Python.

    from zmpc import walking
    scenario = walking.load_scenario("examples/straight.yaml")     # or parse_scenario(text)
    walk = walking.simulate(scenario)
    walk["trajectory"]["zmp_x"]     # numpy arrays, one per column of trajectory.csv
    walk["solver"]["iterations"]    # one entry per QP (solver.csv)
    walk["footsteps"]["x"]          # footsteps.csv
    walk["summary"]["solved"]       # summary.json, as a dict

Times: the scenario's fields are integer ticks of one microsecond (TICKS_PER_SECOND); the
simulation's columns are in seconds, as in the CSV files of `zmpc walk`.
"""

import json as _json
import os as _os

from ._zmpc import walking as _walking
from ._zmpc.walking import (  # noqa: F401  (re-exported)
    FOOTSTEP_COLUMNS,
    SOLVER_COLUMNS,
    TICKS_PER_SECOND,
    TRAJECTORY_COLUMNS,
    Applied,
    Disturbance,
    FallCriterion,
    FirstSample,
    FootGeometry,
    Footstep,
    FootstepGenerator,
    HeightProfile,
    Phase,
    PhaseKind,
    PreviewSettings,
    Rectangle,
    Robot,
    Sampling,
    Scenario,
    Side,
    SolverChoice,
    Timing,
    WalkPlan,
    fall_region_distance,
    generate_footsteps,
    keep_terminal,
    load_scenario,
    match_samples,
    seconds_to_ticks,
    to_seconds,
)


def parse_scenario(text, source="<string>"):
    """A scenario from YAML text, or from a dict with the same schema (docs/walking.md,
    Sec. 7), which is how to build one in code with every check of the reader:

        walking.parse_scenario({"robot": {...}, "footsteps": {"steps": 4, ...}, ...})

    `source` names it in error messages ("SOURCE:LINE: FIELD = VALUE: what").
    """
    if isinstance(text, dict):
        # JSON is YAML: the reader sees the same document.
        text = _json.dumps(text, indent=1)
    elif isinstance(text, bytes):
        text = text.decode()
    elif not isinstance(text, str):
        raise TypeError("text: expected YAML text or a dict, got " + type(text).__name__)
    return _walking._parse_scenario(text, source)


def simulate(scenario):
    """Run the closed-loop walk of a Scenario (or of a scenario file, given as an
    os.PathLike or a path string) and return a dict:

      "trajectory": {column: array} per control tick, the final state included
                    (TRAJECTORY_COLUMNS, as trajectory.csv: t [s], com_x, ..., phase,
                    phase_kind)
      "footsteps":  {column: array} per footstep (FOOTSTEP_COLUMNS)
      "solver":     {column: array} per QP (SOLVER_COLUMNS: status, iterations, time_us,
                    kkt_relative, ...)
      "summary":    the dict of summary.json
      "summary_text": the paragraph `zmpc walk` prints

    Numbers are float64 (int64 for counts, 0/1 flags and indices), text columns numpy
    str arrays. Runs without the GIL; Ctrl-C interrupts it (KeyboardInterrupt).
    """
    if isinstance(scenario, (str, _os.PathLike)):
        scenario = load_scenario(scenario)
    if not isinstance(scenario, Scenario):
        raise TypeError("scenario: expected a zmpc.walking.Scenario or a path, got " +
                        type(scenario).__name__)
    out = _walking._simulate(scenario)
    out["summary"] = _json.loads(out.pop("summary_json"))
    return out
