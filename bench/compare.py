#!/usr/bin/env python3
"""Regression check of two builds of visbuf on this machine: `visbuf bench`
of the old and the new build alternated for each scene and sample count, for
several rounds (the order flips every time), so both see the same machine load. Prints, per
scene, sample count and pipeline, the median frame time of each build over
all rounds and their ratio (new / old).

    bench/compare.py OLD_BUILD NEW_BUILD [--rounds 3] [--frames 5] [--samples 1,4]
                     [--new-args "--shading paper"] [--old-args "--shading paper"]

A build is a folder with the `visbuf` program and its `shaders/` (a copy of
build/ from another revision does). Run it from scripts/env.sh's environment
(GLIBC_TUNABLES) as bench.sh does.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile


def bench(build, scene, samples, args, out, extra):
    env = dict(os.environ, VISBUF_SHADER_DIR=os.path.join(build, "shaders"))
    cmd = [os.path.join(build, "visbuf"), "bench", "--scenes", scene, "--samples", samples,
           "--pipelines", args.pipelines, "--width", str(args.width), "--height", str(args.height),
           "--warmup", str(args.warmup), "--frames", str(args.frames), "--out", out] + extra
    subprocess.run(cmd, env=env, check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "bench.json")) as f:
        data = json.load(f)
    times = {}
    for s in data["scenes"]:
        for run in s["runs"]:
            for p in run["pipelines"]:
                # One strategy per run (--new-args "--shading X"): "visibility:X" compares with "visibility".
                times[(s["name"], run["samples"], p["pipeline"].split(":")[0])] = p["frame_median_ms"]
    return data["device"]["name"], times


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--scenes", default="warehouse,ecosystem,spheres")
    ap.add_argument("--samples", default="1,4")
    ap.add_argument("--pipelines", default="visibility,gbuffer,forward,depth")
    ap.add_argument("--width", type=int, default=1920)
    ap.add_argument("--height", type=int, default=1080)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--warmup", type=int, default=1)
    ap.add_argument("--frames", type=int, default=5)
    ap.add_argument("--json", help="also write every measurement here")
    ap.add_argument("--new-args", default="", help="extra arguments for the new build only (e.g. its --shading)")
    ap.add_argument("--old-args", default="", help="extra arguments for the old build only")
    args = ap.parse_args()

    samples = {"old": {}, "new": {}}
    device = None
    with tempfile.TemporaryDirectory() as tmp:
        configs = [(sc, n) for sc in args.scenes.split(",") for n in args.samples.split(",")]
        for r in range(args.rounds):
            for i, (scene, n) in enumerate(configs):
                order = ["old", "new"] if (r + i) % 2 == 0 else ["new", "old"]
                for which in order:
                    extra = (args.new_args if which == "new" else args.old_args).split()
                    device, times = bench(getattr(args, which), scene, n, args, os.path.join(tmp, which), extra)
                    for k, v in times.items():
                        samples[which].setdefault(k, []).append(v)
                print(f"round {r + 1}/{args.rounds}: {scene} {n} spp done", file=sys.stderr)

    print(f"device: {device}; {args.width}x{args.height}; {args.rounds} rounds x median of {args.frames} frames, "
          f"builds alternated per scene and sample count\n")
    print("| scene | spp | pipeline | old ms | new ms | new / old |")
    print("|---|---|---|---|---|---|")
    rows = []
    for k in sorted(samples["old"], key=lambda k: (k[0], k[1], args.pipelines.split(",").index(k[2]))):
        old, new = statistics.median(samples["old"][k]), statistics.median(samples["new"].get(k, [float("nan")]))
        rows.append({"scene": k[0], "samples": k[1], "pipeline": k[2], "old_ms": samples["old"][k],
                     "new_ms": samples["new"].get(k, [])})
        print(f"| {k[0]} | {k[1]} | {k[2]} | {old:.1f} | {new:.1f} | {new / old:.3f} |")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"device": device, "rows": rows}, f, indent=1)


if __name__ == "__main__":
    main()
