#!/usr/bin/env python3
"""Independent FElupe peer computation of the fabricated single shell.

Optional: nothing in the Rust build needs Python. Requires numpy, scipy and
FElupe (written against felupe 11.3: ``python3 -m pip install felupe==11.3``).

Usage
-----
    python3 scripts/peer/felupe_single_shell.py [--n-along 72] [--n-through 4]
        [--grading 0.5] [--rim-share 0.2] [--bulk-ratio 5000] [--kappa-ratio 0]
        [--inertia] [--quiet]

Prints progress on stderr (unless --quiet) and one JSON line on stdout.
Compare with ``shellwave shell --mesh 72,4 --no-mep --json`` (see
scripts/peer/compare_felupe.sh).

The problem (the same as crates/shell for ``shellwave shell``, spec 1.1 / 3)
----------------------------------------------------------------------------
* Inner meridian h(r) = H [1 + 2 (r/R)^3 - 3 (r/R)^2] on 0 <= r <= R, flat rim
  R <= r <= R + S; the solid is the band between h and its offset by T along
  the unit normal (-h', 1)/sqrt(1 + h'^2) (rim: 0 <= z <= T). R = 25.4 mm,
  H = 15 mm, T = 2 mm, S = 20 mm, mu = 83 kPa.
* Mesh: the layout of crates/shell/src/mesh/shell.rs, node for node: Q9,
  n_along x n_through elements, n_rim = max(1, round(rim_share n_along)) of
  them on the rim; dome node columns at the inner arc length
  s = L_dome (z - g sin(2 pi z)/(2 pi)) (grading g = 0.5: elements 3 times
  smaller at pole and foot than mid-dome), nodes (mid-side ones included) on
  the exact offset curves; rim columns geometric from the foot, the first rim
  element as long as the last dome element.
* Boundary conditions (clamped rim): u = 0 on both rim faces (z = 0 and
  z = T, r >= R), u_r = 0 on the axis. The rim's interior nodes are free, as
  in the Rust mesh.
* Material / element (this is where the peer differs from the Rust code):
  FElupe ``FieldAxisymmetric`` on ``RegionBiQuadraticQuad`` (Q9, 3x3 Gauss),
  ``SolidBodyNearlyIncompressible`` with the isochoric ``NeoHooke(mu)``,
  W = mu/2 (J^-2/3 I1 - 3) + K/2 (Jbar - 1)^2, Jbar the cell-wise constant
  (P0, mean-dilatation) volume ratio, K = bulk_ratio mu (5000 mu). The Rust
  code uses Q9/P1 (discontinuous linear pressure, J = 1 exactly against it)
  plus a dilatation penalty 10 mu/2 (J - 1)^2 at the Gauss points.
  --kappa-ratio k adds that pointwise penalty, k mu/2 (J - 1)^2 at the Gauss
  points, to FElupe's NeoHooke (``NeoHooke(mu, bulk=k mu)`` as the umat of
  the same SolidBodyNearlyIncompressible); k = 10 is the Rust code's value.
  FElupe's element-level (p, Jbar) fields are condensed; this script sets
  them to Jbar = v/V, p = K (Jbar - 1) after every extraction (FElupe would
  carry their linearised update from the previous iterate), i.e. it works
  with the pure-displacement mean-dilatation energy
  Pi(u) = sum_cells [int psi dV + K V_c/2 (v_c/V_c - 1)^2], whose exact
  gradient and Hessian FElupe assembles (2 pi R dA included; checked against
  finite differences of Pi).
* Cavity: the volume enclosed between the deformed inner dome surface and
  the base plane z = 0, V = sum_seg int pi r^2 dz over the quadratic inner
  segments from the foot (R, 0) to the pole (exact for the discretised
  curve, 3-point Gauss), with its exact gradient and Hessian (numpy; FElupe
  has no volume constraint). The foot node is clamped, so the base plane
  closes the cavity.
* Control: volume control with the cavity pressure p as a Lagrange
  multiplier, one extra unknown: stationarity of U(u) - p (V(u) - V_target),
  bordered tangent [[K - p d2V, -dV], [-dV^T, 0]], sparse LU (SuperLU) on the
  augmented matrix. Pressure control (p fixed) for the stationary states.
* Newton: as crates/shell/src/solver/newton.rs (Armijo backtracking on the
  normalised residual, up to 30 iterations, 12 halvings, stagnation check
  after 4 iterations), residual normalised by mu L^2 (forces) and L^3
  (volume), L = 45.4 mm, tolerance 1e-10. One difference: with K = 5000 mu
  the first full step from a predictor raises the force residual (by the
  second-order volume error times K, x40 and more) before Newton converges,
  so in the first 2 iterations a full step is accepted if it raises the
  residual less than 1e3 times; a solve that fails so is repeated with the
  plain monotone line search. Sparse LU: SuperLU, natural (banded) order
  without pivoting, checked, else COLAMD with partial pivoting.
* Continuation: volume steps V0/200 .. V0/25, growth 1.5 after <= 4
  iterations, halving on failure, a step is rejected when the pole moves by
  more than H/8; a failure below the minimum step V0 * 1e-4 after one jump
  of a largest step has failed is the volume limit point (V0 = 0.3 pi H R^2).
  Secant predictor (s1 + t (s1 - s0)).

The study
---------
1. Natural branch: deflation by volume control from the undeformed state to
   its volume limit point (the snap). p_d,min = the most negative pressure
   on it (parabola through the three lowest samples); the p = 0 crossing on
   it (the saddle on the pressure-loaded path) refined by Newton at p = 0.
2. Inverted state: the mirrored shape of crates/shell (mid-surface mirrored
   about z = T/2, the band rebuilt along the mirrored normal, rim kept),
   relaxed at p = 0 by an implicit gradient flow [K + M/dt] dx = -G in the
   lumped-volume metric M (row sums of FElupe's mass matrix, the ~0 ones of
   the axis nodes floored at 5 % of the median), Armijo on the energy along
   the step (1, 1/2, 1/4, 1/8); dt x4 after a full step, /4 when none is
   accepted; large dt = Newton; ends at residual 1e-10.
3. Inverted branch: inflation by volume control from the inverted state
   until p has passed its maximum p_i,max and come back to 0: that crossing
   (the lowest saddle in the Rust results) refined by Newton at p = 0. The
   state of the inverted branch at the natural branch's limit volume minus
   V0/400 is reported as the snap landing (taken from the branch, not by a
   dynamic relaxation as the Rust code does).
4. Energies: U_r = U(inverted) - U(natural) (U(natural) = 0), U_b = the lower
   of the two saddles' energies; the check int p dV along the inverted
   branch = U(saddle) - U(inverted) (trapezoid).
5. --inertia: the lowest eigenvalues of the free-dof tangent K at p = 0
   (pressure control; dense, a few seconds each) for the inverted state and
   the saddles: index 0 = minimum, 1 = saddle. Off by default (not timed in
   the comparison).

Pole displacement: the area-weighted mean vertical displacement of the pole
cap (inner nodes with r <= T, reference area 2 pi r ds), as crates/shell.
surface_folds (inverted state, saddles): consecutive dome-surface nodes whose
deformed radius does not grow toward the foot, a crease indicator (0 =
smooth).

Newton iteration counts: newton_iterations = every linear solve of Newton
and of the relaxation, failed and retried solves included;
newton_iterations_converged_solves = those of converged solves only (what
shellwave reports as newton_iterations, roughly).

Results (felupe 11.3, numpy 2.4, scipy 1.17, one thread, on a 2-core machine
shared with cargo builds; wall times vary by +-30 %), against
``shellwave shell --mesh N,4 --no-mep --json`` (same machine, same hour):

  quantity             | 32x4 Rust | 32x4 P0 | 32x4 P0+k10 | 72x4 Rust | 72x4 P0 | 72x4 P0+k10
  inverted pole (mm)   |  -28.547  | -28.717 |   -28.555   |  -28.534  | -28.625 |   -28.542
  U_r (mJ)             |    5.952  |   5.569 |     5.913   |    5.946  |   5.623 |     5.909
  U_b (mJ)             |    6.735  |   6.364 |     6.695   |    6.731  |   6.426 |     6.694
  saddle, nat. (mJ)    |    8.112  |   7.514 |     8.053   |    8.091  |   7.596 |     8.037
  p_d,min (Pa)         |   -879.2  |  -803.2 |    -871.9   |   -876.4  |  -807.4 |    -869.7
  p_i,max (Pa)         |    180.0  |   179.2 |     179.5   |    180.0  |   180.5 |     179.8
  wall (s)             |      5.3  |   26-32 |     19-29   |     28.4  |    67   |       62

Plain Q9/P0 is 5-8 % softer (the cell-wise constraint leaves the linear
through-thickness part of J free, which bending uses) and creases the
compressed outer surface of the inverted pole (2 folds on 32x4; which
crease state the relaxation lands in depends on its path); with the
pointwise penalty kappa = 10 mu the peer agrees with shellwave to 0.1-0.8 %.

Units inside: mm, N, MPa (energies in mJ); reported in mm, mJ, Pa, ml.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

try:
    import felupe as fem
except ImportError:  # pragma: no cover
    sys.stderr.write("felupe is not installed: python3 -m pip install felupe==11.3\n")
    raise

# ---------------------------------------------------------------- geometry
R_BASE, H_DOME, T_WALL, S_RIM = 25.4, 15.0, 2.0, 20.0  # mm
MU = 0.083  # MPa (83 kPa)

G3X = np.array([-math.sqrt(0.6), 0.0, math.sqrt(0.6)])
G3W = np.array([5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0])
ARC_PANELS = 64

LOG = True


def log(msg: str) -> None:
    if LOG:
        sys.stderr.write(msg + "\n")
        sys.stderr.flush()


def height(r: float) -> float:
    if r >= R_BASE:
        return 0.0
    x = r / R_BASE
    return H_DOME * (1.0 + 2.0 * x**3 - 3.0 * x**2)


def slope(r: float) -> float:
    if r >= R_BASE:
        return 0.0
    x = r / R_BASE
    return 6.0 * H_DOME * (x * x - x) / R_BASE


def band_point(r: float, t: float) -> tuple[float, float]:
    d = slope(r)
    s = math.sqrt(1.0 + d * d)
    return r + t * T_WALL * (-d / s), height(r) + t * T_WALL / s


def arc_length(r: float) -> float:
    rd = min(max(r, 0.0), R_BASE)
    w = rd / ARC_PANELS
    s = 0.0
    for k in range(ARC_PANELS):
        a = k * w
        for x, g in zip(G3X, G3W):
            d = slope(a + 0.5 * w * (x + 1.0))
            s += 0.5 * w * g * math.sqrt(1.0 + d * d)
    return s + max(r - R_BASE, 0.0)


def abscissa_at_arc_length(s: float) -> float:
    dome = arc_length(R_BASE)
    if s >= dome:
        return R_BASE + (s - dome)
    if s <= 0.0:
        return 0.0
    r = s / dome * R_BASE
    for _ in range(50):
        d = slope(r)
        step = (arc_length(r) - s) / math.sqrt(1.0 + d * d)
        r = min(max(r - step, 0.0), R_BASE)
        if abs(step) <= 1e-15 * R_BASE:
            break
    return r


def geometric_ratio(h: float, n: int, s: float) -> float:
    def total(q):
        return h * n if abs(q - 1.0) < 1e-12 else h * (q**n - 1.0) / (q - 1.0)

    lo, hi = 0.25, 4.0
    if total(lo) >= s:
        return lo
    if total(hi) <= s:
        return hi
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if total(mid) < s:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def build_mesh(n_along: int, n_through: int, grading: float, rim_share: float):
    """Nodes (r, z) on the (i, j) grid of crates/shell/src/mesh/shell.rs."""
    n_rim = max(1, int(math.floor(n_along * rim_share + 0.5)))
    n_dome = n_along - n_rim
    dome_length = arc_length(R_BASE)

    def dmap(z):
        return z - grading * math.sin(2.0 * math.pi * z) / (2.0 * math.pi)

    absc = []
    for i in range(2 * n_dome + 1):
        z = i / (2 * n_dome)
        if i == 0:
            r = 0.0
        elif i == 2 * n_dome:
            r = R_BASE
        else:
            r = abscissa_at_arc_length(dome_length * dmap(z))
        absc.append(r)
    last = dome_length * (1.0 - dmap(1.0 - 1.0 / n_dome))
    q = geometric_ratio(last, n_rim, S_RIM)
    for i in range(1, 2 * n_rim + 1):
        z = i / (2 * n_rim)
        f = z if abs(q - 1.0) < 1e-12 else (q ** (z * n_rim) - 1.0) / (q**n_rim - 1.0)
        absc.append(R_BASE + S_RIM if i == 2 * n_rim else R_BASE + S_RIM * f)
    ni, nj = 2 * n_along + 1, 2 * n_through + 1
    nodes = np.zeros((ni * nj, 2))
    for i, r in enumerate(absc):
        for j in range(nj):
            frac = j / (nj - 1)
            nodes[j + nj * i] = band_point(r, frac) if i <= 2 * n_dome else (r, T_WALL * frac)
    return dict(
        nodes=nodes, absc=np.array(absc), ni=ni, nj=nj, n_dome=n_dome, n_rim=n_rim,
        n_along=n_along, n_through=n_through,
    )


def felupe_cells(m):
    """Q9 cells in FElupe's (VTK) order on points (x1, x2) = (z, r): parent xi
    runs through the thickness (j), eta along the meridian (i), so that
    det d(z, r)/d(xi, eta) > 0."""
    nj = m["nj"]
    vtk = [(-1, -1), (1, -1), (1, 1), (-1, 1), (0, -1), (1, 0), (0, 1), (-1, 0), (0, 0)]
    cells = []
    for ei in range(m["n_along"]):
        for ej in range(m["n_through"]):
            cells.append([
                (2 * ej + xi + 1) + nj * (2 * ei + eta + 1) for xi, eta in vtk
            ])
    return np.array(cells, dtype=np.int64)


# ---------------------------------------------------------------- cavity volume
_L = np.array([[0.5 * s * (s - 1.0), 1.0 - s * s, 0.5 * s * (s + 1.0)] for s in G3X])
_DL = np.array([[s - 0.5, -2.0 * s, s + 0.5] for s in G3X])


class Cavity:
    """V = sum_seg int pi r^2 dz over quadratic inner segments (foot -> pole),
    dofs 2 n + 0 = z, 2 n + 1 = r (FElupe's axisymmetric order)."""

    def __init__(self, segs: np.ndarray, ndof: int):
        self.segs = segs  # (nseg, 3)
        self.ndof = ndof
        zd = 2 * segs
        rd = 2 * segs + 1
        self.rd, self.zd = rd, zd
        # Hessian pattern: rr (3x3) and rz / zr blocks per segment
        rows = np.concatenate([
            np.repeat(rd, 3, axis=1).ravel(), np.repeat(rd, 3, axis=1).ravel(),
            np.repeat(zd, 3, axis=1).ravel(),
        ])
        cols = np.concatenate([
            np.tile(rd, (1, 3)).ravel(), np.tile(zd, (1, 3)).ravel(),
            np.tile(rd, (1, 3)).ravel(),
        ])
        self.hrows, self.hcols = rows, cols

    def evaluate(self, x: np.ndarray, hessian: bool = True):
        """x: current positions (npoints, 2) as (z, r)."""
        z = x[self.segs, 0]  # (nseg, 3)
        r = x[self.segs, 1]
        rg = r @ _L.T  # (nseg, 3 gauss)
        dzg = z @ _DL.T
        w = G3W[None, :]
        vol = float(np.sum(w * math.pi * rg * rg * dzg))
        grad = np.zeros(self.ndof)
        gr = (w * 2.0 * math.pi * rg * dzg) @ _L  # (nseg, 3 nodes)
        gz = (w * math.pi * rg * rg) @ _DL
        np.add.at(grad, self.rd.ravel(), gr.ravel())
        np.add.at(grad, self.zd.ravel(), gz.ravel())
        if not hessian:
            return vol, grad, None
        # rr: sum_g w 2 pi L_a L_b dz ; r_a z_b: sum_g w 2 pi r L_a dL_b
        hrr = np.einsum("sg,ga,gb->sab", w * 2.0 * math.pi * dzg, _L, _L)
        hrz = np.einsum("sg,ga,gb->sab", w * 2.0 * math.pi * rg, _L, _DL)
        hzr = np.transpose(hrz, (0, 2, 1))
        vals = np.concatenate([hrr.ravel(), hrz.ravel(), hzr.ravel()])
        hess = sp.coo_matrix((vals, (self.hrows, self.hcols)), shape=(self.ndof, self.ndof)).tocsr()
        return vol, grad, hess


# ---------------------------------------------------------------- the model
class Shell:
    def __init__(self, n_along, n_through, grading=0.5, rim_share=0.2, bulk_ratio=5000.0,
                 kappa_ratio=0.0):
        self.m = m = build_mesh(n_along, n_through, grading, rim_share)
        nodes_rz = m["nodes"]
        self.X_rz = nodes_rz
        points = np.column_stack([nodes_rz[:, 1], nodes_rz[:, 0]])  # (z, r)
        self.X = points
        cells = felupe_cells(m)
        mesh = fem.Mesh(points, cells, cell_type="quad9")
        self.region = fem.RegionBiQuadraticQuad(mesh)
        if np.any(self.region.dV <= 0.0):
            raise RuntimeError("non-positive det J in the FElupe mesh")
        self.field = fem.FieldContainer([fem.FieldAxisymmetric(self.region, dim=2)])
        # isochoric neo-Hooke; optionally with the pointwise dilatation penalty
        # kappa/2 (J - 1)^2 of crates/shell (kappa = 10 mu there)
        self.umat = fem.NeoHooke(mu=MU, bulk=kappa_ratio * MU if kappa_ratio > 0.0 else None)
        self.bulk = bulk_ratio * MU
        self.solid = fem.SolidBodyNearlyIncompressible(self.umat, self.field, bulk=self.bulk)
        npts = points.shape[0]
        self.ndof = 2 * npts
        ni, nj = m["ni"], m["nj"]
        dome_end = 2 * m["n_dome"]

        def nid(i, j):
            return j + nj * i

        fixed = set()
        for j in range(nj):  # axis: u_r = 0
            fixed.add(2 * nid(0, j) + 1)
        for i in range(dome_end, ni):  # rim faces clamped
            for j in (0, nj - 1):
                fixed.add(2 * nid(i, j))
                fixed.add(2 * nid(i, j) + 1)
        self.fixed = np.array(sorted(fixed))
        self.free = np.setdiff1d(np.arange(self.ndof), self.fixed)
        self.nfree = self.free.size
        segs = np.array([[nid(2 * e + 2, 0), nid(2 * e + 1, 0), nid(2 * e, 0)]
                         for e in reversed(range(m["n_dome"]))])
        self.cavity = Cavity(segs, self.ndof)
        # pole cap weights (reference area 2 pi r ds), as crates/shell
        absc = m["absc"]
        cap_r = max(T_WALL * (1.0 + 1e-12), absc[2])
        cap = {nid(i, 0) for i in range(dome_end + 1) if absc[i] <= cap_r}
        wts = {}
        area = 0.0
        for seg in segs:
            if not all(n in cap for n in seg):
                continue
            xr = nodes_rz[seg]
            for s, ws in zip(G3X, G3W):
                n = np.array([0.5 * s * (s - 1.0), 1.0 - s * s, 0.5 * s * (s + 1.0)])
                dn = np.array([s - 0.5, -2.0 * s, s + 0.5])
                x = n @ xr
                dx = dn @ xr
                da = ws * 2.0 * math.pi * x[0] * math.hypot(dx[0], dx[1])
                area += da
                for a in range(3):
                    wts[seg[a]] = wts.get(seg[a], 0.0) + n[a] * da
        self.cap_nodes = np.array(sorted(wts))
        self.cap_w = np.array([wts[n] / area for n in self.cap_nodes])
        self.V0 = float(self.cavity.evaluate(points, hessian=False)[0])
        self.L = float(np.max(np.abs(nodes_rz)))
        self.fs = MU * self.L**2
        # lumped (row-sum) volumes of the nodes, the relaxation metric
        M = self.solid.assemble.mass(density=1.0)
        lump = np.asarray(M.sum(axis=1)).ravel()[self.free]
        # the row sums of the axis nodes (r = 0) are ~0 or slightly negative
        # (int N_a 2 pi r dA): floor them so that M/dt is positive definite
        self.metric = np.maximum(lump, 0.05 * float(np.median(lump)))
        self.evals = 0
        self.factorizations = 0
        self.iterations = 0  # Newton iterations and relaxation steps, all solves
        self.pivoted_factorizations = 0
        self.retries = 0

    # state: free displacement vector uf (nfree,)
    def full(self, uf):
        u = np.zeros(self.ndof)
        u[self.free] = uf
        return u

    def set_state(self, uf):
        self.field[0].values[:] = self.full(uf).reshape(-1, 2)
        self.solid._extract(self.field)
        # FElupe updates the cell fields (Jbar, p) by their linearisation from
        # the previous state (a Newton update of the three-field system); set
        # them to their exact values for this u, Jbar = v/V, p = K (Jbar - 1),
        # so that the evaluation has no history: the force (in which p
        # cancels) is the gradient of the mean-dilatation energy, the
        # stiffness its Hessian
        st = self.solid.results.state
        st.J[:] = st.volume() / self.solid.V
        st.p[:] = self.bulk * (st.J - 1.0)
        self.evals += 1

    def positions(self, uf):
        return self.X + self.full(uf).reshape(-1, 2)

    def energy_current(self):
        s = self.solid
        F = s.results.kinematics[0]
        detF = np.linalg.det(np.transpose(F, (2, 3, 0, 1)))
        if not np.all(np.isfinite(detF)) or np.any(detF <= 0.0):
            return math.inf
        W = self.umat.function([F, s.results.statevars])[0]
        dV = 2.0 * math.pi * self.field[0].radius * self.region.dV
        v = s.results.state.volume()
        return float(np.sum(W * dV) + np.sum(0.5 * self.bulk * (v / s.V - 1.0) ** 2 * s.V))

    def evaluate(self, uf, p, tangent=True):
        """Energy U, internal force f (free), volume V, dV (free), and the
        tangents K (free x free), d2V (free x free) if requested."""
        self.set_state(uf)
        U = self.energy_current()
        if not math.isfinite(U):
            return None
        f = self.solid.assemble.vector().toarray().ravel()[self.free]
        V, gV, HV = self.cavity.evaluate(self.positions(uf), hessian=tangent)
        out = dict(U=U, f=f, V=V, gV=gV[self.free])
        if tangent:
            K = self.solid.assemble.matrix()
            fr = self.free
            out["K"] = K[fr][:, fr]
            out["HV"] = HV[fr][:, fr]
        return out

    def surface_folds(self, uf):
        """Surface creases: how many consecutive node pairs along the inner
        (j = 0) and the outer (j = 2 n_through) dome surface have a deformed
        radius that does not increase from the pole to the foot (0 on a
        smooth surface; mesh-scale folds of a compressed surface count)."""
        x = self.positions(uf)
        nj, dome_end = self.m["nj"], 2 * self.m["n_dome"]
        out = {}
        for name, j in (("inner", 0), ("outer", nj - 1)):
            r = x[[j + nj * i for i in range(dome_end + 1)], 1]
            out[name] = int(np.sum(np.diff(r) <= 0.0))
        return out

    def pole(self, uf):
        u = self.full(uf).reshape(-1, 2)
        return float(np.dot(self.cap_w, u[self.cap_nodes, 0]))

    # residual norms as crates/shell Problem::residual_norm
    def norm_vol(self, g, c):
        return math.sqrt(np.sum((g / self.fs) ** 2) + (c / self.L**3) ** 2)

    def norm_pre(self, g):
        return math.sqrt(np.sum((g / self.fs) ** 2))


class NoConvergence(Exception):
    pass


ARMIJO = 1e-4
# The penalised mean-dilatation energy (K = 5000 mu) makes the force residual
# of a full Newton step from a converged state jump by the second-order
# volume error times K (e.g. x40 on the first step of a path) before it
# converges quadratically; the Armijo test on the residual then cuts good
# steps. So the full step is accepted in the first iterations of a solve
# when it raises the residual by less than this factor (non-monotone).
NONMONOTONE_ITERATIONS = 2
# The node numbering (j + nj i) is banded along the meridian (about 53 dofs):
# SuperLU in the natural order without pivoting is 3 times faster than with
# COLAMD and partial pivoting here. Its solution is checked (relative linear
# residual below 1e-8), else the system is solved again with COLAMD and
# partial pivoting.
LU_ORDERING = "NATURAL"


def solve_sparse(sh, A, b):
    """x with A x = b (A csc)."""
    try:
        x = spla.splu(A, permc_spec=LU_ORDERING, diag_pivot_thresh=0.0,
                      options=dict(SymmetricMode=True)).solve(b)
        sh.factorizations += 1
        if np.all(np.isfinite(x)) and np.linalg.norm(A @ x - b) <= 1e-8 * np.linalg.norm(b):
            return x
    except RuntimeError:
        pass
    sh.pivoted_factorizations += 1
    return spla.splu(A, permc_spec="COLAMD").solve(b)
NONMONOTONE_GROWTH = 1e3


def _newton_volume(sh: Shell, uf, p, Vt, max_it=30, tol=1e-10, halvings=12, stagnation=True,
                   nonmonotone=True):
    """Volume control: unknowns (u, p). Returns (uf, p, ev, iterations)."""
    ev = sh.evaluate(uf, p)
    if ev is None:
        raise NoConvergence("start state invalid")

    def res(ev, p):
        g = ev["f"] - p * ev["gV"]
        c = -(ev["V"] - Vt)
        return g, c

    g, c = res(ev, p)
    norm = sh.norm_vol(g, c)
    norms = [norm]
    it = 0
    n = sh.nfree
    while norm > tol:
        if it >= max_it:
            raise NoConvergence(f"{it} iterations, residual {norm:.3e}")
        if stagnation and it >= 4 and norms[it] > 0.5 * norms[it - 2]:
            raise NoConvergence(f"stagnating at {norm:.3e}")
        A = sp.bmat([[ev["K"] - p * ev["HV"], -ev["gV"][:, None]],
                     [-ev["gV"][None, :], None]], format="csc")
        try:
            dx = solve_sparse(sh, A, -np.concatenate([g, [c]]))
        except RuntimeError as e:
            raise NoConvergence(f"singular: {e}")
        if not np.all(np.isfinite(dx)):
            raise NoConvergence("non-finite step")
        alpha = 1.0
        accepted = None
        for _ in range(halvings + 1):
            ut = uf + alpha * dx[:n]
            pt = p + alpha * dx[n]
            evt = sh.evaluate(ut, pt, tangent=(alpha == 1.0))
            if evt is not None:
                gt, ct = res(evt, pt)
                tn = sh.norm_vol(gt, ct)
                if math.isfinite(tn) and (tn <= (1.0 - ARMIJO * alpha) * norm or (
                        nonmonotone and alpha == 1.0 and it < NONMONOTONE_ITERATIONS
                        and tn <= NONMONOTONE_GROWTH * norm)):
                    accepted = (ut, pt, evt, gt, ct, tn)
                    break
            alpha *= 0.5
        if accepted is None:
            raise NoConvergence(f"line search failed at {norm:.3e}")
        uf, p, ev, g, c, norm = accepted
        if "K" not in ev:
            ev = sh.evaluate(uf, p)
        it += 1
        sh.iterations += 1
        norms.append(norm)
    return uf, p, ev, it


def _newton_pressure(sh: Shell, uf, p, max_it=30, tol=1e-10, halvings=12, stagnation=True,
                     nonmonotone=True):
    """Pressure control (p prescribed): unknowns u."""
    ev = sh.evaluate(uf, p)
    if ev is None:
        raise NoConvergence("start state invalid")
    g = ev["f"] - p * ev["gV"]
    norm = sh.norm_pre(g)
    norms = [norm]
    it = 0
    while norm > tol:
        if it >= max_it:
            raise NoConvergence(f"{it} iterations, residual {norm:.3e}")
        if stagnation and it >= 4 and norms[it] > 0.5 * norms[it - 2]:
            raise NoConvergence(f"stagnating at {norm:.3e}")
        A = (ev["K"] - p * ev["HV"]).tocsc()
        try:
            dx = solve_sparse(sh, A, -g)
        except RuntimeError as e:
            raise NoConvergence(f"singular: {e}")
        alpha = 1.0
        accepted = None
        for _ in range(halvings + 1):
            ut = uf + alpha * dx
            evt = sh.evaluate(ut, p, tangent=(alpha == 1.0))
            if evt is not None:
                gt = evt["f"] - p * evt["gV"]
                tn = sh.norm_pre(gt)
                if math.isfinite(tn) and (tn <= (1.0 - ARMIJO * alpha) * norm or (
                        nonmonotone and alpha == 1.0 and it < NONMONOTONE_ITERATIONS
                        and tn <= NONMONOTONE_GROWTH * norm)):
                    accepted = (ut, evt, gt, tn)
                    break
            alpha *= 0.5
        if accepted is None:
            raise NoConvergence(f"line search failed at {norm:.3e}")
        uf, ev, g, norm = accepted
        if "K" not in ev:
            ev = sh.evaluate(uf, p)
        it += 1
        sh.iterations += 1
        norms.append(norm)
    return uf, ev, it


def newton_volume(sh: Shell, uf, p, Vt, **kw):
    """[_newton_volume] with the non-monotone first steps; on failure again
    with the plain (monotone) Armijo line search."""
    try:
        return _newton_volume(sh, uf, p, Vt, **kw)
    except NoConvergence:
        sh.retries += 1
        return _newton_volume(sh, uf, p, Vt, nonmonotone=False, **kw)


def newton_pressure(sh: Shell, uf, p, **kw):
    """[_newton_pressure], retried with the monotone line search on failure."""
    try:
        return _newton_pressure(sh, uf, p, **kw)
    except NoConvergence:
        sh.retries += 1
        return _newton_pressure(sh, uf, p, nonmonotone=False, **kw)


def relax_pressure(sh: Shell, uf, p=0.0, tol=1e-10, max_steps=400):
    """Implicit gradient flow at fixed pressure in the lumped-volume metric:
    (K + M/dt) dx = -G, accepted when E = U - p V falls. Returns (uf, ev, steps)."""
    ev = sh.evaluate(uf, p)
    if ev is None:
        raise NoConvergence("mirrored state invalid")
    E = ev["U"] - p * ev["V"]
    g = ev["f"] - p * ev["gV"]
    kdiag = np.abs((ev["K"]).diagonal())
    dt = 10.0 * float(np.mean(sh.metric / np.maximum(kdiag, 1e-300)))  # M/dt ~ K/10
    Mdiag = sp.diags(sh.metric)
    steps = 0
    for _ in range(max_steps):
        norm = sh.norm_pre(g)
        if norm <= tol:
            return uf, ev, steps
        A = (ev["K"] - p * ev["HV"] + Mdiag / dt).tocsc()
        try:
            dx = solve_sparse(sh, A, -g)
        except RuntimeError:
            dt *= 0.25
            continue
        steps += 1
        sh.iterations += 1
        slope0 = float(g @ dx)
        accepted = None
        if slope0 < 0.0:
            # Armijo on the energy along the flow step, full step first
            for alpha in (1.0, 0.5, 0.25, 0.125):
                evt = sh.evaluate(uf + alpha * dx, p, tangent=False)
                if evt is None:
                    continue
                Et = evt["U"] - p * evt["V"]
                if Et <= E + ARMIJO * alpha * slope0:
                    accepted = alpha
                    break
        if accepted is None and norm < 1e-6:
            # round-off at convergence: accept a residual decrease
            evt = sh.evaluate(uf + dx, p, tangent=False)
            if evt is not None and sh.norm_pre(evt["f"] - p * evt["gV"]) < norm:
                accepted = 1.0
        if accepted is None:
            dt *= 0.25
            if dt < 1e-30:
                break
            continue
        uf = uf + accepted * dx
        ev = sh.evaluate(uf, p)
        E = ev["U"] - p * ev["V"]
        g = ev["f"] - p * ev["gV"]
        if accepted == 1.0:
            dt = min(dt * 4.0, 1e20)
    raise NoConvergence(f"relaxation did not converge (residual {sh.norm_pre(g):.3e})")


# ---------------------------------------------------------------- continuation
class Counter:
    def __init__(self):
        self.newton_iterations = 0
        self.newton_solves = 0
        self.failed_solves = 0


def trace_volume(sh: Shell, start_uf, start_p, direction, stop, cnt: Counter, label):
    """Volume-controlled trace from a converged state. direction = -1 deflation,
    +1 inflation. stop(points) -> True ends the trace. Returns (points, limit)."""
    V0 = abs(sh.V0)
    init, vmax, vmin = V0 / 200.0, V0 / 25.0, V0 * 1e-4
    max_pole_step = H_DOME / 8.0
    ev = sh.evaluate(start_uf, start_p, tangent=False)
    pts = [dict(V=ev["V"], p=start_p, pole=sh.pole(start_uf), U=ev["U"], uf=start_uf, it=0)]
    step = init
    limit = None
    jumped = False
    while True:
        last = pts[-1]
        prev = pts[-2] if len(pts) >= 2 else None
        Vt = last["V"] + direction * step
        if prev is not None:
            t = (Vt - last["V"]) / (last["V"] - prev["V"])
            u0 = last["uf"] + t * (last["uf"] - prev["uf"])
            p0 = last["p"] + t * (last["p"] - prev["p"])
        else:
            u0, p0 = last["uf"], last["p"]
        try:
            cnt.newton_solves += 1
            uf, p, ev, it = newton_volume(sh, u0, p0, Vt)
            cnt.newton_iterations += it
            pole = sh.pole(uf)
            if abs(pole - last["pole"]) > max_pole_step:
                raise NoConvergence(f"pole jumped {pole - last['pole']:+.2f} mm")
        except NoConvergence as e:
            cnt.failed_solves += 1
            if step > vmin:
                step *= 0.5
                continue
            if not jumped:
                # one jump of a largest step over the stall (bifurcation?)
                jumped = True
                try:
                    cnt.newton_solves += 1
                    Vj = last["V"] + direction * vmax
                    uf, p, ev, it = newton_volume(sh, last["uf"], last["p"], Vj, max_it=12)
                    cnt.newton_iterations += it
                    pole = sh.pole(uf)
                    if abs(pole - last["pole"]) <= max_pole_step:
                        log(f"[{label}] jumped over a stall at dV = {(last['V'] - sh.V0) / 1e3:.4f} ml")
                        pts.append(dict(V=ev["V"], p=p, pole=pole, U=ev["U"], uf=uf, it=it))
                        step = init
                        continue
                except NoConvergence:
                    cnt.failed_solves += 1
            limit = last
            log(f"[{label}] volume limit at dV = {(last['V'] - sh.V0) / 1e3:.4f} ml, "
                f"p = {last['p'] * 1e6:.1f} Pa, pole = {last['pole']:.3f} mm ({e})")
            break
        jumped = False
        pts.append(dict(V=ev["V"], p=p, pole=pole, U=ev["U"], uf=uf, it=it))
        if it <= 4:
            step = min(step * 1.5, vmax)
        if stop(pts):
            break
        if len(pts) > 2000:
            break
    return pts, limit


def refine_saddle(sh: Shell, a, b, cnt: Counter, ptol=1e-10):
    """The p = 0 point between bracket points a, b (p of opposite signs):
    Illinois regula falsi on the volume, each point by volume-controlled
    Newton from the interpolated bracket states, then Newton at p = 0
    (pressure control) from the last one. ptol in MPa (1e-10 = 1e-4 Pa)."""
    fa, fb = a["p"], b["p"]
    side = 0
    best = None
    for _ in range(40):
        t = fa / (fa - fb)
        for tt in (t, 0.5):  # regula falsi, else bisection
            Vt = a["V"] + tt * (b["V"] - a["V"])
            u0 = a["uf"] + tt * (b["uf"] - a["uf"])
            p0 = a["p"] + tt * (b["p"] - a["p"])
            cnt.newton_solves += 1
            try:
                uf, p, ev, it = newton_volume(sh, u0, p0, Vt)
                break
            except NoConvergence:
                cnt.failed_solves += 1
                if tt == 0.5:
                    raise
        cnt.newton_iterations += it
        best = dict(V=ev["V"], p=p, uf=uf, U=ev["U"])
        if abs(p) < ptol or abs(b["V"] - a["V"]) < 1e-12 * abs(sh.V0):
            break
        if (p > 0.0) == (fb > 0.0):
            b, fb = best, p
            if side == -1:
                fa *= 0.5
            side = -1
        else:
            a, fa = best, p
            if side == 1:
                fb *= 0.5
            side = 1
    try:
        cnt.newton_solves += 1
        uf, ev, it = newton_pressure(sh, best["uf"], 0.0)
        cnt.newton_iterations += it
        best = dict(uf=uf, U=ev["U"], V=ev["V"], p=0.0)
    except NoConvergence:
        pass  # the volume-controlled point at |p| < ptol stands
    return dict(uf=best["uf"], U=best["U"], V=best["V"], pole=sh.pole(best["uf"]), p=best["p"])


def parabola_min(pts, k):
    """Vertex of the parabola p(V) through points k-1, k, k+1 (else the sample)."""
    if k <= 0 or k >= len(pts) - 1:
        return pts[k]["p"], pts[k]["V"]
    x = np.array([pts[i]["V"] for i in (k - 1, k, k + 1)])
    y = np.array([pts[i]["p"] for i in (k - 1, k, k + 1)])
    c = np.polyfit(x - x[1], y, 2)
    if c[0] == 0.0:
        return pts[k]["p"], pts[k]["V"]
    xv = -c[1] / (2.0 * c[0])
    if not (min(x - x[1]) <= xv <= max(x - x[1])):
        return pts[k]["p"], pts[k]["V"]
    return float(np.polyval(c, xv)), float(xv + x[1])


def inertia(sh: Shell, uf):
    import scipy.linalg as sla
    ev = sh.evaluate(uf, 0.0)
    K = ev["K"].toarray()
    w = sla.eigh(K, eigvals_only=True, subset_by_index=[0, 5])
    # scale-free: eigenvalues of M^-1/2 K M^-1/2 would be nicer; the count is metric free
    return dict(negative=int(np.sum(w < 0.0)), lowest=[float(x) for x in w[:4]])


def mirrored_guess(sh: Shell):
    m = sh.m
    nj = m["nj"]
    u = np.zeros((sh.X.shape[0], 2))  # (z, r) components
    for n in range(sh.X.shape[0]):
        i, j = divmod(n, nj)
        r = m["absc"][i]
        if r >= R_BASE:
            continue
        frac = j / (nj - 1)
        h, d = height(r), slope(r)
        s = math.sqrt(1.0 + d * d)
        mid = (r - 0.5 * T_WALL * d / s, h + 0.5 * T_WALL / s)
        mir = (mid[0], T_WALL - mid[1])
        off = (frac - 0.5) * T_WALL
        target = (mir[0] + off * d / s, mir[1] + off / s)
        x = sh.X_rz[n]
        u[n, 1] = target[0] - x[0]
        u[n, 0] = target[1] - x[1]
    return u.ravel()[sh.free]


# ---------------------------------------------------------------- main
def main(argv=None):
    global LOG
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n-along", type=int, default=72)
    ap.add_argument("--n-through", type=int, default=4)
    ap.add_argument("--grading", type=float, default=0.5)
    ap.add_argument("--rim-share", type=float, default=0.2)
    ap.add_argument("--bulk-ratio", type=float, default=5000.0,
                    help="K / mu of the cell-wise (P0) volumetric energy")
    ap.add_argument("--kappa-ratio", type=float, default=0.0,
                    help="kappa / mu of an extra pointwise penalty kappa/2 (J - 1)^2 at the Gauss "
                         "points (crates/shell uses 10 on top of Q9/P1); 0 = plain Q9/P0")
    ap.add_argument("--inertia", action="store_true", help="lowest eigenvalues at p = 0 (slow)")
    ap.add_argument("--quiet", action="store_true")
    a = ap.parse_args(argv)
    LOG = not a.quiet
    t_start = time.perf_counter()
    timings = {}
    cnt = Counter()

    t0 = time.perf_counter()
    sh = Shell(a.n_along, a.n_through, a.grading, a.rim_share, a.bulk_ratio, a.kappa_ratio)
    timings["setup_s"] = time.perf_counter() - t0
    V0 = sh.V0
    log(f"mesh {a.n_along}x{a.n_through} (dome {sh.m['n_dome']}, rim {sh.m['n_rim']}), "
        f"{sh.X.shape[0]} nodes, {sh.nfree} free dofs (+1 multiplier), "
        f"V0 = {V0 / 1e3:.5f} ml (0.3 pi H R^2 = {0.3 * math.pi * H_DOME * R_BASE**2 / 1e3:.5f}), "
        f"pole cap {sh.cap_nodes.size} nodes")

    # 1. natural branch, deflation to the volume limit
    t0 = time.perf_counter()
    u_nat = np.zeros(sh.nfree)
    nat, nat_limit = trace_volume(sh, u_nat, 0.0, -1, lambda pts: False, cnt, "natural")
    timings["natural_branch_s"] = time.perf_counter() - t0
    k = int(np.argmin([q["p"] for q in nat]))
    pdmin, pdmin_V = parabola_min(nat, k)
    log(f"natural branch: {len(nat)} points, p_d,min = {pdmin * 1e6:.2f} Pa at dV = "
        f"{(pdmin_V - V0) / 1e3:.4f} ml ({time.perf_counter() - t0:.1f} s)")
    sad_nat = None
    for i in range(k, len(nat) - 1):
        if nat[i]["p"] < 0.0 <= nat[i + 1]["p"]:
            try:
                sad_nat = refine_saddle(sh, nat[i], nat[i + 1], cnt)
            except NoConvergence as e:
                log(f"natural-branch saddle: {e}")
            break

    # 2. inverted state from the mirrored shape, relaxed at p = 0
    t0 = time.perf_counter()
    inv = None
    try:
        u_inv, ev_inv, steps = relax_pressure(sh, mirrored_guess(sh), 0.0)
        cnt.newton_iterations += steps
        inv = dict(uf=u_inv, U=ev_inv["U"], V=ev_inv["V"], pole=sh.pole(u_inv), steps=steps)
        log(f"inverted state: pole {inv['pole']:.4f} mm, dV {(inv['V'] - V0) / 1e3:.4f} ml, "
            f"U {inv['U']:.5f} mJ ({steps} relaxation steps, {time.perf_counter() - t0:.1f} s)")
    except NoConvergence as e:
        log(f"inverted search failed: {e}")
    timings["inverted_search_s"] = time.perf_counter() - t0
    bistable = inv is not None and inv["pole"] < -H_DOME

    # 3. inverted branch, inflation until p is back at 0 after its maximum
    t0 = time.perf_counter()
    sad_inv = None
    pimax = None
    landing = None
    invb = []
    if bistable:
        def stop(pts):
            if len(pts) < 3:
                return False
            pmax = max(q["p"] for q in pts)
            return pmax > 0.0 and pts[-1]["p"] < 0.0

        invb, inv_limit = trace_volume(sh, inv["uf"], 0.0, +1, stop, cnt, "inverted")
        kk = int(np.argmax([q["p"] for q in invb]))
        pimax, pimax_V = parabola_min([dict(p=-q["p"], V=q["V"]) for q in invb], kk)
        pimax = -pimax
        if invb[-1]["p"] < 0.0 and len(invb) >= 2:
            try:
                sad_inv = refine_saddle(sh, invb[-2], invb[-1], cnt)
            except NoConvergence as e:
                log(f"inverted-branch saddle: {e}")
        # snap landing: the inverted branch at the natural limit volume - V0/400
        if nat_limit is not None:
            Vl = nat_limit["V"] - V0 / 400.0
            for i in range(len(invb) - 1):
                if invb[i]["V"] <= Vl <= invb[i + 1]["V"]:
                    t = (Vl - invb[i]["V"]) / (invb[i + 1]["V"] - invb[i]["V"])
                    u0 = invb[i]["uf"] + t * (invb[i + 1]["uf"] - invb[i]["uf"])
                    p0 = invb[i]["p"] + t * (invb[i + 1]["p"] - invb[i]["p"])
                    try:
                        cnt.newton_solves += 1
                        ul, pl, evl, itl = newton_volume(sh, u0, p0, Vl)
                        cnt.newton_iterations += itl
                        landing = dict(dV_ml=(Vl - V0) / 1e3, pole_mm=sh.pole(ul), p_Pa=pl * 1e6,
                                       U_mJ=evl["U"])
                    except NoConvergence as e:
                        log(f"snap landing: {e}")
                    break
        log(f"inverted branch: {len(invb)} points, p_i,max = {pimax * 1e6:.2f} Pa "
            f"({time.perf_counter() - t0:.1f} s)")
    timings["inverted_branch_s"] = time.perf_counter() - t0
    wall = time.perf_counter() - t_start

    # int p dV along each branch to its saddle = the saddle's energy above
    # the branch's start (trapezoid on the path's own points; consistency)
    trap = getattr(np, "trapezoid", None) or np.trapz
    check = {}
    for name, branch, sad, U0 in (("natural_branch", nat, sad_nat, 0.0),
                                  ("inverted_branch", invb, sad_inv, None if inv is None else inv["U"])):
        if sad is None or len(branch) < 2:
            continue
        before = [q for q in branch if (q["V"] - sad["V"]) * (branch[0]["V"] - sad["V"]) > 0.0]
        Vs = [q["V"] for q in before] + [sad["V"]]
        ps = [q["p"] for q in before] + [0.0]
        check[name] = dict(int_p_dV_mJ=float(trap(ps, Vs)), dU_mJ=sad["U"] - U0)

    saddles = []
    for name, s in (("natural_branch", sad_nat), ("inverted_branch", sad_inv)):
        if s is not None:
            saddles.append(dict(branch=name, U_mJ=s["U"], pole_mm=s["pole"],
                                dV_ml=(s["V"] - V0) / 1e3, surface_folds=sh.surface_folds(s["uf"])))
    U_b = min((s["U_mJ"] for s in saddles), default=None)

    inert = None
    if a.inertia:
        t0 = time.perf_counter()
        inert = {}
        if inv is not None:
            inert["inverted"] = inertia(sh, inv["uf"])
        for name, s in (("saddle_natural_branch", sad_nat), ("saddle_inverted_branch", sad_inv)):
            if s is not None:
                inert[name] = inertia(sh, s["uf"])
        timings["inertia_s"] = time.perf_counter() - t0

    out = dict(
        code="felupe", felupe_version=fem.__version__,
        element="Q9/P0 mean dilatation (SolidBodyNearlyIncompressible), isochoric NeoHooke"
                + (f" + pointwise kappa/2 (J-1)^2, kappa = {a.kappa_ratio:g} mu" if a.kappa_ratio > 0 else ""),
        bulk_ratio=a.bulk_ratio, kappa_ratio=a.kappa_ratio,
        mesh=dict(n_along=a.n_along, n_through=a.n_through, n_dome=sh.m["n_dome"],
                  n_rim=sh.m["n_rim"], grading=a.grading, rim_share=a.rim_share,
                  nodes=int(sh.X.shape[0]), free_dofs=int(sh.nfree)),
        V0_ml=V0 / 1e3,
        bistable=bool(bistable),
        stable_states=dict(
            natural=dict(pole_mm=0.0, dV_ml=0.0, U_mJ=0.0),
            inverted=None if inv is None else dict(pole_mm=inv["pole"], dV_ml=(inv["V"] - V0) / 1e3,
                                                   U_mJ=inv["U"],
                                                   surface_folds=sh.surface_folds(inv["uf"])),
        ),
        U_r_mJ=None if inv is None else inv["U"],
        U_b_mJ=U_b,
        saddles=saddles,
        p_d_min_Pa=pdmin * 1e6, p_d_min_dV_ml=(pdmin_V - V0) / 1e3,
        p_i_max_Pa=None if pimax is None else pimax * 1e6,
        natural_volume_limit=None if nat_limit is None else dict(
            dV_ml=(nat_limit["V"] - V0) / 1e3, p_Pa=nat_limit["p"] * 1e6, pole_mm=nat_limit["pole"]),
        snap_landing_on_inverted_branch=landing,
        energy_check=check,
        path_points=dict(natural=len(nat), inverted=len(invb)),
        newton_iterations=sh.iterations,
        newton_iterations_converged_solves=cnt.newton_iterations,
        monotone_retries=sh.retries,
        newton_solves=cnt.newton_solves, failed_solves=cnt.failed_solves,
        factorizations=sh.factorizations, pivoted_refactorizations=sh.pivoted_factorizations,
        evaluations=sh.evals,
        inertia=inert,
        timings_s={k_: round(v_, 3) for k_, v_ in timings.items()},
        wall_s=round(wall, 3),
    )
    print(json.dumps(out))
    return out


if __name__ == "__main__":
    main()
