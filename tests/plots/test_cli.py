"""The command line: outputs, exit codes and degradation."""
import json
import os
import re
import shutil
import subprocess
import unittest

import plot_test_support as sup


class Degradation(unittest.TestCase):
    def test_not_a_run_dir(self):
        d = sup.temp_dir()
        p = sup.plot_cli([d])
        self.assertEqual(p.returncode, 2)
        self.assertEqual(p.stderr.strip(), "rendezvous plot: error: %s is not a rendezvous run "
                         "output (missing summary.json)" % d)
        self.assertEqual(p.stdout, "")
        self.assertFalse(os.path.exists(os.path.join(d, "figures")))

    def test_missing_csv(self):
        d = sup.temp_dir()
        shutil.copy(os.path.join(sup.synthetic_dir(duration=2.0), "summary.json"), d)
        p = sup.plot_cli([d])
        self.assertEqual(p.returncode, 2)
        self.assertIn("(missing timeseries.csv)", p.stderr)
        self.assertEqual(len(p.stderr.strip().splitlines()), 1)

    def test_not_a_directory(self):
        p = sup.plot_cli([os.path.join(sup.temp_dir(), "nope")])
        self.assertEqual(p.returncode, 2)
        self.assertIn("is not a rendezvous run output", p.stderr)

    def test_corrupt_summary(self):
        d = sup.temp_dir()
        src = sup.synthetic_dir(duration=2.0)
        for f in os.listdir(src):
            if os.path.isfile(os.path.join(src, f)):
                shutil.copy(os.path.join(src, f), d)
        with open(os.path.join(d, "summary.json"), "w") as f:
            f.write("{not json")
        p = sup.plot_cli([d, "--no-animation"])
        self.assertEqual(p.returncode, 2)
        self.assertRegex(p.stderr, r"^rendezvous plot: error: .*summary.json is not valid JSON")

    def test_bad_format_is_usage_error(self):
        p = sup.plot_cli([sup.synthetic_dir(duration=2.0), "--formats", "gif"])
        self.assertEqual(p.returncode, 2)
        self.assertIn("unknown format 'gif'", p.stderr)

    def test_help(self):
        p = sup.plot_cli(["--help"])
        self.assertEqual(p.returncode, 0)
        self.assertIn("exit status", p.stdout)
        self.assertIn("--no-animation", p.stdout)

    def test_missing_matplotlib_is_exit_3(self):
        block = sup.temp_dir()
        os.makedirs(os.path.join(block, "matplotlib"))
        with open(os.path.join(block, "matplotlib", "__init__.py"), "w") as f:
            f.write("raise ImportError('matplotlib blocked by the test')\n")
        d = sup.synthetic_dir(duration=2.0)
        p = sup.plot_cli([d], pythonpath_prefix=block)
        self.assertEqual(p.returncode, 3)
        lines = p.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, p.stderr)
        self.assertTrue(lines[0].startswith("rendezvous plot: warning:"))
        self.assertIn("matplotlib", lines[0])

    def test_missing_matplotlib_still_reports_bad_dir(self):
        block = sup.temp_dir()
        os.makedirs(os.path.join(block, "matplotlib"))
        with open(os.path.join(block, "matplotlib", "__init__.py"), "w") as f:
            f.write("raise ImportError('blocked')\n")
        p = sup.plot_cli([sup.temp_dir()], pythonpath_prefix=block)
        self.assertEqual(p.returncode, 2)

    def test_gif_fallback_without_ffmpeg(self):
        cfg = sup.temp_dir()
        with open(os.path.join(cfg, "matplotlibrc"), "w") as f:
            f.write("animation.ffmpeg_path: /nonexistent/ffmpeg\n")
        d = sup.temp_dir()
        import synthetic_run
        synthetic_run.generate(d, duration=2.0)
        p = sup.plot_cli([d, "--formats", "png"], env_extra={"MPLCONFIGDIR": cfg})
        self.assertEqual(p.returncode, 0, p.stderr)
        warnings = [ln for ln in p.stderr.splitlines() if "warning" in ln]
        self.assertEqual(len(warnings), 1, p.stderr)
        self.assertIn("animation.gif", warnings[0])
        gif = os.path.join(d, "figures", "animation.gif")
        with open(gif, "rb") as f:
            self.assertEqual(f.read(6), b"GIF89a")
        self.assertFalse(os.path.exists(os.path.join(d, "figures", "animation.mp4")))
        with open(os.path.join(d, "report.html")) as f:
            self.assertIn('<img id="animation" alt="animation" src="data:image/gif;base64,',
                          f.read())

    def test_report_without_pyyaml(self):
        block = sup.temp_dir()
        os.makedirs(os.path.join(block, "yaml"))
        with open(os.path.join(block, "yaml", "__init__.py"), "w") as f:
            f.write("raise ImportError('yaml blocked by the test')\n")
        d = sup.temp_dir()
        import synthetic_run
        synthetic_run.generate(d, duration=2.0, event=False)
        p = sup.plot_cli([d, "--no-animation", "--formats", "png"], pythonpath_prefix=block)
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(os.path.join(d, "report.html")) as f:
            text = f.read()
        self.assertIn('<pre id="scenario_yaml">', text)
        self.assertNotIn('id="settings_table"', text)

    def test_incomplete_run_warns_and_plots(self):
        d = sup.temp_dir()
        import synthetic_run
        synthetic_run.generate(d, duration=2.0, event=False, incomplete=True)
        p = sup.plot_cli([d, "--no-animation", "--formats", "png"])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("warning:", p.stderr)
        self.assertIn("INCOMPLETE", p.stderr)
        with open(os.path.join(d, "report.html")) as f:
            self.assertIn("INCOMPLETE run", f.read())


def option_names(help_text):
    """The long options a --help text lists in its option table (--help, --version left
    out); the format of argparse ("  -q, --quiet") and of CLI11 ("  -q,--quiet")."""
    return set(re.findall(r"^\s+(?:-\w,\s*)?(--[a-z][a-z-]*)", help_text, re.M)) \
        - {"--help", "--version"}


class UsageText(unittest.TestCase):
    """The usage text lists exactly the options that exist, in Python and in C++."""

    def test_every_listed_option_is_accepted(self):
        d = sup.synthetic_dir(duration=2.0, event=False)
        help_text = sup.plot_cli(["--help"]).stdout
        names = option_names(help_text)
        self.assertEqual(names, {"--formats", "--dpi", "--style", "--titles", "--no-animation",
                                 "--no-report", "--lyapunov-scale", "--video", "--timing",
                                 "--quiet"})
        p = sup.plot_cli([d, "--formats", "png", "--dpi", "72", "--style", "paper", "--titles",
                          "--no-animation", "--lyapunov-scale", "log", "--video", "link",
                          "--timing", "--quiet"])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertRegex(p.stdout, r"^rendezvous plot: timing: load [\d.]+ s")
        import struct
        with open(os.path.join(d, "figures", "total_distance.png"), "rb") as f:
            data = f.read()
        k = data.find(b"pHYs")
        self.assertAlmostEqual(struct.unpack(">I", data[k + 4:k + 8])[0] * 0.0254, 72, delta=1)

    def test_bad_dpi_is_a_usage_error(self):
        p = sup.plot_cli([sup.synthetic_dir(duration=2.0), "--dpi", "0"])
        self.assertEqual(p.returncode, 2)
        self.assertIn("expected a whole number of dots per inch", p.stderr)

    def test_the_cli_lists_the_same_options(self):
        cli = os.environ.get("RENDEZVOUS_CLI")
        if not cli:
            self.skipTest("the rendezvous CLI is not built")
        cpp = subprocess.run([cli, "plot", "--help"], capture_output=True, text=True)
        self.assertEqual(cpp.returncode, 0, cpp.stderr)
        self.assertEqual(option_names(cpp.stdout), option_names(sup.plot_cli(["--help"]).stdout))
        d = sup.synthetic_dir(duration=2.0, event=False)
        env = dict(os.environ, RENDEZVOUS_PLOT_PYTHONPATH=sup.PYTHONPATH)
        p = subprocess.run([cli, "plot", d, "--formats", "png", "--dpi", "72", "--style",
                            "paper", "--titles", "--no-animation", "--no-report",
                            "--lyapunov-scale", "linear", "--video", "link", "--timing", "-q"],
                           capture_output=True, text=True, env=env, timeout=300)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("timing:", p.stdout)


class FullOutput(unittest.TestCase):
    """The files a plot of the test run leaves behind (the run is plotted by this test
    unless RENDEZVOUS_PLOT_ALREADY_PLOTTED is set by CTest's fixture)."""

    @classmethod
    def setUpClass(cls):
        cls.dir, cls.kind = sup.run_dir()
        if not os.environ.get("RENDEZVOUS_PLOT_ALREADY_PLOTTED"):
            p = sup.plot_cli([cls.dir, "--timing"])
            assert p.returncode == 0, p.stderr
        cls.fig = os.path.join(cls.dir, "figures")

    def test_figure_files(self):
        for name in ("trajectories", "total_distance", "linear_velocity", "rendezvous_flag",
                     "angular_velocity", "lyapunov", "theta_hat", "control_inputs"):
            for ext in ("png", "svg"):
                p = os.path.join(self.fig, "%s.%s" % (name, ext))
                self.assertTrue(os.path.getsize(p) > 1000, p)
            with open(os.path.join(self.fig, name + ".png"), "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
            with open(os.path.join(self.fig, name + ".svg")) as f:
                self.assertIn("<svg", f.read(2000))

    def test_png_dpi_150(self):
        import struct
        with open(os.path.join(self.fig, "total_distance.png"), "rb") as f:
            data = f.read()
        k = data.find(b"pHYs")
        self.assertGreater(k, 0)
        ppm = struct.unpack(">I", data[k + 4:k + 8])[0]
        self.assertAlmostEqual(ppm * 0.0254, 150, delta=1)

    def test_animation_is_browser_h264(self):
        mp4 = os.path.join(self.fig, "animation.mp4")
        if not shutil.which("ffprobe"):
            self.skipTest("ffprobe missing")
        out = subprocess.run(["ffprobe", "-v", "error", "-select_streams", "v:0",
                              "-show_entries", "stream=codec_name,pix_fmt,width,height,nb_frames",
                              "-of", "json", mp4], capture_output=True, text=True, check=True)
        s = json.loads(out.stdout)["streams"][0]
        self.assertEqual(s["codec_name"], "h264")
        self.assertEqual(s["pix_fmt"], "yuv420p")
        self.assertEqual(s["width"] % 2, 0)
        summary = sup.load_summary(self.dir)
        duration = summary["end_time_s"]
        self.assertLessEqual(int(s["nb_frames"]), min(300, 15 * duration + 1))

    def test_report_numbers_in_html(self):
        # the browser test reads the same values from the rendered DOM
        import html.parser

        class P(html.parser.HTMLParser):
            def __init__(self):
                super().__init__()
                self.values = {}

            def handle_starttag(self, tag, attrs):
                a = dict(attrs)
                if "id" in a and "data-value" in a:
                    self.values[a["id"]] = json.loads(a["data-value"])

        p = P()
        with open(os.path.join(self.dir, "report.html")) as f:
            text = f.read()
        p.feed(text)
        s = sup.load_summary(self.dir)
        for k in ("status", "rendezvous_time_s", "final_total_distance_m", "final_spread_m",
                  "rendezvous_reached", "delta_m"):
            self.assertEqual(p.values[k], s[k], k)
        for i, v in enumerate(s["peak_speed_mps"]):
            self.assertEqual(p.values["peak_speed_mps_%d" % i], v)
        self.assertNotRegex(text, r"(src|href)=\"https?:")
        self.assertNotIn("<script src", text)


if __name__ == "__main__":
    unittest.main()
