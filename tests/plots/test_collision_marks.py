"""Collisions (docs/bodies.md) in the figures and report.html: each pair of
summary.json collision_pairs is marked at its first contact onset."""
import json
import os
import unittest

import plot_test_support as sup
from rendezvous_plot import load_run
from rendezvous_plot.figures import build_figures
from rendezvous_plot.report import write_report


def with_collisions(src, pairs):
    """A copy of the synthetic run src whose summary.json lists `pairs`."""
    d = sup.temp_dir("rv-collisions-")
    for name in os.listdir(src):
        with open(os.path.join(src, name), "rb") as f, open(os.path.join(d, name), "wb") as g:
            g.write(f.read())
    path = os.path.join(d, "summary.json")
    with open(path) as f:
        s = json.load(f)
    s["collision_mode"] = "ghost"
    s["collisions"] = sum(p["collisions"] for p in pairs)
    s["first_collision_time_s"] = min(p["first_time_s"] for p in pairs) if pairs else None
    s["collision_pairs"] = pairs
    with open(path, "w") as f:
        json.dump(s, f)
    return d


class CollisionMarks(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        src = sup.synthetic_dir(duration=20.0, event=False)
        cls.pairs = [
            {"robots": ["tb3_0", "tb3_2"], "collisions": 2, "first_time_s": 3.5,
             "contact_time_s": 0.4, "max_penetration_m": 0.05},
            {"robots": ["tb3_1", "tb3_4"], "collisions": 1, "first_time_s": 7.25,
             "contact_time_s": 0.1, "max_penetration_m": 0.01},
        ]
        cls.dir = with_collisions(src, cls.pairs)
        cls.rd = load_run(cls.dir)
        cls.figs = build_figures(cls.rd)
        cls.plain = build_figures(load_run(src))

    def marks(self, fig, prefix):
        return [ln for ax in fig.axes for ln in ax.get_lines()
                if (ln.get_gid() or "").startswith(prefix)]

    def test_every_time_plot_marks_every_pair_at_its_first_onset(self):
        for name, fig in self.figs.items():
            if name == "trajectories":
                continue
            for ax in fig.axes:
                got = sorted((ln.get_gid(), float(ln.get_xdata()[0])) for ln in ax.get_lines()
                             if (ln.get_gid() or "").startswith("collision:"))
                self.assertEqual(got, [("collision:0", 3.5), ("collision:1", 7.25)], name)

    def test_trajectories_mark_where_the_pair_touched(self):
        marks = self.marks(self.figs["trajectories"], "collision_at:")
        self.assertEqual([m.get_gid() for m in marks], ["collision_at:0", "collision_at:1"])
        by = {r.name: r for r in self.rd.robots}
        a, b = by["tb3_0"], by["tb3_2"]
        k = int(abs(a.t - 3.5).argmin())
        mid = 0.5 * (a.q[k, :2] + b.q[k, :2])
        self.assertAlmostEqual(float(marks[0].get_xdata()[0]), float(mid[0]), places=12)
        self.assertAlmostEqual(float(marks[0].get_ydata()[0]), float(mid[1]), places=12)

    def test_no_marks_without_collisions(self):
        for fig in self.plain.values():
            self.assertEqual(self.marks(fig, "collision"), [])

    def test_report_lists_the_pairs(self):
        out = os.path.join(self.dir, "report.html")
        write_report(self.rd, out, {})
        with open(out) as f:
            page = f.read()
        self.assertIn('id="collisions_table"', page)
        self.assertIn('id="collision_1" data-robots="tb3_1,tb3_4" data-first-time-s="7.25"', page)
        self.assertIn('<span id="collisions" data-value="3">', page)


if __name__ == "__main__":
    unittest.main()
