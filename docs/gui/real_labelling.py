#!/usr/bin/env python3
"""A labelling session by real input on a `lineloc gui --label --cloud` window under Xvfb
(issue 13): xdotool clicks and keys, a screenshot (`import -window root`) after each step, at
1000x650 and 1920x1080, on the bundled sample with a cloud of its room's walls.

The session is docs/gui/labelling_session.txt (a `lineloc gui --script`, also run headless by the
test GuiLabellingScript.ARealLabellingSessionAtTwoSizes): map line ends picked in the map view,
their pixels in the image (snapping on), Esc cancelling a pick, a cloud point (pick mode C),
undo / redo, delete and undo, solve, use. Each click's screen position comes from a headless run
of the same script at the same size (`dump` after each click: fields mouse_x, mouse_y). The
pairs file of the real window must equal the headless one. Starts Xvfb on :152 and stops what it
started, by PID.

    python3 docs/gui/real_labelling.py build/bin/lineloc /tmp/labelling_clicks
"""
import json, os, signal, subprocess, sys, time

LL, OUT = sys.argv[1], sys.argv[2]
HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "labelling_session.txt")
os.makedirs(OUT, exist_ok=True)
D = ":152"
KEYS = {"escape": "Escape", "delete": "Delete", "ctrl+z": "ctrl+z", "ctrl+y": "ctrl+y"}


def room_cloud(path):
    """A 0.4 m grid on the faces of the sample room's box (0, 0, 0)-(5, 4.1, 2.6), ASCII PLY."""
    lo, hi, points = (0, 0, 0), (5, 4.1, 2.6), []
    for axis in range(3):
        u, v = (axis + 1) % 3, (axis + 2) % 3
        for side in (lo[axis], hi[axis]):
            a = 0.2
            while a < hi[u]:
                b = 0.2
                while b < hi[v]:
                    p = [0.0, 0.0, 0.0]
                    p[axis], p[u], p[v] = side, a, b
                    points.append(p)
                    b += 0.4
                a += 0.4
    with open(path, "w") as f:
        f.write("ply\nformat ascii 1.0\nelement vertex %d\n" % len(points))
        f.write("property float x\nproperty float y\nproperty float z\nend_header\n")
        for p in points:
            f.write("%.3f %.3f %.3f\n" % tuple(p))


def clean(pairs):
    for f in (pairs, pairs + ".journal"):
        if os.path.exists(f):
            os.remove(f)


def positions(size, cloud):
    """Headless: the script with `dump` after each click; the pointer's position after each."""
    lines = open(SCRIPT).read().splitlines()
    script = os.path.join(OUT, "positions.txt")
    with open(script, "w") as f:
        for line in lines:
            f.write(line + "\n")
            if line.startswith("click "):
                f.write("dump\n")
    pairs = os.path.join(OUT, "headless_%s.json" % size)
    clean(pairs)
    r = subprocess.run([LL, "gui", "--backend", "osmesa", "--size", size, "--label", "--cloud",
                        cloud, "--pairs", pairs, "--script", script],
                       capture_output=True, text=True)
    failed = [l for l in (r.stdout + r.stderr).splitlines() if "failed" in l]
    xs = [float(l.split(" = ")[1]) for l in r.stdout.splitlines() if l.startswith("mouse_x = ")]
    ys = [float(l.split(" = ")[1]) for l in r.stdout.splitlines() if l.startswith("mouse_y = ")]
    return list(zip(xs, ys)), pairs, failed


def run_window(size, cloud, xy):
    env = dict(os.environ, DISPLAY=D)
    pairs = os.path.join(OUT, "window_%s.json" % size)
    clean(pairs)
    log = open(os.path.join(OUT, "gui_%s.log" % size), "w")
    gui = subprocess.Popen([LL, "gui", "--backend", "glfw", "--size", size, "--label", "--cloud",
                            cloud, "--pairs", pairs], env=env, stdout=log,
                           stderr=subprocess.STDOUT)
    xdo = lambda *a: subprocess.run(["xdotool", *a], env=env, check=False)
    shot = lambda name: subprocess.run(
        ["import", "-window", "root", os.path.join(OUT, "%s_%s.png" % (size, name))], env=env)
    try:
        time.sleep(10)
        wid = subprocess.run(["xdotool", "search", "--name", "lineloc"], env=env,
                             capture_output=True, text=True).stdout.split()[0]
        xdo("windowmove", "--sync", wid, "0", "0")
        xdo("windowfocus", "--sync", wid)
        time.sleep(1)
        shot("00_start")
        clicks, step = iter(xy), 0
        for line in open(SCRIPT).read().splitlines():
            words = line.split()
            if not words or words[0] == "#":
                continue
            if words[0] == "click":
                x, y = next(clicks)
                # Come from 12 px left (ImGui sees the pointer move: hover), then click.
                xdo("mousemove", str(int(x) - 12), str(int(y)))
                time.sleep(0.2)
                xdo("mousemove", str(int(x)), str(int(y)))
                time.sleep(0.4)
                xdo("click", "1")
                time.sleep(0.8)
            elif words[0] == "key":
                xdo("key", KEYS.get(words[1], words[1]))
                time.sleep(0.8)
            else:
                continue
            step += 1
            shot("%02d_%s" % (step, "_".join(words[:2])))
        time.sleep(1)
        shot("99_end")
    finally:
        if gui.poll() is None:
            gui.send_signal(signal.SIGTERM)
            try:
                gui.wait(5)
            except subprocess.TimeoutExpired:
                gui.kill()
    return pairs


cloud = os.path.join(OUT, "room_cloud.ply")
room_cloud(cloud)
xvfb = subprocess.Popen(["Xvfb", D, "-screen", "0", "1920x1080x24", "-nolisten", "tcp"])
try:
    time.sleep(1)
    for size in ("1000x650", "1920x1080"):
        xy, headless, failed = positions(size, cloud)
        print(size, "headless:", len(xy), "clicks;", "asserts failed:", failed or "none")
        window = run_window(size, cloud, xy)
        a, b = json.load(open(headless)), json.load(open(window))
        same = [p["map_point"] for p in a["pairs"]] == [p["map_point"] for p in b["pairs"]]
        cloud_pairs = sum(p.get("source") == "cloud" for p in b["pairs"])
        print(size, "window: %d pairs (%d cloud), same 3D points as headless: %s; largest pixel "
              "difference %.2f px" % (len(b["pairs"]), cloud_pairs, same, max(
                  [abs(p["pixel"][k] - q["pixel"][k]) for p, q in zip(a["pairs"], b["pairs"])
                   for k in (0, 1)] or [float("nan")])))
finally:
    if xvfb.poll() is None:
        xvfb.send_signal(signal.SIGTERM)
        xvfb.wait(5)
