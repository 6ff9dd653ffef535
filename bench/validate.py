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
            # The visibility pipeline once per strategy, in --shading order, then the others.
            names = [p["pipeline"].split(":")[0] for p in run["pipelines"]]
            expected = [n for n in data["pipelines"] for _ in (data["shading"] if n == "visibility" else [n])]
            assert names == expected, f"{scene['name']} {run['samples']} spp: pipelines {names}"
            shading = [p["shading"] for p in run["pipelines"] if p["pipeline"].startswith("visibility")]
            assert shading == (data["shading"] if "visibility" in data["pipelines"] else []), shading
            for p in run["pipelines"]:
                stats = {x["name"]: x for x in p["passes"]}
                assert "frame" in stats, f"{p['pipeline']}: no frame time"
                for x in p["passes"]:
                    assert x["min_ms"] <= x["median_ms"] <= x["max_ms"], x
                    assert x["median_ms"] <= x["p95_ms"] + 1e-9 <= x["max_ms"] + 1e-6, x
                assert p["resource_bytes"] == sum(r["bytes"] for r in p["resources"])
    print(f"{path}: valid visbuf-bench/1")


if __name__ == "__main__":
    main(sys.argv[1])
