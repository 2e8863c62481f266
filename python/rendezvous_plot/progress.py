"""Progress of the plotting steps on stderr (figures, animation, report).

On a terminal: one line rewritten in place with each running step's count, percentage
and the estimated time left, shown once a step has run for `delay` seconds. Not a
terminal (a batch job's log): one plain line every `log_interval` seconds. Quiet:
nothing. A background thread draws, so a step only calls `advance`.
"""
import sys
import threading
import time


def format_seconds(s):
    if s < 60:
        return "%.0f s" % s if s >= 10 else "%.1f s" % s
    m, s = divmod(int(round(s)), 60)
    return "%dm%02ds" % (m, s)


class Step:
    def __init__(self, name, total, unit):
        self.name = name
        self.total = max(1, total)
        self.unit = unit
        self.done = 0
        self.start = time.monotonic()
        self.end = None

    def eta(self, now):
        if self.end is not None:
            return 0.0
        if self.done <= 0:
            return None
        return (now - self.start) / self.done * (self.total - self.done)

    def text(self):
        unit = (" " + self.unit) if self.unit else ""
        return "%s %d/%d%s %3.0f%%" % (self.name, self.done, self.total, unit,
                                       100.0 * self.done / self.total)


class Progress:
    def __init__(self, prog, stream=None, quiet=False, delay=1.0, tty_interval=0.2,
                 log_interval=3.0, tty=None):
        self.prog = prog
        self.stream = stream or sys.stderr
        self.quiet = quiet
        self.tty = self.stream.isatty() if tty is None else tty
        self.delay = delay
        self.interval = tty_interval if self.tty else log_interval
        self.steps = []
        self.lock = threading.Lock()
        self.stop_event = threading.Event()
        self.drawn = False
        self.width = 0
        self.thread = None
        if not quiet:
            self.thread = threading.Thread(target=self._loop, daemon=True)
            self.thread.start()

    def start(self, name, total, unit=""):
        step = Step(name, total, unit)
        with self.lock:
            self.steps.append(step)
        return step

    def advance(self, step, n=1):
        step.done = min(step.total, step.done + n)

    def set(self, step, done):
        step.done = min(step.total, done)

    def finish(self, step):
        step.done = step.total
        step.end = time.monotonic()

    def line(self, now=None):
        """The status text of the running steps, or None when none has run `delay` s."""
        now = time.monotonic() if now is None else now
        with self.lock:
            running = [s for s in self.steps if s.end is None]
        if not running or max(now - s.start for s in running) < self.delay:
            return None
        etas = [s.eta(now) for s in running]
        eta = "" if any(e is None for e in etas) else ", ETA %s" % format_seconds(max(etas))
        return "%s: %s%s" % (self.prog, ", ".join(s.text() for s in running), eta)

    def _loop(self):
        first = True
        while not self.stop_event.wait(self.interval if not (first and self.tty) else
                                       min(self.interval, self.delay)):
            first = False
            text = self.line()
            if text is None:
                continue
            if self.tty:
                pad = max(0, self.width - len(text))
                self.stream.write("\r" + text + " " * pad)
                self.width = len(text)
            else:
                self.stream.write(text + "\n")
            self.stream.flush()
            self.drawn = True

    def close(self):
        """Stop drawing; on a terminal the progress line is erased."""
        if self.thread is None:
            return
        self.stop_event.set()
        self.thread.join()
        self.thread = None
        if self.tty and self.drawn:
            self.stream.write("\r" + " " * self.width + "\r")
            self.stream.flush()
