#!/usr/bin/env python3
"""Process CPU of an idle `lineloc gui` window under Xvfb (issue 12, P5 "near-zero CPU idle").

Starts Xvfb on a free display, opens `lineloc gui --backend glfw` on the bundled sample (or the
given sequence), waits for it to settle (--settle seconds, no input), then reads the process'
utime + stime from /proc/PID/stat before and after --seconds of idling: CPU % of one core.
Optionally the same again while playing (`--play`: a Space key sent with xdotool), as the
busy reference. Stops what it started, by PID.

    bench/scripts/gui_idle_cpu.py --lineloc build/bin/lineloc [--seconds 10] [--settle 8]
        [--play] [--json out.json] [-- extra lineloc gui arguments]
"""
import argparse, json, os, signal, subprocess, sys, time


def cpu_seconds(pid):
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    ticks = os.sysconf("SC_CLK_TCK")
    return (int(fields[11]) + int(fields[12])) / ticks  # utime, stime (fields 14, 15)


def measure(pid, seconds):
    before, t0 = cpu_seconds(pid), time.monotonic()
    time.sleep(seconds)
    used, wall = cpu_seconds(pid) - before, time.monotonic() - t0
    return 100.0 * used / wall


def free_display():
    for n in range(140, 200):
        if not os.path.exists(f"/tmp/.X11-unix/X{n}") and not os.path.exists(f"/tmp/.X{n}-lock"):
            return f":{n}"
    sys.exit("no free X display number in :140..:199")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--lineloc", default="build/bin/lineloc")
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--settle", type=float, default=8.0)
    ap.add_argument("--play", action="store_true")
    ap.add_argument("--json")
    ap.add_argument("extra", nargs="*")
    a = ap.parse_args()
    display = free_display()
    xvfb = subprocess.Popen(["Xvfb", display, "-screen", "0", "1920x1080x24", "-nolisten", "tcp"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    gui = None
    try:
        time.sleep(1.0)
        env = dict(os.environ, DISPLAY=display)
        gui = subprocess.Popen([a.lineloc, "gui", "--backend", "glfw", "--size", "1600x900",
                                *a.extra], env=env, stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL)
        time.sleep(a.settle)
        if gui.poll() is not None:
            sys.exit(f"lineloc gui exited with {gui.returncode}")
        result = {"seconds": a.seconds, "idle_cpu_percent": measure(gui.pid, a.seconds),
                  "load_average": os.getloadavg()[0]}
        if a.play:
            subprocess.run(["xdotool", "search", "--name", "lineloc", "windowfocus", "--sync",
                            "key", "space"], env=env, check=False)
            result["play_cpu_percent"] = measure(gui.pid, a.seconds)
        print(json.dumps(result, indent=1))
        if a.json:
            with open(a.json, "w") as f:
                json.dump(result, f, indent=1)
    finally:
        for p in (gui, xvfb):
            if p is not None and p.poll() is None:
                p.send_signal(signal.SIGTERM)
                try:
                    p.wait(5)
                except subprocess.TimeoutExpired:
                    p.kill()


if __name__ == "__main__":
    main()
