"""One run's result: the recorded series as numpy arrays, the summary as a dict."""
import json
import os
import tempfile

import numpy as np

# timeseries.csv's columns (docs/file-formats.md) and the Result attribute of each.
TIMESERIES_COLUMNS = (
    ("t", "t"), ("total_distance_m", "total_distance"), ("rendezvous_flag", "rendezvous_flag"),
    ("active_edges", "active_edges"), ("spread_m", "spread"), ("V", "V"),
    ("V_distance", "V_distance"), ("V_kinetic", "V_kinetic"),
    ("V_estimation", "V_estimation"), ("V_dot", "V_dot"), ("min_clearance_m", "min_clearance"))
# robots.csv's per-robot columns after t, robot, name, model: (prefix or name, attribute).
ROBOT_COLUMNS = (
    ("q_", "q"), ("qd_", "qd"), ("speed_mps", "speed"), ("heading_rad", "heading"),
    ("v_mps", "v"), ("omega_radps", "omega"), ("tau_", "tau"), ("u_", "u"),
    ("theta_hat_", "theta_hat"), ("theta_", "theta"), ("x_", "x"))


class Result:
    """What :func:`rendezvous.run` returns.

    Arrays (``T`` output samples, ``N`` robots, ``d`` = num_dofs; units and meaning
    as the columns of docs/file-formats.md):

    - ``t`` (T,) [s]; ``total_distance`` (T,), sum over edges of |q_i - q_j| (Figs. 5, 10);
      ``rendezvous_flag`` (T,) bool, Delta of (23); ``active_edges`` (T,) int;
      ``spread`` (T,); ``V``, ``V_distance``, ``V_kinetic``, ``V_estimation`` (T,), (7);
      ``V_dot`` (T,), (8) as corrected; ``min_clearance`` (T,), the smallest gap between
      two robots' bodies (docs/bodies.md; NaN with one robot).
    - ``q``, ``qd``, ``tau`` (T, N, d); ``u`` (T, N, U) native inputs; ``theta_hat``
      (T, N, P); ``x`` (T, N, S) physical states; ``speed``, ``heading``, ``v``,
      ``omega`` (T, N). Entries a robot's model does not have (a shorter ``u`` or
      ``theta_hat`` in a mixed team, ``heading`` of a point mass) are NaN, where
      robots.csv leaves the cell empty.
    - ``theta`` (N, P): the true parameters (NaN-padded), for plots against the estimate.

    ``laws`` names each robot's control law ("adaptive", a built-in baseline such as
    "frozen" (docs/baselines.md), or "python:<name>"),
    ``summary`` is summary.json's content as a dict, ``engine`` the engine that ran
    ("optimised" or "reference") and ``engine_note`` why not the optimised one
    (empty otherwise). With ``record=False`` the arrays have T = 0.
    """

    def __init__(self, handle, scenario):
        self._handle = handle
        self.scenario = scenario
        self.engine = handle.engine
        self.engine_note = handle.engine_note
        self.laws = list(handle.laws)
        self.summary = json.loads(handle.summary_json(True))
        for name, array in handle.arrays().items():
            array.flags.writeable = False
            setattr(self, name, array)
        P = self.theta_hat.shape[2]
        theta = np.full((scenario.num_robots, P), np.nan)
        for i, r in enumerate(self.summary["robots"]):
            theta[i, :len(r["theta"])] = r["theta"]
        theta.flags.writeable = False
        self.theta = theta

    @property
    def status(self):
        """"ok", "diverged" or "coincidence"."""
        return self.summary["status"]

    @property
    def robot_names(self):
        return self.scenario.robot_names

    def save(self, directory, timing=True):
        """Writes timeseries.csv, robots.csv, scenario.yaml and summary.json into
        ``directory``, as ``rendezvous run --out DIR --no-plots`` does (timing=False
        writes wall_time_s as null, as --no-timing). Returns the directory."""
        directory = os.fspath(directory)
        self._handle.save(directory, timing)
        return directory

    def report(self, directory, animation=True):
        """Saves the run into ``directory`` and makes its figures, animation and
        report.html there with rendezvous_plot (as ``rendezvous plot DIR``).
        Returns the path of report.html."""
        from rendezvous_plot import cli
        self.save(directory)
        argv = [os.fspath(directory), "-q"] + ([] if animation else ["--no-animation"])
        status = cli.main(argv)
        if status != 0:
            raise RuntimeError("rendezvous_plot failed on %s (exit %d; its error is on stderr)"
                               % (directory, status))
        return os.path.join(os.fspath(directory), "report.html")

    def plot(self, names=None):
        """The paper's figures (rendezvous_plot.figures) as a dict name -> matplotlib
        Figure: trajectories, total_distance, linear_velocity, rendezvous_flag,
        lyapunov, theta_hat, control_inputs (or only ``names``)."""
        import matplotlib
        backend = matplotlib.get_backend()
        from rendezvous_plot import load_run
        from rendezvous_plot.figures import ALL_FIGURES, build_figures
        if matplotlib.get_backend() != backend:
            # rendezvous_plot.figures selects Agg when imported; give a notebook back
            # its own backend (e.g. inline) for the user's next pyplot figures.
            matplotlib.use(backend)
        with tempfile.TemporaryDirectory(prefix="rendezvous_plot_") as d:
            run = load_run(self.save(d, timing=False))
        return build_figures(run, tuple(names) if names else ALL_FIGURES)

    def to_pandas(self, table="timeseries"):
        """A pandas DataFrame with the columns of timeseries.csv (``table="timeseries"``)
        or robots.csv (``table="robots"``, one row per robot per sample, by time then
        robot). Needs pandas (Debian: python3-pandas)."""
        import pandas as pd
        if table == "timeseries":
            return pd.DataFrame({c: getattr(self, a) for c, a in TIMESERIES_COLUMNS})
        if table != "robots":
            raise ValueError("table: expected 'timeseries' or 'robots', got %r" % (table,))
        T, N = self.speed.shape
        cols = {"t": np.repeat(self.t, N), "robot": np.tile(np.arange(N), T),
                "name": np.tile(np.array(self.robot_names, dtype=object), T),
                "model": np.tile(np.array(self.scenario.model_names, dtype=object), T)}
        for key, attr in ROBOT_COLUMNS:
            a = getattr(self, attr)
            if attr == "theta":
                a = np.broadcast_to(a, (T,) + a.shape)
            if key.endswith("_"):
                for k in range(a.shape[2]):
                    cols["%s%d" % (key, k)] = a[:, :, k].reshape(T * N)
            else:
                cols[key] = a.reshape(T * N)
        return pd.DataFrame(cols)

    def __repr__(self):
        return "<rendezvous.Result %s on the %s engine: %s, %d samples, rendezvous_time %s>" % (
            self.scenario.name, self.engine, self.status, len(self.t),
            self.summary.get("rendezvous_time_s"))
