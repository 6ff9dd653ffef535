#!/usr/bin/env python3
"""The lower bound of any culling: a scene of only the triangles that own a
sample. Reads the OBJ `visbuf export` writes (one object per instance,
`instance_<ID>`, faces in the mesh's triangle order, world-space positions)
and a `--dump-ids` file of the same scene and camera, and writes a .glb
holding, per instance, the triangles some sample shows (or, without an IDs
file, all of them, for the same file format's unculled baseline). Benchmark
both with `visbuf bench --scenes FILE.glb --camera SCENE.camera.json`.

    visbuf export --scene warehouse --out w.obj
    visbuf render --scene warehouse --width 1920 --height 1080 --samples 4 --culling off --dump-ids w.ids --out w.png
    bench/visible_only.py w.obj w.ids visible.glb
    bench/visible_only.py w.obj - all.glb
"""
import json
import struct
import sys

import numpy as np

BACKGROUND = 0xFFFFFFFF


def visible_triangles(path):
    ids = np.fromfile(path, dtype=np.uint32).reshape(-1, 2)
    ids = np.unique(ids[ids[:, 0] != BACKGROUND], axis=0)
    keep = {}
    for instance, triangle in ids:
        keep.setdefault(int(instance), []).append(int(triangle))
    return keep, len(ids)


def read_obj(path):
    """(instance, positions, faces as 0-based indices into the instance's positions)."""
    objects, first = [], 1  # OBJ indices count from 1 over the whole file
    instance, positions, faces = None, [], []

    def close():
        nonlocal first
        if instance is not None:
            objects.append((instance, np.array(positions, np.float32), np.array(faces, np.int64) - first))
            first += len(positions)

    with open(path) as f:
        for line in f:
            if line.startswith("o "):
                close()
                instance, positions, faces = int(line.split("_")[-1]), [], []
            elif line.startswith("v "):
                positions.append([float(x) for x in line.split()[1:4]])
            elif line.startswith("f "):
                faces.append([int(x.split("/")[0]) for x in line.split()[1:4]])
    close()
    return objects


def write_glb(path, meshes):
    data, views, accessors, gltf_meshes = bytearray(), [], [], []
    for positions, indices in meshes:
        for blob, target in ((positions.tobytes(), 34962), (indices.tobytes(), 34963)):
            data += b"\0" * (-len(data) % 4)
            views.append({"buffer": 0, "byteOffset": len(data), "byteLength": len(blob), "target": target})
            data += blob
        accessors.append({"bufferView": len(views) - 2, "componentType": 5126, "count": len(positions),
                          "type": "VEC3", "min": positions.min(0).tolist(), "max": positions.max(0).tolist()})
        accessors.append({"bufferView": len(views) - 1, "componentType": 5125, "count": len(indices), "type": "SCALAR"})
        gltf_meshes.append({"primitives": [{"attributes": {"POSITION": len(accessors) - 2},
                                            "indices": len(accessors) - 1, "material": 0}]})
    data += b"\0" * (-len(data) % 4)
    gltf = {"asset": {"version": "2.0"}, "scene": 0,
            "scenes": [{"nodes": list(range(len(gltf_meshes)))}],
            "nodes": [{"mesh": i} for i in range(len(gltf_meshes))], "meshes": gltf_meshes,
            # Double-sided, as the procedural scenes' materials: nothing is back-face culled.
            "materials": [{"doubleSided": True, "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1]}}],
            "accessors": accessors, "bufferViews": views, "buffers": [{"byteLength": len(data)}]}
    text = json.dumps(gltf).encode()
    text += b" " * (-len(text) % 4)
    with open(path, "wb") as f:
        f.write(struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(text) + 8 + len(data)))
        f.write(struct.pack("<II", len(text), 0x4E4F534A) + text)
        f.write(struct.pack("<II", len(data), 0x004E4942) + data)


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    obj, ids, out = sys.argv[1:]
    keep, shown = visible_triangles(ids) if ids != "-" else (None, None)
    meshes, triangles = [], 0
    for instance, positions, faces in read_obj(obj):
        if keep is not None:
            faces = faces[sorted(keep[instance])] if instance in keep else faces[:0]
        if len(faces) == 0:
            continue
        used, remap = np.unique(faces.ravel(), return_inverse=True)  # only the vertices the kept faces use
        meshes.append((positions[used], remap.astype(np.uint32)))
        triangles += len(faces)
    write_glb(out, meshes)
    print(f"wrote {out}: {triangles} triangles of {len(meshes)} instances"
          + (f" ({shown} shown by a sample)" if shown is not None else ""))


if __name__ == "__main__":
    main()
