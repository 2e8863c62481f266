"""figures.render(fig, "png") writes what matplotlib's savefig writes, pixel for pixel,
at less cost (issue 18 item 4): RGB when the figure is opaque, RGBA when it is not, the
dpi in the pHYs chunk, and the shared renderer of one size does not carry one figure
into the next."""
import io
import struct
import unittest

import numpy as np
from PIL import Image

import plot_test_support as sup
from rendezvous_plot import load_run
from rendezvous_plot.figures import Look, build_figure, build_figures, render


def pixels(png):
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGBA"))


def savefig_png(fig, look, dpi):
    import matplotlib
    buf = io.BytesIO()
    with matplotlib.rc_context(look.s["rc"]):
        fig.savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()


class PngWriter(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.rd = load_run(sup.synthetic_dir(duration=40.0))

    def check_same_as_savefig(self, look, dpi):
        for name, fig in build_figures(self.rd, look=look).items():
            ours = render(fig, "png", look, dpi)
            theirs = savefig_png(fig, look, dpi)
            a, b = pixels(ours), pixels(theirs)
            self.assertEqual(a.shape, b.shape, name)
            self.assertTrue((a == b).all(), "%s: %d pixels differ from savefig's"
                            % (name, int((a != b).any(axis=2).sum())))
            self.assertEqual(Image.open(io.BytesIO(ours)).mode, "RGB", name)
            k = ours.find(b"pHYs")
            self.assertAlmostEqual(struct.unpack(">I", ours[k + 4:k + 8])[0] * 0.0254, dpi,
                                   delta=1)

    def test_default_style(self):
        self.check_same_as_savefig(Look(dpi=150), 150)

    def test_paper_style_other_dpi(self):
        self.check_same_as_savefig(Look(style="paper", titles=True, dpi=300), 300)

    def test_transparent_figure_keeps_its_alpha(self):
        look = Look()
        fig = build_figure(self.rd, "total_distance", look)
        fig.patch.set_alpha(0.0)
        ours = render(fig, "png", look, 150)
        self.assertEqual(Image.open(io.BytesIO(ours)).mode, "RGBA")
        self.assertTrue((pixels(ours) == pixels(savefig_png(fig, look, 150))).all())

    def test_shared_renderer_does_not_leak_between_figures(self):
        look = Look()
        alone = render(build_figure(self.rd, "total_distance", look), "png", look, 150)
        # a figure of the same size drawn in between, then the first again
        other = build_figure(self.rd, "lyapunov", look)
        again = build_figure(self.rd, "total_distance", look)
        render(other, "png", look, 150)
        self.assertEqual(render(again, "png", look, 150), alone)


if __name__ == "__main__":
    unittest.main()
