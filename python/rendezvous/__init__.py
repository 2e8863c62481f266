"""Bearing-only adaptive rendezvous of networked Euler-Lagrange robots, from Python.

The simulator of the C++ library (docs/python.md)::

    import rendezvous
    sc = rendezvous.Scenario.from_yaml("scenarios/experiment1_ideal.yaml")
    r = rendezvous.run(sc)                  # Result: numpy arrays, r.summary (dict)
    r.q.shape                               # (samples, robots, d)
    batch = rendezvous.run_batch([sc.with_seed(s) for s in range(100)])
    batch["rendezvous_time"]                # one entry per run

Every simulation runs in C++ with the GIL released. Invalid input raises
ScenarioError (a ValueError) whose message is the line ``rendezvous`` prints.
"""
import _rendezvous as _core

from .batch import Table, run_batch, sweep
from .executor import ShardFailed
from .result import Result
from .scenario import InvalidArgument, OutputError, Scenario, ScenarioError, SweepError, as_scenario

__version__ = "0.1.0"

Observation = _core.Observation

ENGINES = ("auto", "optimised", "reference")

#: The built-in control laws (scenario key ``controller.law``, docs/baselines.md).
LAWS = tuple(_core.law_names())


def _laws(law, sc):
    """law= of run(): None, a callable for every robot, a list (one per robot, None =
    the adaptive law) or a dict robot name -> callable."""
    if law is None:
        return None
    if callable(law):
        per_robot = [law] * sc.num_robots
    elif isinstance(law, dict):
        unknown = sorted(set(law) - set(sc.robot_names))
        if unknown:
            raise InvalidArgument("law: no robot named %s (robots: %s)"
                                  % (", ".join(map(str, unknown)), ", ".join(sc.robot_names)))
        per_robot = [law.get(n) for n in sc.robot_names]
    else:
        per_robot = list(law)
    out = []
    for k, fn in enumerate(per_robot):
        if fn is not None and not callable(fn):
            raise TypeError("law: entry %d is not callable (%s)" % (k, type(fn).__name__))
        name = getattr(fn, "__name__", type(fn).__name__)
        out.append(None if fn is None else (fn, "python:" + name))
    return out


def run(scenario, engine="auto", threads=1, record=True, progress=None, law=None):
    """Simulates one scenario through ``rendezvous::run_simulation`` and returns a
    :class:`Result`.

    ``scenario``: a :class:`Scenario`, a scenario file path or a dict.
    ``engine``: "auto" (the optimised engine where it supports the scenario, else
    the reference; ``Result.engine_note`` says why), "optimised" (an error where it
    cannot) or "reference". ``threads``: worker threads inside the run.
    ``record=False`` keeps the summary only. ``progress``: None, a callable
    ``(t, duration)`` called about every 0.1 s, or True for a tqdm bar (when tqdm
    is installed). The GIL is released while the run goes.

    ``law``: your own control law (docs/python.md, "Your own law"): a callable
    ``law(obs) -> (tau, theta_hat_dot)`` for every robot, a list with one entry per
    robot (None keeps the adaptive law), or a dict robot name -> callable. ``obs``
    is an :class:`Observation` with Problem 1's information only. Python laws run
    on the reference engine; ``Result.laws`` names the law of each robot.
    A string selects a built-in C++ law for every robot, the scenario key
    ``controller.law`` (one of :data:`LAWS`: "adaptive", "frozen", "known",
    "kinematic"; docs/baselines.md); a bad name raises ScenarioError naming
    ``controller.law``.
    """
    from .batch import progress_callback
    sc = as_scenario(scenario)
    if isinstance(law, str):
        sc = sc.with_overrides("controller.law=" + law)
        law = None
    cb, close = progress_callback(progress, "simulating", "s")
    try:
        handle = _core.run(sc._impl, str(engine), int(threads), bool(record), cb,
                           _laws(law, sc))
    finally:
        close()
    return Result(handle, sc)


__all__ = ["ENGINES", "LAWS", "InvalidArgument", "Observation", "OutputError", "Result", "Scenario",
           "ScenarioError", "ShardFailed", "SweepError", "Table", "__version__", "as_scenario", "run", "run_batch",
           "sweep"]
