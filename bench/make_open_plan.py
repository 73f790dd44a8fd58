#!/usr/bin/env python3
"""Writes the open-plan bench scenes (issue 15): an empty L x W x 3 m office with a regular
grid of recessed downlights, and optionally desks and cabinets. Used for bench/open-plan*.json
and by scripts/scaling (docs/performance.md, "Building scale").

  bench/make_open_plan.py LENGTH WIDTH [--desks] [--patch P] [--texel T] [--photometry F] > scene.json

Luminaires: one per 12.5 m2 on a grid of nx x ny (nx/ny close to L/W), 3000 lm each at
2.95 m; desks (1.6 x 0.8 x 0.75 m) one per 15 m2 in rows, cabinets (1.0 x 0.5 x 1.2 m) along
the walls, one per 75 m2."""
import argparse
import json
import math


def grid(n_total, length, width):
    nx = max(1, round(math.sqrt(n_total * length / width)))
    ny = max(1, round(n_total / nx))
    return nx, ny


def scene(length, width, desks=False, patch=0.25, texel=0.125, name=None, photometry="../examples/luminaires/downlight.ies"):
    area = length * width
    nx, ny = grid(max(1, round(area / 12.5)), length, width)
    s = {
        "format": "luxgrid-scene/1",
        "name": name or ("open-plan-%gx%g%s" % (length, width, "-furnished" if desks else "")),
        "room": {"length": length, "width": width, "height": 3.0},
        "workplane_height": 0.75,
        "reflectance": {"ceiling": 0.8, "walls": 0.5, "floor": 0.2},
        "maintenance_factor": 0.8,
        "texel_size": texel,
        "indirect": "radiosity",
        "patch_size": patch,
        "luminaires": [
            {"photometry": photometry,
             "position": [round((i + 0.5) * length / nx, 4), round((j + 0.5) * width / ny, 4), 2.95]}
            for j in range(ny) for i in range(nx)
        ],
    }
    if desks:
        obstacles = []
        kx, ky = grid(max(1, round(area / 15.0)), length, width)
        for j in range(ky):
            for i in range(kx):
                obstacles.append({"name": "desk-%d" % (len(obstacles) + 1),
                                  "position": [round((i + 0.5) * length / kx, 4), round((j + 0.5) * width / ky, 4), 0.0],
                                  "size": [1.6, 0.8, 0.75],
                                  "reflectance": {"top": 0.5, "bottom": 0.3, "sides": 0.4}})
        n_cab = max(1, round(area / 75.0))
        for k in range(n_cab):
            # Along the two long walls, 5 cm off them, alternating.
            x = (k // 2 + 0.5) * length / ((n_cab + 1) // 2)
            y = 0.3 if k % 2 == 0 else width - 0.3
            obstacles.append({"name": "cabinet-%d" % (k + 1), "position": [round(x, 4), y, 0.0],
                              "size": [1.0, 0.5, 1.2], "reflectance": {"top": 0.6, "bottom": 0.3, "sides": 0.6}})
        s["obstacles"] = obstacles
    return s


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("length", type=float)
    ap.add_argument("width", type=float)
    ap.add_argument("--desks", action="store_true")
    ap.add_argument("--patch", type=float, default=0.25)
    ap.add_argument("--texel", type=float, default=0.125)
    ap.add_argument("--name")
    ap.add_argument("--photometry", default="../examples/luminaires/downlight.ies",
                    help="the luminaires' file, relative to the scene's folder or absolute")
    a = ap.parse_args()
    print(json.dumps(scene(a.length, a.width, a.desks, a.patch, a.texel, a.name, a.photometry), indent=1))


if __name__ == "__main__":
    main()
