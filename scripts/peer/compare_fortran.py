#!/usr/bin/env python3
"""Side-by-side timing of `shellwave chain` and Hairer's Fortran DOP853 peer
(issue 22), interleaved in one run.

The peer is ../shared/peers/fortran-dop853 (Hairer's DOP853 with a compiled
right-hand side, the quartic landscape, arrival events located on the dense
output): build it with

    bash ../shared/peers/fortran-dop853/build.sh     # -> /tmp/fortran-dop853/chain_dop853

(needs gfortran: apt-get install -y gfortran). The peer is optional: without
its binary this script says how to build it and exits with status 0.

Cases (the quartic ks = 247.7 N/m, h = 15 mm, a = 1.101e-3 m^2; m = 30 g,
R = 25.4 mm, L_t = 28 mm, tanh drive f = 43.4 1/s, t0 = 0.136 s, paper
coupling, vented outlet, rtol 1e-9, atol 1e-12, events on):

    n500   N = 500, beta = 0,        t in [0, 1.5 s]
    n10    N = 10,  beta = 2.5 kg/s, t in [0, 1 s]

Each case runs the Rust side with the energy ledger (the default) and with
`--no-energy`; the Fortran peer has no ledger and runs once per round. The
runs are interleaved (round r: Rust ledger, Fortran, Rust --no-energy, for
every case, the order rotated from round to round), so that a load that comes
and goes on the machine hits both sides alike. Reported per side: the median
over the rounds of

    wall   the whole process, fork to exit (what a user waits for)
    cpu    the process's user + system CPU time (less sensitive to other jobs)
    integ  the integration alone: `wall_s` of either side's JSON

and the ratio Rust / Fortran of each median, with the RHS calls, accepted and
rejected steps of both sides and the largest difference of their arrival
times (the two codes agree to about 1e-11 s; FMA contraction in the
-march=native Fortran build and the order of operations differ).

Usage: python3 scripts/peer/compare_fortran.py [--runs K] [--cases n500,n10]
       [--rust-bin PATH] [--fortran-bin PATH] [--no-build] [--json-out FILE]
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
PEER_DIR = os.path.abspath(os.path.join(ROOT, "..", "shared", "peers", "fortran-dop853"))
DEFAULT_FORTRAN = os.path.join(
    os.environ.get("BUILD", os.path.join(os.environ.get("TMPDIR", "/tmp"), "fortran-dop853")),
    "chain_dop853",
)
DEFAULT_RUST = os.path.join(ROOT, "target", "release", "shellwave")

QUARTIC = "quartic:ks=247.7N/m,h=15mm,a=1.101e-3m2"

# name: (N, beta kg/s, t_end s)
CASES = {
    "n500": (500, 0.0, 1.5),
    "n10": (10, 2.5, 1.0),
}


def rust_flags(n, beta, t_end):
    return ["chain", "--n", str(n), "--beta", repr(beta), "--t-end", f"{t_end!r}s",
            "--m", "30g", "--r", "25.4mm", "--lt", "28mm", "--landscape", QUARTIC,
            "--excite", "tanh", "--f", "43.4", "--t0", "0.136s",
            "--rtol", "1e-9", "--atol", "1e-12", "--json"]


def fortran_flags(n, beta, t_end):
    return ["--N", str(n), "--beta", repr(beta), "--t-end", repr(t_end),
            "--m", "0.03", "--R", "0.0254", "--Lt", "0.028", "--H", "0.015",
            "--ks", "247.7", "--a", "1.101e-3", "--f", "43.4", "--t0", "0.136",
            "--rtol", "1e-9", "--atol", "1e-12"]


def timed_rusage(cmd):
    """Run cmd with os.wait4 for its CPU time; return (stdout, wall, cpu)."""
    r, w = os.pipe()
    t0 = time.perf_counter()
    pid = os.fork()
    if pid == 0:  # child
        os.close(r)
        os.dup2(w, 1)
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 2)
        try:
            os.execv(cmd[0], cmd)
        finally:
            os._exit(127)
    os.close(w)
    chunks = []
    while True:
        b = os.read(r, 1 << 16)
        if not b:
            break
        chunks.append(b)
    os.close(r)
    _, status, ru = os.wait4(pid, 0)
    wall = time.perf_counter() - t0
    code = os.waitstatus_to_exitcode(status)
    if code != 0:
        raise RuntimeError(f"{' '.join(cmd)} exited {code}")
    return b"".join(chunks).decode(), wall, ru.ru_utime + ru.ru_stime


def median(xs):
    return statistics.median(xs) if xs else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=9, help="interleaved rounds (at least 7)")
    ap.add_argument("--cases", default="n500,n10")
    ap.add_argument("--rust-bin", default=DEFAULT_RUST)
    ap.add_argument("--fortran-bin", default=DEFAULT_FORTRAN)
    ap.add_argument("--no-build", action="store_true",
                    help="do not run `cargo build --release -p shellwave` when the binary is missing")
    ap.add_argument("--json-out", help="write every measurement to this file")
    args = ap.parse_args()

    cases = [c.strip() for c in args.cases.split(",") if c.strip()]
    for c in cases:
        if c not in CASES:
            sys.exit(f"unknown case {c!r}: expected one of {', '.join(CASES)}")
    if args.runs < 1:
        sys.exit("--runs must be >= 1")

    if not (os.path.isfile(args.fortran_bin) and os.access(args.fortran_bin, os.X_OK)):
        print(f"Fortran peer not found at {args.fortran_bin}.\n"
              f"Build it with:  bash {os.path.relpath(os.path.join(PEER_DIR, 'build.sh'))}\n"
              "(needs gfortran: apt-get install -y gfortran; BUILD=DIR puts it elsewhere,\n"
              " then pass --fortran-bin DIR/chain_dop853). Nothing to compare.")
        return 0
    if not os.path.isfile(args.rust_bin):
        if args.no_build:
            sys.exit(f"{args.rust_bin} missing (build: cargo build --release -p shellwave)")
        print("building shellwave (cargo build --release -p shellwave)", file=sys.stderr)
        subprocess.run(["cargo", "build", "--release", "-p", "shellwave"], cwd=ROOT, check=True)

    rust = os.path.abspath(args.rust_bin)
    fort = os.path.abspath(args.fortran_bin)
    # variant: (label, command builder)
    variants = {}
    for c in cases:
        n, beta, t_end = CASES[c]
        variants[(c, "rust")] = [rust] + rust_flags(n, beta, t_end)
        variants[(c, "rust --no-energy")] = [rust] + rust_flags(n, beta, t_end) + ["--no-energy"]
        variants[(c, "fortran")] = [fort] + fortran_flags(n, beta, t_end)
    keys = list(variants)
    meas = {k: {"wall": [], "cpu": [], "integ": []} for k in keys}
    last = {}
    # one warm-up round (page cache, CPU frequency), not counted
    for k in keys:
        timed_rusage(variants[k])
    for r in range(args.runs):
        order = keys[r % len(keys):] + keys[:r % len(keys)]
        for k in order:
            out, wall, cpu = timed_rusage(variants[k])
            j = json.loads(out)
            meas[k]["wall"].append(wall)
            meas[k]["cpu"].append(cpu)
            meas[k]["integ"].append(float(j["wall_s"]))
            last[k] = j

    print(f"# shellwave chain vs Fortran DOP853, {args.runs} interleaved rounds, medians")
    print(f"# rust: {rust}\n# fortran: {fort}")
    print(f"{'case':6} {'side':18} {'wall ms':>8} {'cpu ms':>8} {'integ ms':>9}  "
          f"{'x wall':>6} {'x cpu':>6} {'x integ':>7}  {'rhs':>6} {'acc':>4} {'rej':>3}  max|dt_arr| s")
    report = {"runs": args.runs, "rust_bin": rust, "fortran_bin": fort, "cases": {}}
    for c in cases:
        fk = (c, "fortran")
        fmed = {m: median(meas[fk][m]) for m in ("wall", "cpu", "integ")}
        fj = last[fk]
        report["cases"][c] = {}
        for side in ("rust", "rust --no-energy", "fortran"):
            k = (c, side)
            j = last[k]
            med = {m: median(meas[k][m]) for m in ("wall", "cpu", "integ")}
            if side == "fortran":
                rhs, acc, rej = j["nfev"], j["n_steps"], j["n_rejected"]
                darr = ""
            else:
                rhs, acc, rej = j["rhs_evaluations"], j["accepted_steps"], j["rejected_steps"]
                ra = [t for t in j["arrival_times_s"][1:] if t is not None]
                fa = [t for t in fj["arrival_times_s"][1:] if t is not None and t >= 0]
                if len(ra) == len(fa) and ra:
                    darr = f"{max(abs(a - b) for a, b in zip(ra, fa)):.1e}"
                else:
                    darr = f"arrivals differ: {len(ra)} vs {len(fa)}"
            ratio = {m: med[m] / fmed[m] for m in med}
            print(f"{c:6} {side:18} {med['wall'] * 1e3:8.2f} {med['cpu'] * 1e3:8.2f} "
                  f"{med['integ'] * 1e3:9.3f}  {ratio['wall']:6.2f} {ratio['cpu']:6.2f} "
                  f"{ratio['integ']:7.2f}  {rhs:6d} {acc:4d} {rej:3d}  {darr}")
            report["cases"][c][side] = {
                "median_s": med, "ratio_to_fortran": ratio, "all_s": meas[k],
                "rhs_evaluations": rhs, "accepted_steps": acc, "rejected_steps": rej,
                "max_arrival_difference_s": darr,
            }
    print("# wall: whole process; cpu: user+sys of the process; integ: the JSON's wall_s "
          "(integration only; the Fortran peer's is the median of its --repeat, here 1)")
    print("# Fortran rhs = nfev (its dense output's 3 stages per accepted step included); "
          "acc = accepted steps")
    if args.json_out:
        with open(args.json_out, "w") as fh:
            json.dump(report, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
