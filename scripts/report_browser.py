#!/usr/bin/env python3
"""Opens an HTML page in headless Chromium, driven over the DevTools
protocol on a pipe (--remote-debugging-pipe: commands on fd 3, replies on
fd 4, NUL-terminated JSON), at each given viewport width, and prints one
JSON line of what it finds: layout width, scroll width, tables that overflow
their own box, where the verdict strip ends, images (scrolled through, so
that lazy ones load) and whether each has loaded, the interactive charts
(opened; their canvases, whether they drew, and whether a mouse drag across
the first changed its x range), console errors, requests that left the
machine. Saves a screenshot of the top of the page, its first figure, the
paper's Fig. 7 beside our rerun and the first chart, per width; with --pdf,
prints the page to PDF (A4 as its print sheet asks) and reports its pages,
page size and raster images.

Standard library only. Exit status 0 when the page was measured (the
caller judges the numbers), 2 when Chromium could not be driven.

    report_browser.py --chromium chromium --page out/report.html \
        --widths 390,1280 --screenshots target/report-screenshots/dir \
        [--pdf target/report-screenshots/report.pdf]
"""

import argparse
import base64
import fcntl
import json
import os
import re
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
  const screenImgs = Array.from(document.images).filter(i => !i.classList.contains('print'));
  const imgs = screenImgs.map(i => ({
    src: i.currentSrc.slice(0, 80), complete: i.complete, naturalWidth: i.naturalWidth,
    shownWidth: i.getBoundingClientRect().width, lazy: i.loading === 'lazy'}));
  const overflowing = Array.from(document.querySelectorAll('table')).filter(t => {
    const box = t.parentElement;
    return box.scrollWidth > box.clientWidth + 1
      || t.getBoundingClientRect().right > box.getBoundingClientRect().right + 1;
  }).map(t => ({first: (t.querySelector('th') || t).textContent.slice(0, 40), box: t.parentElement.clientWidth,
                 table: Math.round(t.getBoundingClientRect().width), scroll: t.parentElement.scrollWidth}));
  const verdict = document.getElementById('verdict');
  return JSON.stringify({
    innerWidth: window.innerWidth,
    innerHeight: window.innerHeight,
    clientWidth: document.documentElement.clientWidth,
    scrollWidth: document.documentElement.scrollWidth,
    bodyScrollWidth: document.body.scrollWidth,
    images: imgs,
    printImages: document.querySelectorAll('img.print').length,
    tables: document.querySelectorAll('table').length,
    tablesInScroll: document.querySelectorAll('.scroll > table').length,
    overflowingTables: overflowing,
    theads: document.querySelectorAll('table > thead').length,
    verdictBottom: verdict ? verdict.getBoundingClientRect().bottom + window.scrollY : null,
    fontSizePx: parseFloat(getComputedStyle(document.body).fontSize),
  });
})()"""

# Scrolls through the page so that lazy images load, then brings each one
# still missing into view (a loaded machine may skip frames while the page
# scrolls past) and waits for it.
LOAD_LAZY = """(async () => {
  const frame = () => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
  for (let y = 0; y < document.documentElement.scrollHeight; y += window.innerHeight / 2) {
    window.scrollTo(0, y);
    await frame();
  }
  const screen = Array.from(document.images).filter(i => !i.classList.contains('print'));
  const deadline = Date.now() + 60000;
  for (const img of screen) {
    if (img.complete) continue;
    img.scrollIntoView();
    await frame();
    while (!img.complete && Date.now() < deadline) await new Promise(r => setTimeout(r, 25));
  }
  window.scrollTo(0, 0);
  return screen.filter(i => !i.complete).length;
})()"""

# Opens every chart box and waits until each has drawn; reports its canvases.
OPEN_CHARTS = """(async () => {
  const boxes = Array.from(document.querySelectorAll('details.chart'));
  boxes.forEach(b => { b.open = true; });
  const deadline = Date.now() + 20000;
  while (boxes.some(b => !b.hydroservoPlots) && Date.now() < deadline) await new Promise(r => setTimeout(r, 50));
  return JSON.stringify(boxes.map(b => {
    const canvases = Array.from(b.querySelectorAll('canvas'));
    return {
      id: b.getAttribute('data-chart'),
      drawn: !!b.hydroservoPlots,
      panes: b.hydroservoPlots ? b.hydroservoPlots.length : 0,
      canvases: canvases.length,
      inked: canvases.filter(c => {
        if (!c.width || !c.height) return false;
        const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
        let n = 0;
        for (let k = 3; k < d.length; k += 16) if (d[k] > 0) n++;
        return n > 50;
      }).length,
    };
  }));
})()"""

FIRST_PANE = """(() => {
  const b = document.querySelector('details.chart');
  if (!b || !b.hydroservoPlots) return null;
  const over = b.querySelector('.u-over');
  over.scrollIntoView({block: 'center'});
  const r = over.getBoundingClientRect();
  const x = b.hydroservoPlots.map(p => [p.scales.x.min, p.scales.x.max]);
  return JSON.stringify({left: r.left, top: r.top, width: r.width, height: r.height, x: x});
})()"""


def evaluate(pipe, session, expression, awaited=False):
    params = {"expression": expression, "returnByValue": True, "awaitPromise": awaited}
    return pipe.call("Runtime.evaluate", params, session, timeout=90)["result"].get("value")


def drag_first_chart(pipe, session):
    """Drags across the middle third of the first chart's first pane; returns
    every pane's x range before and after."""
    before = evaluate(pipe, session, FIRST_PANE)
    if before is None:
        return None
    b = json.loads(before)
    y = b["top"] + b["height"] / 2
    x0, x1 = b["left"] + b["width"] / 3, b["left"] + 2 * b["width"] / 3
    mouse = lambda kind, x, **kw: pipe.call(
        "Input.dispatchMouseEvent", {"type": kind, "x": x, "y": y, "button": "left", **kw}, session)
    mouse("mouseMoved", x0, buttons=0)
    mouse("mousePressed", x0, buttons=1, clickCount=1)
    for k in range(1, 11):
        mouse("mouseMoved", x0 + (x1 - x0) * k / 10, buttons=1)
    mouse("mouseReleased", x1, buttons=0, clickCount=1)
    time.sleep(0.2)
    after = json.loads(evaluate(pipe, session, FIRST_PANE))
    return {"before": b["x"], "after": after["x"]}


def measure(pipe, session, url, width, mobile, shots, name):
    height = 844 if mobile else 900
    pipe.call(
        "Emulation.setDeviceMetricsOverride",
        {"width": width, "height": height, "deviceScaleFactor": 2 if mobile else 1, "mobile": mobile},
        session,
    )
    pipe.call("Page.navigate", {"url": url}, session)
    pipe.wait_event("Page.loadEventFired", session, timeout=120)
    # The first screen as it loads, before anything scrolls.
    first = json.loads(evaluate(pipe, session, MEASURE))
    unloaded = evaluate(pipe, session, LOAD_LAZY, awaited=True)
    result = json.loads(evaluate(pipe, session, MEASURE))
    result["lazyImagesAtLoad"] = sum(1 for i in first["images"] if not i["complete"])
    result["unloadedAfterScroll"] = unloaded
    result["width"] = width
    result["mobile"] = mobile
    os.makedirs(shots, exist_ok=True)
    views = (
        ("top", "window.scrollTo(0, 0)"),
        ("figure", "document.querySelector('figure').scrollIntoView()"),
        ("paper", "(document.getElementById('paper-Fig7') || document.body).scrollIntoView()"),
    )
    for tag, scroll in views:
        shoot(pipe, session, scroll, os.path.join(shots, f"{name}-{width}-{tag}.png"), result)
    result["charts"] = json.loads(evaluate(pipe, session, OPEN_CHARTS, awaited=True))
    if result["charts"]:
        result["drag"] = drag_first_chart(pipe, session)
        shoot(pipe, session, "0", os.path.join(shots, f"{name}-{width}-chart.png"), result)
    return result


def shoot(pipe, session, scroll, path, result):
    pipe.call("Runtime.evaluate", {"expression": scroll}, session)
    shot = pipe.call("Page.captureScreenshot", {"format": "png"}, session)
    with open(path, "wb") as f:
        f.write(base64.b64decode(shot["data"]))
    result.setdefault("screenshots", []).append(path)


def print_pdf(pipe, session, url, path):
    """Prints the page as its print sheet asks; the PDF's pages, first page
    size [pt] and raster images, and whether every print figure loaded."""
    pipe.call("Emulation.clearDeviceMetricsOverride", {}, session)
    pipe.call("Page.navigate", {"url": url}, session)
    pipe.wait_event("Page.loadEventFired", session, timeout=120)
    pdf = base64.b64decode(pipe.call("Page.printToPDF", {"preferCSSPageSize": True, "printBackground": True},
                                     session, timeout=180)["data"])
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "wb") as f:
        f.write(pdf)
    box = re.search(rb"/MediaBox\s*\[\s*([\d.]+)\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)\s*\]", pdf)
    printed = evaluate(pipe, session, "JSON.stringify(Array.from(document.querySelectorAll('img.print'))"
                       ".map(i => i.complete && i.naturalWidth > 0))")
    return {
        "path": path,
        "bytes": len(pdf),
        "pages": len(re.findall(rb"/Type\s*/Page(?![a-zA-Z])", pdf)),
        "pageSizePt": [float(box.group(3)), float(box.group(4))] if box else None,
        "rasterImages": len(re.findall(rb"/Subtype\s*/Image", pdf)),
        "printFiguresLoaded": json.loads(printed).count(True),
        "printFigures": len(json.loads(printed)),
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--chromium", required=True)
    ap.add_argument("--page", required=True)
    ap.add_argument("--widths", default="390,1280")
    ap.add_argument("--screenshots", required=True)
    ap.add_argument("--name", default="report")
    ap.add_argument("--pdf", help="print the page to this PDF file")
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
            if a.pdf:
                pipe.events.clear()
                out.append({"pdf": print_pdf(pipe, session, url, a.pdf)})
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
