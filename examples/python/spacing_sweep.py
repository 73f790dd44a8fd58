#!/usr/bin/env python3
"""Sweep the spacing and mounting height of a grid of direct-indirect luminaires in an 8 x 6 m office, plot the
working plane's Em and U0 against the spacing, and pick the cheapest layout (fewest luminaires)
that meets EN 12464-1's office task values: Em >= 500 lx and U0 >= 0.6.

Run from the repository root after `pip install .`:  python examples/python/spacing_sweep.py
Pass --client tcp://scheduler:8786 to run the variants on a Dask cluster."""
import argparse
import os

import luxgrid

HERE = os.path.dirname(os.path.abspath(__file__))
LUMINAIRE = os.path.join(HERE, "..", "luminaires", "direct-indirect.ies")
LENGTH, WIDTH, HEIGHT = 8.0, 6.0, 3.0


def grid_layout(nx, ny, z):
    """nx x ny luminaires on a regular grid (spacing L/nx, W/ny, half a spacing from the walls)."""
    return [{"photometry": LUMINAIRE, "position": [LENGTH * (i + 0.5) / nx, WIDTH * (j + 0.5) / ny, z]}
            for j in range(ny) for i in range(nx)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="luxgrid-out/python-example", help="folder for the plot")
    ap.add_argument("--client", default=None, help="dask.distributed scheduler address (default: in-process)")
    args = ap.parse_args()

    scene = {"format": "luxgrid-scene/1", "name": "office-8x6",
             "room": {"length": LENGTH, "width": WIDTH, "height": HEIGHT}, "workplane_height": 0.8,
             "reflectance": {"ceiling": 0.7, "walls": 0.5, "floor": 0.2}, "maintenance_factor": 0.8,
             "texel_size": 0.1, "luminaires": grid_layout(3, 2, 2.8)}
    layouts, labels = [], []
    for nx in (3, 4, 5, 6):
        for ny in (2, 3, 4):
            for z in (2.4, 2.8):
                layouts.append(grid_layout(nx, ny, z))
                labels.append((nx, ny, z))
    client = None
    if args.client:
        from distributed import Client
        client = Client(args.client)
    frame = luxgrid.sweep(scene, {"/luminaires": layouts}, client=client)
    frame["nx"] = [l[0] for l in labels]
    frame["ny"] = [l[1] for l in labels]
    frame["height_m"] = [l[2] for l in labels]
    frame["count"] = frame["nx"] * frame["ny"]
    frame["spacing_m"] = LENGTH / frame["nx"]
    frame = frame.drop(columns=["/luminaires"])
    assert frame["error"].isna().all(), frame["error"].dropna().tolist()

    ok = frame[(frame["workplane.mean_lux"] >= 500) & (frame["workplane.uniformity_u0"] >= 0.6)]
    print(frame[["nx", "ny", "height_m", "spacing_m", "workplane.mean_lux", "workplane.uniformity_u0"]]
          .to_string(index=False))
    if ok.empty:
        print("no layout meets Em >= 500 lx and U0 >= 0.6")
    else:
        best = ok.sort_values(["count", "workplane.mean_lux"]).iloc[0]
        print(f"cheapest layout meeting Em >= 500 lx, U0 >= 0.6: {int(best.nx)} x {int(best.ny)} at "
              f"{best.height_m} m: Em {best['workplane.mean_lux']:.0f} lx, U0 {best['workplane.uniformity_u0']:.2f}")

    import matplotlib
    matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    for (ny, z), g in frame.groupby(["ny", "height_m"]):
        g = g.sort_values("spacing_m")
        a.plot(g["spacing_m"], g["workplane.mean_lux"], marker="o", label=f"{ny} rows, {z} m")
        b.plot(g["spacing_m"], g["workplane.uniformity_u0"], marker="o", label=f"{ny} rows, {z} m")
    a.axhline(500, color="grey", ls="--")
    b.axhline(0.6, color="grey", ls="--")
    a.set(xlabel="spacing along x (m)", ylabel="Em (lx)")
    b.set(xlabel="spacing along x (m)", ylabel="U0")
    a.legend(fontsize=7)
    fig.tight_layout()
    os.makedirs(args.out, exist_ok=True)
    fig.savefig(os.path.join(args.out, "spacing.png"), dpi=100)
    print("plot:", os.path.join(args.out, "spacing.png"))


if __name__ == "__main__":
    main()
