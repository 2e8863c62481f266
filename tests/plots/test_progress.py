"""Progress of `rendezvous plot` (rendezvous_plot/progress.py and the command line)."""
import io
import re
import time
import unittest

import plot_test_support as sup
from rendezvous_plot.progress import Progress, format_seconds


class Stream(io.StringIO):
    def __init__(self, tty):
        super().__init__()
        self._tty = tty

    def isatty(self):
        return self._tty


class ProgressLines(unittest.TestCase):
    def test_terminal_line_has_percentage_and_eta(self):
        s = Stream(True)
        p = Progress("rendezvous plot", stream=s, delay=0.0, tty_interval=0.01)
        step = p.start("animation", 300, "frames")
        fig = p.start("figures", 8)
        p.set(step, 150)
        p.advance(fig, 2)
        text = p.line(now=step.start + 3.0)
        # 150 frames in 3 s: 150 more take 3 s; 2 figures in 3 s: 6 more take 9 s
        self.assertEqual(text, "rendezvous plot: animation 150/300 frames  50%, "
                               "figures 2/8  25%, ETA 9.0 s")
        time.sleep(0.1)
        p.finish(step)
        p.finish(fig)
        p.close()
        out = s.getvalue()
        self.assertTrue(out.startswith("\rrendezvous plot: "), out[:80])
        self.assertNotIn("\n", out)          # one line, rewritten in place
        self.assertTrue(out.endswith("\r"))  # and erased at the end

    def test_log_gets_plain_lines_every_interval(self):
        s = Stream(False)
        p = Progress("rendezvous plot", stream=s, delay=0.0, log_interval=0.05)
        step = p.start("figures", 4)
        for _ in range(4):
            time.sleep(0.08)
            p.advance(step)
        p.finish(step)
        p.close()
        lines = s.getvalue().splitlines()
        self.assertGreaterEqual(len(lines), 2, lines)
        self.assertNotIn("\r", s.getvalue())
        for line in lines:
            self.assertRegex(line, r"^rendezvous plot: figures \d/4 +\d+%")

    def test_nothing_before_the_delay_nor_when_quiet(self):
        s = Stream(True)
        p = Progress("x", stream=s, delay=10.0, tty_interval=0.01)
        p.start("figures", 4)
        time.sleep(0.1)
        p.close()
        self.assertEqual(s.getvalue(), "")
        q = Stream(True)
        p = Progress("x", stream=q, quiet=True, delay=0.0)
        p.start("figures", 4)
        time.sleep(0.05)
        p.close()
        self.assertEqual(q.getvalue(), "")

    def test_format_seconds(self):
        self.assertEqual(format_seconds(2.34), "2.3 s")
        self.assertEqual(format_seconds(42.4), "42 s")
        self.assertEqual(format_seconds(173), "2m53s")


class CommandLineProgress(unittest.TestCase):
    def test_quiet_prints_nothing_and_log_gets_lines(self):
        d = sup.temp_dir()
        import synthetic_run
        synthetic_run.generate(d, duration=8.0)
        p = sup.plot_cli([d, "-q"])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual((p.stdout, p.stderr), ("", ""))
        # stderr is a pipe here: plain lines; the test shortens the interval
        p = sup.plot_cli([d], env_extra={"RENDEZVOUS_PLOT_PROGRESS_INTERVAL": "0.05"})
        self.assertEqual(p.returncode, 0, p.stderr)
        lines = p.stderr.splitlines()
        self.assertTrue(lines, "no progress line")
        for line in lines:
            self.assertRegex(line, r"^rendezvous plot: (animation|figures|report) \d+/\d+")
        self.assertTrue(any(re.search(r"figures \d+/8", ln) for ln in lines), lines)


if __name__ == "__main__":
    unittest.main()
