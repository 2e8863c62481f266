"""Content of the figures, checked on the Figure objects the builders return."""
import os
import unittest

import numpy as np

import plot_test_support as sup
from rendezvous_plot import load_run
from rendezvous_plot.figures import ALL_FIGURES, build_figures


def lines_by_gid(fig, prefix):
    out = []
    for ax in fig.axes:
        out += [ln for ln in ax.get_lines() if (ln.get_gid() or "").startswith(prefix)]
    return out


class FigureContent(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir, cls.kind = sup.run_dir()
        cls.rd = load_run(cls.dir)
        cls.summary = sup.load_summary(cls.dir)
        cls.figs = build_figures(cls.rd)
        cls.names = [r["name"] for r in cls.summary["robots"]]
        cls.ts_rows = sup.csv_rows(os.path.join(cls.dir, "timeseries.csv"))

    def test_all_figures_built(self):
        self.assertEqual(list(self.figs), list(ALL_FIGURES))

    def test_run_read_completely(self):
        n = len(self.names)
        self.assertEqual(len(self.rd.robots), n)
        self.assertEqual(self.rd.robots_rows, n * self.ts_rows)
        for r in self.rd.robots:
            self.assertEqual(len(r.t), self.ts_rows)

    def test_total_distance_has_every_sample(self):
        (ln,) = lines_by_gid(self.figs["total_distance"], "total_distance")
        x, y = ln.get_data()
        self.assertEqual(len(x), self.ts_rows)
        self.assertAlmostEqual(float(y[-1]), self.summary["final_total_distance_m"], places=9)
        self.assertIn("[m]", self.figs["total_distance"].axes[0].get_ylabel())

    def test_one_trajectory_per_robot_and_markers(self):
        fig = self.figs["trajectories"]
        ax = fig.axes[0]
        traj = lines_by_gid(fig, "traj:")
        self.assertEqual([ln.get_gid() for ln in traj], ["traj:" + n for n in self.names])
        self.assertEqual(len(lines_by_gid(fig, "start:")), len(self.names))
        self.assertEqual(len(lines_by_gid(fig, "end:")), len(self.names))
        for ln in lines_by_gid(fig, "start:"):
            self.assertEqual(ln.get_marker(), "o")
        for ln in lines_by_gid(fig, "end:"):
            self.assertEqual(ln.get_marker(), "x")
        self.assertEqual(len(lines_by_gid(fig, "edge:")), len(self.summary["graph"]["edges"]))
        self.assertEqual(ax.get_aspect(), 1.0)
        # the end marker sits on the last head point of robots.csv
        for r in self.rd.robots:
            (end,) = lines_by_gid(fig, "end:" + r.name)
            np.testing.assert_allclose(end.get_xydata()[0], r.q[-1, :2])

    def test_experiment2_dashed_before_solid_after(self):
        if not self.summary["events"]:
            self.skipTest("run has no event")
        fig = self.figs["trajectories"]
        t_ev = self.summary["events"][0]["time_s"]
        before = lines_by_gid(fig, "traj_before:")
        self.assertEqual(len(before), len(self.names))
        for ln in before:
            self.assertEqual(ln.get_linestyle(), "--")
        for ln in lines_by_gid(fig, "traj:"):
            self.assertEqual(ln.get_linestyle(), "-")
        r0 = self.rd.robots[0]
        n_before = int(np.sum(r0.t < t_ev))
        self.assertEqual(len(lines_by_gid(fig, "traj_before:" + r0.name)[0].get_xdata()),
                         n_before)
        self.assertEqual(len(lines_by_gid(fig, "traj:" + r0.name)[0].get_xdata()),
                         len(r0.t) - n_before)

    def test_event_line_in_every_time_plot(self):
        events = self.summary["events"]
        if not events:
            self.skipTest("run has no event")
        if self.summary.get("scenario") in ("experiment2_ideal", "synthetic_fixture"):
            self.assertEqual(events[0]["time_s"], 28.0)
        robot = self.names[events[0]["robot"]]
        for name, fig in self.figs.items():
            if name == "trajectories":
                continue
            for ax in fig.axes:
                ev = lines_by_gid(type("F", (), {"axes": [ax]}), "event:0")
                self.assertEqual(len(ev), 1, "%s lacks the event line" % name)
                self.assertEqual(list(ev[0].get_xdata()), [events[0]["time_s"]] * 2)
                self.assertEqual(ev[0].get_linestyle(), "--")
            labels = [t.get_text().strip() for ax in fig.axes for t in ax.texts
                      if (t.get_gid() or "").startswith("event_label:0")]
            self.assertIn("relocate " + robot, labels, name)

    def test_legends_name_the_robots(self):
        for name in ("trajectories", "linear_velocity", "theta_hat", "control_inputs"):
            fig = self.figs[name]
            leg = fig.axes[0].get_legend()
            self.assertIsNotNone(leg, name)
            labels = [t.get_text() for t in leg.get_texts()
                      if not t.get_text().startswith("limit ")]  # the speed limit line
            self.assertEqual([lab.split(" (")[0] for lab in labels], self.names, name)

    def test_linear_velocity_is_v_for_unicycles(self):
        fig = self.figs["linear_velocity"]
        for r in self.rd.robots:
            (ln,) = lines_by_gid(fig, "speed:" + r.name)
            expect = r.v if (r.is_unicycle and r.v is not None) else r.speed
            np.testing.assert_array_equal(ln.get_ydata(), expect)
        if all(r.model == "unicycle" for r in self.rd.robots):
            self.assertEqual(fig.axes[0].get_ylabel(), r"linear velocity $v_i$ [m/s]")
            peaks = self.summary["peak_speed_mps"]
            for r, p in zip(self.rd.robots, peaks):
                self.assertLessEqual(float(np.nanmax(np.abs(r.speed))), p * (1 + 1e-12) + 1e-12)

    def test_rendezvous_flag_is_a_step_plot(self):
        (ln,) = lines_by_gid(self.figs["rendezvous_flag"], "flag")
        self.assertEqual(ln.get_drawstyle(), "steps-post")
        self.assertEqual(len(ln.get_xdata()), self.ts_rows)
        self.assertTrue(set(np.unique(ln.get_ydata())) <= {0.0, 1.0})

    def test_lyapunov_parts(self):
        fig = self.figs["lyapunov"]
        gids = [ln.get_gid() for ln in fig.axes[0].get_lines()]
        for g in ("V", "V_distance", "V_kinetic", "V_estimation"):
            self.assertIn(g, gids)
        v = self.rd.ts["V"]
        s = sum(self.rd.ts[c] for c in ("V_distance", "V_kinetic", "V_estimation"))
        np.testing.assert_allclose(v, s, rtol=1e-9, atol=1e-9)
        log = build_figures(self.rd, ["lyapunov"], lyapunov_scale="log")["lyapunov"]
        self.assertEqual(log.axes[0].get_yscale(), "log")

    def test_theta_hat_against_truth(self):
        fig = self.figs["theta_hat"]
        params = []
        for r in self.summary["robots"]:
            params += [p for p in r["param_names"] if p not in params]
        self.assertEqual(len(fig.axes), len(params))
        for r in self.summary["robots"]:
            for k, p in enumerate(r["param_names"]):
                (est,) = lines_by_gid(fig, "theta_hat:%s:%s" % (r["name"], p))
                (true,) = lines_by_gid(fig, "theta:%s:%s" % (r["name"], p))
                self.assertEqual(true.get_linestyle(), "--")
                self.assertEqual(est.get_color(), true.get_color())
                self.assertEqual(list(true.get_ydata()), [r["theta"][k]] * 2)
                self.assertEqual(len(est.get_xdata()), self.ts_rows)

    def test_control_inputs_per_robot(self):
        fig = self.figs["control_inputs"]
        for n in self.names:
            self.assertTrue(lines_by_gid(fig, "tau0:" + n))

    def test_axis_labels_have_units(self):
        for name, fig in self.figs.items():
            for ax in fig.axes:
                if ax.get_xlabel():
                    self.assertRegex(ax.get_xlabel(), r"\[.+\]", name)
            self.assertRegex(fig.axes[0].get_ylabel(), r"\[.+\]|^\$\\Delta\$$|\\hat", name)


class OtherModels(unittest.TestCase):
    """Synthetic teams of the other models: labels and projections."""

    def test_arm_axes_are_joint_angles(self):
        run = load_run(sup.synthetic_dir(model="two_link_arm", duration=4.0, event=False))
        figs = build_figures(run, ["trajectories", "linear_velocity", "theta_hat"])
        ax = figs["trajectories"].axes[0]
        self.assertEqual((ax.get_xlabel(), ax.get_ylabel()),
                         (r"$q_{i,1}$ [rad]", r"$q_{i,2}$ [rad]"))
        self.assertIn(r"speed $\|\dot q_i\|$ [rad/s]",
                      figs["linear_velocity"].axes[0].get_ylabel())
        self.assertEqual(len(figs["theta_hat"].axes), 5)
        self.assertFalse(lines_by_gid(figs["trajectories"], "traj_before:"))

    def test_point_mass_3d_is_projected(self):
        run = load_run(sup.synthetic_dir(model="point_mass3", duration=4.0, event=False))
        fig = build_figures(run, ["trajectories"], titles=True)["trajectories"]
        self.assertIn("x-y projection", fig.axes[0].get_title())
        self.assertEqual(len(lines_by_gid(fig, "traj:")), 6)
        for ln in lines_by_gid(fig, "traj:"):
            self.assertEqual(ln.get_xydata().shape[1], 2)
        self.assertIsNone(run.robots[0].heading)


if __name__ == "__main__":
    unittest.main()
