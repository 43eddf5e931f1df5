#!/usr/bin/env python3
"""Peak memory and time per frame of `lineloc track` at 1k and 30k frames (issue 15, item 5).

The sequence: protocol A's simulation (bench/README.md) on the real V1 map along the EuRoC V1_01
ground truth looped back and forth in time (ping-pong: forward, reversed, forward, ...; the
turning poses are not repeated, so the motion is continuous) until it has enough keyframes.
`lineloc simulate` writes it once; each run is a separate `lineloc track` process on that same
folder (--max-frames N, so the runs differ only in the frames tracked). Peak RSS is the kernel's
(wait4 ru_maxrss); time per frame is the --stats column time_ms (Track() alone).

    bench/scripts/track_memory.py --lineloc build/bin/lineloc [--frames 1000,30000]
        [--data ../shared/data] [--work-dir /dev/shm] [--json out.json]
"""
import argparse, json, os, shutil, subprocess, sys, time


def ping_pong(src, dst, seconds):
    rows = []
    for line in open(src):
        if line.strip() and not line.startswith('#'):
            f = line.strip().split(',')
            rows.append((int(f[0]) * 1e-9, [float(x) for x in f[1:8]]))
    t0, span = rows[0][0], rows[-1][0] - rows[0][0]
    out, p, last = ["# body in world: timestamp(s) tx ty tz qx qy qz qw"], 0, None
    while last is None or last - t0 < seconds:
        seq = rows if p % 2 == 0 else rows[::-1]
        for i, (t, v) in enumerate(seq):
            if p > 0 and i == 0:
                continue
            ts = t0 + p * span + (t - t0 if p % 2 == 0 else t0 + span - t)
            px, py, pz, qw, qx, qy, qz = v
            out.append("%.9f %.9f %.9f %.9f %.9f %.9f %.9f %.9f" % (ts, px, py, pz, qx, qy, qz, qw))
            last = ts
        p += 1
    open(dst, 'w').write("\n".join(out) + "\n")


def percentile(values, q):
    v = sorted(values)
    k = (len(v) - 1) * q / 100.0
    f = int(k)
    c = min(f + 1, len(v) - 1)
    return v[f] + (v[c] - v[f]) * (k - f)


def track(lineloc, dataset, map_path, frames, out):
    args = [lineloc, "track", "--dataset", dataset, "--map", map_path, "--max-frames", str(frames),
            "--out", out + ".tum", "--stats", out + ".csv"]
    start = time.time()
    child = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    output = child.stdout.read().decode()
    _, status, usage = os.wait4(child.pid, 0)
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit("lineloc track failed:\n" + output)
    ms = [float(l.rsplit(',', 1)[1]) for l in open(out + ".csv").read().splitlines()[1:]]
    return {"frames": len(ms), "peak_rss_mb": usage.ru_maxrss / 1024.0,
            "wall_s": time.time() - start, "ms_p50": percentile(ms, 50), "ms_p99": percentile(ms, 99),
            "first_1k_ms_p50": percentile(ms[:1000], 50), "last_1k_ms_p50": percentile(ms[-1000:], 50)}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lineloc", default="build/bin/lineloc")
    parser.add_argument("--frames", default="1000,30000")
    parser.add_argument("--data", default=os.environ.get("LINELOC_DATA", "../shared/data"))
    parser.add_argument("--work-dir", default="/dev/shm" if os.path.isdir("/dev/shm") else "/tmp")
    parser.add_argument("--json")
    a = parser.parse_args()
    counts = [int(n) for n in a.frames.split(",")]
    work = os.path.join(a.work_dir, "lineloc_track_memory_%d" % os.getpid())
    os.makedirs(work)
    euroc = os.path.join(a.data, "euroc")
    map_path = os.path.join(euroc, "V1_room", "line_3d.txt")
    try:
        gt = os.path.join(work, "pingpong.tum")
        ping_pong(os.path.join(euroc, "V1_01_easy", "groundtruth_vicon2gt.csv"), gt, max(counts) / 20.0 + 1)
        subprocess.run([a.lineloc, "simulate", "--gt", gt, "--map", map_path, "--camera",
                        os.path.join(euroc, "cam0_sensor.yaml"), "--seed", "1", "--duration-s",
                        str(max(counts) / 20.0 + 0.5), "--out", os.path.join(work, "seq")],
                       check=True, stdout=subprocess.DEVNULL)
        runs = [track(a.lineloc, os.path.join(work, "seq"), map_path, n, os.path.join(work, str(n)))
                for n in counts]
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print("%-8s %12s %9s %9s %13s %12s %8s" % ("frames", "peak RSS MB", "p50 ms", "p99 ms",
                                               "first 1k p50", "last 1k p50", "wall s"))
    for r in runs:
        print("%-8d %12.1f %9.3f %9.3f %13.3f %12.3f %8.1f" % (
            r["frames"], r["peak_rss_mb"], r["ms_p50"], r["ms_p99"], r["first_1k_ms_p50"],
            r["last_1k_ms_p50"], r["wall_s"]))
    ratio = runs[-1]["peak_rss_mb"] / runs[0]["peak_rss_mb"]
    print("peak RSS %d / %d frames: %.3f (target: within 10 %%)" % (counts[-1], counts[0], ratio))
    if a.json:
        json.dump({"runs": runs, "rss_ratio": ratio, "within_10_percent": ratio <= 1.1},
                  open(a.json, "w"), indent=2)


if __name__ == "__main__":
    main()
