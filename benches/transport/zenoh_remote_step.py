"""Remote unit step over Zenoh (loopback) beside Zenoh's own primitives and a raw TCP
ping-pong of the same 66 bytes, all from one process pair per run, interleaved sample by sample.

    .venv/bin/python benches/transport/zenoh_remote_step.py [--quick] [--json PATH]

The figures come from `target/release/examples/rtt small` (engine/transport/examples/rtt.rs:
3000 samples after warm-up of each of: a raw TCP ping-pong between two Rust processes
(`TCP_NODELAY`), a Zenoh get/reply in the remote unit's query mode (`ConsolidationMode::None`),
a pre-declared Zenoh querier, a Zenoh pub/sub ping-pong with express publishers, and the remote
unit step; median and p99 of each run). Runs alternate between Zenoh's default configuration
and its low-latency unicast transport without QoS (benches/transport/zenoh_lowlatency.json5)
with one worker thread per Zenoh runtime pool (`ZENOH_RUNTIME`), the options issue 21 names.
The full size also runs `rtt` once for the Jacobi step over 1, 2 and 4 remote units.
Accuracy: the remote delay unit returns its input on every step and the TCP echo its bytes
(rtt asserts both).
"""

import re
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import harness  # noqa: E402

RTT = harness.REPO / "target/release/examples/rtt"
LOWLATENCY = {
    "MIMIC_BENCH_ZENOH_CONFIG": str(harness.REPO / "benches/transport/zenoh_lowlatency.json5"),
    "ZENOH_RUNTIME": "(app: (worker_threads: 1), acc: (worker_threads: 1), tx: (worker_threads: 1), "
                     "rx: (worker_threads: 1), net: (worker_threads: 1))",
}
SIDES = {
    "tcp": r"raw TCP ping-pong \(Rust, TCP_NODELAY\)",
    "get": r"zenoh get/reply",
    "querier": r"zenoh querier get/reply",
    "pubsub": r"zenoh pub/sub ping-pong \(express\)",
    "step": r"remote unit-step \(set \+ do_step \+ get\)",
}


def rtt_run(low_latency: bool, small: bool = True) -> dict:
    import os
    env = dict(os.environ, **LOWLATENCY) if low_latency else {k: v for k, v in os.environ.items() if k not in LOWLATENCY}
    out = subprocess.run([str(RTT)] + (["small"] if small else []), capture_output=True, text=True, check=True,
                         timeout=300, env=env).stdout
    num = lambda pat: [float(x) for x in re.search(pat, out).groups()]  # noqa: E731
    r = {k: num(pat + r"\s+median\s+(\d+) us, p99\s+(\d+) us") for k, pat in SIDES.items()}
    for n in (1, 2, 4):
        m = re.search(rf"Jacobi step over {n} remote unit\(s\) in {n} process\(es\): median (\d+) us, p99 (\d+) us", out)
        if m:
            r[f"jacobi{n}"] = [float(m.group(1)), float(m.group(2))]
    return r


def main() -> None:
    args = harness.parse_args(__doc__)
    reps = 1 if args.quick else 5
    zenoh_ver = "zenoh 1.10.2"
    with harness.Run(args) as run:
        runs = {False: [], True: []}
        for _ in range(reps):
            for low in (False, True):
                runs[low].append(rtt_run(low))
        med = lambda low, k: [r[k][0] for r in runs[low]]  # noqa: E731
        p99 = lambda low, k: [r[k][1] for r in runs[low]]  # noqa: E731
        note = (f"median of each run's median over {reps} run(s) per configuration, default and low-latency alternating; "
                f"p99 per run: remote step {p99(False, 'step')} (default), {p99(True, 'step')} (low-latency); "
                "every side interleaved sample by sample in one process pair")
        acc_step = harness.accuracy("remote delay returns its input (asserted by rtt)", passed=True, reference="the step's input")
        acc_tcp = harness.accuracy("bytes echoed unchanged (asserted by rtt)", passed=True, reference="the bytes sent")
        for low, tag, what in ((False, "", "default"), (True, "_lowlatency", "low-latency unicast, no QoS, 1 thread per runtime pool")):
            run.add(harness.row(f"remote_step_vs_zenoh{tag}", f"remote unit step over Zenoh (set + do_step + get, 66 B) vs a bare Zenoh get/reply in the same mode, loopback, Zenoh {what}",
                                unit="us", mimic=med(low, "step"), peer=harness.peer("bare Zenoh get/reply (Rust)", zenoh_ver, med(low, "get")),
                                accuracy=acc_step, notes=note))
            run.add(harness.row(f"remote_step_vs_tcp{tag}", f"remote unit step over Zenoh vs a raw TCP ping-pong of 66 B between two Rust processes (TCP_NODELAY), loopback, Zenoh {what}",
                                unit="us", mimic=med(low, "step"), peer=harness.peer("raw TCP ping-pong (Rust std::net, TCP_NODELAY)", "Linux loopback", med(low, "tcp")),
                                accuracy=acc_tcp, notes=note + "; issue 21's moonshot: step within 2x of this and under 50 us"))
            run.add(harness.row(f"zenoh_floor_vs_tcp{tag}", f"Zenoh's fastest request/response primitive here (pub/sub ping-pong, express publishers; querier {sorted(med(low, 'querier'))[len(med(low, 'querier')) // 2]:.0f} us) vs the raw TCP ping-pong: what any Zenoh transport costs on this machine, Zenoh {what}",
                                unit="us", mimic=med(low, "pubsub"), peer=harness.peer("raw TCP ping-pong (Rust std::net, TCP_NODELAY)", "Linux loopback", med(low, "tcp")),
                                accuracy=acc_tcp, notes=note + "; the 'mimic' column is bare Zenoh, no mimic code: the floor for a remote step"))
        if not args.quick:
            full = rtt_run(False, small=False)
            run.add(harness.row("jacobi_4_remote_vs_1", "Jacobi step over 4 remote units in 4 processes vs 1 remote unit (steps sent before any reply is awaited), loopback",
                                unit="us", mimic=[full["jacobi4"][0]], peer=harness.peer("mimic, 1 remote unit (same run)", harness.commit(), [full["jacobi1"][0]]),
                                accuracy=acc_step, notes=f"2 units: {full['jacobi2'][0]:.0f} us; 4 sequential round trips would be 4x the 1-unit step (ratio 0.25)"))


if __name__ == "__main__":
    main()
