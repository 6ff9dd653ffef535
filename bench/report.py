#!/usr/bin/env python3
"""Plots and a report from a `visbuf bench` folder, using bench.json alone.

Writes fig5_speedup.png (paper Figure 5), fig6_phases.png (Figure 6),
shading.png (the shading pass of every strategy beside the G-buffer's
lighting and forward's pass), material_sweep.png (with --material-sweep),
memory.png, contact_sheet.png, report.md and a self-contained report.html.
The visibility pipeline's default strategy is "visibility"; the others are
"visibility:<strategy>".
"""
import base64
import html
import json
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

# Phase of each pass, for Figure 6's stacked bars.
PHASES = {
    "visibility": "geometry", "gbuffer": "geometry", "depth": "geometry",
    "light lists": "light lists",
    "worklist build": "worklist", "worklist sort": "worklist", "bin scatter": "worklist",
    "shading": "shading", "lighting": "shading", "forward": "shading",
    # Transparent surfaces (sorted; oit), on scenes that have them.
    "transparency": "transparency", "transparent visibility": "transparency", "transparent resolve": "transparency",
    "transparent worklist": "transparency", "transparent shading": "transparency",
}
PHASE_COLORS = {"geometry": "#4c72b0", "light lists": "#8172b2", "worklist": "#222222", "shading": "#dd8452",
                "transparency": "#64b5cd"}
PIPE_COLORS = {"visibility": "#c44e52", "gbuffer": "#4c72b0", "forward": "#55a868", "depth": "#8c8c8c"}
MB = 1e6
MIB = 2 ** 20


def color(name):
    return PIPE_COLORS.get(name.split(":")[0], "#8c8c8c")


def strategy_runs(run):
    """(strategy, pipeline) of every visibility run, the default first."""
    return [(p.get("shading", "?"), p) for p in run["pipelines"] if p["pipeline"].split(":")[0] == "visibility"]


def shading_plot(data, out):
    """Shading-pass time of every strategy per scene and sample count, with
    the G-buffer's lighting pass and forward's whole fragment pass beside them."""
    groups = [(sc, run) for sc in data["scenes"] for run in sc["runs"] if strategy_runs(run)]
    if not groups or data.get("material_sweep"):
        return False
    names = []
    for sc, run in groups:
        for s, _ in strategy_runs(run):
            if s not in names:
                names.append(s)
    bars = [f"visibility {s}" for s in names] + ["gbuffer lighting", "forward pass"]
    cmap = plt.get_cmap("Reds")
    colors = [cmap(0.45 + 0.5 * i / max(len(names) - 1, 1)) for i in range(len(names))] + [
        PIPE_COLORS["gbuffer"], PIPE_COLORS["forward"]]
    fig, ax = plt.subplots(figsize=(1.6 + 1.5 * len(groups), 4.0))
    width = 0.8 / len(bars)
    for g, (sc, run) in enumerate(groups):
        p = by_pipeline(run)
        vals = {f"visibility {s}": passes(v).get("shading") for s, v in strategy_runs(run)}
        vals["gbuffer lighting"] = passes(p["gbuffer"]).get("lighting") if "gbuffer" in p else None
        vals["forward pass"] = passes(p["forward"]).get("forward") if "forward" in p else None
        for i, b in enumerate(bars):
            if vals.get(b) is not None:
                ax.bar(g + (i - (len(bars) - 1) / 2) * width, vals[b], width, color=colors[i], label=b if g == 0 else None)
    ax.set_xticks(range(len(groups)), [f"{sc['name']}\n{run['samples']} spp" for sc, run in groups], fontsize=7)
    ax.set_ylabel("ms")
    ax.set_title(f"shading pass per strategy, {data['device']['name']}", fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "shading.png", dpi=110)
    plt.close(fig)
    return True


def sweep_materials(name):
    return int(name[len("spheres-"):-1]) if name.startswith("spheres-") and name.endswith("m") else None


def material_sweep_plot(data, out):
    """Shading time against the material count, one line per strategy."""
    if not data.get("material_sweep"):
        return False
    series = {}
    for sc in data["scenes"]:
        n = sweep_materials(sc["name"])
        for run in sc["runs"]:
            for s, v in strategy_runs(run):
                series.setdefault(s, []).append((n, passes(v).get("shading", 0)))
    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    for s, pts in series.items():
        pts.sort()
        ax.plot([n for n, _ in pts], [ms for _, ms in pts], "o-", label=s)
    ax.set_xscale("log", base=4)
    ax.set_xlabel("materials (spheres-<N>m: the same picture)")
    ax.set_ylabel("shading pass (ms)")
    ax.set_title(f"material-count sweep at {data['samples'][0]} spp, {data['device']['name']}", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "material_sweep.png", dpi=110)
    plt.close(fig)
    return True


def shading_per_record(run, pipe):
    """The shading pass's milliseconds per thousand shading records of a run."""
    records = run.get("covered_pixels", 0) * pipe.get("shading_samples_per_covered_pixel", 0)
    return 1e3 * passes(pipe).get("shading", 0) / records if records else None


def tessellation_plot(data, out):
    """Scenes with patches run once per tessellation level (<scene>-L<level>):
    G-buffer/visibility and forward/visibility frame-time ratios against the
    level, one line per sample count, and the visibility shading pass's cost
    per record against the plain-triangle scenes'."""
    tess = [sc for sc in data["scenes"] if "tess_level" in sc and not sc.get("tess_edge_pixels")]
    if not tess:
        return False
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 3.8))
    for spp in data["samples"]:
        pts = []
        for sc in tess:
            run = next((r for r in sc["runs"] if r["samples"] == spp), None)
            p = by_pipeline(run) if run else {}
            if "visibility" not in p:
                continue
            v = p["visibility"]["frame_median_ms"]
            pts.append((sc["tess_level"], p["gbuffer"]["frame_median_ms"] / v if "gbuffer" in p else None,
                        p["forward"]["frame_median_ms"] / v if "forward" in p else None,
                        shading_per_record(run, p["visibility"])))
        pts.sort()
        xs = [x for x, *_ in pts]
        if any(g is not None for _, g, _, _ in pts):
            ax.plot(xs, [g for _, g, _, _ in pts], "o-", color=PIPE_COLORS["gbuffer"], alpha=0.5 + 0.5 * (spp == 1),
                    label=f"G-buffer / visibility, {spp} spp")
        if any(f is not None for _, _, f, _ in pts):
            ax.plot(xs, [f for _, _, f, _ in pts], "s--", color=PIPE_COLORS["forward"], alpha=0.5 + 0.5 * (spp == 1),
                    label=f"forward / visibility, {spp} spp")
        bx.plot(xs, [c for *_, c in pts], "o-", label=f"patches, {spp} spp")
        for sc in data["scenes"]:
            if "tess_level" in sc:
                continue
            run = next((r for r in sc["runs"] if r["samples"] == spp), None)
            p = by_pipeline(run) if run else {}
            c = shading_per_record(run, p["visibility"]) if "visibility" in p else None
            if c is not None:
                bx.axhline(c, lw=0.8, ls=":", color="gray")
                bx.annotate(f"{sc['name']} {spp} spp", (xs[-1] if xs else 1, c), fontsize=7, ha="right", va="bottom")
    for a in (ax, bx):
        a.set_xscale("log", base=2)
        a.set_xlabel("tessellation level")
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    ax.axhline(1, color="black", lw=0.8)
    ax.set_ylabel("frame time / visibility's")
    bx.set_ylabel("visibility shading ms per 1000 records")
    fig.suptitle(f"patches (paper §5.1) at {data['resolution'][0]}x{data['resolution'][1]}, {data['device']['name']}",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "tessellation.png", dpi=110)
    plt.close(fig)
    return True


def passes(pipe):
    return {p["name"]: p["median_ms"] for p in pipe["passes"]}


def by_pipeline(run):
    return {p["pipeline"]: p for p in run["pipelines"]}


def fig5(data, out):
    scenes = data["scenes"]
    fig, axes = plt.subplots(1, len(scenes), figsize=(4.2 * len(scenes), 3.6), squeeze=False)
    for ax, sc in zip(axes[0], scenes):
        xs, vs_gb, vs_fw = [], [], []
        for run in sc["runs"]:
            p = by_pipeline(run)
            if "visibility" not in p:
                continue
            v = p["visibility"]["frame_median_ms"]
            xs.append(run["samples"])
            vs_gb.append(100 * (p["gbuffer"]["frame_median_ms"] / v - 1) if "gbuffer" in p else None)
            vs_fw.append(100 * (p["forward"]["frame_median_ms"] / v - 1) if "forward" in p else None)
        labels = [str(x) for x in xs]
        if any(y is not None for y in vs_gb):
            ax.plot(labels, vs_gb, "o-", color=PIPE_COLORS["gbuffer"], label="vs G-buffer")
        if any(y is not None for y in vs_fw):
            ax.plot(labels, vs_fw, "s--", color=PIPE_COLORS["forward"], label="vs forward")
        ax.axhline(0, color="black", lw=0.8)
        ax.set_title(sc["name"])
        ax.set_xlabel("visibility samples per pixel")
        ax.set_ylabel("speedup of visibility buffer (%)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"fps_visibility / fps_other - 1 at {data['resolution'][0]}x{data['resolution'][1]}, {data['device']['name']}",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "fig5_speedup.png", dpi=110)
    plt.close(fig)


def fig6(data, out):
    spp = max(data["samples"])
    scenes = data["scenes"]
    bars = sum(len(r["pipelines"]) for sc in scenes for r in sc["runs"] if r["samples"] == spp)
    fig, ax = plt.subplots(figsize=(2.2 + 0.36 * bars + 0.3 * len(scenes), 5.2))
    x, ticks, tick_labels = 0.0, [], []
    used = set()
    for sc in scenes:
        run = next((r for r in sc["runs"] if r["samples"] == spp), None)
        if run is None:
            continue
        for pipe in run["pipelines"]:
            bottom = 0.0
            totals = {}
            for name, ms in passes(pipe).items():
                phase = PHASES.get(name)
                if phase:
                    totals[phase] = totals.get(phase, 0.0) + ms
            for phase in PHASE_COLORS:
                if phase in totals:
                    ax.bar(x, totals[phase], bottom=bottom, color=PHASE_COLORS[phase], width=0.8,
                           label=phase if phase not in used else None)
                    used.add(phase)
                    bottom += totals[phase]
            ticks.append(x)
            tick_labels.append(f"{sc['name']}: {pipe['pipeline']}")
            x += 1
        x += 0.8
    ax.set_xticks(ticks, tick_labels, fontsize=7, rotation=90)
    ax.set_ylabel("ms")
    ax.set_title(f"time per phase at {spp} samples per pixel, {data['device']['name']}", fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "fig6_phases.png", dpi=110)
    plt.close(fig)


def memory(data, out):
    fig, ax = plt.subplots(figsize=(5.5, 3.6))
    sc = data["scenes"][0]
    series = {}
    for run in sc["runs"]:
        for pipe in run["pipelines"]:
            if ":" in pipe["pipeline"]:
                continue  # another shading strategy: the same targets
            targets = sum(r["bytes"] for r in pipe["resources"] if "light lists" not in r["name"]
                          and not r["name"].startswith(("worklist", "tile list")))
            series.setdefault(pipe["pipeline"], []).append((run["samples"], targets / MIB))
    for name, pts in series.items():
        ax.plot([str(s) for s, _ in pts], [m for _, m in pts], "o-", color=color(name), label=name)
    ax.set_xlabel("samples per pixel")
    ax.set_ylabel("render targets (MiB)")
    ax.set_title(f"render-target memory at {data['resolution'][0]}x{data['resolution'][1]}", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "memory.png", dpi=110)
    plt.close(fig)


def contact_sheet(data, folder, out):
    spp = max(data["samples"])
    cells = []
    for sc in data["scenes"]:
        run = next((r for r in sc["runs"] if r["samples"] == spp), None)
        row = [(sc["name"], p["pipeline"], p["image"]) for p in (run["pipelines"] if run else []) if "image" in p]
        if row:
            cells.append(row)
    if not cells:
        return
    cols = max(len(r) for r in cells)
    fig, axes = plt.subplots(len(cells), cols, figsize=(3.4 * cols, 2.1 * len(cells)), squeeze=False)
    for i, row in enumerate(cells):
        for k in range(cols):
            ax = axes[i][k]
            ax.axis("off")
            if k < len(row):
                scene, pipe, img = row[k]
                ax.imshow(mpimg.imread(folder / img))
                ax.set_title(f"{scene} / {pipe}, {spp} spp", fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "contact_sheet.png", dpi=110)
    plt.close(fig)


def targets(data):
    """The speed goals, each met or not, with the numbers and the pass responsible.
    They were set for lavapipe at 1920x1080 on the paper's scenes and are
    checked with the default strategy ("visibility")."""
    rows = []
    lavapipe = "llvmpipe" in data["device"]["name"] and list(data["resolution"]) == [1920, 1080]
    goal_gb4 = {"warehouse": 1.5, "ecosystem": 1.5, "spheres": 1.25}
    paper = ("warehouse", "ecosystem", "spheres")
    for sc in data["scenes"]:
        for run in sc["runs"]:
            p = by_pipeline(run)
            if "visibility" not in p:
                continue
            vis = p["visibility"]
            vp = passes(vis)
            vf = vis["frame_median_ms"]
            label = f"{sc['name']} {run['samples']} spp"
            goals = lavapipe and run["samples"] in (1, 4)
            if "gbuffer" in p and goals and sc["name"] in paper:
                goal = goal_gb4[sc["name"]] if run["samples"] == 4 else 1.0
                gp = passes(p["gbuffer"])
                ratio = p["gbuffer"]["frame_median_ms"] / vf
                why = ""
                if ratio < goal:
                    why = (f"visibility pass {vp.get('visibility', 0):.0f} ms vs G-buffer pass {gp.get('gbuffer', 0):.0f} ms; "
                           f"shading {vp.get('shading', 0):.0f} ms vs lighting {gp.get('lighting', 0):.0f} ms")
                rows.append((f"gbuffer/visibility >= {goal}x ({label})", ratio >= goal, f"{ratio:.2f}x", why))
            if "forward" in p and goals and (sc["name"] in paper or sc["name"].endswith((".glb", ".gltf"))):
                goal = 1.0 if run["samples"] == 4 else 0.95
                if run["samples"] == 4 or sc["name"] in paper:
                    fp = passes(p["forward"])
                    ratio = p["forward"]["frame_median_ms"] / vf
                    why = "" if ratio >= goal else (
                        f"shading {vp.get('shading', 0):.0f} ms vs forward pass {fp.get('forward', 0):.0f} ms; visibility "
                        f"pass {vp.get('visibility', 0):.0f} ms vs depth prepass {fp.get('depth', 0):.0f} ms")
                    rows.append((f"forward/visibility >= {goal}x ({label})", ratio >= goal, f"{ratio:.2f}x", why))
            for name, keys in (("light lists", ("light lists",)), ("worklist", ("worklist build", "worklist sort", "bin scatter"))):
                ms = sum(vp.get(k, 0) for k in keys)
                share = 100 * ms / vf
                rows.append((f"{name} <= 5% of the visibility frame ({label})", share <= 5,
                             f"{share:.1f}% ({ms:.1f} of {vf:.1f} ms)", "" if share <= 5 else " + ".join(keys)))
            if "depth" in p:
                ratio = vp.get("visibility", 0) / max(passes(p["depth"]).get("depth", 1e-9), 1e-9)
                rows.append((f"visibility pass <= 1.15x depth-only ({label})", ratio <= 1.15, f"{ratio:.2f}x",
                             "" if ratio <= 1.15 else "visibility pass: the ID write (fragment shader and color target)"))
    if data.get("material_sweep"):
        shade = {sc["name"]: passes(by_pipeline(sc["runs"][0])["visibility"]).get("shading")
                 for sc in data["scenes"] if sc["runs"] and "visibility" in by_pipeline(sc["runs"][0])}
        if shade.get("spheres-1024m") and shade.get("spheres-4m"):
            ratio = shade["spheres-1024m"] / shade["spheres-4m"]
            rows.append(("shading of spheres-1024m <= 1.1x spheres-4m (default strategy)", ratio <= 1.1,
                         f"{ratio:.2f}x ({shade['spheres-1024m']:.1f} vs {shade['spheres-4m']:.1f} ms)",
                         "" if ratio <= 1.1 else "shading: a fixed cost per (tile, material) pair of the worklist"))
    # Memory at 1080p, 8 samples, from each pipeline's bytes per sample.
    sc = data["scenes"][0]
    run = sc["runs"][-1]
    w, h = data["resolution"]
    per = w * h * run["samples"]
    for pipe in run["pipelines"]:
        if ":" in pipe["pipeline"]:
            continue  # another shading strategy: the same targets
        res = {r["name"]: r["bytes"] for r in pipe["resources"]}
        if "visibility IDs" in res:
            ids = res["visibility IDs"] / per * 1920 * 1080 * 8
            if "tess_level" in sc:  # paper §5.1's 8-byte patch sample
                rows.append(("patch IDs at 1080p, 8 spp = 133 MB", abs(ids - 132_710_400) < 1,
                             f"{ids / MB:.1f} MB ({ids / MIB:.1f} MiB)", ""))
            else:
                rows.append(("IDs at 1080p, 8 spp = 64 MB", abs(ids - 66_355_200) < 1, f"{ids / MB:.1f} MB ({ids / MIB:.1f} MiB)", ""))
        gb = sum(v for k, v in res.items() if k.startswith("gbuffer "))
        if gb:
            gb = gb / per * 1920 * 1080 * 8
            rows.append(("G-buffer at 1080p, 8 spp = 398 MB", abs(gb - 398_131_200) < 1, f"{gb / MB:.1f} MB", ""))
    return rows


# The scopes of each method's transparent passes (common/transparent_pass,
# visibility/oit_*), and the resources that hold the layers.
TRANSPARENT_SCOPES = ("transparency", "transparent visibility", "transparent resolve", "transparent worklist",
                      "transparent shading")
TRANSPARENT_RESOURCES = ("transparent layers", "transparent list", "transparent worklist", "transparent tile list",
                         "transparent dispatch", "transparent draw")


def transparency(data):
    """Scenes with transparent surfaces, per pipeline and method: the
    transparent passes beside the frame, and the memory that holds the layers
    (sorted: RGBA16F layer targets; oit: the per-pixel lists, 8 bytes of depth
    and ID per layer plus 8 of link, coverage and alpha, where a G-buffer layer
    would need 24)."""
    lines = []
    for sc in data["scenes"]:
        for run in sc["runs"]:
            for pipe in run["pipelines"]:
                ps = passes(pipe)
                ms = sum(ps.get(k, 0.0) for k in TRANSPARENT_SCOPES)
                if "transparency" not in pipe or pipe["pipeline"] == "depth":
                    continue
                res = {r["name"]: r["bytes"] for r in pipe["resources"]}
                mem = sum(v for k, v in res.items() if k.startswith(TRANSPARENT_RESOURCES))
                lists = pipe.get("transparent_lists")
                note = ""
                if pipe["transparency"] == "stochastic":
                    lines.append(f"| {sc['name']} | {run['samples']} | {pipe['pipeline']} | stochastic | "
                                 f"{pipe['frame_median_ms']:.1f} | in the opaque passes | | 0 | transparent fragments "
                                 f"cover alpha x samples of their pixel in the "
                                 f"{'G-buffer' if pipe['pipeline'].startswith('gbuffer') else 'visibility buffer'} |")
                    continue
                if lists:
                    note = (f"{lists['layers']:,} layers, at most {lists['max_layers_per_pixel']} a pixel, "
                            f"{lists['overflow_pixels']} pixels past 16, {lists['nodes_dropped_pool_full']} dropped; "
                            f"as 24-byte G-buffer layers {24 * lists['layers'] / MIB:.1f} MiB")
                lines.append(f"| {sc['name']} | {run['samples']} | {pipe['pipeline']} | {pipe['transparency']} | "
                             f"{pipe['frame_median_ms']:.1f} | {ms:.1f} | {100 * ms / pipe['frame_median_ms']:.0f}% | "
                             f"{mem / MIB:.1f} | {note} |")
    if not lines:
        return []
    return ["| scene | spp | pipeline | method | frame ms | transparency ms | share | transparency memory MiB | lists |",
            "|---|---|---|---|---|---|---|---|---|"] + lines


# The raster pass of each pipeline that culling relieves.
RASTER_PASS = {"visibility": "visibility", "depth": "depth", "gbuffer": "gbuffer", "forward": "depth"}


def culling(data):
    """Every pipeline with a culling mode beside itself with --culling off
    in the same interleaving (a mode other than the device's default is named
    <pipeline>@<mode>): the frame, its raster pass (the forward pipeline's
    depth prepass; its colour pass draws the same triangles), and the
    triangles each culling test left."""
    lines = []
    for sc in data["scenes"]:
        for run in sc["runs"]:
            groups = {}
            for pipe in run["pipelines"]:
                groups.setdefault(pipe["pipeline"].split("@", 1)[0].split("~", 1)[0], []).append(pipe)
            for base, pipes in groups.items():
                off = next((q for q in pipes if q.get("culling", {}).get("mode") == "off"), None)
                if off is None:
                    continue
                rp = RASTER_PASS.get(base.split(":")[0].split("+")[0], "")
                for pipe in pipes:
                    cu = pipe.get("culling", {})
                    mode = cu.get("mode", "off")
                    if pipe is off or mode == "off":
                        continue
                    a, b = passes(off).get(rp), passes(pipe).get(rp)
                    tris = cu.get("triangles", 0)
                    drawn = f"{cu.get('drawn_triangles', 0):,} of {tris:,} ({100 * cu.get('drawn_triangles', 0) / tris:.0f}%)" if tris else ""
                    occ = f"{cu['occlusion_culled_triangles']:,}" if "occlusion_culled_triangles" in cu else "–"
                    if cu.get("raster", "hardware") != "hardware":
                        mode += f", {cu['raster']} raster"
                    if cu.get("triangle_culling") is False:
                        mode += ", clusters only"
                    lines.append(f"| {sc['name']} | {run['samples']} | {base} | {mode} | {off['frame_median_ms']:.1f} | "
                                 f"{pipe['frame_median_ms']:.1f} | {pipe['frame_median_ms'] / off['frame_median_ms']:.2f} | "
                                 f"{rp} {'' if a is None else f'{a:.1f}'} → {'' if b is None else f'{b:.1f}'} "
                                 f"({'' if not a or b is None else f'{b / a:.2f}'}) | {drawn} | "
                                 f"{cu.get('frustum_culled_triangles', 0):,} / {cu.get('cone_culled_triangles', 0):,} / {occ} | "
                                 f"{passes(pipe).get('culling', 0):.1f} |")
    if not lines:
        return []
    return ["| scene | spp | pipeline | culling | frame ms off | frame ms on | on / off | raster pass ms off → on (ratio) | "
            "triangles drawn | culled by frustum / cone / occlusion | culling pass ms |",
            "|---|---|---|---|---|---|---|---|---|---|---|"] + lines


def sweep_area(name):
    """The triangle area of a triangle-sweep scene ("triangles-<A>px"), else None."""
    if not name.startswith("triangles-") or not name.endswith("px"):
        return None
    try:
        return float(name[len("triangles-"):-2])
    except ValueError:
        return None


def raster_sweep(data, out):
    """The visibility pass (its hardware draws and the compute rasterizer
    together) per raster mode against triangle area: a table and a plot."""
    runs = {}  # (area, spp) -> raster -> (ms, drawn triangles, compute triangles)
    for sc in data["scenes"]:
        area = sweep_area(sc["name"])
        if area is None:
            continue
        for run in sc["runs"]:
            for pipe in run["pipelines"]:
                if pipe["pipeline"].split(":")[0].split("@")[0].split("~")[0] != "visibility":
                    continue
                cu = pipe.get("culling", {})
                ms = passes(pipe).get("visibility")
                if ms is not None:
                    runs.setdefault((area, run["samples"]), {})[cu.get("raster", "hardware")] = (
                        ms, cu.get("drawn_triangles", 0), cu.get("compute_rasterized_triangles", 0))
    if not runs:
        return []
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for spp in sorted({sp for _, sp in runs}):
        for raster in sorted({r for v in runs.values() for r in v}):
            pts = sorted((a, v[raster][0]) for (a, sp), v in runs.items() if sp == spp and raster in v)
            ax.plot([a for a, _ in pts], [m for _, m in pts], "o-" if raster == "hardware" else "s--",
                    label=f"{raster}, {spp} spp")
    ax.set_xscale("log", base=2)
    ax.set_yscale("log")
    ax.set_xlabel("triangle area (pixels)")
    ax.set_ylabel("visibility pass (ms)")
    ax.set_title("Visibility pass against triangle size")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "raster_sweep.png", dpi=110)
    plt.close(fig)
    lines = ["| triangle px | spp | raster | visibility ms | / hardware | triangles drawn | of them in compute |",
             "|---|---|---|---|---|---|---|"]
    for (a, sp), v in sorted(runs.items(), key=lambda kv: (kv[0][1], kv[0][0])):
        hw = v.get("hardware", (None,))[0]
        for r, (ms, drawn, comp) in sorted(v.items(), key=lambda kv: (kv[0] != "hardware", kv[0])):
            ratio = f"{ms / hw:.2f}" if hw else ""
            lines.append(f"| {a:g} | {sp} | {r} | {ms:.1f} | {ratio} | {drawn:,} | {comp:,} |")
    return lines


def table(data):
    lines = ["| scene | spp | pipeline | frame ms | passes (median ms) | shading samples / covered px | lights / covered px |",
             "|---|---|---|---|---|---|---|"]
    for sc in data["scenes"]:
        for run in sc["runs"]:
            for pipe in run["pipelines"]:
                ps = ", ".join(f"{k} {v:.1f}" for k, v in passes(pipe).items() if k != "frame" and not k.startswith(("shading:", "transparent shading:")))
                ssp = pipe.get("shading_samples_per_covered_pixel")
                lights = run.get("lights_per_covered_pixel") if pipe["pipeline"] == "visibility" else None
                lines.append(f"| {sc['name']} | {run['samples']} | {pipe['pipeline']} | {pipe['frame_median_ms']:.1f} | {ps} | "
                             f"{'' if ssp is None else f'{ssp:.2f}'} | {'' if lights is None else f'{lights:.1f}'} |")
    return lines


def set_failed_aside(data):
    """Moves the configurations whose pictures failed the bench's check out of
    the runs (they carry no time), and returns them as report lines."""
    lines = []
    for sc in data["scenes"]:
        for run in sc["runs"]:
            failed = [p for p in run["pipelines"] if "failed" in p]
            run["pipelines"] = [p for p in run["pipelines"] if "failed" not in p]
            lines += [f"| {sc['name']} | {run['samples']} | {p['pipeline']} | {p['failed']} |" for p in failed]
    return lines


def main(folder):
    folder = pathlib.Path(folder)
    data = json.loads((folder / "bench.json").read_text())
    failed = set_failed_aside(data)
    sweep = data.get("material_sweep", False)
    if not sweep:
        fig5(data, folder)
        fig6(data, folder)
    has_shading = shading_plot(data, folder)
    has_sweep = material_sweep_plot(data, folder)
    has_tess = tessellation_plot(data, folder)
    memory(data, folder)
    contact_sheet(data, folder, folder)
    dev = data["device"]
    md = [f"# visbuf benchmark: {dev['name']}", "",
          f"{dev['type']}, driver {dev['driver']}, Vulkan {dev['vulkan']}. Resolution {data['resolution'][0]}x"
          f"{data['resolution'][1]}, {data['warmup']} warm-up and {data['frames']} timed frames per pipeline, pipelines "
          f"interleaved frame by frame; medians of GPU timestamps. {data['date']}, revision {data['git_revision']}.", "",
          f"`{data['command_line']}`", ""]
    if data.get("skipped_samples"):
        md += [f"Sample counts not supported by this device, skipped: {data['skipped_samples']}.", ""]
    md += ["## Pictures checked", "",
           "Every timed configuration's last frame was compared with its own first frame and with the run's "
           "reference picture (the G-buffer's of its transparency method): at least 40 dB PSNR and at most 0.25% "
           "of pixels more than 4/255 apart (`kSamePicture`, core/image_compare.h)."
           + (" **These drew a wrong picture and are not timed:**" if failed else " All passed."), ""]
    if failed:
        md += ["| scene | spp | pipeline | check |", "|---|---|---|---|"] + failed + [""]
    if not sweep:
        md += ["## Speedup (paper Figure 5)", "", "![speedup](fig5_speedup.png)", "",
               "## Time per phase (paper Figure 6)", "", "![phases](fig6_phases.png)", ""]
    if has_shading:
        md += ["## Shading strategies", "", "![shading](shading.png)", ""]
    if has_sweep:
        md += ["## Material-count sweep", "", "![material sweep](material_sweep.png)", ""]
    if has_tess:
        md += ["## Tessellation (paper §5.1)", "",
               "Patches tessellated in every pipeline by the same hull and domain stages; the visibility buffer "
               "stores §5.1's 8-byte sample (ID word, patch UV as two 16-bit floats) and reruns the domain stage "
               "per shading record.", "", "![tessellation](tessellation.png)", ""]
    md += ["## Memory", "", "![memory](memory.png)", "",
           "## Targets", "", "| target | met | measured | responsible |", "|---|---|---|---|"]
    for name, ok, value, why in targets(data):
        md.append(f"| {name} | {'yes' if ok else '**no**'} | {value} | {why} |")
    cull = culling(data)
    if cull:
        md += ["", "## Cluster culling", "",
               "Each pipeline with a culling mode beside itself with `--culling off`, interleaved in the same run: "
               "clusters (meshoptimizer meshlets) outside the frustum or facing away, and with "
               "occlusion culling those behind the depth pyramid of what the frame before saw, are not drawn by any "
               "raster pass (`render/common/cluster_cull_pass`). Raster pass times of occlusion culling are both "
               "phases together; the culling pass's time includes the depth pyramid.", ""] + cull
    rsweep = raster_sweep(data, folder)
    if rsweep:
        md += ["", "## Rasterizers against triangle size", "",
               "The visibility pass (hardware draws plus the compute rasterizer and its merge) on screen-filling "
               "grids of equal triangles (`--triangle-sweep`), per `--raster` mode: `compute` takes every cluster "
               "at most 64 pixels across, `hybrid` those whose screen rectangle per triangle is at most "
               f"{data.get('compute_raster_area', 4):g} pixels.", "", "![raster sweep](raster_sweep.png)", ""] + rsweep
    trans = transparency(data)
    if trans:
        md += ["", "## Transparency", "",
               "`sorted`: transparent surfaces sorted back to front per instance and forward-shaded over the "
               "opaque frame, the same pass in every pipeline (`render/common/transparent_pass`). `oit` (visibility "
               "pipeline, default shading strategy): per-pixel lists of the layers' depth and visibility ID, the "
               "nearest 16 weighed in depth order and shaded through their own worklist "
               "(`render/visibility/oit_*`). Transparency ms sums the transparent passes; memory is the buffers "
               "and targets that hold the layers. `stochastic` (visibility and G-buffer pipelines, 4 samples or more): "
               "each transparent fragment covers a hashed subset of its pixel's samples by its alpha and is stored "
               "like an opaque one, no sorting, no lists, no extra memory (Enderton et al. 2010).", ""] + trans
    md += ["", "## All numbers", ""] + table(data)
    md += ["", "## Images", "", "![contact sheet](contact_sheet.png)", ""]
    (folder / "report.md").write_text("\n".join(md) + "\n")

    # Self-contained HTML: the same content with the images inlined.
    def img(name):
        b64 = base64.b64encode((folder / name).read_bytes()).decode()
        return f'<img src="data:image/png;base64,{b64}" style="max-width:100%">'
    body = []
    for line in md:
        if line.startswith("!["):
            body.append(img(line[line.index("(") + 1:-1]))
        elif line.startswith("# "):
            body.append(f"<h1>{html.escape(line[2:])}</h1>")
        elif line.startswith("## "):
            body.append(f"<h2>{html.escape(line[3:])}</h2>")
        elif line.startswith("|"):
            if set(line) <= set("|-"):
                continue
            cells = [html.escape(c.strip()).replace("**", "") for c in line.strip("|").split("|")]
            body.append("<tr>" + "".join(f"<td>{c}</td>" for c in cells) + "</tr>")
        elif line:
            body.append(f"<p>{html.escape(line)}</p>")
    page, in_table = [], False
    for b in body:
        if b.startswith("<tr>") and not in_table:
            page.append('<table border="1" cellspacing="0" cellpadding="3">')
            in_table = True
        if not b.startswith("<tr>") and in_table:
            page.append("</table>")
            in_table = False
        page.append(b)
    if in_table:
        page.append("</table>")
    (folder / "report.html").write_text(
        "<!doctype html><meta charset='utf-8'><title>visbuf benchmark</title>"
        "<body style='font-family:sans-serif;font-size:13px'>" + "\n".join(page) + "</body>\n")
    for name, ok, value, why in targets(data):
        print(f"{'met    ' if ok else 'MISSED '} {name}: {value}{'  -- ' + why if why else ''}")
    for line in failed:
        print(f"FAILED  {line.strip('|').strip()}")
    print(f"report: {folder / 'report.md'} and {folder / 'report.html'}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/bench")
