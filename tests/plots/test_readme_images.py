"""The README shows Experiment 1's paper figures as the current code draws them
(issue 18): the files it references are docs/images/experiment1_<figure>.png, and
their pixels are those of the figures plotted from a fresh
`rendezvous run scenarios/experiment1.yaml` (regenerate: scripts/readme_images.sh)."""
import os
import re
import subprocess
import unittest

import numpy as np

import plot_test_support as sup
from rendezvous_plot import load_run
from rendezvous_plot.figures import PAPER_FIGURES, Look, build_figure, render

ROOT = os.path.normpath(os.path.join(sup.HERE, "..", ".."))


def pixels(png):
    import io
    from PIL import Image
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGBA"))


class ReadmeImages(unittest.TestCase):
    def setUp(self):
        with open(os.path.join(ROOT, "README.md")) as f:
            self.refs = re.findall(r"\]\((docs/images/[^)\s]+)\)", f.read())

    def test_readme_shows_the_paper_figures_of_experiment1(self):
        self.assertEqual(self.refs, ["docs/images/experiment1_%s.png" % n
                                     for n in PAPER_FIGURES])
        for ref in self.refs:
            size = os.path.getsize(os.path.join(ROOT, ref))
            self.assertLess(size, 100_000, "%s is %d bytes; keep README images small"
                            % (ref, size))

    def test_images_are_what_the_current_code_draws(self):
        cli = os.environ.get("RENDEZVOUS_CLI")
        if not cli:
            self.skipTest("RENDEZVOUS_CLI not set (the command line is not built)")
        d = os.path.join(sup.temp_dir(), "experiment1")
        subprocess.run([cli, "run", os.path.join(ROOT, "scenarios", "experiment1.yaml"),
                        "--out", d, "--no-plots", "--no-timing", "-q"], check=True)
        run = load_run(d)
        look = Look()  # the options `rendezvous run` plots with
        for ref in self.refs:
            name = re.match(r"docs/images/experiment1_(\w+)\.png", ref).group(1)
            drawn = pixels(render(build_figure(run, name, look), "png", look, 150))
            with open(os.path.join(ROOT, ref), "rb") as f:
                shown = pixels(f.read())
            self.assertEqual(drawn.shape, shown.shape, ref)
            self.assertTrue((drawn == shown).all(),
                            "%s differs from what the code draws now (%d pixels); run "
                            "scripts/readme_images.sh" % (ref, int((drawn != shown).any(
                                axis=2).sum())))


if __name__ == "__main__":
    unittest.main()
