#!/usr/bin/env bash
# Side by side: `shellwave shell --mesh NA,NT --no-mep --json` (the Rust code,
# Q9/P1 + dilatation penalty) and the FElupe peer
# scripts/peer/felupe_single_shell.py (Q9/P0, see its docstring) on the same
# mesh of the fabricated single shell; prints both wall times and the
# results next to each other.
#
# Usage: scripts/peer/compare_felupe.sh [N_ALONG [N_THROUGH]] [-- FELUPE_ARGS...]
#   e.g. scripts/peer/compare_felupe.sh 72 4
#        scripts/peer/compare_felupe.sh 72 4 -- --kappa-ratio 10
# Environment: SHELLWAVE (binary, default target/release/shellwave; it is
# not built here), PYTHON (default python3), OUT (folder for the two JSON
# outputs, default a temporary one). The Python side runs single-threaded
# (OMP_NUM_THREADS=1); the Rust binary with its own defaults.
# Optional tooling: nothing in the Rust build needs it (needs numpy, scipy,
# felupe: python3 -m pip install felupe==11.3).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
na=72
nt=4
if [[ $# -gt 0 && "$1" != "--" ]]; then na="$1"; shift; fi
if [[ $# -gt 0 && "$1" != "--" ]]; then nt="$1"; shift; fi
if [[ $# -gt 0 && "$1" == "--" ]]; then shift; fi
felupe_args=("$@")

bin="${SHELLWAVE:-$root/target/release/shellwave}"
py="${PYTHON:-python3}"
out="${OUT:-$(mktemp -d)}"
mkdir -p "$out"

now() { date +%s.%N; }

rust_json="$out/shellwave_${na}x${nt}.json"
rust_s=""
if [[ -x "$bin" ]]; then
  echo "rust:   $bin shell --mesh $na,$nt --no-mep --json" >&2
  t0=$(now)
  if "$bin" shell --mesh "$na,$nt" --no-mep --json >"$rust_json" 2>"$out/shellwave.stderr"; then
    rust_s=$(awk -v a="$(now)" -v b="$t0" 'BEGIN { printf "%.3f", a - b }')
  else
    echo "rust run failed (see $out/shellwave.stderr)" >&2
    rm -f "$rust_json"
  fi
else
  echo "no binary at $bin (build it with cargo build --release -p shellwave); Rust side skipped" >&2
fi

fe_json="$out/felupe_${na}x${nt}.json"
fe_s=""
echo "felupe: $py $here/felupe_single_shell.py --n-along $na --n-through $nt ${felupe_args[*]:-}" >&2
t0=$(now)
if OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1 \
    "$py" "$here/felupe_single_shell.py" --n-along "$na" --n-through "$nt" --quiet \
    ${felupe_args[@]+"${felupe_args[@]}"} >"$fe_json"; then
  fe_s=$(awk -v a="$(now)" -v b="$t0" 'BEGIN { printf "%.3f", a - b }')
else
  echo "felupe run failed" >&2
  rm -f "$fe_json"
fi

"$py" - "$rust_json" "$fe_json" "${rust_s:-nan}" "${fe_s:-nan}" <<'EOF'
import json, math, os, sys

rust_path, fe_path, rust_s, fe_s = sys.argv[1:5]
rust = json.load(open(rust_path)) if os.path.exists(rust_path) else None
fe = json.load(open(fe_path)) if os.path.exists(fe_path) else None


def first(d, *keys):
    for k in keys:
        if d.get(k) is not None:
            return d[k]
    return None


def r_get():
    if rust is None:
        return {}
    st = rust.get("stationary", [])
    inv = st[1] if len(st) > 1 and st[1].get("kind") == "minimum" else {}
    sad = {}
    for s in st:
        if s.get("kind") == "saddle":
            src = s.get("source", "").lower()
            sad["natural" if "natural" in src else "inverted" if "inverted" in src else "?"] = s
    ub = first(rust, "energy_barrier_J", "energy_barrier_j")
    ur = first(rust, "energy_release_J", "energy_release_j")
    mm = lambda s, k: None if not s else s[k] * 1e3
    ml = lambda s: None if not s else s["dv_m3"] * 1e6
    mj = lambda s: None if not s else s["energy_j"] * 1e3
    return {
        "inverted pole (mm)": mm(inv, "u_pole_m"),
        "inverted dV (ml)": ml(inv),
        "U_r (mJ)": None if ur is None else ur * 1e3,
        "U_b (mJ)": None if ub is None else ub * 1e3,
        "saddle nat. branch U (mJ)": mj(sad.get("natural")),
        "saddle nat. branch pole (mm)": mm(sad.get("natural"), "u_pole_m"),
        "saddle inv. branch U (mJ)": mj(sad.get("inverted")),
        "saddle inv. branch pole (mm)": mm(sad.get("inverted"), "u_pole_m"),
        "p_d,min (Pa)": first(rust, "p_min_Pa", "p_min_pa"),
        "p_i,max (Pa)": first(rust, "p_max_Pa", "p_max_pa"),
        "unknowns": rust.get("unknowns"),
        "Newton iterations": rust.get("newton_iterations"),
        "wall, own report (s)": rust.get("wall_s"),
    }


def f_get():
    if fe is None:
        return {}
    inv = (fe.get("stable_states") or {}).get("inverted") or {}
    sad = {s["branch"].split("_")[0]: s for s in fe.get("saddles", [])}
    g = lambda name, k: (sad.get(name) or {}).get(k)
    return {
        "inverted pole (mm)": inv.get("pole_mm"),
        "inverted dV (ml)": inv.get("dV_ml"),
        "U_r (mJ)": fe.get("U_r_mJ"),
        "U_b (mJ)": fe.get("U_b_mJ"),
        "saddle nat. branch U (mJ)": g("natural", "U_mJ"),
        "saddle nat. branch pole (mm)": g("natural", "pole_mm"),
        "saddle inv. branch U (mJ)": g("inverted", "U_mJ"),
        "saddle inv. branch pole (mm)": g("inverted", "pole_mm"),
        "p_d,min (Pa)": fe.get("p_d_min_Pa"),
        "p_i,max (Pa)": fe.get("p_i_max_Pa"),
        "unknowns": fe["mesh"]["free_dofs"] + 1,
        "Newton iterations": fe.get("newton_iterations"),
        "wall, own report (s)": fe.get("wall_s"),
    }


def fmt(v):
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.4f}" if abs(v) < 1e3 else f"{v:.1f}"
    return str(v)


r, f = r_get(), f_get()
rows = list(dict.fromkeys(list(r) + list(f)))
print(f"{'':30s} {'shellwave':>12s} {'felupe':>12s} {'rel. diff':>10s}")
for k in rows:
    a, b = r.get(k), f.get(k)
    d = ""
    if isinstance(a, float) and isinstance(b, float) and a != 0.0 and "wall" not in k:
        d = f"{(b - a) / abs(a):+.2%}"
    print(f"{k:30s} {fmt(a):>12s} {fmt(b):>12s} {d:>10s}")
print(f"{'wall, measured here (s)':30s} {fmt(float(rust_s)) if rust_s != 'nan' else '-':>12s} "
      f"{fmt(float(fe_s)) if fe_s != 'nan' else '-':>12s}")
print("unknowns: shellwave counts displacements, element pressures (P1) and the cavity "
      "multiplier; felupe free displacements and the multiplier (P0 condensed).")
if fe is not None:
    print(f"felupe element: {fe['element']}, K = {fe['bulk_ratio']:g} mu")
print(json.dumps({"rust_wall_s": None if rust_s == "nan" else float(rust_s),
                  "felupe_wall_s": None if fe_s == "nan" else float(fe_s),
                  "rust_json": rust_path if rust else None, "felupe_json": fe_path if fe else None}))
EOF
