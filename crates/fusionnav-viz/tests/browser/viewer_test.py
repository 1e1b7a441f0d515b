#!/usr/bin/env python3
"""The episode viewer in a real headless browser (Debian's Chromium driven by Playwright).

Starts `fusionnav view EPISODE_DIR --port 0` on a recorded episode (the server prints its port), opens the page, and checks:
1. the page loads without console errors or uncaught exceptions;
2. the time slider, moved with the keyboard as a person would, moves the robot;
3. a screenshot at a fixed frame matches the expected picture within a tolerance.

Usage: viewer_test.py --bin target/debug/fusionnav [--update] [--screenshot OUT.png]
--update rewrites the expected picture (after a deliberate change of the page).
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", "..", ".."))
EXPECTED = os.path.join(HERE, "expected-viewer.png")
# A recorded episode folder (see episode/SOURCE.md): the picture does not change with the planners.
EPISODE = os.path.join(HERE, "episode")
CHROMIUM = "/usr/bin/chromium"
FLAGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
]
VIEWPORT = {"width": 1280, "height": 860}
# A pixel "differs" when a channel is off by more than this; at most MAX_DIFFERING of them may.
CHANNEL_TOLERANCE = 48
MAX_DIFFERING = 0.01
# Frame shown in the screenshot (a fraction of the episode).
SHOT_FRACTION = 0.5


def start_server(binary):
    proc = subprocess.Popen(
        [binary, "view", EPISODE, "--port", "0"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )
    deadline = time.time() + 120
    line = proc.stdout.readline()
    m = re.search(r"serving (http://127\.0\.0\.1:\d+/)", line or "")
    if not m or time.time() > deadline:
        proc.kill()
        raise SystemExit("fusionnav view did not print its address: %r %s" % (line, proc.stderr.read()))
    return proc, m.group(1)


def compare(actual_path, expected_path):
    from PIL import Image, ImageChops

    a = Image.open(actual_path).convert("RGB")
    e = Image.open(expected_path).convert("RGB")
    if a.size != e.size:
        return "size %s, expected %s" % (a.size, e.size), 1.0
    raw = ImageChops.difference(a, e).tobytes()
    differing = sum(1 for i in range(0, len(raw), 3) if max(raw[i], raw[i + 1], raw[i + 2]) > CHANNEL_TOLERANCE)
    frac = differing / float(a.size[0] * a.size[1])
    if frac > MAX_DIFFERING:
        return "%.3f%% of the pixels differ (at most %.1f%% may)" % (100 * frac, 100 * MAX_DIFFERING), frac
    return None, frac


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--update", action="store_true")
    ap.add_argument("--screenshot", help="also save the screenshot here")
    args = ap.parse_args()

    from playwright.sync_api import sync_playwright

    passed, failed = 0, 0
    failures = []

    def check(name, ok, detail=""):
        nonlocal passed, failed
        if ok:
            passed += 1
            print("ok   %s %s" % (name, detail))
        else:
            failed += 1
            failures.append(name)
            print("FAIL %s %s" % (name, detail))

    proc, url = start_server(args.bin)
    errors = []
    try:
        with tempfile.TemporaryDirectory(prefix="fusionnav-viewer-") as profile, sync_playwright() as p:
            ctx = p.chromium.launch_persistent_context(
                profile, executable_path=CHROMIUM, headless=True, args=FLAGS, viewport=VIEWPORT,
            )
            try:
                page = ctx.new_page()
                page.on("console", lambda m: errors.append("console %s: %s" % (m.type, m.text)) if m.type == "error" else None)
                page.on("pageerror", lambda e: errors.append("page error: %s" % e))
                page.goto(url, wait_until="load")
                page.wait_for_selector('#map[data-frame="0"]', timeout=30000)
                frames = page.evaluate("window.fusionnavViewer.frames")
                check("page loads without console errors", not errors and frames > 10,
                      "(%d frames; %s)" % (frames, "; ".join(errors) or "no errors"))

                def robot():
                    return page.eval_on_selector("#map", "c => [Number(c.dataset.robotX), Number(c.dataset.robotY), Number(c.dataset.frame)]")

                x0, y0, f0 = robot()
                page.focus("#slider")
                page.keyboard.press("End")
                x1, y1, f1 = robot()
                moved = ((x1 - x0) ** 2 + (y1 - y0) ** 2) ** 0.5
                check("the slider moves the robot", f1 == frames - 1 and moved > 50,
                      "(frame %d -> %d, robot moved %.0f px)" % (f0, f1, moved))
                for _ in range(5):
                    page.keyboard.press("ArrowLeft")
                x2, _, f2 = robot()
                check("arrow keys step back through frames", f2 == frames - 6 and x2 != x1, "(frame %d)" % f2)
                clock = page.text_content("#clock")
                check("the clock shows the frame's time", bool(re.match(r"t = \d+\.\d s", clock or "")), "(%s)" % clock)

                shot_frame = int(round(SHOT_FRACTION * (frames - 1)))
                page.eval_on_selector("#slider", "(el, v) => { el.value = String(v); el.dispatchEvent(new Event('input')); }", shot_frame)
                page.wait_for_selector('#map[data-frame="%d"]' % shot_frame)
                out = args.screenshot or os.path.join(profile, "viewer.png")
                page.screenshot(path=out, full_page=False)
                if args.update:
                    import shutil
                    shutil.copyfile(out, EXPECTED)
                    print("updated %s" % EXPECTED)
                problem, frac = compare(out, EXPECTED)
                check("screenshot matches the expected picture", problem is None,
                      "(%s)" % (problem or "%.3f%% of the pixels differ" % (100 * frac)))
                check("no console errors while playing", not errors, "; ".join(errors))
            finally:
                ctx.close()
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
