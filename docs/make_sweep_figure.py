"""Make the figure of docs/sweep.md from a 10**8-sample sweep of the UR5.

Run by hand (it takes tens of minutes on two cores):

    python docs/make_sweep_figure.py [--store ur5-1e8.zarr] [--scheduler tcp://host:8786]

The sweep is written to ``--store`` as it runs, so an interrupted run continues
where it stopped when started again; a finished store is only drawn.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import kinedyn as kd

HERE = Path(__file__).resolve().parent
FIGURE = HERE / "figures" / "sweep_ur5_1e8.png"
ARGS = dict(metrics="reach,gravity_torque_margin", samples=10 ** 8, seed=0, voxel=0.025)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--store", default="ur5-1e8.zarr", help="Zarr store of the sweep (written, or resumed)")
    ap.add_argument("--scheduler", default=None, help="a Dask scheduler address (default: a local cluster)")
    args = ap.parse_args()

    def progress(done, total, samples, seconds):
        if done % 25 == 0 or done == total:
            print(f"{done}/{total} blocks, {samples / max(seconds, 1e-9):,.0f} configurations/s", flush=True)

    ur5 = kd.load("ur5")
    res = kd.sweep(ur5, ARGS["metrics"], ARGS["samples"], seed=ARGS["seed"], voxel=ARGS["voxel"],
                   client=args.scheduler, out=args.store, progress=progress, note=print, checkpoint_seconds=30)
    p = kd.viz.plot_sweep(res, FIGURE, metric="gravity_torque_margin", stat="max", dpi=100)
    print(res)
    print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
