#!/usr/bin/env python3
"""Validates a bench.json against bench/schema.json, plus what a schema cannot say."""
import json
import pathlib
import sys

import jsonschema


def main(path):
    data = json.loads(pathlib.Path(path).read_text())
    schema = json.loads((pathlib.Path(__file__).parent / "schema.json").read_text())
    jsonschema.validate(data, schema)
    for scene in data["scenes"]:
        for run in scene["runs"]:
            # The visibility pipeline once per strategy, in --shading order, then the others;
            # on scenes with transparent surfaces, then the visibility pipeline once per
            # transparency method other than sorted.
            base = [p for p in run["pipelines"] if "+" not in p["pipeline"]]
            extra = [p for p in run["pipelines"] if "+" in p["pipeline"]]
            names = [p["pipeline"].split(":")[0] for p in base]
            expected = [n for n in data["pipelines"] for _ in (data["shading"] if n == "visibility" else [n])]
            assert names == expected, f"{scene['name']} {run['samples']} spp: pipelines {names}"
            shading = [p["shading"] for p in base if p["pipeline"].startswith("visibility")]
            assert shading == (data["shading"] if "visibility" in data["pipelines"] else []), shading
            transparent = any("transparency" in p for p in base)
            methods = [m for m in data.get("transparency", ["sorted"]) if m != "sorted"]
            # oit: the visibility pipeline; stochastic: visibility and gbuffer at 4 samples or more.
            has = {"oit": ["visibility"], "stochastic": ["visibility", "gbuffer"] if run["samples"] >= 4 else []}
            want = [f"{k}+{m}" for m in methods for k in data["pipelines"] if k in has[m]] if transparent else []
            assert [p["pipeline"] for p in extra] == want, f"{scene['name']}: {[p['pipeline'] for p in extra]}"
            for p in extra:
                assert p["transparency"] == p["pipeline"].split("+")[1], p["pipeline"]
                assert p["transparency"] != "oit" or "transparent_lists" in p, p["pipeline"]
            for p in run["pipelines"]:
                # A wrong picture is reported as failed and carries no time; a timed one passed its check.
                if "failed" in p:
                    assert not p["check"]["ok"], p["pipeline"]
                    continue
                assert "image" not in p or p["check"]["ok"], f"{p['pipeline']}: timed, but its check failed"
                stats = {x["name"]: x for x in p["passes"]}
                assert "frame" in stats, f"{p['pipeline']}: no frame time"
                for x in p["passes"]:
                    assert x["min_ms"] <= x["median_ms"] <= x["max_ms"], x
                    assert x["median_ms"] <= x["p95_ms"] + 1e-9 <= x["max_ms"] + 1e-6, x
                assert p["resource_bytes"] == sum(r["bytes"] for r in p["resources"])
    print(f"{path}: valid visbuf-bench/1")


if __name__ == "__main__":
    main(sys.argv[1])
