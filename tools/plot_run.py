#!/usr/bin/env python3
"""A run's health at a glance: every observable of a physim trajectory over time, as one PNG.

    tools/plot_run.py OUT.h5 [-o OUT.png] [--title T]

Panels, each only when the file has its series:
  energy            kinetic, potential and total [J], with the drift of the total
                    relative to its start
  momentum          |linear momentum| [kg m s-1] and |angular momentum| [kg m+2 s-1]
  constraints       max |C| [m] and max |C'| [m s-1] (log scale)
  contacts          contact count per sample
  step size         dt per accepted step [s] (log scale), rejected steps marked
The default output is OUT.png beside OUT.h5 (OUT.h5.partial: OUT.png too), and the
title the run's status and scene. Reads .partial files (the rows flushed so far).
"""
import argparse
import pathlib
import sys

import h5py
import numpy as np


def series(f, name):
    """(time, value) of /observables/NAME, cut to the rows both have, or None."""
    if f"observables/{name}/value" not in f:
        return None
    t, v = f[f"observables/{name}/time"][()], f[f"observables/{name}/value"][()]
    n = min(len(t), len(v))
    return t[:n], v[:n]


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def panels(f):
    """[(title, draw(ax))] for what the file holds."""
    out = []
    energies = [(n, series(f, n)) for n in ("kinetic_energy", "potential_energy", "total_energy")]
    if any(s is not None for _, s in energies):
        def draw(ax):
            for name, s in energies:
                if s is not None:
                    ax.plot(s[0], s[1], label=name.replace("_", " "))
            total = dict(energies)["total_energy"]
            if total is not None and len(total[1]) and total[1][0] != 0:
                drift = (total[1] - total[1][0]) / abs(total[1][0])
                ax.set_title(f"energy [J]; total drifts {drift[-1]:+.2e} relative by the end, "
                             f"{np.abs(drift).max():.2e} at most", fontsize=9)
            ax.set_ylabel("J")
            ax.legend(fontsize=8)
        out.append(("energy [J]", draw))
    momenta = [(n, series(f, n)) for n in ("linear_momentum", "angular_momentum")]
    if any(s is not None for _, s in momenta):
        def draw(ax):
            for (name, s), unit in zip(momenta, ("kg m s-1", "kg m+2 s-1")):
                if s is not None:
                    ax.plot(s[0], np.linalg.norm(s[1], axis=-1), label=f"|{name.replace('_', ' ')}| [{unit}]")
            ax.legend(fontsize=8)
        out.append(("momentum", draw))
    position = series(f, "constraint_position_violation")
    velocity = series(f, "constraint_velocity_violation")
    if position is None and series(f, "constraint_violation") is not None:  # files before the split
        t, v = series(f, "constraint_violation")
        position, velocity = (t, v[:, 0]), (t, v[:, 1])
    if position is not None:
        def draw(ax):
            floor = 1e-18  # log scale: zero (an exact projection) is drawn here
            ax.semilogy(position[0], np.maximum(position[1], floor), label="max |C| [m]")
            ax.semilogy(velocity[0], np.maximum(velocity[1], floor), label="max |C'| [m s-1]")
            ax.legend(fontsize=8)
        out.append(("constraint violation", draw))
    contacts = series(f, "contact_count")
    if contacts is not None:
        out.append(("contacts", lambda ax: ax.step(contacts[0], contacts[1], where="post")))
    if "physim/solver/dt" in f and len(f["physim/solver/dt"]):
        t, dt = f["physim/solver/time"][()], f["physim/solver/dt"][()]
        n = min(len(t), len(dt))
        rejected = f["physim/solver/rejected"][:n] if "physim/solver/rejected" in f else np.zeros(n)

        def draw(ax):
            ax.semilogy(t[:n], dt[:n], lw=0.8, label="dt [s]")
            hit = rejected > 0
            if hit.any():
                ax.semilogy(t[:n][hit], dt[:n][hit], "rx", ms=4, label=f"{int(rejected.sum())} rejected")
            ax.legend(fontsize=8)
        out.append(("step size [s]", draw))
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("trajectory", type=pathlib.Path)
    parser.add_argument("-o", "--output", type=pathlib.Path)
    parser.add_argument("--title")
    args = parser.parse_args(argv)
    path = args.trajectory
    out = args.output or path.with_name(path.name.removesuffix(".partial").removesuffix(".h5") + ".png")
    try:
        f = h5py.File(path, "r")
    except OSError as error:
        print(f"plot_run.py: error: cannot open '{path}': {error}", file=sys.stderr)
        return 4
    with f:
        if "physim" not in f or "observables" not in f:
            print(f"plot_run.py: error: '{path}' is not a physim trajectory (no /physim or /observables)",
                  file=sys.stderr)
            return 4
        drawn = panels(f)
        # Imported only now: a refused file costs no matplotlib start-up.
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        status = text(f["physim"].attrs.get("status", "unknown"))
        scene = text(f["parameters"].attrs.get("scene_path", path.name)) if "parameters" in f else path.name
        fig, axes = plt.subplots(len(drawn), 1, figsize=(8, 2.2 * len(drawn) + 0.6), sharex=True, squeeze=False)
        for ax, (title, draw) in zip(axes[:, 0], drawn):
            ax.set_title(title, fontsize=9)
            draw(ax)
            ax.grid(alpha=0.3)
        axes[-1, 0].set_xlabel("time [s]")
        fig.suptitle(args.title or f"{pathlib.Path(scene).name}: {status}", fontsize=10)
        fig.tight_layout()
        # No timestamp in the PNG: the same file gives the same image bytes.
        fig.savefig(out, dpi=100, metadata={"Software": None})
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
