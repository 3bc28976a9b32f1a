//! The headline results against the study (issue 23): for each, the
//! study's value, ours (a key number of a figure's record), and a verdict
//! that says "agrees", "disagrees" (by how much, with the docs section
//! that explains it) or "not comparable" (ours missing). "Drawn" is a
//! figure's status; "agrees" is a result's.

use crate::commands::reproduce::Entry;
use serde::{Deserialize, Serialize};

/// How ours compares with the study's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// Within the stated tolerance.
    Agrees,
    /// Outside it.
    Disagrees,
    /// Our number is missing (the figure was not drawn or not recorded).
    NotComparable,
}

/// One headline result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Verdict {
    /// What is compared.
    pub result: String,
    /// The figure whose record holds our number.
    pub figure: String,
    /// The study's value, as the study states it.
    pub study: String,
    /// Ours, in the same terms.
    pub ours: Option<String>,
    /// Agrees, disagrees or not comparable.
    pub outcome: Outcome,
    /// The tolerance, or by how much it disagrees.
    pub detail: String,
    /// The docs section that explains a disagreement.
    pub docs: Option<String>,
}

/// How a result is judged.
enum Test {
    /// A count of shells of a published case (its built-in scenario; the
    /// study's count from [`crate::commands::chain_fe::published_case`]):
    /// equal.
    Count { case: &'static str },
    /// A value: within a relative tolerance.
    Relative {
        study: f64,
        tol: f64,
        unit: &'static str,
    },
    /// A number that must be zero: at most this.
    AtMost { bound: f64 },
}

/// One claim: the result, the figure and key (or two keys, the second the
/// scale of `AtMost`), the test and the docs section.
struct Claim {
    result: &'static str,
    figure: &'static str,
    key: &'static str,
    scale: Option<&'static str>,
    test: Test,
    docs: &'static str,
}

const ARRAYS: &str = "docs/status.md#the-arrays-on-the-fe-landscape";
const REDUCED: &str = "docs/model.md#the-reduced-model-against-the-fe-array-issue-20";
const CONTINUUM: &str = "docs/model.md#the-studys-continuum-numbers-issue-20";
const DOUBLE: &str = "docs/status.md#double-shells";

/// The study's mass per shell (kg), for its `k = m c0^2`.
const STUDY_MASS: f64 = 0.03;

fn claims() -> Vec<Claim> {
    let c0 = 364.44_f64;
    let cs = 90.87_f64;
    vec![
        Claim {
            result: "double shells: bistable for every H, T studied (monostable points of the map)",
            figure: "fig6-double",
            key: "monostable",
            scale: None,
            test: Test::AtMost { bound: 0.0 },
            docs: DOUBLE,
        },
        Claim {
            result: "double shell: equal minima, U_r = 0 (|U_r| / U_b)",
            figure: "fig5",
            key: "U_r_J",
            scale: Some("U_b_J"),
            test: Test::AtMost { bound: 1e-6 },
            docs: DOUBLE,
        },
        Claim {
            result: "N = 10 forward, tanh drive: shells reached in order",
            figure: "fig8",
            key: "n10-forward_reached_in_order",
            scale: None,
            test: Test::Count {
                case: "n10-forward",
            },
            docs: ARRAYS,
        },
        Claim {
            result: "N = 10 backward, tanh drive: shells reached in order",
            figure: "fig8",
            key: "n10-backward_reached_in_order",
            scale: None,
            test: Test::Count {
                case: "n10-backward",
            },
            docs: ARRAYS,
        },
        Claim {
            result: "N = 12 forward, tanh drive: shells reached in order",
            figure: "fig8",
            key: "n12-forward_reached_in_order",
            scale: None,
            test: Test::Count {
                case: "n12-forward",
            },
            docs: ARRAYS,
        },
        Claim {
            result: "N = 10, 10 psi pulse: shells reached in order",
            figure: "fig8",
            key: "p10psi-forward_reached_in_order",
            scale: None,
            test: Test::Count {
                case: "p10psi-forward",
            },
            docs: REDUCED,
        },
        Claim {
            result: "N = 10 forward, tanh drive, the FE array: shells switched",
            figure: "fe-array",
            key: "n10-forward_fe_switched",
            scale: None,
            test: Test::Count {
                case: "n10-forward",
            },
            docs: REDUCED,
        },
        Claim {
            result: "continuum coupling k = m c0^2 (c0 = 364.44 shells/s, m = 30 g)",
            figure: "fig10",
            key: "k_N_per_m",
            scale: None,
            test: Test::Relative {
                study: STUDY_MASS * c0 * c0,
                tol: 0.05,
                unit: "N/m",
            },
            docs: CONTINUUM,
        },
        Claim {
            result: "continuum on-site stiffness k_s = m c_s^2 (c_s = 90.87 shells/s)",
            figure: "fig10",
            key: "ks_N_per_m",
            scale: None,
            test: Test::Relative {
                study: STUDY_MASS * cs * cs,
                tol: 0.05,
                unit: "N/m",
            },
            docs: CONTINUUM,
        },
    ]
}

/// The verdicts on the figures' records.
pub fn verdicts(figures: &[Entry]) -> Vec<Verdict> {
    claims()
        .into_iter()
        .map(|c| {
            let numbers = figures
                .iter()
                .find(|e| e.name == c.figure)
                .map(|e| &e.numbers);
            let get = |k: &str| numbers.and_then(|n| n.get(k)).and_then(|v| v.as_f64());
            let ours = get(c.key);
            let (study, ours_text, outcome, detail) = match c.test {
                Test::Count { case } => {
                    let (study, of) =
                        crate::commands::chain_fe::published_case(case).unwrap_or((0, 0));
                    let o = ours.map(|x| x.round() as usize);
                    let outcome = match o {
                        None => Outcome::NotComparable,
                        Some(x) if x == study => Outcome::Agrees,
                        Some(_) => Outcome::Disagrees,
                    };
                    (
                        format!("{study} of {of}"),
                        o.map(|x| format!("{x} of {of}")),
                        outcome,
                        match o {
                            Some(x) if x != study => format!("{x} against {study}"),
                            _ => "exact count".into(),
                        },
                    )
                }
                Test::Relative { study, tol, unit } => {
                    let outcome = match ours {
                        None => Outcome::NotComparable,
                        Some(x) if (x / study - 1.0).abs() <= tol => Outcome::Agrees,
                        Some(_) => Outcome::Disagrees,
                    };
                    (
                        format!("{study:.1} {unit}"),
                        ours.map(|x| format!("{x:.1} {unit}")),
                        outcome,
                        match ours {
                            Some(x) => format!(
                                "{:+.1} % (tolerance {:.0} %)",
                                (x / study - 1.0) * 100.0,
                                tol * 100.0
                            ),
                            None => format!("tolerance {:.0} %", tol * 100.0),
                        },
                    )
                }
                Test::AtMost { bound } => {
                    let value = match (ours, c.scale) {
                        (Some(x), Some(s)) => get(s).map(|s| (x / s).abs()),
                        (Some(x), None) => Some(x.abs()),
                        (None, _) => None,
                    };
                    let outcome = match value {
                        None => Outcome::NotComparable,
                        Some(v) if v <= bound => Outcome::Agrees,
                        Some(_) => Outcome::Disagrees,
                    };
                    (
                        "0".to_string(),
                        value.map(|v| {
                            if c.scale.is_none() && v.fract() == 0.0 {
                                format!("{v:.0}")
                            } else {
                                format!("{v:.3e}")
                            }
                        }),
                        outcome,
                        if c.scale.is_none() && bound == 0.0 {
                            "none".to_string()
                        } else {
                            format!("at most {bound:e}")
                        },
                    )
                }
            };
            Verdict {
                result: c.result.to_string(),
                figure: c.figure.to_string(),
                study,
                ours: ours_text,
                outcome,
                detail,
                docs: (outcome != Outcome::Agrees).then(|| c.docs.to_string()),
            }
        })
        .collect()
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::commands::reproduce::Status;

    fn entry(name: &str, numbers: serde_json::Value) -> Entry {
        Entry {
            name: name.into(),
            description: String::new(),
            status: Status::Ok,
            error: None,
            wall_s: 0.0,
            files: Vec::new(),
            captions: Vec::new(),
            numbers: numbers.as_object().unwrap().clone(),
        }
    }

    #[test]
    fn every_counted_case_is_a_published_one() {
        for c in claims() {
            if let Test::Count { case } = c.test {
                assert!(
                    crate::commands::chain_fe::published_case(case).is_some(),
                    "{case}"
                );
            }
        }
    }

    #[test]
    fn verdicts_say_agrees_disagrees_or_not_comparable() {
        let figs = vec![
            entry(
                "fig8",
                serde_json::json!({"n10-forward_reached_in_order": 1, "n12-forward_reached_in_order": 6}),
            ),
            entry("fig5", serde_json::json!({"U_r_J": 1e-17, "U_b_J": 0.02})),
            entry(
                "fig10",
                serde_json::json!({"k_N_per_m": 3900.0, "ks_N_per_m": 320.0}),
            ),
        ];
        let v = verdicts(&figs);
        let by = |r: &str| v.iter().find(|x| x.result.starts_with(r)).unwrap();
        let n10 = by("N = 10 forward, tanh");
        assert_eq!(n10.outcome, Outcome::Disagrees);
        assert_eq!(n10.ours.as_deref(), Some("1 of 10"));
        assert_eq!(n10.docs.as_deref(), Some(ARRAYS));
        assert_eq!(by("N = 12").outcome, Outcome::Agrees);
        assert!(by("N = 12").docs.is_none());
        assert_eq!(by("double shell: equal").outcome, Outcome::Agrees);
        assert_eq!(by("continuum coupling").outcome, Outcome::Agrees);
        assert_eq!(by("continuum on-site").outcome, Outcome::Disagrees);
        assert!(
            by("continuum on-site").detail.contains("+29.2 %"),
            "{}",
            by("continuum on-site").detail
        );
        // a figure not drawn: not comparable, never "agrees"
        assert_eq!(by("N = 10 backward").outcome, Outcome::NotComparable);
        assert_eq!(
            by("double shells: bistable").outcome,
            Outcome::NotComparable
        );
    }
}
