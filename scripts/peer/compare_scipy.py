#!/usr/bin/env python3
"""Side-by-side comparison of the Rust shellwave chain solver and the scipy
reference (scripts/peer/chain_scipy.py) on identical problems.

Both sides solve the array model of physics.md section 4 with DOP853 (see the
docstring of chain_scipy.py for the exact equations and conventions):
    m u_j'' + beta u_j' + U'(u_j) = A (dp_{j-1} - dp_j),
    dp_j = p_atm (V0 / V_j - 1),  V_j = V0 + dV(u_{j+1}) - dV(u_j),
shell 1 driven by u_1(t) = H [1 + tanh(f (t - t0))], outlet vented.

Cases
  1  N = 10,  m = 0.03 kg, beta = 2.5 kg/s, L_t = 0.028 m, R = 0.0254 m,
     quartic ks = 250 N/m, h = 0.015 m, a = 1.1e-3 m^2, tanh f = 43.4 1/s,
     t0 = 0.136 s, t in [0, 1.0] s, rtol 1e-9, atol 1e-12
  2  N = 500, beta = 0, t in [0, 1.5] s, otherwise as case 1
  3  as case 2 with a tabulated landscape: the same quartic sampled at 521
     uniformly spaced points over u in [-0.5 H, 2.5 H] (CSV u_pole_m,U_J,dV_m3
     in a temporary folder), passed as file:PATH to both
  extra cases (--cases all): 4 = case 3 at rtol 1e-12, atol 1e-15 (the spline
     force is only C^1, so at rtol 1e-9 the arrival times of both codes carry
     ~1e-7 s of integration error); 5 backward tanh with a sealed end; 6, 7 a
     69 kPa / 100 ms pressure pulse (forward vented, backward sealed); 8 work
     coupling, sealed; 9 table landscape, backward wave.

Rust side: `<rust-bin> chain <flags> --json`, run --repeat times (minimum
wall_s kept); built with `cargo build --release -p shellwave` if the binary is
missing (unless --no-build). If the binary cannot be built or run, the scipy
side is still run and reported.

Usage: python3 scripts/peer/compare_scipy.py [--repeat K] [--rust-bin PATH]
       [--cases 1,2,3] [--no-build] [--no-events-timing] [--json-out FILE]
       [--rust-extra '--no-energy']
(--patm is passed to the scipy side only; the Rust CLI uses 101325 Pa.)
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
SCIPY_SCRIPT = os.path.join(HERE, "chain_scipy.py")

QUARTIC = dict(ks=250.0, h=0.015, a=1.1e-3)


def common_flags(n, beta, t_end, landscape, *, rtol="1e-9", atol="1e-12", direction="left",
                 outlet="vented", coupling="paper", excite=("tanh", "--f", "43.4", "--t0", "0.136")):
    return ["--n", str(n), "--m", "0.03", "--beta", repr(beta), "--lt", "0.028",
            "--r", "0.0254", "--patm", "101325", "--landscape", landscape,
            "--excite", *excite, "--from", direction,
            "--coupling", coupling, "--outlet", outlet, "--t-end", repr(t_end),
            "--rtol", rtol, "--atol", atol]


PULSE = ("pressure", "--dp", "68947.57", "--pulse-start", "0", "--pulse", "0.1")


def write_quartic_csv(path, npts=521):
    H, ks, a = QUARTIC["h"], QUARTIC["ks"], QUARTIC["a"]
    u = np.linspace(-0.5 * H, 2.5 * H, npts)
    U = ks / 4 * u**2 * (u / H - 2) ** 2
    with open(path, "w") as fh:
        fh.write("u_pole_m,U_J,dV_m3\n")
        for x, y, z in zip(u, U, a * u):
            fh.write("%.17g,%.17g,%.17g\n" % (x, y, z))
    return path


def parse_json_stdout(text):
    text = text.strip()
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        pass
    for line in reversed(text.splitlines()):
        line = line.strip()
        if line.startswith("{"):
            try:
                return json.loads(line)
            except json.JSONDecodeError:
                continue
    raise ValueError("no JSON object found on stdout")


def run_scipy(flags, repeat, no_events=False, timeout=3600):
    cmd = [sys.executable, SCIPY_SCRIPT] + flags + ["--repeat", str(repeat)]
    if no_events:
        cmd.append("--no-events")
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    if p.returncode != 0:
        raise RuntimeError(f"scipy run failed (rc {p.returncode}): {p.stderr.strip()}")
    return parse_json_stdout(p.stdout)


def find_or_build_rust(rust_bin, build):
    if rust_bin is not None:
        if not os.path.isfile(rust_bin):
            return None, f"--rust-bin {rust_bin} does not exist"
        return rust_bin, None
    path = os.path.join(ROOT, "target", "release", "shellwave")
    if os.path.isfile(path):
        return path, None
    if not build:
        return None, f"{path} missing and --no-build given"
    print(f"[compare] {path} missing; running cargo build --release -p shellwave ...",
          file=sys.stderr)
    try:
        p = subprocess.run(["cargo", "build", "--release", "-p", "shellwave"], cwd=ROOT,
                           capture_output=True, text=True, timeout=3600)
    except (OSError, subprocess.TimeoutExpired) as exc:
        return None, f"cargo build failed to run: {exc}"
    if p.returncode != 0:
        tail = "\n".join(p.stderr.strip().splitlines()[-15:])
        return None, f"cargo build --release -p shellwave failed (rc {p.returncode}):\n{tail}"
    if not os.path.isfile(path):
        return None, f"cargo build succeeded but {path} is missing"
    return path, None


def rust_flags(flags):
    """The Rust CLI has no --patm (it uses p_atm = 101325 Pa); drop it."""
    out, i = [], 0
    while i < len(flags):
        if flags[i] == "--patm":
            if float(flags[i + 1]) != 101325.0:
                raise RuntimeError("the Rust CLI has no --patm; only 101325 Pa is comparable")
            i += 2
            continue
        out.append(flags[i])
        i += 1
    return out


def run_rust(binary, flags, repeat, extra=(), timeout=3600):
    cmd = [binary, "chain"] + rust_flags(flags) + list(extra) + ["--json"]
    best, walls = None, []
    for _ in range(repeat):
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        if p.returncode != 0:
            raise RuntimeError(
                f"rust run failed (rc {p.returncode}): {' '.join(cmd)}\n{p.stderr.strip()[-2000:]}")
        d = parse_json_stdout(p.stdout)
        missing = {"arrival_times_s", "rhs_evaluations", "accepted_steps", "wall_s"} - set(d)
        if missing:
            raise RuntimeError(f"rust JSON lacks keys {sorted(missing)}")
        walls.append(float(d["wall_s"]))
        best = d
    best["wall_s"] = min(walls)
    best["wall_s_all"] = walls
    return best


def arrival_diff(a, b):
    if a is None or b is None:
        return None, None
    if len(a) != len(b):
        return None, f"length {len(a)} vs {len(b)}"
    both = [(x, y) for x, y in zip(a, b) if x is not None and y is not None]
    mismatch = sum((x is None) != (y is None) for x, y in zip(a, b))
    d = max((abs(x - y) for x, y in both), default=0.0)
    return d, f"{len(both)} shells compared, {mismatch} arrived on one side only"


def fmt(v, kind):
    if v is None:
        return "-"
    if kind == "t":
        return f"{v:.4f} s" if v >= 0.1 else f"{v * 1e3:.2f} ms"
    return f"{int(v)}"


def ratio(a, b):
    if a is None or b is None or b == 0:
        return "-"
    return f"{a / b:.2f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__)
    ap.add_argument("--repeat", type=int, default=3, help="repeats per solver (min wall kept)")
    ap.add_argument("--rust-bin", default=None, help="path of the shellwave binary")
    ap.add_argument("--no-build", action="store_true", help="never run cargo build")
    ap.add_argument("--cases", default="1,2,3",
                    help="comma-separated subset of 1..9 (4: case 3 at rtol 1e-12; "
                         "5-9: direction/outlet/pulse/work-coupling conventions), or 'all'")
    ap.add_argument("--no-events-timing", action="store_true",
                    help="also time the scipy side without event location")
    ap.add_argument("--json-out", default=None, help="write all raw results here")
    ap.add_argument("--rust-extra", default="",
                    help="extra flags for the Rust CLI only, e.g. '--no-energy'")
    args = ap.parse_args()
    if args.repeat < 1:
        ap.error("--repeat must be >= 1")
    try:
        cases = list(range(1, 10)) if args.cases == "all" else \
            sorted({int(c) for c in args.cases.split(",") if c.strip()})
    except ValueError:
        ap.error(f"--cases: bad list {args.cases!r}")
    if not cases or any(c not in range(1, 10) for c in cases):
        ap.error("--cases must be a subset of 1..9 or 'all'")

    rust, why = find_or_build_rust(args.rust_bin, not args.no_build)
    if rust is None:
        print(f"[compare] Rust side unavailable: {why}\n[compare] running the scipy side only.\n",
              file=sys.stderr)

    qspec = "quartic:ks={ks},h={h},a={a}".format(**QUARTIC)
    raw = {}
    with tempfile.TemporaryDirectory(prefix="shellwave_cmp_") as tmp:
        csv_path = write_quartic_csv(os.path.join(tmp, "quartic_521.csv"))
        defs = {
            1: ("N=10 beta=2.5 quartic t<=1.0", common_flags(10, 2.5, 1.0, qspec), None),
            2: ("N=500 beta=0 quartic t<=1.5", common_flags(500, 0.0, 1.5, qspec), None),
            3: ("N=500 beta=0 table(521) t<=1.5", common_flags(500, 0.0, 1.5, "file:" + csv_path),
                None),
            # 4: case 3 at tight tolerances. A spline table makes U' only C^1, so
            # at rtol 1e-9 both codes carry ~1e-7 s of integration error in the
            # arrival times; at 1e-12 they should agree to ~1e-9 s.
            4: ("case 3 at rtol 1e-12 atol 1e-15",
                common_flags(500, 0.0, 1.5, "file:" + csv_path, rtol="1e-12", atol="1e-15"), None),
            # 5-9: conventions (direction, sealed end, pressure pulse, work coupling)
            5: ("N=10 tanh from right, sealed", common_flags(10, 2.5, 1.0, qspec, direction="right",
                                                               outlet="sealed"), None),
            6: ("N=12 69kPa/100ms pulse, vented", common_flags(12, 2.5, 0.5, qspec, excite=PULSE),
                None),
            7: ("N=12 69kPa pulse from right, sealed",
                common_flags(12, 2.5, 0.5, qspec, excite=PULSE, direction="right",
                             outlet="sealed"), None),
            8: ("N=10 tanh work coupling, sealed",
                common_flags(10, 2.5, 1.0, qspec, coupling="work", outlet="sealed"), None),
            9: ("N=60 beta=0 table, from right", common_flags(60, 0.0, 0.5, "file:" + csv_path,
                                                               direction="right"), None),
        }
        rows = []
        for c in cases:
            title, flags, _ = defs[c]
            entry = {"title": title, "flags": flags}
            try:
                entry["scipy"] = run_scipy(flags, args.repeat)
            except (RuntimeError, ValueError, subprocess.TimeoutExpired) as exc:
                entry["scipy_error"] = str(exc)
            if args.no_events_timing:
                try:
                    entry["scipy_noev"] = run_scipy(flags, args.repeat, no_events=True)
                except (RuntimeError, ValueError, subprocess.TimeoutExpired) as exc:
                    entry["scipy_noev_error"] = str(exc)
            if rust is not None:
                try:
                    entry["rust"] = run_rust(rust, flags, args.repeat, args.rust_extra.split())
                except (RuntimeError, ValueError, OSError, subprocess.TimeoutExpired) as exc:
                    entry["rust_error"] = str(exc)
            raw[c] = entry
            rows.append((c, entry))

    # ---- table
    w = 16
    print(f"{'case':<36}{'metric':<16}{'rust':>{w}}{'scipy':>{w}}{'scipy/rust':>{w}}")
    print("-" * (36 + 16 + 3 * w))
    for c, e in rows:
        r, s = e.get("rust"), e.get("scipy")
        label = f"{c}: {e['title']}"[:35]
        for key, kind, name in (("wall_s", "t", "wall time"),
                                ("rhs_evaluations", "n", "RHS calls"),
                                ("accepted_steps", "n", "accepted steps")):
            rv = r.get(key) if r else None
            sv = s.get(key) if s else None
            print(f"{label:<36}{name:<16}{fmt(rv, kind):>{w}}{fmt(sv, kind):>{w}}{ratio(sv, rv):>{w}}")
            label = ""
        if "scipy_noev" in e:
            sv = e["scipy_noev"]
            print(f"{'':<36}{'wall, no events':<16}{'':>{w}}{fmt(sv['wall_s'], 't'):>{w}}"
                  f"{ratio(sv['wall_s'], r['wall_s'] if r else None):>{w}}")
            print(f"{'':<36}{'RHS, no events':<16}{'':>{w}}{fmt(sv['rhs_evaluations'], 'n'):>{w}}")
        d, note = arrival_diff(r.get("arrival_times_s") if r else None,
                               s.get("arrival_times_s") if s else None)
        if d is not None:
            print(f"{'':<36}{'max |dt_arr|':<16}{d:>{2 * w}.3e} s   ({note})")
        elif note:
            print(f"{'':<36}{'arrivals':<16}  {note}")
        if s:
            n_arr = sum(x is not None for x in s["arrival_times_s"])
            print(f"{'':<36}{'scipy arrived':<16}{n_arr:>{2 * w}d} of {len(s['arrival_times_s'])}")
        for k in ("scipy_error", "scipy_noev_error", "rust_error"):
            if k in e:
                print(f"{'':<36}{k}: {e[k]}")
        print()
    if rust is None:
        print(f"Rust side not run: {why}")
    if rows and "scipy" in rows[0][1]:
        print(f"scipy {rows[0][1]['scipy'].get('scipy_version')}, numpy "
              f"{rows[0][1]['scipy'].get('numpy_version')}, repeat={args.repeat} (min wall)")
    if args.json_out:
        with open(args.json_out, "w") as fh:
            json.dump(raw, fh, indent=1)
    bad = any("scipy_error" in e for _, e in rows)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
