#!/usr/bin/env python3
"""Opens an HTML page in headless Chromium, driven over the DevTools
protocol on a pipe (--remote-debugging-pipe: commands on fd 3, replies on
fd 4, NUL-terminated JSON), at each given viewport width, and prints one
JSON line of what it finds: layout width, scroll width, images and whether
each has loaded, console errors, requests that left the machine. Saves a
screenshot of the top of the page, its first figure and the paper's Fig. 7
beside our rerun, per width.

Standard library only. Exit status 0 when the page was measured (the
caller judges the numbers), 2 when Chromium could not be driven.

    report_browser.py --chromium chromium --page out/report.html \
        --widths 390,1280 --screenshots target/report-screenshots/dir
"""

import argparse
import base64
import fcntl
import json
import os
import select
import subprocess
import sys
import tempfile
import time


class Pipe:
    """The DevTools protocol over Chromium's debugging pipe."""

    def __init__(self, proc, to_chrome, from_chrome):
        self.proc = proc
        self.to_chrome = to_chrome
        self.from_chrome = from_chrome
        self.buf = b""
        self.next_id = 0
        self.events = []

    def _read_message(self, deadline):
        while b"\0" not in self.buf:
            left = deadline - time.monotonic()
            if left <= 0:
                raise TimeoutError("no reply from Chromium")
            ready, _, _ = select.select([self.from_chrome], [], [], left)
            if ready:
                chunk = os.read(self.from_chrome, 1 << 20)
                if not chunk:
                    raise EOFError("Chromium closed the pipe")
                self.buf += chunk
        msg, _, self.buf = self.buf.partition(b"\0")
        return json.loads(msg)

    def call(self, method, params=None, session=None, timeout=60):
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self.to_chrome, json.dumps(msg).encode() + b"\0")
        deadline = time.monotonic() + timeout
        while True:
            m = self._read_message(deadline)
            if m.get("id") == self.next_id:
                if "error" in m:
                    raise RuntimeError(f"{method}: {m['error']}")
                return m.get("result", {})
            self.events.append(m)

    def wait_event(self, method, session, timeout=60):
        deadline = time.monotonic() + timeout
        while True:
            for i, e in enumerate(self.events):
                if e.get("method") == method and e.get("sessionId") == session:
                    return self.events.pop(i)
            self.events.append(self._read_message(deadline))


def launch(chromium, profile):
    # fd 3: Chromium reads commands; fd 4: Chromium writes replies.
    cmd_r, cmd_w = os.pipe()
    rep_r, rep_w = os.pipe()

    def child_fds():
        # Through fds of 10 and up, so that neither dup2 clobbers the other's source.
        a = fcntl.fcntl(cmd_r, fcntl.F_DUPFD, 10)
        b = fcntl.fcntl(rep_w, fcntl.F_DUPFD, 10)
        os.dup2(a, 3)
        os.dup2(b, 4)

    args = [
        chromium,
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--disable-dev-shm-usage",
        "--hide-scrollbars",
        f"--user-data-dir={profile}",
        "--remote-debugging-pipe",
        "about:blank",
    ]
    proc = subprocess.Popen(
        args,
        # Popen closes every other fd after preexec_fn: keep 3 and 4 open.
        pass_fds=(3, 4, cmd_r, rep_w),
        preexec_fn=child_fds,
        stdin=subprocess.DEVNULL,
        stdout=subprocess.DEVNULL,
        stderr=None if os.environ.get("REPORT_BROWSER_DEBUG") else subprocess.DEVNULL,
    )
    os.close(cmd_r)
    os.close(rep_w)
    return Pipe(proc, cmd_w, rep_r)


MEASURE = """(() => {
  const imgs = Array.from(document.images).map(i => ({
    src: i.currentSrc.slice(0, 80), complete: i.complete, naturalWidth: i.naturalWidth,
    shownWidth: i.getBoundingClientRect().width}));
  return JSON.stringify({
    innerWidth: window.innerWidth,
    clientWidth: document.documentElement.clientWidth,
    scrollWidth: document.documentElement.scrollWidth,
    bodyScrollWidth: document.body.scrollWidth,
    images: imgs,
    tables: document.querySelectorAll('table').length,
    tablesInScroll: document.querySelectorAll('.scroll > table').length,
    theads: document.querySelectorAll('table > thead').length,
    fontSizePx: parseFloat(getComputedStyle(document.body).fontSize),
  });
})()"""


def measure(pipe, session, url, width, mobile, shots, name):
    height = 844 if mobile else 900
    pipe.call(
        "Emulation.setDeviceMetricsOverride",
        {"width": width, "height": height, "deviceScaleFactor": 2 if mobile else 1, "mobile": mobile},
        session,
    )
    pipe.call("Page.navigate", {"url": url}, session)
    pipe.wait_event("Page.loadEventFired", session, timeout=120)
    result = json.loads(pipe.call("Runtime.evaluate", {"expression": MEASURE, "returnByValue": True}, session)["result"]["value"])
    result["width"] = width
    result["mobile"] = mobile
    os.makedirs(shots, exist_ok=True)
    views = (
        ("top", "window.scrollTo(0, 0)"),
        ("figure", "document.querySelector('figure').scrollIntoView()"),
        ("paper", "(document.getElementById('paper-Fig7') || document.body).scrollIntoView()"),
    )
    for tag, scroll in views:
        pipe.call("Runtime.evaluate", {"expression": scroll}, session)
        shot = pipe.call("Page.captureScreenshot", {"format": "png"}, session)
        path = os.path.join(shots, f"{name}-{width}-{tag}.png")
        with open(path, "wb") as f:
            f.write(base64.b64decode(shot["data"]))
        result.setdefault("screenshots", []).append(path)
    return result


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--chromium", required=True)
    ap.add_argument("--page", required=True)
    ap.add_argument("--widths", default="390,1280")
    ap.add_argument("--screenshots", required=True)
    ap.add_argument("--name", default="report")
    a = ap.parse_args()
    url = "file://" + os.path.abspath(a.page)
    with tempfile.TemporaryDirectory(prefix="report-browser-") as profile:
        try:
            pipe = launch(a.chromium, profile)
            target = pipe.call("Target.createTarget", {"url": "about:blank"})["targetId"]
            session = pipe.call("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
            for domain in ("Page", "Runtime", "Log", "Network"):
                pipe.call(f"{domain}.enable", {}, session)
            out = []
            for w in (int(x) for x in a.widths.split(",")):
                pipe.events.clear()
                r = measure(pipe, session, url, w, w < 700, a.screenshots, a.name)
                errors, requests = [], []
                for e in pipe.events:
                    m, p = e.get("method"), e.get("params", {})
                    if m == "Runtime.exceptionThrown":
                        errors.append(p["exceptionDetails"].get("text", "exception"))
                    elif m == "Runtime.consoleAPICalled" and p.get("type") == "error":
                        errors.append(" ".join(str(x.get("value", "")) for x in p.get("args", [])))
                    elif m == "Log.entryAdded" and p["entry"].get("level") == "error":
                        errors.append(p["entry"].get("text", ""))
                    elif m == "Network.requestWillBeSent":
                        requests.append(p["request"]["url"][:80])
                r["consoleErrors"] = errors
                r["externalRequests"] = [u for u in requests if not u.startswith(("file:", "data:", "about:"))]
                out.append(r)
            print(json.dumps(out))
            pipe.call("Browser.close")
        except (OSError, EOFError, TimeoutError, RuntimeError) as e:
            print(f"cannot drive Chromium: {e}", file=sys.stderr)
            return 2
        finally:
            try:
                pipe.proc.wait(timeout=10)
            except Exception:
                pipe.proc.kill()
    return 0


if __name__ == "__main__":
    sys.exit(main())
