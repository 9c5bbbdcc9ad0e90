#!/usr/bin/env python3
"""Stopping distance against road friction, with and without ABS: a
sweep-like loop over the Python binding, plotted with matplotlib when it
is installed (else printed as a table).

    PYTHONPATH=python python3 examples/python/mu_sweep.py [--out mu.png]

From a checkout after `make`: the binding finds build/libabsim.so.1 and
the presets beside it.  With the python3-absim package installed, no
PYTHONPATH is needed."""

import argparse

import numpy as np

import absim

PRESET = "fig3-4-abs"
MODES = ["off", "fixed", "variable", "adaptive"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", help="write the plot to this file (needs matplotlib)")
    ap.add_argument("--preset", default=PRESET)
    args = ap.parse_args()

    mus = np.round(np.arange(0.2, 0.95, 0.1), 2)
    table = {}
    for mode in MODES:
        row = []
        for mu in mus:
            try:
                r = absim.run(args.preset, sets={"road.mu": float(mu), "abs.mode": mode})
                row.append(r.summary["stopping_distance_m"])
            except absim.Error as e:       # a failed run is a result, not a crash
                print("%s mu %.2f: %s" % (mode, mu, e))
                row.append(float("nan"))
        table[mode] = row

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        plt = None
    if plt is None or not args.out:
        print("mu    " + "".join("%10s" % m for m in MODES))
        for i, mu in enumerate(mus):
            print("%.2f  " % mu + "".join("%10.2f" % table[m][i] for m in MODES))
        if args.out:
            print("matplotlib is not installed (Debian: python3-matplotlib): no plot")
        return
    for mode in MODES:
        plt.plot(mus, table[mode], marker="o", label=mode)
    plt.xlabel("road friction mu")
    plt.ylabel("stopping distance, m")
    plt.title("%s (absim %s)" % (args.preset, absim.version()))
    plt.legend()
    plt.grid(True)
    plt.savefig(args.out, dpi=100)
    print("wrote " + args.out)


if __name__ == "__main__":
    main()
