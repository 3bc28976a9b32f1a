#!/usr/bin/env python3
"""Self-checks of the scipy reference chain model (scripts/peer/chain_scipy.py).

Prints one PASS/FAIL line per check and exits non-zero if any check fails.

Checks
  1. energy: --coupling work --beta 0 --excite none --init-kick V conserves
     E = sum [m v^2/2 + U(u) - U(u0)] + sum_enclosed p_atm [V0 ln(V0/V) + V - V0]
     to integrator tolerance (quartic landscape and a table landscape with a
     non-linear dV(u) and an asymmetric U(u); vented and sealed outlets; both
     directions).
  2. mirror: forward and backward waves in the symmetric quartic array give
     mirror-identical arrival sequences, t_j(fwd) = t_{N+1-j}(bwd) to 1e-9 s
     (tanh drive, vented and sealed outlet; pressure pulse).
  3. small amplitude: linearising the paper-coupling model about the rest state
     u = 0 (forward array, ua = 0):
         V_j - V0 = a (u_{j+1} - u_j),  dp_j ~ -(p_atm/V0)(V_j - V0)
         F_j = A (dp_{j-1} - dp_j) = k (u_{j+1} - 2 u_j + u_{j-1}),
         k = A a p_atm / V0 = a p_atm / L_t,
     so m u_j'' + U''(0) u_j - k (u_{j+1} - 2 u_j + u_{j-1}) = 0 with
     U''(0) = 2 ks for the quartic. Normal modes u_j = cos(q (j - 1/2)) have
         omega^2 = (U''(0) + 4 k sin^2(q/2)) / m.
     Boundary conditions (excite none: the inlet tube 0 is vented):
       vented outlet: both ends "free" (ghost u_0 = u_1, u_{N+1} = u_N),
                      q = pi n / N, n = 0..N-1;
       sealed outlet: tube N acts as a spring to a fixed wall (ghost
                      u_{N+1} = 0), q = pi (2n + 1) / (2N + 1).
     A mode of amplitude 1e-4 H is started from rest; the period is measured
     from the downward zero crossings of the modal coordinate phi . u (event
     location) over 20 periods
     (relative limit 1e-7), and the mode shape must persist.
  4. table: the coefficient-based spline evaluation equals scipy's
     CubicSpline/derivative evaluation; a 521-point table of the quartic gives
     the quartic's arrival times; the left_table_range flag works.
  5. CLI: the command line prints one JSON object with the required keys.
"""
from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np
from scipy.integrate import solve_ivp

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import chain_scipy as cs  # noqa: E402

FAILS = []
QUARTIC = "quartic:ks=250,h=0.015,a=1.1e-3"
BASE = ["--m", "0.03", "--lt", "0.028", "--r", "0.0254"]


def report(name, ok, detail):
    print(f"{'PASS' if ok else 'FAIL'}  {name}: {detail}")
    if not ok:
        FAILS.append(name)


def write_table(path, H=0.015, ks=250.0, a=1.1e-3, b=0.0, bias=0.0, npts=521,
                lo=-0.5, hi=2.5):
    """Sample a quartic (optionally tilted by bias*u^3 and with dV = a u + b u^2)."""
    u = np.linspace(lo * H, hi * H, npts)
    U = ks / 4 * u**2 * (u / H - 2) ** 2 + bias * u**3
    dV = a * u + b * u**2
    with open(path, "w") as fh:
        fh.write("u_pole_m,U_J,dV_m3\n")
        for x, y, z in zip(u, U, dV):
            fh.write("%.17g,%.17g,%.17g\n" % (x, y, z))
    return path


# --------------------------------------------------------------------------
def check_energy(tmp):
    tab = write_table(os.path.join(tmp, "nonlin.csv"), b=0.02, bias=-40.0)
    cases = [
        ("quartic fwd vented", ["--landscape", QUARTIC, "--from", "left", "--outlet", "vented"]),
        ("quartic fwd sealed", ["--landscape", QUARTIC, "--from", "left", "--outlet", "sealed"]),
        ("quartic bwd sealed", ["--landscape", QUARTIC, "--from", "right", "--outlet", "sealed"]),
        ("table(nonlin dV) fwd sealed", ["--landscape-csv", tab, "--from", "left", "--outlet", "sealed"]),
        ("table(nonlin dV) bwd vented", ["--landscape-csv", tab, "--from", "right", "--outlet", "vented"]),
    ]
    rtol = 1e-10
    for name, extra in cases:
        res = cs.run(BASE + extra + [
            "--n", "24", "--beta", "0", "--coupling", "work", "--excite", "none",
            "--init-kick", "2.5", "--t-end", "0.4", "--rtol", str(rtol),
            "--atol", "1e-13", "--no-events"])
        e0, e1 = res["energy_initial_J"], res["energy_final_J"]
        rel = abs(e1 - e0) / abs(e0)
        # did something actually happen (a shell switched)?
        moved = max(abs(u - res["landscape"]["ua" if "left" in extra else "ub"])
                    for u in res["final_u_m"])
        # A spline table makes U' only C^1 (piecewise quadratic): at each knot
        # crossing DOP853's error estimate is less reliable, so the drift of a
        # table case is ~1e-8 at rtol 1e-10 (it shrinks with a finer table);
        # allow 1000 rtol there, 100 rtol for the smooth quartic.
        lim = (1000 if "--landscape-csv" in extra else 100) * rtol
        ok = rel < lim and not res["left_table_range"]
        report(f"energy[{name}]", ok,
               f"E0={e0:.9e} J E1={e1:.9e} J rel drift={rel:.2e} (limit {lim:.0e}),"
               f" max|u-u0| at end={moved:.3e} m, nfev={res['rhs_evaluations']}")
    # negative control: paper coupling with A != dV' does not conserve E
    res = cs.run(BASE + ["--landscape", QUARTIC, "--n", "24", "--beta", "0",
                         "--coupling", "paper", "--excite", "none",
                         "--init-kick", "2.5", "--t-end", "0.4", "--rtol", "1e-10",
                         "--atol", "1e-13", "--no-events"])
    rel = abs(res["energy_final_J"] - res["energy_initial_J"]) / res["energy_initial_J"]
    report("energy[control: paper coupling is not conservative]", rel > 1e-4,
           f"rel drift={rel:.2e} (expected large)")


# --------------------------------------------------------------------------
def mirror(args, n):
    common = BASE + ["--landscape", QUARTIC, "--n", str(n)] + args
    f = cs.run(common + ["--from", "left"])["arrival_times_s"]
    b = cs.run(common + ["--from", "right"])["arrival_times_s"]
    br = b[::-1]
    if any((x is None) != (y is None) for x, y in zip(f, br)):
        return None, f, b
    diffs = [abs(x - y) for x, y in zip(f, br) if x is not None]
    return (max(diffs) if diffs else 0.0), f, b


def check_mirror():
    cases = [
        ("tanh N=10 beta=2.5 vented", ["--beta", "2.5", "--excite", "tanh", "--t-end", "1.0",
                                        "--outlet", "vented"], 10),
        ("tanh N=10 beta=2.5 sealed", ["--beta", "2.5", "--excite", "tanh", "--t-end", "1.0",
                                        "--outlet", "sealed"], 10),
        ("tanh N=60 beta=0 vented", ["--beta", "0", "--excite", "tanh", "--t-end", "0.5",
                                      "--outlet", "vented"], 60),
        ("pressure 69kPa/100ms N=12 sealed", ["--beta", "2.5", "--excite", "pressure",
                                               "--dp", "68947.57", "--pulse-start", "0.01",
                                               "--pulse", "0.1", "--t-end", "0.5",
                                               "--outlet", "sealed"], 12),
    ]
    for name, args, n in cases:
        d, f, b = mirror(args + ["--rtol", "1e-10", "--atol", "1e-13"], n)
        narr = sum(x is not None for x in f)
        ok = d is not None and d <= 1e-9 and narr >= 2
        report(f"mirror[{name}]", ok,
               f"max |t_j(fwd) - t_(N+1-j)(bwd)| = {d if d is None else f'{d:.2e}'} s,"
               f" {narr}/{n} shells arrived, last fwd arrival {max(x for x in f if x is not None):.6f} s")


# --------------------------------------------------------------------------
def measure_mode(n_sh, mode, outlet, ks=250.0, H=0.015, a=1.1e-3, m=0.03, lt=0.028,
                 r=0.0254, patm=101325.0):
    land = cs.QuarticLandscape(ks, H, a)
    ch = cs.Chain(n=n_sh, m=m, beta=0.0, lt=lt, r=r, patm=patm, land=land,
                  excite="none", direction="left", coupling="paper", outlet=outlet)
    k = ch.A * a * patm / ch.V0  # = a p_atm / L_t
    if outlet == "vented":
        q = math.pi * mode / n_sh
    else:
        q = math.pi * (2 * mode + 1) / (2 * n_sh + 1)
    omega_th = math.sqrt((2 * ks + 4 * k * math.sin(q / 2) ** 2) / m)
    # 1e-4 H: small enough that the quadratic nonlinearity shifts omega by
    # ~ (5/12)(1.5 eps/H)^2 ~ 1e-8, large enough that the roundoff of
    # V0/V_j - 1 (|V_j - V0| ~ 3e-5 V0) stays far below the tolerances
    eps = 1e-4 * H
    j = np.arange(1, n_sh + 1)
    y0 = np.concatenate((eps * np.cos(q * (j - 0.5)), np.zeros(n_sh)))
    T = 2 * math.pi / omega_th

    # Measure on the modal coordinate phi . u rather than on one shell: the
    # quadratic terms (U''' u^2/2 in U' and the Boyle curvature) drive modes 0 and 2q at O(eps^2), which
    # would shift the zero crossings of a single shell at O(eps) relative.
    # They are orthogonal to phi, so the modal coordinate sees only the true
    # O(eps^2) frequency shift.
    phi = np.cos(q * (j - 0.5))

    def ev(t, y):
        return float(phi @ y[:n_sh])
    ev.terminal = False
    ev.direction = -1.0  # same-direction crossings: immune to a DC offset
    sol = solve_ivp(ch.make_rhs(0.0), (0.0, 20.5 * T), y0, method="DOP853",
                    rtol=1e-11, atol=1e-11 * eps, events=[ev])
    tz = sol.t_events[0]
    period = (tz[-1] - tz[0]) / (len(tz) - 1)
    omega_num = 2 * math.pi / period
    # amplitude check: the mode shape should be preserved (it is an eigenmode)
    u_end = sol.y[:n_sh, -1]
    shape_err = np.max(np.abs(u_end - eps * np.cos(q * (j - 0.5)) *
                              math.cos(omega_th * sol.t[-1]))) / eps
    return omega_th, omega_num, k, q, shape_err, len(tz)


def check_small_amplitude():
    for outlet, modes in (("vented", (0, 1, 7, 15)), ("sealed", (0, 3, 15))):
        for mode in modes:
            w_th, w_num, k, q, shape_err, nz = measure_mode(16, mode, outlet)
            rel = abs(w_num - w_th) / w_th
            ok = rel < 1e-7 and shape_err < 1e-3
            report(f"small-amplitude[{outlet} N=16 mode n={mode}]", ok,
                   f"q={q:.4f} k={k:.3f} N/m omega_theory={w_th:.9f} omega_measured={w_num:.9f}"
                   f" rad/s rel err={rel:.1e}, mode-shape err={shape_err:.1e} ({nz} zero crossings)")


# --------------------------------------------------------------------------
def check_table(tmp):
    path = write_table(os.path.join(tmp, "t.csv"), b=0.02, bias=-40.0, npts=97)
    land = cs.TableLandscape(path)
    u = np.linspace(land.x[0] - 1e-3, land.x[-1] + 1e-3, 2001)
    e = max(np.max(np.abs(land.dU(u) - land.sdU(u))),
            np.max(np.abs(land.dV(u) - land.sdV(u))) * 1e3,
            np.max(np.abs(land.ddV(u) - land.sddV(u))) * 1e3)
    report("table[coefficient evaluation == CubicSpline]", e < 1e-9,
           f"max abs difference {e:.1e}; ua={land.ua:.6e} ub={land.ub:.6e} m")
    # the quartic sampled at 521 points behaves like the analytic quartic
    q521 = write_table(os.path.join(tmp, "q521.csv"))
    common = BASE + ["--n", "10", "--beta", "2.5", "--t-end", "0.6", "--rtol", "1e-12",
                     "--atol", "1e-15"]
    ta = cs.run(common + ["--landscape-csv", q521])["arrival_times_s"]
    tq = cs.run(common + ["--landscape", QUARTIC])["arrival_times_s"]
    dmax = max(abs(x - y) for x, y in zip(ta, tq))
    report("table[521-point quartic table ~ analytic quartic]", dmax < 1e-7,
           f"max |t_table - t_quartic| = {dmax:.2e} s (N=10, rtol 1e-12)")
    # a table that does not cover the motion must raise the flag
    short = write_table(os.path.join(tmp, "short.csv"), lo=-0.1, hi=2.02, npts=213)
    try:
        res = cs.run(BASE + ["--landscape-csv", short, "--n", "8", "--beta", "2.5",
                             "--t-end", "0.4"])
        flag = res["left_table_range"]
        report("table[left_table_range flag]", flag is True, f"flag={flag}")
    except ValueError as exc:
        # the short table may not even contain two minima; that is also an error path
        report("table[left_table_range flag]", False, f"unexpected error {exc}")


def check_cli():
    cmd = [sys.executable, os.path.join(HERE, "chain_scipy.py"), "--n", "10", "--m", "0.03",
           "--beta", "2.5", "--lt", "0.028", "--r", "0.0254", "--patm", "101325",
           "--landscape", QUARTIC, "--excite", "tanh", "--f", "43.4", "--t0", "0.136",
           "--from", "left", "--coupling", "paper", "--outlet", "vented", "--t-end", "1.0",
           "--rtol", "1e-9", "--atol", "1e-12", "--repeat", "2"]
    p = subprocess.run(cmd, capture_output=True, text=True)
    need = {"arrival_times_s", "rhs_evaluations", "accepted_steps", "wall_s", "final_u_m",
            "energy_final_J", "energy_initial_J", "scipy_version"}
    try:
        lines = [ln for ln in p.stdout.splitlines() if ln.strip()]
        d = json.loads(p.stdout)
        ok = p.returncode == 0 and len(lines) == 1 and need <= set(d) \
            and len(d["arrival_times_s"]) == 10 and d["arrival_times_s"][0] == 0.136
        report("cli[json]", ok, f"rc={p.returncode}, keys ok={need <= set(d)}")
    except json.JSONDecodeError:
        report("cli[json]", False, f"rc={p.returncode} stderr={p.stderr[-300:]!r}")
    p = subprocess.run(cmd[:2] + ["--landscape", "quartic:ks=1"], capture_output=True, text=True)
    report("cli[bad landscape -> rc 2 + message]", p.returncode == 2 and "error" in p.stderr,
           f"rc={p.returncode} stderr={p.stderr.strip()!r}")


def main():
    with tempfile.TemporaryDirectory() as tmp:
        check_energy(tmp)
        check_mirror()
        check_small_amplitude()
        check_table(tmp)
        check_cli()
    print(f"{'ALL PASS' if not FAILS else 'FAILED: ' + ', '.join(FAILS)}")
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
