//! The landscape tables a shell analysis writes: the pressure-loaded path
//! (the study's landscape: the deflation leg with its snap bridged) and
//! the path-consistent mass of a table's points.

use super::{LandscapePoint, PathRecord, StationaryState};
use crate::assembly::{Problem, State};
use crate::continuation::snap::{trace_volume_legs, SnapPathParams};
use crate::error::ShellError;
use crate::material::NeoHookean;

/// The study's landscape: the deflation leg (natural branch to its volume
/// limit, the snap bridged by a straight line in (u, U, dV), the inverted
/// branch down to the inverted state `inv`), from the experiment's `path`
/// (its leg 0); `h` the shell's height.
pub(super) fn pressure_loaded(
    path: &[PathRecord],
    inv: &StationaryState,
    h: f64,
) -> Vec<LandscapePoint> {
    let mut landscape = Vec::new();
    for r in path.iter().take_while(|r| r.leg == 0) {
        if r.u_pole_m < inv.u_pole_m {
            break;
        }
        if landscape
            .last()
            .is_some_and(|l: &LandscapePoint| r.u_pole_m >= l.u_pole_m)
        {
            continue;
        }
        // the snap's straight bridge, with nodes about H/50 apart: a
        // table's cubic spline through its two ends alone bulges (on
        // the array shell's 15.8 mm bridge U' > 0 over 3.5 mm and
        // dV' < 0 over 10 mm); the nodes carry no state, and their
        // path mass is interpolated
        if let (true, Some(last)) = (r.snap, landscape.last().copied()) {
            let gap = (last.u_pole_m - r.u_pole_m).abs();
            let n = (gap / (h / 50.0)).ceil() as usize;
            for k in 1..n {
                let t = k as f64 / n as f64;
                let mix = |a: f64, b: f64| a + t * (b - a);
                landscape.push(LandscapePoint {
                    u_pole_m: mix(last.u_pole_m, r.u_pole_m),
                    energy_j: mix(last.energy_j, r.energy_j),
                    dv_m3: mix(last.dv_m3, r.dv_m3),
                    p_pa: mix(last.p_pa, r.p_pa),
                    mass_kg: None,
                });
            }
        }
        landscape.push(LandscapePoint {
            u_pole_m: r.u_pole_m,
            energy_j: r.energy_j,
            dv_m3: r.dv_m3,
            p_pa: r.p_pa,
            mass_kg: None,
        });
    }
    if landscape
        .last()
        .is_some_and(|l| l.u_pole_m > inv.u_pole_m + 1e-9 * h)
    {
        landscape.push(LandscapePoint {
            u_pole_m: inv.u_pole_m,
            energy_j: inv.energy_j,
            dv_m3: inv.dv_m3,
            p_pa: 0.0,
            mass_kg: None,
        });
    }
    landscape
}

/// Fills the `mass_kg` that [`path_mass`] left empty (points without a
/// state: the nodes of a snap's bridge) by linear interpolation in the pole
/// between the nearest points with a mass (the end value beyond them).
pub(super) fn fill_mass_linearly(points: &mut [LandscapePoint]) {
    let known: Vec<(f64, f64)> = points
        .iter()
        .filter_map(|p| p.mass_kg.map(|m| (p.u_pole_m, m)))
        .collect();
    if known.is_empty() {
        return;
    }
    for p in points.iter_mut().filter(|p| p.mass_kg.is_none()) {
        let u = p.u_pole_m;
        // nearest known on either side (the points run either way)
        let below = known
            .iter()
            .filter(|k| k.0 <= u)
            .max_by(|a, b| a.0.total_cmp(&b.0));
        let above = known
            .iter()
            .filter(|k| k.0 >= u)
            .min_by(|a, b| a.0.total_cmp(&b.0));
        p.mass_kg = Some(match (below, above) {
            (Some(a), Some(b)) if b.0 > a.0 => a.1 + (u - a.0) / (b.0 - a.0) * (b.1 - a.1),
            (Some(a), _) => a.1,
            (None, Some(b)) => b.1,
            (None, None) => continue,
        });
    }
}

/// Sets `mass_kg` of the `points` (sorted along the pole) whose state is in
/// `pool` (by exact pole value): `M_u = dx^T M dx / du^2` by the difference
/// between the nearest pooled neighbours at least `h/200` apart, `M` the
/// consistent mass at the density that makes the mesh weigh `shell_mass`.
/// Returns how many points got a mass.
pub(super) fn path_mass(
    problem: &Problem<NeoHookean>,
    points: &mut [LandscapePoint],
    pool: &[(f64, State)],
    shell_mass: f64,
    h: f64,
) -> Result<usize, ShellError> {
    use crate::dynamics::mass::{reference_volume, MassMatrix};
    let density = shell_mass / reference_volume(&problem.mesh)?;
    let m = MassMatrix::consistent(problem, density)?;
    // each point with a pooled state (by exact pole value): its index and
    // its free displacements, computed once
    let by_pole: std::collections::HashMap<u64, &State> =
        pool.iter().map(|(w, st)| (w.to_bits(), st)).collect();
    let with_state: Vec<(usize, Vec<f64>)> = (0..points.len())
        .filter_map(|k| {
            by_pole
                .get(&points[k].u_pole_m.to_bits())
                .map(|st| (k, problem.free_displacement_vector(st)))
        })
        .collect();
    let gap = h / 200.0;
    let mut found = 0;
    for (j, (k, x)) in with_state.iter().enumerate() {
        let (k, u) = (*k, points[*k].u_pole_m);
        // neighbours among the pooled points, far enough apart
        let far = |(i, _): &&(usize, Vec<f64>)| (points[*i].u_pole_m - u).abs() >= gap;
        let before = with_state[..j].iter().rev().find(far);
        let after = with_state[j + 1..].iter().find(far);
        let ((a, xa), (b, xb)) = match (before, after) {
            (Some((a, xa)), Some((b, xb))) => ((*a, xa), (*b, xb)),
            (Some((a, xa)), None) => ((*a, xa), (k, x)),
            (None, Some((b, xb))) => ((k, x), (*b, xb)),
            (None, None) => continue,
        };
        let dx: Vec<f64> = xb.iter().zip(xa).map(|(p, q)| p - q).collect();
        let du = points[b].u_pole_m - points[a].u_pole_m;
        points[k].mass_kg = Some(m.inner(&dx, &dx) / (du * du));
        found += 1;
    }
    Ok(found)
}

/// A table continued past one of its ends: the volume-controlled trace
/// from the state `end` by the volume change `reach` (signed), kept up to a
/// pole travel of `H/4` (`scales = (v_ref, h)`, `v_ref` the natural cavity
/// volume), as table points, and with `want_mass` the `(pole, state)` of
/// each for the path mass. Empty where the trace fails.
pub(super) fn trace_beyond(
    problem: &Problem<NeoHookean>,
    end: &State,
    reach: f64,
    sp: &SnapPathParams,
    monitor: &dyn Fn(&State) -> f64,
    scales: (f64, f64),
    want_mass: bool,
) -> (Vec<LandscapePoint>, Vec<(f64, State)>) {
    let (v_ref, h) = scales;
    let offset = problem.cavity_volume(end) - v_ref;
    let Ok(path) = trace_volume_legs(problem, end, &[reach], sp, monitor) else {
        return (Vec::new(), Vec::new());
    };
    let n = path.limit_point.map_or(path.points.len(), |i| i + 1);
    let start = path.points.first().map_or(0.0, |p| p.monitor);
    let kept: Vec<usize> = (1..n)
        .take_while(|&i| (path.points[i - 1].monitor - start).abs() < 0.25 * h)
        .collect();
    let points = kept
        .iter()
        .map(|&i| {
            let p = path.points[i];
            LandscapePoint {
                u_pole_m: p.monitor,
                energy_j: p.energy,
                dv_m3: offset + p.volume_change,
                p_pa: p.pressure,
                mass_kg: None,
            }
        })
        .collect();
    let states = if want_mass {
        kept.iter()
            .filter_map(|&i| {
                path.states
                    .get(i)
                    .map(|st| (path.points[i].monitor, st.clone()))
            })
            .collect()
    } else {
        Vec::new()
    };
    (points, states)
}
