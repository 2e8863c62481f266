"""Minimal Chrome DevTools Protocol client over --remote-debugging-pipe (stdlib only).

The pipe transport needs no TCP port and no websocket: Chromium reads NUL-terminated
JSON commands from fd 3 and writes NUL-terminated JSON replies/events to fd 4.
"""
import base64
import fcntl
import json
import os
import select
import shutil
import subprocess
import tempfile
import time

CHROMIUM_FLAGS = [
    "--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--disable-default-apps", "--disable-extensions", "--mute-audio",
    "--no-default-browser-check", "--remote-debugging-pipe",
]


def find_chromium():
    for name in (os.environ.get("CHROMIUM"), "chromium", "chromium-browser", "google-chrome"):
        if name and shutil.which(name):
            return shutil.which(name)
    return None


class CDPError(Exception):
    pass


class Browser:
    def __init__(self, exe=None, timeout=60.0):
        self.exe = exe or find_chromium()
        if not self.exe:
            raise CDPError("no chromium executable found")
        self.timeout = timeout
        self.profile = tempfile.mkdtemp(prefix="rv-chromium-")
        to_chrome_r, self._w = os.pipe()
        self._r, from_chrome_w = os.pipe()
        # the child must see the pipes as fds 3 and 4: move them above 10 first so the
        # two dup2 calls cannot clobber each other, then keep 3 and 4 open (pass_fds)
        def child_setup():
            a = fcntl.fcntl(to_chrome_r, fcntl.F_DUPFD, 10)
            b = fcntl.fcntl(from_chrome_w, fcntl.F_DUPFD, 10)
            os.dup2(a, 3)
            os.dup2(b, 4)
        self.stderr_path = os.path.join(self.profile, "chromium-stderr.log")
        self._stderr = open(self.stderr_path, "wb")
        self.proc = subprocess.Popen(
            [self.exe] + CHROMIUM_FLAGS + ["--user-data-dir=" + self.profile, "about:blank"],
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=self._stderr,
            preexec_fn=child_setup, pass_fds=(3, 4, to_chrome_r, from_chrome_w))
        os.close(to_chrome_r)
        os.close(from_chrome_w)
        self._buf = b""
        self._id = 0
        self.events = []

    # -- transport
    def _send(self, msg):
        data = json.dumps(msg).encode() + b"\0"
        while data:
            n = os.write(self._w, data)
            data = data[n:]

    def _recv(self, deadline):
        while b"\0" not in self._buf:
            left = deadline - time.monotonic()
            if left <= 0:
                raise CDPError("timed out waiting for chromium")
            r, _, _ = select.select([self._r], [], [], left)
            if r:
                chunk = os.read(self._r, 1 << 20)
                if not chunk:
                    raise CDPError("chromium closed the pipe (exit %s): %s"
                                   % (self.proc.poll(), self.stderr_tail()))
                self._buf += chunk
        msg, self._buf = self._buf.split(b"\0", 1)
        return json.loads(msg)

    def stderr_tail(self, n=2000):
        try:
            with open(self.stderr_path, "rb") as f:
                return f.read()[-n:].decode(errors="replace")
        except OSError:
            return ""

    def call(self, method, params=None, session=None, timeout=None):
        self._id += 1
        msg = {"id": self._id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        self._send(msg)
        deadline = time.monotonic() + (timeout or self.timeout)
        while True:
            m = self._recv(deadline)
            if m.get("id") == self._id:
                if "error" in m:
                    raise CDPError("%s: %s" % (method, m["error"]))
                return m.get("result", {})
            self.events.append(m)

    def wait_event(self, method, session=None, timeout=None):
        deadline = time.monotonic() + (timeout or self.timeout)
        for m in self.events:
            if m.get("method") == method and (session is None or m.get("sessionId") == session):
                return m
        while True:
            m = self._recv(deadline)
            self.events.append(m)
            if m.get("method") == method and (session is None or m.get("sessionId") == session):
                return m

    # -- helpers
    def new_page(self, width=1280, height=1800):
        tid = self.call("Target.createTarget", {"url": "about:blank"})["targetId"]
        sid = self.call("Target.attachToTarget", {"targetId": tid, "flatten": True})["sessionId"]
        for dom in ("Page", "Runtime", "Log", "Network"):
            self.call(dom + ".enable", session=sid)
        self.call("Emulation.setDeviceMetricsOverride", {"width": width, "height": height,
                  "deviceScaleFactor": 1, "mobile": False}, session=sid)
        return sid

    def navigate(self, sid, url):
        self.call("Page.navigate", {"url": url}, session=sid)
        self.wait_event("Page.loadEventFired", session=sid)

    def evaluate(self, sid, expression, timeout=None):
        r = self.call("Runtime.evaluate", {"expression": expression, "awaitPromise": True,
                      "returnByValue": True}, session=sid, timeout=timeout)
        if "exceptionDetails" in r:
            raise CDPError("evaluate failed: %s" % r["exceptionDetails"])
        return r["result"].get("value")

    def screenshot(self, sid, path, full_page=False):
        params = {"format": "png"}
        if full_page:
            m = self.call("Page.getLayoutMetrics", session=sid)
            size = m.get("cssContentSize") or m["contentSize"]
            params.update({"captureBeyondViewport": True, "clip": {
                "x": 0, "y": 0, "width": size["width"], "height": size["height"], "scale": 0.5}})
        data = self.call("Page.captureScreenshot", params, session=sid)["data"]
        with open(path, "wb") as f:
            f.write(base64.b64decode(data))
        return path

    def problems(self, sid=None):
        """Console errors, uncaught exceptions, error log entries and failed loads."""
        out = []
        for m in self.events:
            if sid and m.get("sessionId") not in (sid, None):
                continue
            meth, p = m.get("method"), m.get("params", {})
            if meth == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                out.append("console.%s: %s" % (p["type"], [a.get("value", a.get("description"))
                                                          for a in p.get("args", [])]))
            elif meth == "Runtime.exceptionThrown":
                out.append("exception: %s" % p.get("exceptionDetails", {}).get("text"))
            elif meth == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
                out.append("log: %s %s" % (p["entry"].get("text"), p["entry"].get("url", "")))
            elif meth == "Network.loadingFailed" and not p.get("canceled"):
                out.append("load failed: %s %s" % (p.get("errorText"), p.get("requestId")))
        return out

    def requests(self, sid=None):
        return [m["params"]["request"]["url"] for m in self.events
                if m.get("method") == "Network.requestWillBeSent"
                and (sid is None or m.get("sessionId") == sid)]

    def close(self):
        try:
            self.call("Browser.close", timeout=10)
        except (CDPError, OSError):
            pass
        try:
            self.proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        for fd in (self._r, self._w):
            try:
                os.close(fd)
            except OSError:
                pass
        self._stderr.close()
        shutil.rmtree(self.profile, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
