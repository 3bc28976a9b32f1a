#!/usr/bin/env python3
"""The reduced (1-DOF chain) models against the FE array (issue 20).

Runs `shellwave chain --json` for every reduced model and published case
and prints what each reaches, with the FE array's numbers beside them.
The FE numbers are those of docs/fe-array.md (`shellwave chain --model fe`,
32 x 4 for the tanh drive, 16 x 2 at --tol 1e-6 for the pulses): rerunning
them takes hours, so they are copied here. Usage, from the repository root
after `cargo build --release -p shellwave` (about 30 s):

    python3 scripts/reduced_vs_fe.py [PATH_TO_SHELLWAVE]
"""
import json
import subprocess
import sys

EXE = sys.argv[1] if len(sys.argv) > 1 else "./target/release/shellwave"
TRAVEL_MM = 29.248  # 2 H_d of the array shell

# FE array: arrivals (ms) of the shells reached before its stop; shells 2-4 (mm)
FE = {
    "n10-forward": dict(u=[2.467, 1.177, 0.58], stop=None),
    "n10-backward": dict(u=[2.467, 1.177, 0.58], stop=None),
    "n12-forward": dict(u=[2.47, 1.18, None], stop=None),
    "p10psi-forward": dict(arr=[2.361, 3.541, 4.915, 6.363, 8.050], stop=10.1),
    "p10psi-backward": dict(arr=[2.361, 3.541, 4.915, 6.363, 8.050], stop=10.1),
    "p15psi-forward": dict(arr=[], stop=1.10),
    "p20psi-forward": dict(arr=[], stop=0.96),
    "p25psi-forward": dict(arr=[], stop=0.82),
}

# (name, flags, run the pulses too: a drive table changes only the tanh drive)
MODELS = [
    ("default: loaded, work, 30 g, drive table", [], True),
    ("loaded, work, path mass, drive table", ["--mass-model", "path"], True),
    ("loaded, work, 30 g, no drive table", ["--drive-table", "none"], False),
    ("loaded, paper, path mass", ["--coupling", "paper", "--mass-model", "path", "--drive-table", "none"], True),
    ("loaded, paper, path mass, drive table", ["--coupling", "paper", "--mass-model", "path"], False),
    ("MEP, work, 30 g, drive table",
     ["--landscape", "builtin:paper-double", "--coupling", "work", "--drive-table", "builtin:paper-double"], False),
    ("MEP, paper, 30 g, drive table",
     ["--landscape", "builtin:paper-double", "--coupling", "paper", "--drive-table", "builtin:paper-double"], False),
    ("MEP, work, 30 g", ["--landscape", "builtin:paper-double", "--coupling", "work"], True),
    ("MEP, work, path mass", ["--landscape", "builtin:paper-double", "--coupling", "work", "--mass-model", "path"], True),
    ("MEP, paper, 30 g (the model before)", ["--landscape", "builtin:paper-double", "--coupling", "paper"], True),
]


def run(case, flags):
    tanh = case.startswith("n1")
    cmd = [EXE, "chain", "-s", case, "--json", "--t-end", "0.4s" if tanh else "0.2s"] + flags
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        return None, r.stderr.strip().splitlines()[-1][:160]
    return json.loads(r.stdout), None


for name, flags, pulses in MODELS:
    print(f"== {name}")
    for case, fe in FE.items():
        tanh = case.startswith("n1")
        if not tanh and not pulses:
            continue
        d, err = run(case, flags)
        if d is None:
            print(f"  {case:16s} error: {err}")
            continue
        n = len(d["final_u_m"])
        fwd = d["direction"] == "forward"
        order = list(range(n)) if fwd else list(range(n - 1, -1, -1))
        arr = [d["arrival_times_s"][j] for j in order]
        if tanh:
            u = [d["final_u_m"][j] * 1e3 for j in order[1:4]]
            u = u if fwd else [TRAVEL_MM - x for x in u]
            reached = sum(a is not None for a in arr)
            dev = " ".join(f"{(x - f) / f * 100:+.1f}%" for x, f in zip(u, fe["u"]) if f)
            print(f"  {case:16s} reached {reached} (FE 1), switched {d['switched']}; shells 2-4 at "
                  f"{u[0]:.2f} {u[1]:.2f} {u[2]:.2f} mm (FE {fe['u'][0]} {fe['u'][1]} {fe['u'][2]}: {dev})")
        else:
            win = [a * 1e3 for a in arr if a is not None and a * 1e3 <= fe["stop"]]
            dev = " ".join(f"{(w - f) / f * 100:+.0f}%" for w, f in zip(win, fe["arr"]))
            print(f"  {case:16s} reached by {fe['stop']} ms: {len(win)} (FE {len(fe['arr'])}); "
                  f"arrivals {' '.join(f'{w:.2f}' for w in win)} ({dev}); switched at 0.2 s {d['switched']}")
