"""report.html in headless Chromium, from file://, driven over the DevTools protocol.

Why CDP (tests/plots/cdp.py, --remote-debugging-pipe) and not --dump-dom plus
--enable-logging=stderr: Chromium's stderr is full of unrelated ERROR lines
(D-Bus, GPU) in a container, so scanning it for console errors is fragile; CDP
reports console messages, uncaught exceptions, log entries and failed loads as
structured events, and needs no TCP port.
"""
import json
import os
import unittest

import cdp
import plot_test_support as sup

CHECK_JS = r"""
(async () => {
  const v = document.getElementById("animation");
  if (v && v.tagName === "VIDEO" && v.readyState < 1) {
    await new Promise(res => {
      v.addEventListener("loadedmetadata", res, {once: true});
      v.addEventListener("error", res, {once: true});
      setTimeout(res, 8000);
    });
  }
  const imgs = [...document.images];
  await Promise.all(imgs.map(i => i.complete ? null : new Promise(r => {
    i.addEventListener("load", r); i.addEventListener("error", r); })));
  const values = {};
  document.querySelectorAll("[id][data-value]").forEach(e => {
    values[e.id] = JSON.parse(e.dataset.value); });
  const events = [...document.querySelectorAll("tr[id^=event_]")].map(e => ({
    time_s: JSON.parse(e.dataset.timeS), robot: JSON.parse(e.dataset.robot),
    lost: JSON.parse(e.dataset.lost), regained_time_s: JSON.parse(e.dataset.regainedTimeS)}));
  const r = {
    images: imgs.map(i => ({id: i.id, w: i.naturalWidth, h: i.naturalHeight})),
    video: v ? {tag: v.tagName, readyState: v.readyState, duration: v.duration,
                error: v.error ? v.error.code : null, width: v.videoWidth} : null,
    values: values, events: events,
    robots: [...document.querySelectorAll("tr[id^=robot_]")].map(e => e.dataset.name),
    scenario_yaml: (document.getElementById("scenario_yaml") || {}).textContent || null,
  };
  const pre = document.createElement("pre");
  pre.id = "selftest"; pre.textContent = JSON.stringify(r);
  document.body.appendChild(pre);
  return r;
})()
"""


@unittest.skipUnless(cdp.find_chromium(), "chromium not installed")
class ReportInBrowser(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir, cls.kind = sup.run_dir()
        report = os.path.join(cls.dir, "report.html")
        if not os.environ.get("RENDEZVOUS_PLOT_ALREADY_PLOTTED") or not os.path.exists(report):
            p = sup.plot_cli([cls.dir, "-q"])
            assert p.returncode == 0, p.stderr
        cls.summary = sup.load_summary(cls.dir)
        cls.screenshot = os.path.join(sup.out_dir(), "report_screenshot.png")
        cls.full = os.path.join(sup.out_dir(), "report_fullpage.png")
        with cdp.Browser() as b:
            sid = b.new_page(1280, 1800)
            b.navigate(sid, "file://" + os.path.abspath(report))
            cls.result = b.evaluate(sid, CHECK_JS, timeout=30)
            b.screenshot(sid, cls.screenshot)
            b.screenshot(sid, cls.full, full_page=True)
            cls.problems = b.problems(sid)
            cls.requests = b.requests(sid)
            # negative control: the same checks must see a broken page's errors
            bad = os.path.join(sup.out_dir(), "broken_page.html")
            with open(bad, "w") as f:
                f.write('<!DOCTYPE html><html><head><link rel="icon" href="data:,"></head>'
                        '<body><img id="x" src="missing.png"><script>console.error("boom");'
                        'undefinedFunction();</script></body></html>')
            sid2 = b.new_page(400, 300)
            b.navigate(sid2, "file://" + bad)
            cls.bad_images = b.evaluate(sid2, "[...document.images].map(i => i.naturalWidth)")
            cls.bad_problems = b.problems(sid2)
        with open(os.path.join(sup.out_dir(), "report_selftest.json"), "w") as f:
            json.dump(cls.result, f, indent=1)

    def test_no_console_errors_or_failed_loads(self):
        self.assertEqual(self.problems, [])

    def test_detector_sees_errors_of_a_broken_page(self):
        text = "\n".join(self.bad_problems)
        self.assertIn("boom", text)
        self.assertIn("exception", text)
        self.assertEqual(self.bad_images, [0])

    def test_offline(self):
        for url in self.requests:
            self.assertRegex(url, r"^(file|data):", url[:80])

    def test_images_decoded(self):
        imgs = self.result["images"]
        ids = [i["id"] for i in imgs]
        for name in ("trajectories", "total_distance", "linear_velocity", "rendezvous_flag",
                     "lyapunov", "theta_hat", "control_inputs"):
            self.assertIn("fig-" + name, ids)
        for i in imgs:
            self.assertGreater(i["w"], 0, i["id"])

    def test_video_metadata_loaded(self):
        v = self.result["video"]
        self.assertIsNotNone(v, "no #animation element")
        if v["tag"] == "IMG":  # GIF fallback
            return
        self.assertIsNone(v["error"])
        self.assertGreaterEqual(v["readyState"], 1)
        self.assertGreater(v["duration"], 0)
        self.assertGreater(v["width"], 0)

    def test_summary_numbers_match(self):
        vals = self.result["values"]
        s = self.summary
        for k in ("status", "complete", "end_time_s", "rendezvous_reached", "rendezvous_time_s",
                  "rendezvous_at_end", "final_total_distance_m", "final_spread_m", "delta_m",
                  "edge_switches", "steps"):
            self.assertEqual(vals[k], s[k], k)
        for i, v in enumerate(s["peak_speed_mps"]):
            self.assertEqual(vals["peak_speed_mps_%d" % i], v)
        for i, v in enumerate(s["max_theta_hat_norm"]):
            self.assertEqual(vals["max_theta_hat_norm_%d" % i], v)
        self.assertEqual(vals["graph_edge_count"], len(s["graph"]["edges"]))
        self.assertEqual(self.result["robots"], [r["name"] for r in s["robots"]])
        self.assertEqual(self.result["events"], [
            {k: e.get(k) for k in ("time_s", "robot", "lost", "regained_time_s")}
            for e in s["events"]])

    def test_scenario_shown(self):
        with open(os.path.join(self.dir, "scenario.yaml")) as f:
            self.assertEqual(self.result["scenario_yaml"], f.read())

    def test_screenshot_written(self):
        with open(self.screenshot, "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")


if __name__ == "__main__":
    unittest.main()
