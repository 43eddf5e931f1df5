#!/usr/bin/env python3
"""Real input on a `lineloc gui` window under Xvfb (issue 12): xdotool clicks, drags, keys and
window resizes, with a screenshot (`import -window root`) after each step, to look at.

Widget positions come from a headless `lineloc gui --script` dump at the same size and with the
same sections opened (field widget.NAME = x y w h). Steps: collapse "frame"; click the 2D-lines
opacity slider at 30 %, drag the map's from 90 % to 20 %; open "what-if", pin A, keep B; the
scrubber keys [ [ [ ]; resize to 1000x650 and 1920x1080; click "save session" (the session file
then holds the opacities). Starts Xvfb on :151 and stops what it started, by PID.

    python3 docs/gui/real_clicks.py build/bin/lineloc /tmp/clicks
"""
import os, signal, subprocess, sys, time, json
LL = sys.argv[1]
OUT = sys.argv[2]
os.makedirs(OUT, exist_ok=True)
D = ":151"

def widgets(w, h, pre=""):
    s = os.path.join(OUT, "dump.txt")
    open(s, "w").write(pre + "frames 3\ndump\n")
    r = subprocess.run([LL, "gui", "--backend", "osmesa", "--size", f"{w}x{h}", "--script", s],
                       capture_output=True, text=True)
    out = {}
    for line in r.stdout.splitlines():
        if line.startswith("widget.") and " = " in line:
            k, v = line.split(" = ", 1)
            out[k[7:]] = [float(x) for x in v.split()]
    return out

def xdo(*a):
    subprocess.run(["xdotool", *a], env=ENV, check=False)

def shot(name):
    subprocess.run(["import", "-window", "root", os.path.join(OUT, name + ".png")], env=ENV)

def at(wd, name, fx=0.5, fy=0.5):
    x, y, w, h = wd[name]
    return str(int(x + fx * w)), str(int(y + fy * h))

xvfb = subprocess.Popen(["Xvfb", D, "-screen", "0", "1920x1080x24", "-nolisten", "tcp"])
time.sleep(1)
ENV = dict(os.environ, DISPLAY=D)
session = os.path.join(OUT, "session.json")
gui = subprocess.Popen([LL, "gui", "--backend", "glfw", "--size", "1600x900", "--save-session",
                        session], env=ENV, stdout=open(os.path.join(OUT, "gui.log"), "w"),
                       stderr=subprocess.STDOUT)
try:
    time.sleep(12)
    wid = subprocess.run(["xdotool", "search", "--name", "lineloc"], env=ENV, capture_output=True,
                         text=True).stdout.split()[0]
    xdo("windowfocus", "--sync", wid)
    shot("00_start")
    def click(wd, name, fx=0.5, fy=0.5, wait=1.5):
        x, y = at(wd, name, fx, fy)
        xdo("mousemove", x, y); time.sleep(0.3); xdo("click", "1"); time.sleep(wait)
    wd = widgets(1600, 900)
    click(wd, "frame_header")
    wd = widgets(1600, 900, "click widget frame_header\n")
    click(wd, "opacity_lines2d", 0.3)
    x, y = at(wd, "opacity_map", 0.9)
    xdo("mousemove", x, y); time.sleep(0.3); xdo("mousedown", "1"); time.sleep(0.3)
    for f in (0.7, 0.5, 0.3, 0.2):
        xdo("mousemove", at(wd, "opacity_map", f)[0], y); time.sleep(0.2)
    xdo("mouseup", "1"); time.sleep(1.5)
    shot("01_opacity")
    pre = "click widget frame_header\nclick widget layers_header\nclick widget selection_header\n"
    click(wd, "layers_header")
    wd = widgets(1600, 900, "click widget frame_header\nclick widget layers_header\n")
    click(wd, "selection_header")
    wd = widgets(1600, 900, pre)
    click(wd, "what-if_header")
    pre += "click widget what-if_header\n"
    wd = widgets(1600, 900, pre)
    print("what-if widgets:", {k: v for k, v in wd.items() if "pin" in k or "keep" in k or "what" in k})
    if "pin_a" in wd:
        click(wd, "pin_a", wait=3)
    shot("02_pinned")
    wd = widgets(1600, 900, pre + "click widget pin_a\n")
    print("after pin:", {k: v for k, v in wd.items() if "pin" in k or "keep" in k or "what" in k})
    shot("03_pinned_open")
    if "keep_b" in wd:
        click(wd, "keep_b", wait=2)
    shot("03_keep_b")
    # Scrubber keys (the frame section open again).
    click(wd, "frame_header")
    xdo("mousemove", "1000", "200")
    for k in ["bracketleft", "bracketleft", "bracketleft"]:
        xdo("key", k); time.sleep(0.8)
    shot("04_scrub_back3")
    xdo("key", "bracketright"); time.sleep(1.0)
    shot("05_scrub_fwd1")
    # Resizes.
    xdo("windowsize", wid, "1000", "650"); time.sleep(3)
    shot("06_1000x650")
    xdo("windowsize", wid, "1920", "1080"); time.sleep(3)
    shot("07_1920x1080")
    wd3 = widgets(1920, 1080)
    click(wd3, "save_session", wait=2)
    shot("08_saved")
finally:
    for p in (gui, xvfb):
        if p.poll() is None:
            p.send_signal(signal.SIGTERM)
            try: p.wait(5)
            except subprocess.TimeoutExpired: p.kill()
print(open(os.path.join(OUT, "gui.log")).read()[-2000:])
if os.path.exists(session):
    print(open(session).read()[:3000])
