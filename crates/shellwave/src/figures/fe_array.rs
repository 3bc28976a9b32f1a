//! `fe-array`: the array resolved by finite elements (crate `array`)
//! against the reduced chain (the default model) on the same published cases: every shell's
//! pole history side by side, with the switched counts and arrival times
//! in the caption and on the index page (issue 18).

use std::path::Path;

use anyhow::Result;
use array::{simulate, Observer, Outcome, Record};
use chain::ChainResult;
use plot::{Figure, Series};
use serde::{Deserialize, Serialize};
use shell::State;

use super::{Detail, Made};
use crate::commands::chain_fe::{build, published, FeArgs};
use crate::scenario::{Overrides, ScenarioFile};

/// One FE case as recorded: the run's outcome and every shell's pole
/// history (at most [`MAX_POINTS`] times).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FeCase {
    /// Built-in scenario.
    pub scenario: String,
    /// Mesh of each half, `N_ALONG,N_THROUGH`.
    pub mesh: String,
    /// End time asked for (s).
    pub t_end: f64,
    /// What the run gave (its `stopped` says where and why it ended early).
    pub outcome: Outcome,
    /// Times (s).
    pub t: Vec<f64>,
    /// `u[k][j]`: shell j's pole displacement at `t[k]` (m).
    pub u: Vec<Vec<f64>>,
}

/// Most recorded times kept per case.
const MAX_POINTS: usize = 3000;

/// Keeps `(t, u)` of every step.
#[derive(Default)]
struct Collect {
    t: Vec<f64>,
    u: Vec<Vec<f64>>,
}

impl Observer for Collect {
    fn record(&mut self, r: &Record, _: &State, _: usize) -> Result<(), String> {
        self.t.push(r.t);
        self.u.push(r.u.clone());
        Ok(())
    }
}

/// The cases, each with its mesh and end time at `detail`. The pulse runs
/// on the 16 x 2 mesh even in full detail: the ballooning shells stop
/// Newton within about 10 ms, and on the default mesh that point was not
/// reached in 9 minutes (docs/fe-array.md).
fn cases(detail: Detail) -> Vec<(&'static str, &'static str, &'static str)> {
    vec![
        ("n10-forward", detail.pick("32,4", "12,2"), "0.4s"),
        (
            "p10psi-forward",
            detail.pick("16,2", "12,2"),
            detail.pick("0.2s", "4ms"),
        ),
    ]
}

/// `"; the study: S of N"` for a published case.
fn study(name: &str) -> String {
    ScenarioFile::load(name)
        .ok()
        .and_then(|f| published(&f.origin))
        .map_or(String::new(), |(s, n)| format!("; the study: {s} of {n}"))
}

fn run_case(name: &str, mesh: &str, t_end: &str) -> Result<FeCase> {
    let mut file = ScenarioFile::load(name)?;
    file.apply(&Overrides {
        t_end: Some(t_end.to_string()),
        ..Overrides::default()
    })?;
    let fe = FeArgs {
        model: "fe".into(),
        mesh: Some(mesh.to_string()),
        ..FeArgs::default()
    };
    eprintln!("fe-array: {name} on the FE array ({mesh} per half, to {t_end}) ...");
    let (array, run) = build(&file, &fe, false)?;
    let mut c = Collect::default();
    let outcome = simulate(&array, &run, &mut c)?;
    let stride = c.t.len().div_ceil(MAX_POINTS).max(1);
    let keep = |k: usize| k.is_multiple_of(stride) || k + 1 == c.t.len();
    Ok(FeCase {
        scenario: name.to_string(),
        mesh: mesh.to_string(),
        t_end: run.t_end,
        outcome,
        t: (0..c.t.len())
            .filter(|&k| keep(k))
            .map(|k| c.t[k])
            .collect(),
        u: (0..c.u.len())
            .filter(|&k| keep(k))
            .map(|k| c.u[k].clone())
            .collect(),
    })
}

/// Poles offset by index, `j + u_j / (2 H_d)`, of the FE run.
fn fe_poles(c: &FeCase, title: &str) -> Figure {
    let h = c.outcome.half_travel_m;
    let t: Vec<f64> = c.t.iter().map(|t| t * 1e3).collect();
    let mut fig = Figure::new(title, "t (ms)", "j + u_j / (2 H_d)");
    for j in 0..c.outcome.n {
        let y: Vec<f64> = c.u.iter().map(|u| j as f64 + u[j] / (2.0 * h)).collect();
        fig.push(Series::line(format!("{}", j + 1), t.clone(), y).color(j));
    }
    fig
}

/// The reduced chain's model in words: landscape, coupling, mass and the
/// driven shell's drive table.
fn reduced_model(r: &chain::ChainResult) -> String {
    format!(
        "{}, {:?} coupling, {} mass{}",
        r.landscapes.join(" + "),
        r.coupling,
        r.mass_model.name(),
        r.drive_table
            .as_ref()
            .map_or(String::new(), |t| format!(", drive table {t}"))
    )
}

/// The same for the reduced chain, over the FE run's time span.
fn chain_poles(r: &ChainResult, t_max: f64, title: &str) -> Figure {
    let mut fig = Figure::new(title, "t (ms)", "j + u_j / (2 H_d)");
    if let Some(s) = &r.series {
        let k_end = s.t.iter().position(|&t| t > t_max).unwrap_or(s.t.len());
        let t: Vec<f64> = s.t[..k_end].iter().map(|t| t * 1e3).collect();
        for j in 0..r.n {
            let h = r.half_travel_m[j];
            let y: Vec<f64> = s.u[j][..k_end]
                .iter()
                .map(|u| j as f64 + u / (2.0 * h))
                .collect();
            fig.push(Series::line(format!("{}", j + 1), t.clone(), y).color(j));
        }
    }
    fig
}

fn arrivals(a: &[Option<f64>]) -> String {
    let reached: Vec<String> = a
        .iter()
        .enumerate()
        .filter_map(|(j, t)| t.map(|t| format!("{}: {:.1}", j + 1, t * 1e3)))
        .collect();
    if reached.is_empty() {
        "none".into()
    } else {
        format!("{} ms", reached.join(", "))
    }
}

/// Draws the figure.
pub fn fe_array(out: &Path, detail: Detail) -> Result<Made> {
    let mut made = Made::default();
    let rec = out.join("records");
    let list = cases(detail);
    let names: Vec<&str> = list.iter().map(|c| c.0).collect();
    let reduced = super::run_scenarios(&names, out)?;
    let mut lines = Vec::new();
    for ((name, mesh, t_end), r) in list.iter().zip(&reduced) {
        let file = rec.join(format!(
            "fe-array-{name}-{}-{t_end}.json",
            mesh.replace(',', "x")
        ));
        let c: FeCase = super::recorded(&file, || run_case(name, mesh, t_end))?;
        let o = &c.outcome;
        let ended = match &o.stopped {
            Some(_) => format!(", stopped at {:.2} ms (Newton)", o.t_reached * 1e3),
            None => String::new(),
        };
        let figs = [
            fe_poles(
                &c,
                &format!(
                    "FE array, {} per half: {} of {} switched{ended}",
                    mesh.replace(',', "x"),
                    o.switched,
                    o.n
                ),
            ),
            chain_poles(
                r,
                o.t_reached,
                &format!("reduced chain: {} of {} switched", r.switched, r.n),
            ),
        ];
        made.draw_grid(
            &figs,
            2,
            Some(&format!(
                "{name}: FE array against the reduced chain{}",
                study(name)
            )),
            &out.join(format!("fe-array-{name}")),
        )?;
        made.number(&format!("{name}_fe_switched"), o.switched);
        made.number(&format!("{name}_chain_switched"), r.switched);
        made.number(&format!("{name}_fe_t_reached_s"), o.t_reached);
        lines.push(format!(
            "{name}: FE ({mesh} per half, {} unknowns, {} steps{ended}) switched {} of {}, \
             arrivals {}; the reduced chain ({}) switched {} of {}, arrivals {}{}",
            o.dofs,
            o.time_steps,
            o.switched,
            o.n,
            arrivals(&o.arrival_times_s),
            reduced_model(r),
            r.switched,
            r.n,
            arrivals(&r.arrival_times_s),
            study(name)
        ));
    }
    lines.push(
        "Switched: the FE array counts a shell whose pole ends past its midpoint H_d; the \
         reduced chain one whose pole ends past its landscape's barrier (at a third of the \
         travel on the FE tables), so a shell the tube air holds between the two counts in the \
         chain only"
            .into(),
    );
    made.captions.push(lines.join(". "));
    Ok(made)
}
