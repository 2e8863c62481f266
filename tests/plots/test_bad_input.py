"""`rendezvous plot` on run folders that are not what docs/file-formats.md says: exit 2
and one line naming the file and what is wrong (issue 15 item 5), nothing written."""
import json
import os
import shutil
import subprocess
import unittest

import plot_test_support as sup


def broken_copy(edit):
    """A copy of a small synthetic run with `edit(dir)` applied."""
    src = sup.synthetic_dir(duration=2.0)
    d = sup.temp_dir("rv-bad-")
    for f in os.listdir(src):
        if os.path.isfile(os.path.join(src, f)):
            shutil.copy(os.path.join(src, f), d)
    edit(d)
    return d


def rewrite(d, name, fn):
    p = os.path.join(d, name)
    with open(p, "rb") as f:
        data = f.read()
    with open(p, "wb") as f:
        f.write(fn(data))


def edit_summary(fn):
    def edit(d):
        s = sup.load_summary(d)
        fn(s)
        with open(os.path.join(d, "summary.json"), "w") as f:
            json.dump(s, f)
    return edit


class BadRunFolder(unittest.TestCase):
    def check(self, d, expect):
        p = sup.plot_cli([d])
        self.assertEqual(p.returncode, 2, p.stderr)
        lines = p.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, p.stderr)
        self.assertTrue(lines[0].startswith("rendezvous plot: error: %s/" % d), lines[0])
        self.assertRegex(lines[0], expect)
        self.assertFalse(os.path.exists(os.path.join(d, "figures")))
        self.assertFalse(os.path.exists(os.path.join(d, "report.html")))
        return lines[0]

    def test_binary_timeseries(self):
        d = broken_copy(lambda d: rewrite(d, "timeseries.csv",
                                          lambda b: bytes(range(256)) * 40))
        self.check(d, r"timeseries\.csv is not a CSV text file \(binary data at line 1\)$")

    def test_binary_rows_after_a_good_header(self):
        def edit(d):
            rewrite(d, "robots.csv", lambda b: b[:b.index(b"\n") + 1] + b"\x81\xfe\x10"
                    + b",0" * (b[:b.index(b"\n")].count(b",")) + b"\n")
        self.check(broken_copy(edit), r"robots\.csv is not a CSV text file \(binary data at "
                   r"line 2\)$")

    def test_summary_with_wrong_types(self):
        d = broken_copy(edit_summary(lambda s: s.update(delta_m="0.6")))
        self.check(d, r'summary\.json: delta_m must be a finite number or null, got "0.6"$')
        d = broken_copy(edit_summary(lambda s: s["robots"][2].update(name=3)))
        self.check(d, r"summary\.json: robots\[2\]\.name must be a string, got 3$")
        d = broken_copy(edit_summary(lambda s: s["events"][0].update(robot=9)))
        self.check(d, r"summary\.json: events\[0\]\.robot is 9, but the run has robots 0\.\.5$")
        d = broken_copy(edit_summary(lambda s: s["graph"].update(edges=[[0, "1"]])))
        self.check(d, r"summary\.json: graph\.edges\[0\] must be \[i, j\]")

    def test_empty_object_summary(self):
        d = broken_copy(lambda d: rewrite(d, "summary.json", lambda b: b"{}\n"))
        self.check(d, r"summary\.json has no key status$")

    def test_summary_not_an_object(self):
        d = broken_copy(lambda d: rewrite(d, "summary.json", lambda b: b"[1, 2]\n"))
        self.check(d, r"summary\.json is not a JSON object \(got list\)$")

    def test_truncated_last_row(self):
        d = broken_copy(lambda d: rewrite(d, "robots.csv", lambda b: b[:-9]))
        self.check(d, r"robots\.csv: the last row \(line \d+\) is truncated \(no end of line\)$")

    def test_row_of_the_wrong_width(self):
        def edit(d):
            rewrite(d, "timeseries.csv", lambda b: b.replace(b"\n", b",7\n", 3)
                    .replace(b",7\n", b"\n", 2))
        self.check(broken_copy(edit), r"timeseries\.csv line 3 has \d+ cells, the header has \d+$")

    def test_time_running_backwards(self):
        def edit(d):
            def fn(b):
                rows = b.split(b"\n")
                cells = rows[10].split(b",")
                cells[0] = b"0.001"
                rows[10] = b",".join(cells)
                return b"\n".join(rows)
            rewrite(d, "timeseries.csv", fn)
        self.check(broken_copy(edit), r"timeseries\.csv line 11: time runs backwards "
                   r"\(t = 0\.001 after 0\.16\)$")

    def test_robot_rows_out_of_order(self):
        def edit(d):
            def fn(b):
                rows = b.split(b"\n")
                rows[1], rows[40] = rows[40], rows[1]
                return b"\n".join(rows)
            rewrite(d, "robots.csv", fn)
        self.check(broken_copy(edit), r"robots\.csv line \d+: ")

    def test_robot_name_disagrees_with_summary(self):
        d = broken_copy(edit_summary(lambda s: s["robots"][0].update(name="other")))
        self.check(d, r"robots\.csv line 2: robot 0 is tb3_0 \(unicycle\), summary\.json "
                   r"robots\[0\] says other \(unicycle\)$")

    def test_the_cli_exits_2_as_well(self):
        cli = os.environ.get("RENDEZVOUS_CLI")
        if not cli:
            self.skipTest("the rendezvous CLI is not built")
        d = broken_copy(lambda d: rewrite(d, "summary.json", lambda b: b"{}\n"))
        p = subprocess.run([cli, "plot", d], capture_output=True, text=True, timeout=300)
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertEqual(p.stderr.strip(), "rendezvous plot: error: %s/summary.json has no key "
                         "status" % d)


if __name__ == "__main__":
    unittest.main()
