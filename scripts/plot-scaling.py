#!/usr/bin/env python3
"""Plot `seafrost bench --json` runs of the scaling study (docs/PERFORMANCE.md, issue 16).

Usage: scripts/plot-scaling.py DIR OUT.png, where DIR holds WxH_P.json for the sizes
640x360, 1280x720, 1920x1080 and the prop factors 1, 4, 16 (the loop in PERFORMANCE.md).
Needs matplotlib.
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

SIZES = ["640x360", "1280x720", "1920x1080"]
PROPS = [1, 4, 16]
PASSES = ["shadow.sun", "scene.prepass", "scene.opaque", "water.surface",
          "water.reflection", "post.camera_blur", "post.grade"]


def load(d, s, p):
    with open(f"{d}/{s}_{p}.json") as f:
        return json.load(f)


def gpu(j, name):
    for p in j["passes"]:
        if p["name"] == name and p["gpu_ms"] is not None:
            return p["gpu_ms"]
    return float("nan")


def main(d, out):
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    mpx = [int(s.split("x")[0]) * int(s.split("x")[1]) / 1e6 for s in SIZES]
    for p in PROPS:
        a.plot(mpx, [load(d, s, p)["frame_ms"]["gpu_median"] for s in SIZES], "o-",
               label=f"frame, props x{p}")
    base = load(d, SIZES[0], 1)["frame_ms"]["gpu_median"]
    a.plot(mpx, [base * m / mpx[0] for m in mpx], "k:", label="in proportion to pixels")
    a.set_xlabel("megapixels")
    a.set_ylabel("GPU ms (median)")
    a.set_title("The island's frame against the pixels")
    a.legend(fontsize=8)
    objs = [load(d, "1280x720", p)["objects"] for p in PROPS]
    for name in PASSES:
        b.plot(objs, [gpu(load(d, "1280x720", p), name) for p in PROPS], "o-", label=name)
    b.plot(objs, [load(d, "1280x720", p)["frame_ms"]["gpu_median"] / 10 for p in PROPS],
           "k--", label="frame / 10")
    b.set_xscale("log")
    b.set_xlabel("objects in the scene (props x1, x4, x16)")
    b.set_ylabel("GPU ms (median)")
    b.set_title("1280x720: the passes against the object count")
    b.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=90)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
