#!/usr/bin/env python3
"""Independent numpy/scipy reference for the shellwave discrete array model.

Implements /work/shared/spec/physics.md section 4 (an array of bistable shells
coupled through the air in the tube segments between them) and solves one
scenario with ``scipy.integrate.solve_ivp(method="DOP853")`` using a fully
vectorised right-hand side (no Python loop over shells). Prints exactly one
JSON object on stdout. Written to cross-check the Rust implementation.

Model
-----
Shells j = 1..N in a tube of radius R, A = pi R^2. Tube j (j = 0..N) lies to
the right of shell j and to the left of shell j+1 (tube 0 in front of shell 1,
tube N behind shell N). Each tube holds V0 = A L_t at p_atm initially.

Landscape (identical for all shells)
    quartic: U(u) = ks/4 u^2 (u/H - 2)^2,  U'(u) = ks u (u/H - 1)(u/H - 2),
             dV(u) = a u,  dV'(u) = a,      ua = 0, ub = 2H.
    table  : CSV with header, columns u_pole_m,U_J,dV_m3[,p_Pa];
             U = CubicSpline(u, U_J), dV = CubicSpline(u, dV_m3) (scipy default
             not-a-knot), U' and dV' are those splines' derivatives. ua, ub are
             the outermost local minima of the U spline (U' = 0, U'' > 0),
             H = (ub - ua)/2.
    u_mid = (ua + ub)/2.

Reference states u0_j: ua ("--from left", forward wave), ub ("--from right",
backward wave), for every shell (also the prescribed one).

Tube volumes (s_j = dV(u_j) - dV(u0_j)):
    V_j = V0 + s_{j+1} - s_j      (1 <= j <= N-1)
    V_0 = V0 + s_1,   V_N = V0 - s_N     (end tubes, used only when sealed)
    enclosed tube: dp_j = p_atm (V0 / V_j - 1)   (Boyle, isothermal, gauge)

Tube roles
    tanh, forward : shell 1 prescribed; tubes 1..N-1 enclosed; tube N outlet.
    tanh, backward: shell N prescribed; tubes 1..N-1 enclosed; tube 0 outlet.
    pressure, fwd : all shells free; dp_0(t) prescribed; tube N outlet.
    pressure, bwd : all shells free; dp_N(t) prescribed; tube 0 outlet.
    none          : like "pressure" with dp = 0 (the inlet tube is vented);
                    used with --init-kick for energy-conservation tests.
    outlet vented : dp = 0; outlet sealed: enclosed (Boyle on V_0 or V_N).

Excitation
    tanh fwd: u_1(t) = ua + H [1 + tanh(f (t - t0))]
    tanh bwd: u_N(t) = ua + H [1 - tanh(f (t - t0))]
    The prescribed shell is not integrated; its arrival time is exactly t0.
    pressure: dp_inlet(t) = dp for pulse_start <= t < pulse_start + pulse, else
    0. The integration is restarted at the pulse edges (segments
    [0, ts], [ts, ts + pulse], [ts + pulse, t_end], empty ones skipped); inside
    a segment the inlet pressure is the segment's constant value.

Force and motion
    F_j = c_j (dp_{j-1} - dp_j),  c_j = A ("paper") or dV'(u_j) ("work")
    m u_j'' + beta u_j' + U'(u_j) = F_j        (free shells only)

State y = [u of free shells (increasing j), v of free shells (increasing j)];
scalar rtol/atol on all components.

Events: g_j = u_j - u_mid for every free shell, direction +1 (forward) / -1
(backward), non-terminal; the first crossing is the arrival time.

Energy
    E = sum_free [m v_j^2/2 + U(u_j) - U(u0_j)]
      + sum_enclosed p_atm [V0 ln(V0/V_j) + V_j - V0]
    conserved for --coupling work, --beta 0, --excite none.

Output keys: arrival_times_s, rhs_evaluations, accepted_steps, wall_s,
final_u_m, energy_initial_J, energy_final_J, scipy_version (+ diagnostics).
Note: with events, solve_ivp builds the step interpolant on every step that
contains a sign change; for DOP853 that costs 3 extra RHS calls per such step,
and they are included in rhs_evaluations (use --no-events for pure timing).
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import sys
import time

import numpy as np

try:
    import scipy
    from scipy.integrate import solve_ivp
    from scipy.interpolate import CubicSpline
except ImportError as exc:  # pragma: no cover
    sys.exit(f"chain_scipy.py: scipy is required ({exc}); pip install scipy numpy")


# --------------------------------------------------------------------------
# Landscapes
# --------------------------------------------------------------------------
class QuarticLandscape:
    kind = "quartic"

    def __init__(self, ks: float, h: float, a: float):
        if not (h > 0 and ks > 0):
            raise ValueError("quartic landscape needs ks > 0 and h > 0")
        self.ks, self.h, self.a = float(ks), float(h), float(a)
        self.ua, self.ub = 0.0, 2.0 * self.h
        self.H = self.h
        self.umid = self.h
        self.u_range = None  # analytic: no range limit

    def U(self, u):
        x = u / self.h - 2.0
        return 0.25 * self.ks * u * u * x * x

    def dU(self, u):
        q = u / self.h
        return self.ks * u * (q - 1.0) * (q - 2.0)

    def d2U(self, u):
        q = u / self.h
        return self.ks * (3.0 * q * q - 6.0 * q + 2.0)

    def dV(self, u):
        return self.a * u

    def ddV(self, u):
        return np.full_like(np.asarray(u, dtype=float), self.a)

    def dU_dV(self, u):
        """(U'(u), dV(u)) in one call (what the RHS needs)."""
        return self.dU(u), self.a * u

    def dU_dV_ddV(self, u):
        return self.dU(u), self.a * u, np.full_like(u, self.a)


class TableLandscape:
    """Cubic-spline landscape read from a CSV table.

    The splines are scipy CubicSpline objects (default not-a-knot); for speed
    the RHS evaluates their piecewise-polynomial coefficients with a single
    searchsorted (identical to PPoly evaluation, including use of the end
    pieces outside the table)."""

    kind = "table"

    def __init__(self, path: str):
        u, U, dV = read_table(path)
        self.path = path
        self.sU = CubicSpline(u, U)
        self.sdU = self.sU.derivative()
        self.sd2U = self.sU.derivative(2)
        self.sdV = CubicSpline(u, dV)
        self.sddV = self.sdV.derivative()
        self.x = self.sU.x
        self.u_range = (float(u[0]), float(u[-1]))
        # coefficient arrays, shape (k, n_intervals), highest power first
        self.cdU = self.sdU.c
        self.cdV = self.sdV.c
        self.cddV = self.sddV.c
        # stable states: zeros of U' with U'' > 0; outermost pair
        roots = np.asarray(self.sdU.roots(extrapolate=False), dtype=float)
        roots = roots[np.isfinite(roots)]
        minima = np.sort(roots[self.sd2U(roots) > 0]) if roots.size else roots
        if minima.size < 2:
            raise ValueError(
                f"{path}: the U spline has {minima.size} local minima; need two "
                "(a bistable landscape)")
        self.ua, self.ub = float(minima[0]), float(minima[-1])
        self.H = 0.5 * (self.ub - self.ua)
        self.umid = 0.5 * (self.ua + self.ub)

    def _idx(self, u):
        i = np.searchsorted(self.x, u, side="right") - 1
        np.clip(i, 0, self.x.size - 2, out=i)
        return i, u - self.x[i]

    @staticmethod
    def _horner(c, i, d):
        r = c[0, i]
        for k in range(1, c.shape[0]):
            r = r * d + c[k, i]
        return r

    def U(self, u):
        return self.sU(u)

    def dU(self, u):
        i, d = self._idx(u)
        return self._horner(self.cdU, i, d)

    def d2U(self, u):
        return self.sd2U(u)

    def dV(self, u):
        i, d = self._idx(u)
        return self._horner(self.cdV, i, d)

    def ddV(self, u):
        i, d = self._idx(u)
        return self._horner(self.cddV, i, d)

    def dU_dV(self, u):
        i, d = self._idx(u)
        return self._horner(self.cdU, i, d), self._horner(self.cdV, i, d)

    def dU_dV_ddV(self, u):
        i, d = self._idx(u)
        return (self._horner(self.cdU, i, d), self._horner(self.cdV, i, d),
                self._horner(self.cddV, i, d))


def read_table(path: str):
    try:
        with open(path, newline="") as fh:
            # '#' lines are comments / metadata (the shellwave table schema)
            rows = list(csv.reader(l for l in fh if l.strip() and not l.lstrip().startswith('#')))
    except OSError as exc:
        raise ValueError(f"cannot read landscape table {path!r}: {exc}") from None
    rows = [r for r in rows if r and any(c.strip() for c in r)]
    if len(rows) < 5:
        raise ValueError(f"{path}: need a header row and at least 4 data rows")
    header = [h.strip() for h in rows[0]]
    need = ["u_pole_m", "U_J", "dV_m3"]
    missing = [c for c in need if c not in header]
    if missing:
        raise ValueError(f"{path}: missing column(s) {missing}; header is {header}")
    idx = [header.index(c) for c in need]
    try:
        data = np.array([[float(r[i]) for i in idx] for r in rows[1:]])
    except (ValueError, IndexError) as exc:
        raise ValueError(f"{path}: bad numeric row ({exc})") from None
    if not np.all(np.isfinite(data)):
        raise ValueError(f"{path}: non-finite values in the table")
    u = data[:, 0]
    if np.any(np.diff(u) <= 0):
        raise ValueError(f"{path}: u_pole_m must be strictly increasing")
    return u, data[:, 1], data[:, 2]


def parse_landscape(spec: str | None, csv_path: str | None):
    if csv_path is not None:
        if spec is not None:
            raise ValueError("give either --landscape or --landscape-csv, not both")
        return TableLandscape(csv_path)
    if spec is None:
        spec = "quartic:ks=250,h=0.015,a=1.1e-3"
    if spec.startswith("file:"):
        return TableLandscape(spec[5:])
    if spec.startswith("quartic:"):
        kv = {}
        for part in spec[8:].split(","):
            if not part.strip():
                continue
            if "=" not in part:
                raise ValueError(f"bad quartic parameter {part!r} (want key=value)")
            k, v = part.split("=", 1)
            kv[k.strip().lower()] = float(v)
        unknown = set(kv) - {"ks", "h", "a"}
        if unknown or len(kv) != 3:
            raise ValueError(
                f"quartic landscape needs exactly ks=,h=,a= (got {sorted(kv)})")
        return QuarticLandscape(kv["ks"], kv["h"], kv["a"])
    raise ValueError(
        f"unknown landscape {spec!r}; use quartic:ks=..,h=..,a=.. or file:PATH")


# --------------------------------------------------------------------------
# The array
# --------------------------------------------------------------------------
class Chain:
    def __init__(self, *, n, m, beta, lt, r, patm, land, excite="tanh",
                 f=43.4, t0=0.136, dp=0.0, pulse_start=0.0, pulse=0.1,
                 direction="left", coupling="paper", outlet="vented"):
        if n < 2:
            raise ValueError("--n must be >= 2")
        if m <= 0 or lt <= 0 or r <= 0 or patm <= 0:
            raise ValueError("--m, --lt, --r, --patm must be positive")
        if excite not in ("tanh", "pressure", "none"):
            raise ValueError(f"unknown excitation {excite!r}")
        if direction not in ("left", "right"):
            raise ValueError(f"--from must be left or right, not {direction!r}")
        if coupling not in ("paper", "work"):
            raise ValueError(f"--coupling must be paper or work, not {coupling!r}")
        if outlet not in ("vented", "sealed"):
            raise ValueError(f"--outlet must be vented or sealed, not {outlet!r}")
        self.N, self.m, self.beta, self.patm = int(n), float(m), float(beta), float(patm)
        self.A = math.pi * r * r
        self.V0 = self.A * lt
        self.land = land
        self.excite, self.f, self.t0 = excite, float(f), float(t0)
        self.dp, self.pulse_start, self.pulse = float(dp), float(pulse_start), float(pulse)
        self.forward = direction == "left"
        self.coupling, self.outlet = coupling, outlet
        N = self.N
        self.u0 = land.ua if self.forward else land.ub
        self.dV0 = float(land.dV(np.array([self.u0]))[0])
        self.U0 = float(np.asarray(land.U(np.array([self.u0])))[0])
        # free shells (0-based contiguous slice) and prescribed shell
        if excite == "tanh":
            self.free = slice(1, N) if self.forward else slice(0, N - 1)
            self.presc = 0 if self.forward else N - 1
        else:
            self.free = slice(0, N)
            self.presc = None
        self.nf = self.free.stop - self.free.start
        # end-tube roles: "off" (no role / vented / prescribed: dp given),
        # "sealed" (Boyle on end-tube volume)
        out_sealed = outlet == "sealed"
        if self.forward:
            self.left_sealed, self.right_sealed = False, out_sealed
        else:
            self.left_sealed, self.right_sealed = out_sealed, False
        self.direction_sign = 1.0 if self.forward else -1.0

    # prescribed displacement
    def u_presc(self, t):
        th = math.tanh(self.f * (t - self.t0))
        L = self.land
        return L.ua + L.H * (1.0 + th) if self.forward else L.ua + L.H * (1.0 - th)

    def full_u(self, t, uf):
        if self.presc is None:
            return uf
        if self.forward:
            return np.concatenate(([self.u_presc(t)], uf))
        return np.concatenate((uf, [self.u_presc(t)]))

    def make_rhs(self, dp_inlet: float):
        """RHS for one segment in which the inlet gauge pressure is constant."""
        N, nf, free = self.N, self.nf, self.free
        V0, patm, A, m, beta = self.V0, self.patm, self.A, self.m, self.beta
        dV0 = self.dV0
        land = self.land
        work = self.coupling == "work"
        fwd = self.forward
        left_sealed, right_sealed = self.left_sealed, self.right_sealed
        full_u = self.full_u
        # inlet tube index gets dp_inlet (tube 0 fwd, tube N bwd); tanh: 0
        dp_left_const = dp_inlet if fwd else 0.0
        dp_right_const = 0.0 if fwd else dp_inlet
        dp = np.empty(N + 1)
        inv_m = 1.0 / m

        def rhs(t, y):
            uf = y[:nf]
            vf = y[nf:]
            u = full_u(t, uf)
            if work:
                dU_all, dVv, c = land.dU_dV_ddV(u)
            else:
                dU_all, dVv = land.dU_dV(u)
                c = A
            s = dVv - dV0
            dp[1:N] = patm * (V0 / (V0 + s[1:] - s[:-1]) - 1.0)
            dp[0] = patm * (V0 / (V0 + s[0]) - 1.0) if left_sealed else dp_left_const
            dp[N] = patm * (V0 / (V0 - s[-1]) - 1.0) if right_sealed else dp_right_const
            F = c * (dp[:-1] - dp[1:])
            acc = (F[free] - beta * vf - dU_all[free]) * inv_m
            return np.concatenate((vf, acc))

        return rhs

    def energy(self, t, y):
        nf = self.nf
        uf, vf = y[:nf], y[nf:]
        u = self.full_u(t, uf)
        s = self.land.dV(u) - self.dV0
        V0, patm = self.V0, self.patm
        vols = [V0 + s[1:] - s[:-1]]
        if self.left_sealed:
            vols.append(np.array([V0 + s[0]]))
        if self.right_sealed:
            vols.append(np.array([V0 - s[-1]]))
        V = np.concatenate(vols)
        gas = patm * np.sum(V0 * np.log(V0 / V) + V - V0)
        shell = np.sum(0.5 * self.m * vf * vf + self.land.U(uf) - self.U0)
        return float(shell + gas)

    def segments(self, t_end):
        """List of (t_a, t_b, dp_inlet)."""
        if self.excite != "pressure":
            return [(0.0, t_end, 0.0)]
        ts, te = self.pulse_start, self.pulse_start + self.pulse
        edges = [(0.0, min(ts, t_end), 0.0), (max(ts, 0.0), min(te, t_end), self.dp),
                 (max(te, 0.0), t_end, 0.0)]
        return [(a, b, p) for a, b, p in edges if b > a]

    def initial_state(self, init_kick=0.0):
        y = np.concatenate((np.full(self.nf, self.u0), np.zeros(self.nf)))
        if init_kick:
            j = self.N // 2  # 1-based shell index floor(N/2)
            k = j - 1 - self.free.start
            if not (0 <= k < self.nf):
                raise ValueError(f"--init-kick: shell {j} is prescribed, not free")
            y[self.nf + k] = init_kick
        return y

    def make_events(self):
        umid, d = self.land.umid, self.direction_sign
        evs = []
        for i in range(self.nf):
            def ev(t, y, i=i):
                return y[i] - umid
            ev.terminal = False
            ev.direction = d
            evs.append(ev)
        return evs


def solve(chain: Chain, *, t_end, rtol, atol, events=True, init_kick=0.0,
          max_step=np.inf):
    """Run the (segmented) solve. Returns a dict of raw results."""
    y = chain.initial_state(init_kick)
    y_init = y.copy()
    evs = chain.make_events() if events else None
    nfev = 0
    nsteps = 0
    first = [None] * chain.nf
    umin, umax = np.min(y[:chain.nf]), np.max(y[:chain.nf])
    segs = chain.segments(t_end)
    wall = 0.0
    for (a, b, p) in segs:
        rhs = chain.make_rhs(p)
        tic = time.perf_counter()
        sol = solve_ivp(rhs, (a, b), y, method="DOP853", rtol=rtol, atol=atol,
                        events=evs, dense_output=False, t_eval=None,
                        max_step=max_step)
        wall += time.perf_counter() - tic
        if sol.status < 0:
            raise RuntimeError(f"solve_ivp failed on [{a}, {b}]: {sol.message}")
        nfev += sol.nfev
        nsteps += len(sol.t) - 1
        uy = sol.y[:chain.nf]
        umin = min(umin, float(uy.min()))
        umax = max(umax, float(uy.max()))
        if events:
            for i, te in enumerate(sol.t_events):
                if first[i] is None and te.size:
                    first[i] = float(te[0])
        y = sol.y[:, -1].copy()
    arrivals = [None] * chain.N
    for i in range(chain.nf):
        arrivals[chain.free.start + i] = first[i]
    if chain.presc is not None:
        arrivals[chain.presc] = chain.t0
    out_of_range = False
    if chain.land.u_range is not None:
        lo, hi = chain.land.u_range
        pmin, pmax = umin, umax
        if chain.presc is not None:
            # prescribed shell moves monotonically between its values at 0, t_end
            pv = [chain.u_presc(0.0), chain.u_presc(t_end)]
            pmin, pmax = min(pmin, *pv), max(pmax, *pv)
        out_of_range = bool(pmin < lo or pmax > hi)
    return dict(
        arrival_times_s=arrivals if events else [None] * chain.N,
        rhs_evaluations=int(nfev),
        accepted_steps=int(nsteps),
        wall_s=wall,
        final_u_m=[float(v) for v in chain.full_u(t_end, y[:chain.nf])],
        energy_initial_J=chain.energy(0.0, y_init),
        energy_final_J=chain.energy(t_end, y),
        left_table_range=out_of_range,
        n_segments=len(segs),
        events=bool(events),
    )


def build_parser():
    p = argparse.ArgumentParser(
        description="scipy DOP853 reference solver for the shellwave array model "
                    "(physics.md section 4). Plain numbers are SI.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--n", type=int, default=10, help="number of shells N")
    p.add_argument("--m", type=float, default=0.03, help="shell mass [kg]")
    p.add_argument("--beta", type=float, default=2.5, help="damping [kg/s]")
    p.add_argument("--lt", type=float, default=0.028, help="tube segment length [m]")
    p.add_argument("--r", type=float, default=0.0254, help="tube inner radius [m]")
    p.add_argument("--patm", type=float, default=101325.0, help="p_atm [Pa]")
    p.add_argument("--landscape", default=None,
                   help="quartic:ks=VAL,h=VAL,a=VAL or file:PATH "
                        "(default quartic:ks=250,h=0.015,a=1.1e-3)")
    p.add_argument("--landscape-csv", default=None, metavar="PATH",
                   help="CSV table u_pole_m,U_J,dV_m3[,p_Pa] with a header row")
    p.add_argument("--excite", choices=["tanh", "pressure", "none"], default="tanh")
    p.add_argument("--f", type=float, default=43.4, help="tanh rate f [1/s]")
    p.add_argument("--t0", type=float, default=0.136, help="tanh centre t0 [s]")
    p.add_argument("--dp", type=float, default=0.0, help="pulse gauge pressure [Pa]")
    p.add_argument("--pulse-start", type=float, default=0.0, help="pulse start [s]")
    p.add_argument("--pulse", type=float, default=0.1, help="pulse duration [s]")
    p.add_argument("--from", dest="direction", choices=["left", "right"], default="left")
    p.add_argument("--coupling", choices=["paper", "work"], default="paper")
    p.add_argument("--outlet", choices=["vented", "sealed"], default="vented")
    p.add_argument("--t-end", type=float, default=1.0, help="end time [s]")
    p.add_argument("--rtol", type=float, default=1e-9)
    p.add_argument("--atol", type=float, default=1e-12)
    p.add_argument("--max-step", type=float, default=float("inf"))
    p.add_argument("--repeat", type=int, default=1,
                   help="solve K times, report the minimum wall time")
    p.add_argument("--no-events", action="store_true",
                   help="no event location (pure timing); arrivals are null")
    p.add_argument("--init-kick", type=float, default=0.0, metavar="V",
                   help="initial velocity [m/s] of shell floor(N/2)")
    return p


def run(argv=None):
    args = build_parser().parse_args(argv)
    if args.repeat < 1:
        raise ValueError("--repeat must be >= 1")
    if not (args.t_end > 0):
        raise ValueError("--t-end must be > 0")
    if not (args.rtol > 0 and args.atol > 0):
        raise ValueError("--rtol and --atol must be > 0")
    if args.excite == "pressure" and args.pulse < 0:
        raise ValueError("--pulse must be >= 0")
    land = parse_landscape(args.landscape, args.landscape_csv)
    chain = Chain(n=args.n, m=args.m, beta=args.beta, lt=args.lt, r=args.r,
                  patm=args.patm, land=land, excite=args.excite, f=args.f,
                  t0=args.t0, dp=args.dp, pulse_start=args.pulse_start,
                  pulse=args.pulse, direction=args.direction,
                  coupling=args.coupling, outlet=args.outlet)
    best = None
    walls = []
    for _ in range(args.repeat):
        res = solve(chain, t_end=args.t_end, rtol=args.rtol, atol=args.atol,
                    events=not args.no_events, init_kick=args.init_kick,
                    max_step=args.max_step)
        walls.append(res["wall_s"])
        best = res
    best["wall_s"] = min(walls)
    best["wall_s_all"] = walls
    best["scipy_version"] = scipy.__version__
    best["numpy_version"] = np.__version__
    best["landscape"] = {"kind": land.kind, "ua": land.ua, "ub": land.ub,
                         "H": land.H, "u_mid": land.umid}
    best["n_free"] = chain.nf
    return best


def main(argv=None):
    try:
        res = run(argv)
    except (ValueError, RuntimeError) as exc:
        print(f"chain_scipy.py: error: {exc}", file=sys.stderr)
        return 2
    json.dump(res, sys.stdout)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
