"""Paper-ready figures: labels, titles, limit lines, event labels, styles and formats,
checked on the matplotlib objects and in the SVG text (issue 18 item 1)."""
import copy
import re
import unittest

import plot_test_support as sup
from rendezvous_plot import load_run
from rendezvous_plot.figures import Look, build_figures, render, speed_limits


def by_gid(fig, gid):
    return [a for ax in fig.axes for a in list(ax.get_lines()) + list(ax.texts)
            if a.get_gid() == gid]


def all_labels(fig):
    return [t for ax in fig.axes for t in (ax.get_xlabel(), ax.get_ylabel()) if t]


class PaperLabels(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        # the synthetic unicycle run: Burgers with stated limits and a relocation of tb3_5
        cls.rd = load_run(sup.synthetic_dir(duration=40.0))
        cls.figs = build_figures(cls.rd)

    def test_no_titles_by_default_and_titles_on_request(self):
        for name, fig in self.figs.items():
            self.assertEqual([ax.get_title() for ax in fig.axes if ax.get_title()], [], name)
        titled = build_figures(self.rd, titles=True)
        for name, fig in titled.items():
            self.assertIn("synthetic_fixture", fig.axes[0].get_title(), name)
        self.assertIn("Head-point trajectories", titled["trajectories"].axes[0].get_title())

    def test_labels_are_mathtext(self):
        f = self.figs
        self.assertEqual(f["linear_velocity"].axes[0].get_ylabel(), r"linear velocity $v_i$ [m/s]")
        self.assertEqual(f["angular_velocity"].axes[0].get_ylabel(),
                         r"angular velocity $\omega_i$ [rad/s]")
        self.assertEqual(f["total_distance"].axes[0].get_ylabel(),
                         r"total distance $\sum\, \|p_i - p_j\|$ [m]")
        self.assertEqual(f["rendezvous_flag"].axes[0].get_ylabel(), r"$\Delta$")
        self.assertEqual(f["theta_hat"].axes[0].get_ylabel(), r"$\hat m_i$ [kg]")
        self.assertEqual(f["lyapunov"].axes[0].get_ylabel(), r"$V$ [J-like]")
        self.assertIn(r"$\tau_{i,1}$", f["control_inputs"].axes[0].get_ylabel())
        for name, fig in f.items():
            for label in all_labels(fig):
                self.assertNotRegex(label, r"theta_hat|Delta(?!\$)|\|q_i - q_j\|", name)
                self.assertEqual(label.count("$") % 2, 0, label)

    def test_burger_limits_drawn_where_they_apply(self):
        self.assertEqual(speed_limits(self.rd), {"v": (0.22, "model max_linear_speed"),
                                                  "omega": (2.84, "model max_angular_speed")})
        for fig, key, value in ((self.figs["linear_velocity"], "v", 0.22),
                                (self.figs["angular_velocity"], "omega", 2.84)):
            (up,) = by_gid(fig, "limit:%s:+" % key)
            (down,) = by_gid(fig, "limit:%s:-" % key)
            self.assertEqual(list(up.get_ydata()), [value, value])
            self.assertEqual(list(down.get_ydata()), [-value, -value])
            labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
            self.assertIn(r"limit $\pm$%g %s (hardware)" % (value, "m/s" if key == "v"
                                                            else "rad/s"), labels)
        for name in ("total_distance", "rendezvous_flag", "lyapunov", "theta_hat"):
            self.assertFalse([ln for ax in self.figs[name].axes for ln in ax.get_lines()
                              if (ln.get_gid() or "").startswith("limit:")], name)

    def test_enforced_limit_comes_from_realism(self):
        run = copy.copy(self.rd)
        doc = copy.deepcopy(self.rd.scenario_doc)
        doc["realism"] = {"actuation": {"command": "velocity", "max_speed": 0.1}}
        run._scenario_doc = doc
        self.assertEqual(speed_limits(run)["v"], (0.1, "realism.actuation.max_speed"))
        fig = build_figures(run, ["linear_velocity"])["linear_velocity"]
        (up,) = by_gid(fig, "limit:v:+")
        self.assertEqual(list(up.get_ydata()), [0.1, 0.1])
        self.assertIn("(enforced)", up.get_label())

    def test_no_limit_without_a_stated_one(self):
        run = copy.copy(self.rd)
        run._scenario_doc = {"name": "x"}
        self.assertEqual(speed_limits(run), {})
        fig = build_figures(run, ["linear_velocity"])["linear_velocity"]
        self.assertEqual(by_gid(fig, "limit:v:+"), [])

    def test_event_label_keeps_the_name_and_sits_beside_its_line(self):
        for name, fig in self.figs.items():
            if name == "trajectories":
                continue
            render(fig, "png")  # lays out and draws, so extents are final
            renderer = fig.canvas.get_renderer()
            (label,) = by_gid(fig, "event_label:0")
            self.assertEqual(label.get_text(), "relocate tb3_5", name)
            line = [ln for ln in fig.axes[0].get_lines() if ln.get_gid() == "event:0"][0]
            x_line = fig.axes[0].transData.transform((line.get_xdata()[0], 0))[0]
            box = label.get_window_extent(renderer)
            gap = min(abs(box.x0 - x_line), abs(box.x1 - x_line))
            self.assertFalse(box.x0 < x_line < box.x1, "%s: the label covers its line" % name)
            self.assertLess(gap, 8, "%s: the label is %g px from its line" % (name, gap))
            ax_box = fig.axes[0].get_window_extent(renderer)
            self.assertGreater(box.y1, ax_box.y1 - 0.25 * ax_box.height, name)

    def test_svg_holds_the_text(self):
        svg = render(self.figs["linear_velocity"], "svg").decode()
        self.assertIn("relocate tb3_5", svg)
        self.assertIn("linear velocity", svg)
        self.assertIn("tb3_0", svg)
        self.assertNotIn("<dc:date>", svg)  # the same run gives the same file
        pdf = render(self.figs["linear_velocity"], "pdf")
        self.assertTrue(pdf.startswith(b"%PDF"))

    def test_same_figure_same_bytes(self):
        a = render(build_figures(self.rd, ["total_distance"])["total_distance"], "svg")
        b = render(build_figures(self.rd, ["total_distance"])["total_distance"], "svg")
        self.assertEqual(a, b)

    def test_paper_style(self):
        look = Look(style="paper")
        figs = build_figures(self.rd, ["linear_velocity", "trajectories"], look=look)
        fig = figs["linear_velocity"]
        self.assertAlmostEqual(fig.get_figwidth(), 3.5)
        self.assertLessEqual(figs["trajectories"].get_figwidth(), 3.5)
        ylabel = fig.axes[0].yaxis.label
        self.assertEqual(ylabel.get_fontproperties().get_math_fontfamily(), "stix")
        self.assertIn("serif", ylabel.get_fontfamily())
        self.assertEqual(ylabel.get_fontsize(), 8)
        png = render(fig, "png", look, dpi=300)
        width = int.from_bytes(png[16:20], "big")
        self.assertEqual(width, 3.5 * 300)
        default = build_figures(self.rd, ["linear_velocity"])["linear_velocity"]
        self.assertGreater(default.get_figwidth(), 6)

    def test_unknown_style_is_refused(self):
        with self.assertRaisesRegex(ValueError, "unknown style 'poster'"):
            Look(style="poster")


class ModelWording(unittest.TestCase):
    def test_point_masses_are_not_head_points(self):
        run = load_run(sup.synthetic_dir(model="point_mass", duration=4.0, event=False))
        figs = build_figures(run, titles=True)
        self.assertNotIn("angular_velocity", figs)  # no heading, no omega
        title = figs["trajectories"].axes[0].get_title()
        self.assertIn("Point-mass trajectories", title)
        self.assertNotIn("Head", title)
        self.assertIn(r"\|q_i - q_j\|", figs["total_distance"].axes[0].get_ylabel())
        self.assertIn(r"speed $\|\dot q_i\|$", figs["linear_velocity"].axes[0].get_ylabel())
        self.assertEqual(speed_limits(run), {})

    def test_arms_are_joint_space(self):
        run = load_run(sup.synthetic_dir(model="two_link_arm", duration=4.0, event=False))
        figs = build_figures(run, ["trajectories", "total_distance"], titles=True)
        self.assertIn("Joint-space trajectories", figs["trajectories"].axes[0].get_title())
        self.assertTrue(figs["total_distance"].axes[0].get_ylabel().endswith("[rad]"))
        self.assertTrue(re.search(r"\$q_\{i,1\}\$ \[rad\]",
                                  figs["trajectories"].axes[0].get_xlabel()))


if __name__ == "__main__":
    unittest.main()
