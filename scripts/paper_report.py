#!/usr/bin/env python3
"""Writes report.md from the `visbuf render --stats` JSON files in a folder."""
import json
import pathlib
import sys


def main(folder: str) -> None:
    out = pathlib.Path(folder)
    order = {"warehouse": 0, "ecosystem": 1, "spheres": 2}
    runs = [json.loads(p.read_text()) for p in out.glob("*spp.json")]
    runs.sort(key=lambda r: (order.get(r["scene"], 9), r["scene"], r["samples"]))
    if not runs:
        sys.exit(f"paper_report: no *spp.json in {out}")
    dev = runs[0]["device"]
    lines = ["# visbuf: the paper's scenes", "",
             f"Device: **{dev['name']}** ({dev['driver']}). Medians of timed frames after warm-up, "
             "GPU timestamps. Pipeline: visibility buffer (paper §2-3).", ""]
    lines += ["| scene | spp | frame ms | visibility | light lists | worklist build | worklist sort | shading | "
              "lights / covered px (paper) | shading samples / covered px (paper) | ID bytes |",
              "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in runs:
        vis = r["pipelines"][0]
        p = {x["name"]: x["median_ms"] for x in vis["passes"]}
        paper = r.get("paper", {})
        ids = next(x["bytes"] for x in vis["resources"] if x["name"] == "visibility IDs")
        lines.append(
            f"| {r['scene']} | {r['samples']} | {p['frame']:.1f} | {p['visibility']:.1f} | {p['light lists']:.1f} | "
            f"{p['worklist build']:.1f} | {p['worklist sort']:.1f} | {p['shading']:.1f} | "
            f"{r['lights_per_covered_pixel']:.1f} ({paper.get('lights_per_pixel', '-')}) | "
            f"{vis['shading_samples_per_covered_pixel']:.2f} ({paper.get('shading_samples_per_covered_pixel', '-')}) | "
            f"{ids / 2**20:.1f} MiB |")
    lines += ["", "Worklist share of the frame (paper §2: at most 10%):", ""]
    for r in runs:
        p = {x["name"]: x["median_ms"] for x in r["pipelines"][0]["passes"]}
        share = 100 * (p["worklist build"] + p["worklist sort"]) / p["frame"]
        lines.append(f"- {r['scene']} {r['samples']} spp: {share:.1f}%")
    lines += ["", "## Images", ""]
    for r in runs:
        name = f"{r['scene']}_{r['samples']}spp.png"
        lines.append(f"**{r['scene']}, {r['samples']} spp**  \n![{name}]({name})\n")
    lines += ["## Scene statistics", "", "```", (out / "scenes.txt").read_text().rstrip(), "```", ""]
    (out / "report.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/paper")
