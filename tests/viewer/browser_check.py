#!/usr/bin/python3
"""Opens a tetherplan view page in headless Chromium over the DevTools protocol and checks it.

Checked: the page loads from file:// with no console error, no exception and no request but
itself and its inline data: scripts; the scene graph holds the expected objects (counted in the
page, from three.js's scene); the time slider moves every UAV and its straight tether; at the
slider's end the UAV is where the trajectory CSV says the flight ended; the rendered pixels are not
blank.  Optionally writes a screenshot (PNG) and prints timings as JSON.

Exit 0 when every check passes, 1 when one fails (each failure on its own line), 77 when
Chromium or the websocket module is missing (the test is skipped).

Usage: browser_check.py PAGE --expect KIND=N ... [--trajectory CSV] [--screenshot PNG]
                        [--chromium PATH] [--timing]
"""
import argparse
import base64
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.request

try:
    import websocket  # Debian's python3-websocket
except ImportError:
    print("skip: the Python module websocket is missing (Debian package python3-websocket)")
    sys.exit(77)


def segment_distance(p, a, b):
    """The distance from point p to the segment [a, b]."""
    d = [y - x for x, y in zip(a, b)]
    dd = sum(c * c for c in d)
    t = 0.0 if dd == 0 else max(0.0, min(1.0, sum((pc - ac) * dc for pc, ac, dc in zip(p, a, d)) / dd))
    return sum((pc - ac - t * dc) ** 2 for pc, ac, dc in zip(p, a, d)) ** 0.5


class Browser:
    """Chromium headless with one page, driven over the DevTools protocol."""

    def __init__(self, chromium, width=1280, height=800):
        self.profile = tempfile.mkdtemp(prefix="tetherplan-chromium-")
        # The flags of a machine with a closed network (no background fetches, no sign-in, no
        # updates), WebGL in software (SwiftShader), and a fresh profile.
        args = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--use-angle=swiftshader",
                "--enable-unsafe-swiftshader", "--disable-background-networking", "--disable-component-update",
                "--disable-sync", "--disable-quic", "--no-first-run", "--disable-default-apps",
                "--disable-extensions", "--mute-audio", "--hide-scrollbars",
                f"--window-size={width},{height}", f"--user-data-dir={self.profile}",
                "--remote-debugging-port=0", "about:blank"]
        self.process = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        port_file = os.path.join(self.profile, "DevToolsActivePort")
        deadline = time.time() + 30
        while not os.path.exists(port_file) or os.path.getsize(port_file) == 0:
            if self.process.poll() is not None or time.time() > deadline:
                err = self.process.stderr.read().decode(errors="replace") if self.process.poll() is not None else ""
                raise RuntimeError("Chromium did not start: " + err[-2000:])
            time.sleep(0.05)
        port = open(port_file).read().split()[0]
        targets = json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=10))
        page = next(t for t in targets if t["type"] == "page")
        # Generous: on a loaded 2-core machine software WebGL can take tens of seconds for a frame
        # of a 100-trial page (seen once at 60 s with four busy loops beside it).
        self.ws = websocket.create_connection(page["webSocketDebuggerUrl"], timeout=300, suppress_origin=True)
        self.next_id = 0
        self.events = []

    def call(self, method, **params):
        self.next_id += 1
        self.ws.send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        self.ws.settimeout(300)
        while True:
            try:
                message = json.loads(self.ws.recv())
            except websocket.WebSocketTimeoutException:
                raise RuntimeError(f"{method}: no answer from Chromium in 300 s")
            if message.get("id") == self.next_id:
                if "error" in message:
                    raise RuntimeError(f"{method}: {message['error']}")
                return message.get("result", {})
            self.events.append(message)

    def evaluate(self, expression):
        result = self.call("Runtime.evaluate", expression=expression, returnByValue=True, awaitPromise=True)
        if "exceptionDetails" in result:
            raise RuntimeError(f"{expression}: {result['exceptionDetails']}")
        return result["result"].get("value")

    def wait_for(self, method, timeout):
        deadline = time.time() + timeout
        while time.time() < deadline:
            for e in self.events:
                if e.get("method") == method:
                    return True
            self.ws.settimeout(max(0.1, deadline - time.time()))
            try:
                self.events.append(json.loads(self.ws.recv()))
            except websocket.WebSocketTimeoutException:
                break
        return False

    def close(self):
        try:
            self.ws.close()
        finally:
            self.process.terminate()
            try:
                self.process.wait(10)
            except subprocess.TimeoutExpired:
                self.process.kill()
            shutil.rmtree(self.profile, ignore_errors=True)


def last_positions(trajectory):
    """Each trial's last ground-truth position in the trajectory CSV."""
    last = {}
    with open(trajectory, newline="") as f:
        for row in csv.DictReader(f):
            last[int(row["trial"])] = (float(row["x"]), float(row["y"]), float(row["z"]))
    return [last[k] for k in sorted(last)]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("page")
    parser.add_argument("--expect", action="append", default=[], help="KIND=N: objects of that kind in the scene")
    parser.add_argument("--trajectory")
    parser.add_argument("--screenshot")
    parser.add_argument("--chromium", default=shutil.which("chromium") or "/usr/bin/chromium")
    parser.add_argument("--timing", action="store_true", help="print load and frame times as JSON")
    parser.add_argument("--wrapped", action="store_true",
                        help="a contact plan: every flight's tether ends wrapped round the planned contacts")
    parser.add_argument("--shot-view", default="fit", choices=["fit", "top", "side", "reel"],
                        help="the view the screenshot is taken from")
    args = parser.parse_args()
    if not os.path.exists(args.chromium):
        print("skip: Chromium is not installed (Debian package chromium)")
        return 77

    failures = []
    browser = Browser(args.chromium)
    try:
        for domain in ("Page", "Runtime", "Log", "Network"):
            browser.call(domain + ".enable")
        url = "file://" + os.path.abspath(args.page)
        start = time.time()
        browser.call("Page.navigate", url=url)
        if not browser.wait_for("Page.loadEventFired", 180):
            failures.append("the page did not finish loading in 180 s")
        ready = False
        deadline = time.time() + 180
        while time.time() < deadline:
            state = browser.evaluate("window.tetherplanView ? [window.tetherplanView.ready, window.tetherplanView.error] : [false, null]")
            if state[1]:
                failures.append("the page says: " + state[1])
                break
            if state[0]:
                ready = True
                break
            time.sleep(0.05)
        ready_s = time.time() - start
        if not ready:
            failures.append("window.tetherplanView never became ready")
        else:
            counts = browser.evaluate("tetherplanView.counts()")
            for e in args.expect:
                kind, n = e.split("=")
                if counts.get(kind) != int(n):
                    failures.append(f"scene has {counts.get(kind)} objects of kind {kind}, expected {n}")
            trials = counts.get("trial", 0)
            if counts.get("uav") != trials or counts.get("tether") != trials:
                failures.append(f"{trials} trials but {counts.get('uav')} UAVs and {counts.get('tether')} tethers")
            if trials > 0:
                # The slider: at its start and middle every UAV differs, the tether runs reel to UAV.
                browser.evaluate("tetherplanView.setTimeFromSlider(0)")
                at_start = [browser.evaluate(f"tetherplanView.uavPosition({k})") for k in range(trials)]
                browser.evaluate("tetherplanView.setTimeFromSlider(500)")
                at_middle = [browser.evaluate(f"tetherplanView.uavPosition({k})") for k in range(trials)]
                for k in range(trials):
                    moved = sum((a - b) ** 2 for a, b in zip(at_start[k], at_middle[k])) ** 0.5
                    if moved < 0.05:
                        failures.append(f"trial {k}: the slider moved the UAV only {moved:.3f} m")
                    ends = browser.evaluate(f"tetherplanView.tetherEnds({k})")
                    if max(abs(c) for c in ends[0]) > 1e-9:
                        failures.append(f"trial {k}: the tether does not start at the reel: {ends[0]}")
                    if max(abs(a - b) for a, b in zip(ends[1], at_middle[k])) > 1e-4:
                        failures.append(f"trial {k}: the tether ends at {ends[1]}, the UAV is at {at_middle[k]}")
                if args.wrapped:
                    # A contact plan's flights end wrapped: the tether runs reel, contact(s), UAV,
                    # each contact on one of the edges the plan wraps (where contacts slide).
                    browser.evaluate("tetherplanView.setTimeFromSlider(1000)")
                    edges = browser.evaluate("tetherplanView.contactEdges()")
                    if not edges:
                        failures.append("a contact plan, but the page has none of its edges")
                    for k in range(trials):
                        points = browser.evaluate(f"tetherplanView.tetherPoints({k})")
                        if len(points) < 3:
                            failures.append(f"trial {k}: at the end the tether is straight ({len(points)} points), the plan wraps it")
                        for c in points[1:-1]:
                            near = min(segment_distance(c, a, b) for a, b in edges) if edges else float("inf")
                            if near > 0.005:
                                failures.append(f"trial {k}: a flown contact at {c} is {near:.3f} m from every planned edge")
                if args.trajectory:
                    browser.evaluate("tetherplanView.setTimeFromSlider(1000)")
                    for k, want in enumerate(last_positions(args.trajectory)[:trials]):
                        got = browser.evaluate(f"tetherplanView.uavPosition({k})")
                        if max(abs(a - b) for a, b in zip(got, want)) > 2e-3:
                            failures.append(f"trial {k}: at the end the UAV is at {got}, the trajectory ends at {want}")
                browser.evaluate("tetherplanView.setTimeFromSlider(500)")
            # The frame is not mirrored: from above, east (+x) is right of the reel and north (+z)
            # above it; from the south, east is right and up (+y) is up.
            browser.evaluate("tetherplanView.setView('top')")
            reel, east, north = (browser.evaluate(f"tetherplanView.screenOf({p})") for p in ([0, 0, 0], [1, 0, 0], [0, 0, 1]))
            if not (east[0] > reel[0] + 0.01 and north[1] > reel[1] + 0.01):
                failures.append(f"top view: reel {reel}, east {east}, north {north}: not north-up, east-right")
            browser.evaluate("tetherplanView.setView('side')")
            reel, east, up = (browser.evaluate(f"tetherplanView.screenOf({p})") for p in ([0, 0, 0], [1, 0, 0], [0, 1, 0]))
            if not (east[0] > reel[0] + 0.01 and up[1] > reel[1] + 0.01):
                failures.append(f"side view: reel {reel}, east {east}, up {up}: not east-right, up-up")
            browser.evaluate("tetherplanView.setView('reel')")
            browser.evaluate("tetherplanView.setView('fit')")
            stats = browser.evaluate("tetherplanView.pixelStats()")
            if stats["differing"] < 0.05 * stats["sampled"] or stats["colours"] < 8:
                failures.append(f"the rendering looks blank: {stats}")
            timing = {"ready_s": round(ready_s, 3), "page_bytes": os.path.getsize(args.page)}
            if args.timing:
                timing["frame_ms"] = browser.evaluate(
                    "(() => { const t0 = performance.now(); const n = 30;"
                    " for (let i = 0; i < n; i++) tetherplanView.setTime(tetherplanView.duration * i / n);"
                    " return (performance.now() - t0) / n; })()")
                print(json.dumps(timing))
                browser.evaluate("tetherplanView.setTimeFromSlider(500)")
            browser.evaluate(f"tetherplanView.setView('{args.shot_view}')")
            shot = base64.b64decode(browser.call("Page.captureScreenshot", format="png")["data"])
            if len(shot) < 20000:
                failures.append(f"the screenshot is {len(shot)} bytes: blank?")
            if args.screenshot:
                with open(args.screenshot, "wb") as f:
                    f.write(shot)
        # Whatever the page said or fetched while all this ran.
        browser.call("Runtime.evaluate", expression="0")
        for e in browser.events:
            method, params = e.get("method"), e.get("params", {})
            if method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
                failures.append("console error: " + " ".join(str(a.get("value", a.get("description"))) for a in params["args"]))
            elif method == "Runtime.exceptionThrown":
                failures.append("exception: " + json.dumps(params["exceptionDetails"])[:500])
            elif method == "Log.entryAdded" and params["entry"]["level"] == "error":
                failures.append("browser error: " + params["entry"]["text"])
            elif method == "Network.requestWillBeSent":
                requested = params["request"]["url"]
                if requested != url and not requested.startswith("data:"):
                    failures.append("network request: " + requested)
    except (RuntimeError, websocket.WebSocketException, OSError) as e:
        failures.append(f"the DevTools session failed: {e}")
    finally:
        browser.close()
    for f in failures:
        print("FAIL: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
