"""Report of `msd_split`: the split two-mass oscillator against its monolithic solution.

The coupled system (engine/cosim/src/reference/msd.rs) is linear, x' = A x with
x = (x1, v1, x2, v2); its exact solution x(t) = exp(A t) x0 is the reference the
co-simulation's coupling error is measured against.
"""

from __future__ import annotations

import numpy as np

from _report import Report, load_csv, parse_args, system_toml, unit_parameters


def exact(t: np.ndarray, p1: dict, p2: dict) -> np.ndarray:
    m1, k1, c1 = p1.get("m", 1.0), p1.get("k", 10.0), p1.get("c", 0.1)
    m2, k2, c2 = p2.get("m", 1.5), p2.get("k", 20.0), p2.get("c", 0.2)
    kc, cc = p2.get("kc", 100.0), p2.get("cc", 1.0)
    a = np.array(
        [
            [0, 1, 0, 0],
            [(-k1 - kc) / m1, (-c1 - cc) / m1, kc / m1, cc / m1],
            [0, 0, 0, 1],
            [kc / m2, cc / m2, (-k2 - kc) / m2, (-c2 - cc) / m2],
        ]
    )
    x0 = np.array([p1.get("x0", 1.0), p1.get("v0", 0.0), p2.get("x0", 0.0), p2.get("v0", 0.0)])
    w, v = np.linalg.eig(a)
    coeff = np.linalg.solve(v, x0)
    return np.real(np.einsum("ij,tj->ti", v, np.exp(np.outer(t, w)) * coeff))


def main() -> None:
    args = parse_args()
    sysfile = system_toml(args.system)
    rec = load_csv(args.out / "msd.csv")
    t = rec["time"]
    ref = exact(t, unit_parameters(sysfile, "mass"), unit_parameters(sysfile, "coupled"))
    err1 = np.abs(rec["mass.x"] - ref[:, 0])
    err2 = np.abs(rec["coupled.x"] - ref[:, 2])

    rep = Report(args.out, "msd_split: split two-mass oscillator")
    rep.metric("max_error_x1", float(err1.max()), "m", note="vs exp(A t) x0")
    rep.metric("max_error_x2", float(err2.max()), "m", note="vs exp(A t) x0")
    rep.metric("samples", int(t.size))
    rep.metric("step", str(sysfile["system"]["step"]))

    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    ax1.plot(t, rec["mass.x"], label="x1 co-sim")
    ax1.plot(t, ref[:, 0], "--", label="x1 exact")
    ax1.plot(t, rec["coupled.x"], label="x2 co-sim")
    ax1.plot(t, ref[:, 2], "--", label="x2 exact")
    ax1.set_ylabel("position [m]")
    ax1.legend(ncol=2, fontsize=8)
    ax2.semilogy(t, np.maximum(err1, 1e-16), label="|x1 error|")
    ax2.semilogy(t, np.maximum(err2, 1e-16), label="|x2 error|")
    ax2.set_xlabel("time [s]")
    ax2.set_ylabel("error [m]")
    ax2.legend(fontsize=8)
    rep.figure(fig, "positions.png", "Positions of both masses and the coupling error")
    rep.write(headline=["max_error_x1", "max_error_x2"])


if __name__ == "__main__":
    main()
