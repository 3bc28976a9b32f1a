//! Property-based fuzz tests of every parser a user reaches (issue 22,
//! "inputs that cannot slip through"): quantities with units, landscape
//! spec strings, landscape CSV tables, scenario TOML files, the map grid
//! and mesh specs, meridian CSVs, and the command line end to end.
//!
//! Properties: nothing panics; what is accepted is sane (finite, in range);
//! and an error names the field, flag or line that was broken, where the
//! test knows which one it broke (an oracle for CSV tables, one deliberate
//! mutation of a valid scenario file, landscape spec, map or chain command
//! line).
//!
//! Case counts: `FUZZ_CASES` (default 1000) cases per in-process property.
//! The properties that run the `shellwave` binary (names starting with
//! `cli_`) run `FUZZ_CASES / 10` cases, at least 50: each case is a
//! process. Every process is kept short: invalid input (refused before any
//! computation), or a tiny array run (`--n` of 2 to 4, `--t-end` of at
//! most 2 ms); `--model fe` and `shell` are only given flag sets that are
//! refused before any finite-element work. A process that outlives
//! [`PROCESS_TIMEOUT`] is killed and fails the property. The long run:
//! `FUZZ_CASES=100000 cargo test --release -p shellwave --test fuzz`
//! (add `-- --skip cli_` for the in-process parsers only). Failing cases are
//! not persisted to files: a failure prints its minimal input, and a real
//! bug found this way stays below as a named regression test.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use landscape::{Interpolation, Landscape, Polarity, TableData};
use proptest::prelude::*;
use proptest::sample::{select, Index};
use proptest::test_runner::Config;
use shellwave::commands::map::{parse_mesh, parse_range, plan, MapArgs};
use shellwave::commands::shell::{read_meridian, Support};
use shellwave::scenario::ScenarioFile;
use units::{Dimension, UnitError};

// ---------------------------------------------------------------------------
// settings and helpers

/// Cases per in-process property (`FUZZ_CASES`, default 1000).
fn cases() -> u32 {
    std::env::var("FUZZ_CASES")
        .ok()
        .and_then(|s| s.trim().parse().ok())
        .filter(|&n: &u32| n > 0)
        .unwrap_or(1000)
}

/// Cases per property that runs the binary: a tenth, at least 50.
fn cli_cases() -> u32 {
    (cases() / 10).max(50)
}

fn config(cases: u32) -> Config {
    Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    }
}

/// Longest a single `shellwave` process may run.
const PROCESS_TIMEOUT: Duration = Duration::from_secs(60);

/// A fresh, empty folder of this test process.
fn dir(name: &str) -> PathBuf {
    let d = common::tmp("fuzz", name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A new file name in `dir` (unique within this process).
fn fresh(dir: &Path, ext: &str) -> PathBuf {
    static NEXT: AtomicUsize = AtomicUsize::new(0);
    dir.join(format!("f{}.{ext}", NEXT.fetch_add(1, Ordering::Relaxed)))
}

/// Whether `msg` contains one of `needles`.
fn names_one(msg: &str, needles: &[String]) -> bool {
    needles.iter().any(|n| msg.contains(n.as_str()))
}

/// What a `shellwave` process did.
struct Run {
    code: Option<i32>,
    stdout: String,
    stderr: String,
    wall: Duration,
}

/// Runs the binary with a time limit (killed past it).
fn run_cli(args: &[String]) -> Run {
    let start = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_shellwave"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    let mut out = child.stdout.take().unwrap();
    let mut err = child.stderr.take().unwrap();
    let t_out = std::thread::spawn(move || {
        let mut s = Vec::new();
        let _ = out.read_to_end(&mut s);
        s
    });
    let t_err = std::thread::spawn(move || {
        let mut s = Vec::new();
        let _ = err.read_to_end(&mut s);
        s
    });
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break Some(s);
        }
        if start.elapsed() > PROCESS_TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(2));
    };
    let stdout = String::from_utf8_lossy(&t_out.join().unwrap()).into_owned();
    let stderr = String::from_utf8_lossy(&t_err.join().unwrap()).into_owned();
    Run {
        code: status.and_then(|s| s.code()),
        stdout,
        stderr,
        wall: start.elapsed(),
    }
}

/// Exit 0, 1 or 2 (never a panic, 101, nor a signal), within the limit.
fn check_exit(args: &[String], r: &Run) -> Result<(), TestCaseError> {
    prop_assert!(
        r.wall <= PROCESS_TIMEOUT,
        "shellwave {args:?} ran for more than {PROCESS_TIMEOUT:?}"
    );
    prop_assert!(
        matches!(r.code, Some(0..=2)),
        "shellwave {args:?} ended with {:?}\nstderr: {}",
        r.code,
        r.stderr
    );
    prop_assert!(
        !r.stderr.contains("panicked"),
        "shellwave {args:?} panicked: {}",
        r.stderr
    );
    Ok(())
}

/// Refused (exit 1 or 2) with a message naming one of `needles`.
fn check_refused(args: &[String], r: &Run, needles: &[String]) -> Result<(), TestCaseError> {
    check_exit(args, r)?;
    prop_assert!(
        matches!(r.code, Some(1 | 2)),
        "shellwave {args:?} should have been refused (exit {:?})\nstdout: {}\nstderr: {}",
        r.code,
        r.stdout,
        r.stderr
    );
    prop_assert!(
        names_one(&r.stderr, needles),
        "shellwave {args:?}: the error does not name any of {needles:?}:\n{}",
        r.stderr
    );
    Ok(())
}

fn strings(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

// ---------------------------------------------------------------------------
// quantities with units (crates/units)

const DIMS: [Dimension; 13] = [
    Dimension::Dimensionless,
    Dimension::Length,
    Dimension::Area,
    Dimension::Volume,
    Dimension::Mass,
    Dimension::Time,
    Dimension::Frequency,
    Dimension::Pressure,
    Dimension::Stiffness,
    Dimension::Damping,
    Dimension::Energy,
    Dimension::Force,
    Dimension::Velocity,
];

/// (symbol, dimension, factor to SI): the documented units.
const SYMBOLS: &[(&str, Dimension, f64)] = &[
    ("m", Dimension::Length, 1.0),
    ("cm", Dimension::Length, 1e-2),
    ("mm", Dimension::Length, 1e-3),
    ("um", Dimension::Length, 1e-6),
    ("µm", Dimension::Length, 1e-6),
    ("in", Dimension::Length, 0.0254),
    ("m2", Dimension::Area, 1.0),
    ("cm2", Dimension::Area, 1e-4),
    ("mm2", Dimension::Area, 1e-6),
    ("m3", Dimension::Volume, 1.0),
    ("cm3", Dimension::Volume, 1e-6),
    ("l", Dimension::Volume, 1e-3),
    ("ml", Dimension::Volume, 1e-6),
    ("mL", Dimension::Volume, 1e-6),
    ("cc", Dimension::Volume, 1e-6),
    ("kg", Dimension::Mass, 1.0),
    ("g", Dimension::Mass, 1e-3),
    ("mg", Dimension::Mass, 1e-6),
    ("s", Dimension::Time, 1.0),
    ("ms", Dimension::Time, 1e-3),
    ("us", Dimension::Time, 1e-6),
    ("min", Dimension::Time, 60.0),
    ("1/s", Dimension::Frequency, 1.0),
    ("Hz", Dimension::Frequency, 1.0),
    ("kHz", Dimension::Frequency, 1e3),
    ("Pa", Dimension::Pressure, 1.0),
    ("kPa", Dimension::Pressure, 1e3),
    ("MPa", Dimension::Pressure, 1e6),
    ("GPa", Dimension::Pressure, 1e9),
    ("bar", Dimension::Pressure, 1e5),
    ("psi", Dimension::Pressure, 6_894.757_293_168_361),
    ("atm", Dimension::Pressure, 101_325.0),
    ("N/m", Dimension::Stiffness, 1.0),
    ("N/mm", Dimension::Stiffness, 1e3),
    ("kg/s", Dimension::Damping, 1.0),
    ("g/s", Dimension::Damping, 1e-3),
    ("J", Dimension::Energy, 1.0),
    ("mJ", Dimension::Energy, 1e-3),
    ("N", Dimension::Force, 1.0),
    ("kN", Dimension::Force, 1e3),
    ("m/s", Dimension::Velocity, 1.0),
    ("mm/s", Dimension::Velocity, 1e-3),
];

fn dim() -> impl Strategy<Value = Dimension> {
    select(DIMS.to_vec())
}

fn number_text() -> BoxedStrategy<String> {
    prop_oneof![
        any::<f64>().prop_map(|x| x.to_string()),
        any::<f64>().prop_map(|x| format!("{x:e}")),
        (-1e6f64..1e6).prop_map(|x| x.to_string()),
        "[+-]?[0-9]{0,3}(\\.[0-9]{0,3})?([eE][+-]?[0-9]{1,3})?",
        select(vec![
            "nan",
            "NaN",
            "inf",
            "-inf",
            "+inf",
            "infinity",
            "-Infinity",
            "1e999",
            "-1e999",
            "1e-999",
            "1e308",
            "-1.7e308",
            ".",
            "-",
            "+",
            "e5",
            "1e",
            "1e+",
            "0x10",
            "1_000",
            "١٢",
            "1.2.3",
            "--1",
            "+-1",
            "",
        ])
        .prop_map(String::from),
    ]
    .boxed()
}

fn unit_text() -> BoxedStrategy<String> {
    prop_oneof![
        select(SYMBOLS.iter().map(|s| s.0).collect::<Vec<_>>()).prop_map(String::from),
        "[a-zA-Zµ/^*·0-9 ]{0,6}",
        ".{0,4}",
        Just(String::new()),
    ]
    .boxed()
}

fn quantity_text() -> BoxedStrategy<String> {
    (
        select(vec!["", " ", "\t"]),
        number_text(),
        select(vec!["", " ", "  "]),
        unit_text(),
        select(vec!["", " ", "\n"]),
    )
        .prop_map(|(a, n, s, u, b)| format!("{a}{n}{s}{u}{b}"))
        .boxed()
}

proptest! {
    #![proptest_config(config(cases()))]

    /// Any text: a finite value, or an error that quotes the text.
    #[test]
    fn units_any_text_is_a_finite_value_or_a_quoted_error(
        text in prop_oneof![quantity_text(), ".{0,24}", any::<String>()],
        d in dim(),
    ) {
        match units::parse(&text, d) {
            Ok(v) => prop_assert!(v.is_finite(), "{text:?} as {d:?} = {v}"),
            Err(e) => {
                let msg = e.to_string();
                prop_assert!(msg.contains(&text), "{msg:?} does not quote {text:?}");
            }
        }
    }

    /// A number with a known unit: its SI value, or a wrong-dimension
    /// error naming the unit.
    #[test]
    fn units_known_symbols_scale_or_name_the_unit(
        x in prop_oneof![
            -1e6f64..1e6,
            any::<f64>().prop_filter("finite", |x| x.is_finite()),
            select(vec![1e300, -1e300, 1.7e308, -1.7e308, 5e-324, 1e-310]),
        ],
        sym in select(SYMBOLS.to_vec()),
        space in any::<bool>(),
        same in any::<bool>(),
        d in dim(),
    ) {
        // the unit's own dimension half of the time
        let d = if same { sym.1 } else { d };
        // a unit that starts with a digit needs the space ("3 1/s")
        let sep = if space || sym.0.starts_with(|c: char| c.is_ascii_digit()) { " " } else { "" };
        let text = format!("{x}{sep}{}", sym.0);
        match units::parse(&text, d) {
            Ok(v) => {
                prop_assert_eq!(sym.1, d, "{} accepted as {:?}", text, d);
                prop_assert!(v.is_finite(), "{text} = {v}");
                prop_assert_eq!(v, x * sym.2);
            }
            Err(UnitError::WrongDimension { unit, .. }) => {
                prop_assert_ne!(sym.1, d);
                prop_assert_eq!(unit, sym.0);
            }
            Err(UnitError::NonFinite { .. }) => {
                prop_assert!(!(x * sym.2).is_finite(), "{text}: {}", x * sym.2);
            }
            Err(e) => prop_assert!(false, "{text} as {d:?}: {e}"),
        }
    }
}

#[test]
fn regression_units_overflowing_in_si_are_refused() {
    // 1e300 GPa is 1e309 Pa: the number is finite, its SI value is not
    for (text, d) in [
        ("1e300 GPa", Dimension::Pressure),
        ("1.7e308 min", Dimension::Time),
        ("-1e308 kN", Dimension::Force),
    ] {
        let e = units::parse(text, d).unwrap_err();
        assert!(matches!(e, UnitError::NonFinite { .. }), "{text}: {e}");
        assert!(e.to_string().contains(text), "{e}");
    }
}

// ---------------------------------------------------------------------------
// landscape spec strings (Landscape::from_spec, `--landscape`)

const SPEC_KEYS: &[&str] = &["ks", "h", "a", "m", "release", "polarity"];

fn valid_spec_value(key: &str) -> &'static [&'static str] {
    match key {
        "ks" => &["250N/m", "250", "0.25 N/mm", "1e3", "40 N/m"],
        "h" => &["15mm", "0.015", "1.5cm", "0.5in", "12 mm"],
        "a" => &["1.1e-3m2", "1.1e-3", "11 cm2", "1000mm2"],
        "m" => &["30g", "0.03", "0.1kg"],
        "release" => &["2mJ", "0", "0.005", "5 mJ"],
        _ => &["forward", "backward", "+", "-", "left", "right", "Forward"],
    }
}

fn wrong_dim(key: &str) -> &'static str {
    match key {
        "h" | "m" => "3 s",
        _ => "3 mm",
    }
}

/// A valid `quartic:` or `biased:` spec: (kind as written, key, value).
fn valid_spec() -> impl Strategy<Value = (String, Vec<(String, String)>)> {
    (
        any::<bool>(),
        select(vec!["", " ", "  "]),
        any::<[Index; 6]>(),
        any::<[bool; 3]>(),
        any::<u64>().prop_map(Order),
    )
        .prop_map(|(biased, pad, pick, opt, order)| {
            let kind = if biased { "biased" } else { "quartic" };
            let mut keys: Vec<&str> = vec!["ks", "h", "a"];
            if opt[0] {
                keys.push("m");
            }
            if biased {
                keys.push("release");
                if opt[1] {
                    keys.push("polarity");
                }
            }
            let mut kv: Vec<(String, String)> = keys
                .iter()
                .enumerate()
                .map(|(i, k)| {
                    let pool = valid_spec_value(k);
                    let key = if opt[2] && i == 0 {
                        k.to_ascii_uppercase()
                    } else {
                        k.to_string()
                    };
                    (key, pick[i].get(pool).to_string())
                })
                .collect();
            order.apply(&mut kv);
            (format!("{pad}{kind}{pad}"), kv)
        })
}

/// A deterministic permutation from a seed.
#[derive(Debug, Clone)]
struct Order(u64);

impl Order {
    fn apply<T>(&self, v: &mut [T]) {
        let mut s = self.0 | 1;
        for i in (1..v.len()).rev() {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            v.swap(i, (s % (i as u64 + 1)) as usize);
        }
    }
}

fn render_spec(kind: &str, kv: &[(String, String)]) -> String {
    let body: Vec<String> = kv.iter().map(|(k, v)| format!("{k}={v}")).collect();
    format!("{kind}:{}", body.join(","))
}

/// One deliberate mistake in a valid spec: (spec, what the error names).
fn broken_spec() -> impl Strategy<Value = (String, Vec<String>)> {
    (
        valid_spec(),
        0usize..9,
        any::<Index>(),
        select(vec![
            "3furlongs",
            "abc",
            "nan",
            "inf",
            "",
            "1e999",
            "WRONG_DIM",
            "1 2",
        ]),
        select(vec!["-1", "0", "-0", "-3e-3"]),
        "[a-z]{2,6}".prop_filter("not a key or kind", |k| {
            !SPEC_KEYS.contains(&k.as_str()) && !["file", "biased"].contains(&k.as_str())
        }),
    )
        .prop_map(|((kind, mut kv), what, at, bad, neg, word)| {
            let biased = kind.contains("biased");
            let lower = |k: &str| k.to_ascii_lowercase();
            let quantity_keys: Vec<usize> = (0..kv.len())
                .filter(|&i| lower(&kv[i].0) != "polarity")
                .collect();
            match what {
                0 => {
                    // a required key missing
                    let required: Vec<usize> = (0..kv.len())
                        .filter(|&i| {
                            ["ks", "h", "a", "release"].contains(&lower(&kv[i].0).as_str())
                        })
                        .collect();
                    let i = *at.get(&required);
                    let k = lower(&kv.remove(i).0);
                    (render_spec(&kind, &kv), vec![format!("missing key '{k}'")])
                }
                1 => {
                    // a quantity that does not read
                    let i = *at.get(&quantity_keys);
                    let k = lower(&kv[i].0);
                    kv[i].1 = if bad == "WRONG_DIM" {
                        wrong_dim(&k).to_string()
                    } else {
                        bad.to_string()
                    };
                    (render_spec(&kind, &kv), vec![format!("key '{k}'")])
                }
                2 => {
                    // a parameter out of range (release may be 0)
                    let i = *at.get(&quantity_keys);
                    let k = lower(&kv[i].0);
                    kv[i].1 = if k == "release" { "-1mJ" } else { neg }.to_string();
                    (render_spec(&kind, &kv), vec![format!("'{k}'")])
                }
                3 => {
                    // an unknown key
                    let i = at.index(kv.len() + 1);
                    kv.insert(i, (word.clone(), "1".into()));
                    (
                        render_spec(&kind, &kv),
                        vec![format!("unknown key '{word}'")],
                    )
                }
                4 if biased => {
                    kv.retain(|(k, _)| lower(k) != "polarity");
                    kv.push(("polarity".into(), word.clone()));
                    (render_spec(&kind, &kv), vec![format!("polarity '{word}'")])
                }
                4 | 5 => {
                    // an unknown kind, or none
                    let spec = render_spec(&word, &kv);
                    if what == 4 {
                        (spec, vec!["unknown landscape kind".into()])
                    } else {
                        (word.clone(), vec!["expected 'builtin:NAME'".into()])
                    }
                }
                6 => (
                    format!("builtin:{word}"),
                    vec![format!("unknown built-in landscape '{word}'")],
                ),
                7 => {
                    let p = format!("/nonexistent/{word}.csv");
                    (format!("file:{p}"), vec![p])
                }
                _ => {
                    // an item that is not key=value
                    let i = at.index(kv.len() + 1);
                    kv.insert(i, (word.clone(), String::new()));
                    let body: Vec<String> = kv
                        .iter()
                        .map(|(k, v)| {
                            if v.is_empty() && *k == word {
                                k.clone()
                            } else {
                                format!("{k}={v}")
                            }
                        })
                        .collect();
                    (
                        format!("{kind}:{}", body.join(",")),
                        vec![format!("'{word}' is not key=value")],
                    )
                }
            }
        })
}

/// Any spec-like text: kinds, keys and values drawn from the grammar and
/// from noise.
fn random_spec() -> impl Strategy<Value = String> {
    let value = prop_oneof![
        quantity_text(),
        select(vec!["1e300", "1e-300", "1e308", "5e-324", "-1", "0"]).prop_map(String::from),
        "[a-z]{0,5}",
    ];
    let item = prop_oneof![
        (select(SPEC_KEYS.to_vec()), value.clone()).prop_map(|(k, v)| format!("{k}={v}")),
        ("[a-zA-Z ]{0,4}", value).prop_map(|(k, v)| format!("{k}={v}")),
        ".{0,6}",
    ];
    let kind = select(vec![
        "quartic", "biased", "builtin", "file", " quartic", "QUARTIC", "", "cubic",
    ]);
    prop_oneof![
        (
            kind,
            select(vec![":", "", "::"]),
            prop::collection::vec(item, 0..8)
        )
            .prop_map(|(k, c, items)| format!("{k}{c}{}", items.join(","))),
        select(vec![
            "builtin:default",
            "builtin:paper-standin",
            "builtin:tunable",
            "builtin:tunable-standin",
            "builtin:",
            "builtin: default ",
            "file:",
            "file:/",
            "file:.",
        ])
        .prop_map(String::from),
        ".{0,40}",
    ]
}

/// Evaluates everything a run asks of a landscape; it must not panic.
fn exercise(l: &Landscape) -> Result<(), TestCaseError> {
    let (a, b) = l.stable_states();
    prop_assert!(
        a.is_finite() && b.is_finite() && a < b,
        "stable states {a}, {b}"
    );
    // what the array starts from and crosses is finite
    for u in [a, b, l.barrier_position()] {
        let fv = l.force_volume(u);
        prop_assert!(
            [l.energy(u), fv.force, fv.dv, fv.dv_slope]
                .iter()
                .all(|x| x.is_finite()),
            "not finite at u = {u}: U = {}, {fv:?}",
            l.energy(u)
        );
    }
    let mut at = vec![a, b, l.barrier_position(), l.midpoint()];
    if let Some((lo, hi)) = l.table_range() {
        let span = hi - lo;
        at.extend([lo, hi, lo - span, hi + span, lo - 1e-9, hi + 1e-9]);
    } else {
        at.extend([a - (b - a), b + (b - a)]);
    }
    for u in at {
        let _ = l.force_volume(u);
        let _ = (l.energy(u), l.stiffness(u), l.path_mass(u));
    }
    let _ = (
        l.barrier_energy(),
        l.energy_difference(),
        l.needs_orientation(),
    );
    let _ = l.sample(a, b, 17);
    let _ = l.mirrored();
    let _ = l.with_polarity(Polarity::Forward);
    let _ = l.with_polarity(Polarity::Backward);
    Ok(())
}

proptest! {
    #![proptest_config(config(cases()))]

    /// Valid specs (any key order, padding, case of a key) build.
    #[test]
    fn spec_valid_builds((kind, kv) in valid_spec()) {
        let spec = render_spec(&kind, &kv);
        let l = Landscape::from_spec(&spec, None, Interpolation::Spline);
        prop_assert!(l.is_ok(), "{spec}: {}", l.unwrap_err());
        exercise(&l.unwrap())?;
    }

    /// One mistake: refused, naming the key (or kind, name, path).
    #[test]
    fn spec_broken_names_the_key((spec, needles) in broken_spec()) {
        match Landscape::from_spec(&spec, None, Interpolation::Spline) {
            Ok(_) => prop_assert!(false, "{spec:?} was accepted"),
            Err(e) => {
                let msg = e.to_string();
                prop_assert!(names_one(&msg, &needles), "{spec:?}: {msg:?} does not name {needles:?}");
            }
        }
    }

    /// Anything: no panic; what builds is usable.
    #[test]
    fn spec_random_never_panics(spec in random_spec(), linear in any::<bool>()) {
        let interp = if linear { Interpolation::LinearForce } else { Interpolation::Spline };
        if let Ok(l) = Landscape::from_spec(&spec, Some(Path::new("/nonexistent")), interp) {
            exercise(&l)?;
        }
    }
}

#[test]
fn regression_spec_kind_with_spaces_is_the_kind() {
    // " quartic:" was matched as quartic but its keys checked as biased
    // ("missing key 'release'")
    let l = Landscape::from_spec(
        " quartic :ks=250,h=15mm,a=1.1e-3",
        None,
        Interpolation::Spline,
    )
    .unwrap();
    assert_eq!(l.stable_states(), (0.0, 0.03));
    let e = Landscape::from_spec(
        " quartic:ks=250,h=15mm,a=1.1e-3,release=1mJ",
        None,
        Interpolation::Spline,
    )
    .unwrap_err();
    assert!(e.to_string().contains("unknown key 'release'"), "{e}");
}

// ---------------------------------------------------------------------------
// landscape CSV tables (`file:PATH.csv`, TableData::from_path)

const COLUMNS: [&str; 5] = ["u_pole_m", "U_J", "dV_m3", "p_Pa", "M_kg"];

/// What the reader must say about a table.
#[derive(Debug)]
enum Expect {
    /// an error at this 1-based line, naming this
    Line(usize, String),
    /// too few rows
    TooFew,
    /// rows read; the `# mass_kg:` value, if any
    Rows(Option<String>),
}

/// The schema of `landscape::table`, applied line by line (no quotes in
/// the generated tables).
fn oracle(text: &str) -> Expect {
    match oracle_rows(text) {
        Ok(mass_kg) => Expect::Rows(mass_kg),
        Err(e) => e,
    }
}

fn oracle_rows(text: &str) -> Result<Option<String>, Expect> {
    let mut mass_kg = None;
    let mut records: Vec<(usize, Vec<String>)> = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        if let Some(c) = t.strip_prefix('#') {
            if let Some((k, v)) = c.split_once(':') {
                if k.trim() == "mass_kg" {
                    mass_kg = Some(v.trim().to_string());
                }
            }
            continue;
        }
        if t.is_empty() {
            continue;
        }
        records.push((
            i + 1,
            line.split(',').map(|c| c.trim().to_string()).collect(),
        ));
    }
    let (header_line, header) = match records.first() {
        Some((l, h)) => (*l, h.clone()),
        None => (1, Vec::new()),
    };
    let col = |name: &str| header.iter().position(|h| h == name);
    for name in &COLUMNS[..3] {
        if col(name).is_none() {
            return Err(Expect::Line(
                header_line,
                format!("missing column '{name}'"),
            ));
        }
    }
    let mut prev: Option<f64> = None;
    let mut rows = 0;
    for (line, cells) in records.iter().skip(1) {
        if cells.len() != header.len() {
            return Err(Expect::Line(*line, "malformed row".into()));
        }
        let value = |name: &str| -> Result<Option<f64>, Expect> {
            let Some(c) = col(name) else { return Ok(None) };
            match cells[c].parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(Some(v)),
                _ => Err(Expect::Line(*line, format!("column '{name}'"))),
            }
        };
        let u = value("u_pole_m")?.unwrap_or(0.0);
        if prev.is_some_and(|p| u <= p) {
            return Err(Expect::Line(*line, "strictly increasing".into()));
        }
        value("U_J")?;
        value("dV_m3")?;
        value("p_Pa")?;
        if value("M_kg")?.is_some_and(|m| m <= 0.0) {
            return Err(Expect::Line(*line, "M_kg must be positive".into()));
        }
        prev = Some(u);
        rows += 1;
    }
    if rows < landscape::table::MIN_POINTS {
        return Err(Expect::TooFew);
    }
    Ok(mass_kg)
}

/// The line numbers a message names ("line 7", "line: 7").
fn lines_named(msg: &str) -> Vec<usize> {
    let mut out = Vec::new();
    let mut rest = msg;
    while let Some(i) = rest.find("line") {
        rest = &rest[i + 4..];
        let t = rest.trim_start_matches([':', ' ']);
        let digits: String = t.chars().take_while(char::is_ascii_digit).collect();
        if let Ok(n) = digits.parse() {
            out.push(n);
        }
    }
    out
}

/// Writes `text` to a file and loads it as `--landscape file:PATH` does.
fn check_table(text: &str, file: &Path, linear: bool) -> Result<(), TestCaseError> {
    std::fs::write(file, text).unwrap();
    let spec = format!("file:{}", file.display());
    let interp = if linear {
        Interpolation::LinearForce
    } else {
        Interpolation::Spline
    };
    let got = Landscape::from_spec(&spec, None, interp);
    let expect = oracle(text);
    let shown = file.display().to_string();
    match (expect, got) {
        (Expect::Line(line, needle), Err(e)) => {
            let msg = e.to_string();
            prop_assert!(
                msg.contains(&format!("line {line}:")) && msg.contains(&needle),
                "expected line {line} and {needle:?} in {msg:?}\n{text}"
            );
            prop_assert!(
                lines_named(&msg).iter().all(|&l| l == line),
                "{msg:?} names another line than {line}"
            );
            prop_assert!(msg.contains(&shown), "{msg:?} does not name the file");
        }
        (Expect::Line(line, needle), Ok(_)) => {
            prop_assert!(false, "accepted, expected line {line}: {needle}\n{text}")
        }
        (Expect::TooFew, Err(e)) => {
            let msg = e.to_string();
            prop_assert!(msg.contains("at least"), "{msg}\n{text}");
        }
        (Expect::TooFew, Ok(_)) => prop_assert!(false, "too few rows accepted\n{text}"),
        (Expect::Rows(mass), got) => {
            let bad_mass = mass
                .as_ref()
                .is_some_and(|m| !m.parse::<f64>().is_ok_and(|v| v.is_finite() && v > 0.0));
            match got {
                Err(e) => {
                    let msg = e.to_string();
                    prop_assert!(msg.contains(&shown), "{msg:?} does not name the file");
                    if bad_mass {
                        prop_assert!(msg.contains("mass_kg"), "{msg:?} does not name mass_kg");
                    }
                }
                Ok(l) => {
                    prop_assert!(!bad_mass, "mass_kg {mass:?} accepted");
                    exercise(&l)?;
                }
            }
        }
    }
    Ok(())
}

const BAD_CELLS: &[&str] = &[
    "NaN", "nan", "inf", "-inf", "infinity", "1e309", "-1e309", "", "abc", "1.2.3", "0x10", "١",
    "--1", "1e", "+",
];

const EXTRA_LINES: &[&str] = &[
    "",
    "   ",
    "#",
    "# a comment",
    "# source: fuzz",
    "# mass_kg: 0.03",
    "# mass_kg: 1e-5",
    "# mass_kg: abc",
    "# mass_kg: -1",
    "# mass_kg: 0",
    "# mass_kg: inf",
    "# mass_kg: NaN",
    "# mass_kg:",
    "#mass_kg : 0.05",
];

/// One generated row: the step to the next `u` and the other columns.
#[derive(Debug, Clone)]
struct RowGen {
    step: f64,
    noise: f64,
    p: f64,
    m: f64,
    corrupt: Option<(Index, &'static str)>,
    length: i8,
}

fn row_gen() -> impl Strategy<Value = RowGen> {
    (
        prop_oneof![
            12 => Just(1e-3),
            4 => 1e-4f64..3e-3,
            1 => Just(0.0),
            1 => Just(-1e-3),
            1 => select(vec![1e-300, 1e300, 5e-324, 1e-12]),
        ],
        prop_oneof![6 => Just(0.0), 1 => any::<f64>(), 1 => -1e-3f64..1e-3],
        any::<f64>(),
        prop_oneof![8 => Just(0.03), 1 => select(vec![0.0, -1.0, 1e-300, 1e300, 5e-4])],
        prop::option::weighted(0.05, (any::<Index>(), select(BAD_CELLS.to_vec()))),
        prop_oneof![30 => Just(0i8), 1 => Just(-1i8), 1 => Just(1i8), 1 => Just(-2i8)],
    )
        .prop_map(|(step, noise, p, m, corrupt, length)| RowGen {
            step,
            noise,
            p,
            m,
            corrupt,
            length,
        })
}

/// A table of random numbers around a double well, with random columns,
/// corrupt cells, short and long rows, comments and metadata.
fn random_table() -> impl Strategy<Value = String> {
    (
        any::<[bool; 3]>(),
        prop::option::weighted(0.08, (any::<Index>(), "[a-zA-Z_ ]{0,6}")),
        any::<u64>(),
        select(vec![-0.0075, 0.0, -1e300, 1e-300, 5.0]),
        select(vec![1.0, 1.0, 1e-300, 1e300, 0.0, -1.0]),
        select(vec![1.1e-3, 0.0, -1.1e-3, 1e300]),
        prop::collection::vec(row_gen(), 0..48),
        prop::collection::vec((any::<Index>(), select(EXTRA_LINES.to_vec())), 0..4),
        any::<bool>(),
    )
        .prop_map(|(opt, rename, seed, u0, scale, a, rows, extra, exp)| {
            let mut cols: Vec<String> = COLUMNS[..3].iter().map(|s| s.to_string()).collect();
            if opt[0] {
                cols.push("p_Pa".into());
            }
            if opt[1] {
                cols.push("M_kg".into());
            }
            if opt[2] {
                cols.push("note".into());
            }
            Order(seed).apply(&mut cols);
            if let Some((i, name)) = rename {
                let i = i.index(cols.len());
                cols[i] = name;
            }
            let fmt = |x: f64| {
                if exp {
                    format!("{x:e}")
                } else {
                    format!("{x}")
                }
            };
            let mut lines = vec![cols.join(",")];
            let mut u = u0;
            for r in &rows {
                let h = 0.015;
                let e = scale * 62.5 * u * u * (u / h - 2.0) * (u / h - 2.0) + r.noise;
                let mut cells: Vec<String> = cols
                    .iter()
                    .map(|c| match c.as_str() {
                        "u_pole_m" => fmt(u),
                        "U_J" => fmt(e),
                        "dV_m3" => fmt(a * u),
                        "p_Pa" => fmt(r.p),
                        "M_kg" => fmt(r.m),
                        _ => "x".into(),
                    })
                    .collect();
                if let Some((i, bad)) = r.corrupt {
                    let i = i.index(cells.len());
                    cells[i] = bad.to_string();
                }
                match r.length {
                    1 => cells.push("0".into()),
                    l if l < 0 => cells.truncate(cells.len().saturating_sub((-l) as usize)),
                    _ => {}
                }
                lines.push(cells.join(","));
                u += r.step;
            }
            for (at, line) in extra {
                let i = at.index(lines.len() + 1);
                lines.insert(i, line.to_string());
            }
            lines.join("\n")
        })
}

/// A mistake made in a valid table.
#[derive(Debug, Clone)]
enum TableEdit {
    SetCell(Index, Index, &'static str),
    Huge(Index, Index, f64),
    DropCell(Index),
    AddCell(Index),
    Duplicate(Index),
    Swap(Index, Index),
    Delete(Index),
    Insert(Index, &'static str),
    Truncate(f64),
}

fn table_edit() -> impl Strategy<Value = TableEdit> {
    prop_oneof![
        3 => (any::<Index>(), any::<Index>(), select(BAD_CELLS.to_vec()))
            .prop_map(|(r, c, v)| TableEdit::SetCell(r, c, v)),
        2 => (any::<Index>(), any::<Index>(), select(vec![1e300, -1e300, 1e-300, 1.7e308, 0.0]))
            .prop_map(|(r, c, v)| TableEdit::Huge(r, c, v)),
        1 => any::<Index>().prop_map(TableEdit::DropCell),
        1 => any::<Index>().prop_map(TableEdit::AddCell),
        1 => any::<Index>().prop_map(TableEdit::Duplicate),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| TableEdit::Swap(a, b)),
        1 => any::<Index>().prop_map(TableEdit::Delete),
        1 => (any::<Index>(), select(EXTRA_LINES.to_vec())).prop_map(|(a, l)| TableEdit::Insert(a, l)),
        1 => (0.0f64..1.0).prop_map(TableEdit::Truncate),
    ]
}

/// A valid quartic table (as the shell command writes them), then edits.
fn edited_table() -> impl Strategy<Value = String> {
    (
        8usize..40,
        50.0f64..500.0,
        0.005f64..0.03,
        any::<bool>(),
        prop::collection::vec(table_edit(), 0..4),
    )
        .prop_map(|(n, ks, h, mass_column, edits)| {
            let mut lines = vec![
                "# mass_kg: 0.03".to_string(),
                "# command: shellwave shell --fuzz".to_string(),
            ];
            lines.push(if mass_column {
                "u_pole_m,U_J,dV_m3,M_kg".into()
            } else {
                "u_pole_m,U_J,dV_m3".into()
            });
            for i in 0..n {
                let u = -0.5 * h + 3.0 * h * i as f64 / (n - 1) as f64;
                let e = 0.25 * ks * u * u * (u / h - 2.0) * (u / h - 2.0);
                let mut row = format!("{u:e},{e:e},{:e}", 1.1e-3 * u);
                if mass_column {
                    row.push_str(",3e-2");
                }
                lines.push(row);
            }
            let first = 3; // the first data row
            for edit in edits {
                if lines.is_empty() {
                    break; // truncated to nothing
                }
                let rows = lines.len().saturating_sub(first).max(1);
                let row = |i: Index| (first + i.index(rows)).min(lines.len().saturating_sub(1));
                match edit {
                    TableEdit::SetCell(r, c, v) => {
                        let r = row(r);
                        let mut cells: Vec<String> =
                            lines[r].split(',').map(String::from).collect();
                        let c = c.index(cells.len());
                        cells[c] = v.to_string();
                        lines[r] = cells.join(",");
                    }
                    TableEdit::Huge(r, c, v) => {
                        let r = row(r);
                        let mut cells: Vec<String> =
                            lines[r].split(',').map(String::from).collect();
                        let c = c.index(cells.len());
                        cells[c] = format!("{v:e}");
                        lines[r] = cells.join(",");
                    }
                    TableEdit::DropCell(r) => {
                        let r = row(r);
                        if let Some(k) = lines[r].rfind(',') {
                            lines[r].truncate(k);
                        }
                    }
                    TableEdit::AddCell(r) => {
                        let r = row(r);
                        lines[r].push_str(",1");
                    }
                    TableEdit::Duplicate(r) => {
                        let r = row(r);
                        let copy = lines[r].clone();
                        lines.insert(r + 1, copy);
                    }
                    TableEdit::Swap(a, b) => {
                        let (a, b) = (row(a), row(b));
                        lines.swap(a, b);
                    }
                    TableEdit::Delete(r) => {
                        let r = row(r);
                        if lines.len() > 1 {
                            lines.remove(r);
                        }
                    }
                    TableEdit::Insert(r, l) => {
                        let r = row(r);
                        lines.insert(r, l.to_string());
                    }
                    TableEdit::Truncate(f) => {
                        let text = lines.join("\n");
                        // back to a char boundary: inserted lines may hold
                        // multi-byte characters
                        let mut cut = ((text.len() as f64) * f) as usize;
                        while !text.is_char_boundary(cut) {
                            cut -= 1;
                        }
                        lines = text[..cut].lines().map(String::from).collect();
                    }
                }
            }
            lines.join("\n")
        })
}

proptest! {
    #![proptest_config(config(cases()))]

    /// Random bytes as a landscape file: an error naming the file, never
    /// a panic.
    #[test]
    fn table_random_bytes_are_refused_by_file(bytes in prop::collection::vec(any::<u8>(), 0..3000)) {
        let d = dir("bytes");
        let file = fresh(&d, "csv");
        std::fs::write(&file, &bytes).unwrap();
        let spec = format!("file:{}", file.display());
        if let Err(e) = Landscape::from_spec(&spec, None, Interpolation::Spline) {
            let msg = e.to_string();
            prop_assert!(msg.contains(&file.display().to_string()), "{msg}");
        }
        let _ = TableData::from_csv_reader(&bytes[..], "bytes");
        let _ = std::fs::remove_file(&file);
    }

    /// Random numeric tables: the reader agrees with the schema, names the
    /// first bad line, and a table it accepts is usable.
    #[test]
    fn table_random_numbers_follow_the_schema(text in random_table(), linear in any::<bool>()) {
        let d = dir("numbers");
        let file = fresh(&d, "csv");
        check_table(&text, &file, linear)?;
        let _ = std::fs::remove_file(&file);
    }

    /// A valid table with truncated rows, NaN, inf, duplicated, swapped,
    /// huge values or a cut-off end: the same.
    #[test]
    fn table_edited_names_the_line(text in edited_table(), linear in any::<bool>()) {
        let d = dir("edited");
        let file = fresh(&d, "csv");
        check_table(&text, &file, linear)?;
        let _ = std::fs::remove_file(&file);
    }
}

/// A valid quartic table (31 rows) with its header on line 2.
fn quartic_text() -> Vec<String> {
    let mut lines = vec![
        "# mass_kg: 0.03".to_string(),
        "u_pole_m,U_J,dV_m3".to_string(),
    ];
    for i in 0..31 {
        let u = -0.0075 + 0.045 * i as f64 / 30.0;
        let e = 62.5 * u * u * (u / 0.015 - 2.0) * (u / 0.015 - 2.0);
        lines.push(format!("{u:e},{e:e},{:e}", 1.1e-3 * u));
    }
    lines
}

fn load_text(name: &str, lines: &[String]) -> (PathBuf, Result<Landscape, String>) {
    let d = dir(name);
    let file = d.join("t.csv");
    std::fs::write(&file, lines.join("\n")).unwrap();
    let got = Landscape::from_spec(
        &format!("file:{}", file.display()),
        None,
        Interpolation::Spline,
    )
    .map_err(|e| e.to_string());
    (file, got)
}

#[test]
fn regression_table_short_row_names_only_its_line() {
    // the csv reader's own "(line: 2, ...)" counted without the comment
    // lines, next to the file's line 4
    let mut lines = quartic_text();
    lines.insert(1, "# a comment".into());
    lines[3] = "-7.5e-3,2.2e-2".into();
    let (_, got) = load_text("short-row", &lines);
    let e = got.unwrap_err();
    assert!(
        e.contains("line 4: malformed row: 2 fields, but the header has 3"),
        "{e}"
    );
    assert_eq!(lines_named(&e), vec![4], "{e}");
}

#[test]
fn regression_table_overflowing_interpolant_is_refused() {
    // dV = 1.7e308 in one row read, its spline overflowed, and the array
    // run failed on infinities without naming the table
    let mut lines = quartic_text();
    let cells: Vec<String> = lines[2].split(',').map(String::from).collect();
    lines[2] = format!("{},{},1.7e308", cells[0], cells[1]);
    let (file, got) = load_text("overflow", &lines);
    let e = got.unwrap_err();
    assert!(e.contains("dV_m3") && e.contains("not finite"), "{e}");
    assert!(e.contains(&file.display().to_string()), "{e}");
}

#[test]
fn regression_chain_integration_failure_names_the_landscape() {
    // a table with one energy of 1e300 J is read (its interpolant is
    // finite), and the run fails at t = 0: the error named only the scenario
    let lines: Vec<String> = [
        "# mass_kg: 0.03",
        "u_pole_m,U_J,dV_m3",
        "-1.1086795880061154e-2,9.602893975479764e-3,-1.219547546806727e-5",
        "-4.4347183520244615e-3,1.189836975137845e-3,-4.878190187226908e-6",
        "2.217359176012231e-3,1e300,2.4390950936134543e-6",
        "8.869436704048923e-3,2.5173410383081676e-3,9.756380374453815e-6",
        "1.5521514232085616e-2,5.089380160700666e-3,1.7073665655294178e-5",
        "2.2173591760122312e-2,6.1458521443070475e-3,2.4390950936134546e-5",
        "2.8825669288159002e-2,5.089380160700667e-3,3.1708236216974904e-5",
        "3.54777468161957e-2,2.5173410383081646e-3,3.902552149781527e-5",
        "4.212982434423239e-2,2.218652624094839e-4,4.634280677865563e-5",
        "4.8781901872269086e-2,1.1898369751378473e-3,5.3660092059496e-5",
        "5.5433979400305776e-2,9.602893975479783e-3,6.0977377340336355e-5",
    ]
    .map(String::from)
    .to_vec();
    let (file, _) = load_text("spike", &lines);
    let args = vec![
        "chain".to_string(),
        format!("--landscape=file:{}", file.display()),
        "--n=2".into(),
        "--t-end=0.5ms".into(),
    ];
    let r = run_cli(&args);
    assert!(matches!(r.code, Some(0 | 1)), "{:?}: {}", r.code, r.stderr);
    if r.code == Some(1) {
        assert!(
            r.stderr.contains(&file.display().to_string()),
            "{}",
            r.stderr
        );
        // the integrator's reason once, not again as the error's source
        assert!(
            r.stderr.matches("step size too small").count() <= 1,
            "{}",
            r.stderr
        );
    }
}

#[test]
fn regression_table_mass_metadata_is_named() {
    // '# mass_kg: inf' (or -1, 0) was refused as "parameter 'm' = inf",
    // naming neither the table nor its metadata
    let d = dir("mass-meta");
    for bad in ["inf", "-1", "0", "NaN"] {
        let mut text = format!("# mass_kg: {bad}\nu_pole_m,U_J,dV_m3\n");
        for i in 0..31 {
            let u = -0.0075 + 0.045 * i as f64 / 30.0;
            let e = 62.5 * u * u * (u / 0.015 - 2.0) * (u / 0.015 - 2.0);
            text.push_str(&format!("{u},{e},{}\n", 1.1e-3 * u));
        }
        let file = d.join(format!("m{bad}.csv"));
        std::fs::write(&file, &text).unwrap();
        let e = Landscape::from_spec(
            &format!("file:{}", file.display()),
            None,
            Interpolation::Spline,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("mass_kg") && e.contains(&file.display().to_string()),
            "{e}"
        );
    }
}

// ---------------------------------------------------------------------------
// scenario TOML files (ScenarioFile::parse and build, `chain -s FILE`)

/// How a key's value is written.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Ty {
    Int,
    Float,
    Qty,
    Str,
}

/// (section, key, type, valid values, values of the right type that
/// `build` refuses, what the error names).
type KeySchema = (
    &'static str,
    &'static str,
    Ty,
    &'static [&'static str],
    &'static [&'static str],
    &'static [&'static str],
);

const Q_BAD: &[&str] = &[
    "\"3 furlongs\"",
    "\"abc\"",
    "\"nan\"",
    "\"inf\"",
    "\"1e999\"",
    "\"\"",
    "nan",
    "inf",
    "-inf",
];

const SCHEMA: &[KeySchema] = &[
    (
        "array",
        "n",
        Ty::Int,
        &["2", "3", "4"],
        &["0", "1000000000000"],
        &["[array] n"],
    ),
    (
        "array",
        "mass",
        Ty::Qty,
        &["\"30 g\"", "0.03", "\"25g\""],
        &["\"3 mm\"", "-0.03", "0", "1000", "\"3 furlongs\"", "nan"],
        &["[array] mass", "'m (shell"],
    ),
    (
        "array",
        "beta",
        Ty::Qty,
        &["\"2.5 kg/s\"", "0", "1.5"],
        &["\"3 mm\"", "-1", "\"abc\"", "inf"],
        &["[array] beta", "'beta (shell"],
    ),
    (
        "array",
        "lt",
        Ty::Qty,
        &["\"28 mm\"", "0.022", "\"3 cm\""],
        &["\"3 kg\"", "-0.028", "0", "1000", "\"1e999 mm\"", "nan"],
        &["[array] lt", "'lt'"],
    ),
    (
        "array",
        "r",
        Ty::Qty,
        &["\"25.4 mm\"", "0.02", "\"1 in\""],
        &["\"3 kg\"", "-0.02", "0", "1000", "\"abc\""],
        &["[array] r", "'r'"],
    ),
    (
        "array",
        "pitch",
        Ty::Qty,
        &["\"28 mm\"", "0.03"],
        &["\"3 kg\"", "-0.03", "0", "1000", "inf"],
        &["[array] pitch", "'pitch'"],
    ),
    (
        "array",
        "p_atm",
        Ty::Qty,
        &["101325", "\"101.3 kPa\"", "\"1 atm\""],
        &["\"3 mm\"", "-1", "0", "1", "1e12", "\"nan\""],
        &["[array] p_atm", "'p_atm'"],
    ),
    (
        "array",
        "landscape",
        Ty::Str,
        &[
            "\"builtin:default\"",
            "\"builtin:paper-standin\"",
            "\"quartic:ks=250N/m,h=15mm,a=1.1e-3m2\"",
            "\"biased:ks=250,h=15mm,a=1.1e-3,release=2mJ,polarity=forward\"",
        ],
        &[
            "\"builtin:zz\"",
            "\"quartic:ks=250\"",
            "\"file:/nonexistent/zz.csv\"",
            "\"zz\"",
            "\"\"",
        ],
        &["[array] landscape"],
    ),
    (
        "array",
        "interp",
        Ty::Str,
        &["\"spline\"", "\"linear-force\"", "\"linear\""],
        &["\"cubic\"", "\"\""],
        &["[array] interp"],
    ),
    (
        "array",
        "coupling",
        Ty::Str,
        &["\"paper\"", "\"work\""],
        &["\"zz\""],
        &["[array] coupling"],
    ),
    (
        "array",
        "outlet",
        Ty::Str,
        &["\"vented\"", "\"sealed\""],
        &["\"zz\""],
        &["[array] outlet"],
    ),
    (
        "array",
        "orientation",
        Ty::Str,
        &["\"initial-state\"", "\"as-tabulated\""],
        &["\"zz\""],
        &["[array] orientation"],
    ),
    (
        "array",
        "mass_model",
        Ty::Str,
        &["\"constant\""],
        &["\"zz\""],
        &["[array] mass_model"],
    ),
    (
        "drive",
        "excite",
        Ty::Str,
        &["\"tanh\"", "\"pressure\"", "\"none\""],
        &["\"zz\"", "\"\""],
        &["[drive] excite"],
    ),
    (
        "drive",
        "f",
        Ty::Qty,
        &["\"43.4 1/s\"", "20", "\"30 Hz\""],
        Q_BAD,
        &["[drive] f"],
    ),
    (
        "drive",
        "t0",
        Ty::Qty,
        &["\"0.136 s\"", "0", "\"-1 ms\""],
        Q_BAD,
        &["[drive] t0"],
    ),
    (
        "drive",
        "dp",
        Ty::Qty,
        &["\"10 psi\"", "\"69 kPa\"", "5000"],
        Q_BAD,
        &["[drive] dp"],
    ),
    (
        "drive",
        "pulse_start",
        Ty::Qty,
        &["\"0 s\"", "0.0001"],
        Q_BAD,
        &["[drive] pulse_start"],
    ),
    (
        "drive",
        "pulse",
        Ty::Qty,
        &["\"100 ms\"", "0.01"],
        Q_BAD,
        &["[drive] pulse"],
    ),
    (
        "drive",
        "from",
        Ty::Str,
        &["\"left\"", "\"right\"", "\"forward\"", "\"backward\""],
        &["\"up\""],
        &["[drive] from"],
    ),
    (
        "solver",
        "t_end",
        Ty::Qty,
        &["\"1 ms\"", "0.0005", "\"2 ms\""],
        &["\"3 kg\"", "\"-1 ms\"", "0", "\"abc\"", "nan"],
        &["[solver] t_end", "'t_end'"],
    ),
    (
        "solver",
        "rtol",
        Ty::Float,
        &["1e-6", "1e-9"],
        &["-1.0", "0.0", "nan", "inf"],
        &["'rtol'"],
    ),
    (
        "solver",
        "atol",
        Ty::Float,
        &["1e-9", "1e-12"],
        &["-1.0", "0.0", "nan"],
        &["'atol'"],
    ),
    (
        "solver",
        "dt_out",
        Ty::Qty,
        &["\"0.1 ms\"", "0.0001"],
        &["\"-1 ms\"", "\"1e-12 s\"", "\"abc\"", "0"],
        &["[solver] dt_out", "'dt_out'"],
    ),
    (
        "solver",
        "max_steps",
        Ty::Int,
        &["100000", "1000000"],
        &[],
        &[],
    ),
];

/// `[[shell]]` keys (position is written separately).
const SHELL_SCHEMA: &[KeySchema] = &[
    (
        "shell",
        "landscape",
        Ty::Str,
        &[
            "\"builtin:tunable\"",
            "\"builtin:tunable-standin\"",
            "\"builtin:paper-standin\"",
        ],
        &["\"builtin:zz\"", "\"biased:ks=1\""],
        &["landscape"],
    ),
    (
        "shell",
        "mass",
        Ty::Qty,
        &["\"30 g\"", "0.025"],
        &["\"3 furlongs\"", "\"3 mm\"", "-1"],
        &["mass", "'m (shell"],
    ),
    (
        "shell",
        "beta",
        Ty::Qty,
        &["\"2 kg/s\"", "0"],
        &["\"abc\"", "-1"],
        &["beta", "'beta (shell"],
    ),
    (
        "shell",
        "polarity",
        Ty::Str,
        &["\"face\"", "\"forward\"", "\"backward\"", "\"+\""],
        &["\"up\""],
        &["polarity"],
    ),
];

fn wrong_type(ty: Ty) -> &'static [&'static str] {
    match ty {
        Ty::Int => &["\"3\"", "true", "1.5", "[1]", "{ a = 1 }", "-1"],
        Ty::Float => &["\"1e-6\"", "true", "[1.0]"],
        Ty::Qty => &["true", "[1, 2]", "{ a = 1 }", "1979-05-27"],
        Ty::Str => &["1", "true", "[\"a\"]", "2.5"],
    }
}

/// One `key = value` line of a document.
#[derive(Debug, Clone)]
struct Entry {
    /// "", "array", "drive", "solver" or "shell"
    section: &'static str,
    /// which `[[shell]]` (0-based), for shell keys
    shell: usize,
    key: String,
    value: String,
    schema: Option<&'static KeySchema>,
}

/// A scenario document as lines, with the line of each entry.
#[derive(Debug, Clone)]
struct Doc {
    entries: Vec<Entry>,
    shells: usize,
    extra: Vec<String>,
}

impl Doc {
    /// The text, and the 1-based line of every entry.
    fn render(&self) -> (String, Vec<usize>) {
        let mut lines: Vec<String> = Vec::new();
        let mut at = vec![0; self.entries.len()];
        let mut put = |lines: &mut Vec<String>, filter: &dyn Fn(&Entry) -> bool| {
            for (i, e) in self.entries.iter().enumerate() {
                if filter(e) {
                    lines.push(format!("{} = {}", e.key, e.value));
                    at[i] = lines.len();
                }
            }
        };
        put(&mut lines, &|e| e.section.is_empty());
        for s in ["array", "drive", "solver"] {
            lines.push(format!("[{s}]"));
            put(&mut lines, &|e| e.section == s);
        }
        for k in 0..self.shells {
            lines.push("[[shell]]".into());
            put(&mut lines, &|e| e.section == "shell" && e.shell == k);
        }
        lines.extend(self.extra.iter().cloned());
        (lines.join("\n") + "\n", at)
    }
}

/// A valid scenario: every key present or not, always a small `n` and a
/// short `t_end` (it may be run).
fn valid_doc() -> impl Strategy<Value = Doc> {
    (
        prop::collection::vec((any::<bool>(), any::<Index>()), SCHEMA.len()),
        0usize..3,
        prop::collection::vec((any::<Index>(), any::<[bool; 4]>(), any::<[Index; 4]>()), 2),
        "[a-zA-Z0-9 ]{0,30}",
        any::<bool>(),
    )
        .prop_map(|(keys, shells, shell_keys, description, describe)| {
            let mut entries = Vec::new();
            if describe {
                entries.push(Entry {
                    section: "",
                    shell: 0,
                    key: "description".into(),
                    value: format!("\"{description}\""),
                    schema: None,
                });
            }
            let mut n = 3;
            for (s, (on, pick)) in SCHEMA.iter().zip(keys) {
                let always = matches!(s.1, "n" | "t_end");
                if on || always {
                    let value = pick.get(s.3).to_string();
                    if s.1 == "n" {
                        n = value.parse().unwrap();
                    }
                    entries.push(Entry {
                        section: s.0,
                        shell: 0,
                        key: s.1.into(),
                        value,
                        schema: Some(s),
                    });
                }
            }
            for (k, (pos, on, pick)) in shell_keys.iter().take(shells).enumerate() {
                entries.push(Entry {
                    section: "shell",
                    shell: k,
                    key: "position".into(),
                    value: (1 + pos.index(n)).to_string(),
                    schema: None,
                });
                for (j, s) in SHELL_SCHEMA.iter().enumerate() {
                    if on[j] {
                        entries.push(Entry {
                            section: "shell",
                            shell: k,
                            key: s.1.into(),
                            value: pick[j].get(s.3).to_string(),
                            schema: Some(s),
                        });
                    }
                }
            }
            Doc {
                entries,
                shells,
                extra: Vec::new(),
            }
        })
}

/// A mistake made in a valid document.
#[derive(Debug, Clone)]
enum DocEdit {
    UnknownKey(Index, String),
    UnknownSection(String),
    WrongType(Index, Index),
    BadValue(Index, Index),
    Duplicate(Index),
    Syntax(Index, &'static str),
    NoPosition,
}

fn doc_edit() -> impl Strategy<Value = DocEdit> {
    let word = "zz_[a-z]{1,6}";
    prop_oneof![
        1 => (any::<Index>(), word).prop_map(|(i, w)| DocEdit::UnknownKey(i, w)),
        1 => word.prop_map(DocEdit::UnknownSection),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(i, j)| DocEdit::WrongType(i, j)),
        4 => (any::<Index>(), any::<Index>()).prop_map(|(i, j)| DocEdit::BadValue(i, j)),
        1 => any::<Index>().prop_map(DocEdit::Duplicate),
        1 => (any::<Index>(), select(vec!["= 3", "\"unclosed", "3 3", "1 = 2", "'a"]))
            .prop_map(|(i, s)| DocEdit::Syntax(i, s)),
        1 => Just(DocEdit::NoPosition),
    ]
}

/// The edited text and what its error must name (`None`: the edit did
/// not apply, the document stays valid).
fn apply_edit(doc: &Doc, edit: &DocEdit) -> (String, Option<Vec<String>>) {
    let mut d = doc.clone();
    let (_, lines) = doc.render();
    let in_doc = |i: &Index| {
        i.index(doc.entries.len().max(1))
            .min(doc.entries.len().saturating_sub(1))
    };
    let needles: Vec<String> = match edit {
        DocEdit::UnknownKey(i, w) => {
            let e = doc.entries.get(in_doc(i)).cloned();
            let (section, shell) = e.map(|e| (e.section, e.shell)).unwrap_or(("array", 0));
            d.entries.push(Entry {
                section,
                shell,
                key: w.clone(),
                value: "1".into(),
                schema: None,
            });
            vec![w.clone()]
        }
        DocEdit::UnknownSection(w) => {
            d.extra = vec![format!("[{w}]"), "x = 1".into()];
            vec![w.clone()]
        }
        DocEdit::WrongType(i, j) => {
            let k = in_doc(i);
            let Some(e) = d.entries.get_mut(k) else {
                return (doc.render().0, None);
            };
            let ty = match (e.key.as_str(), e.schema) {
                ("position", _) => Ty::Int,
                (_, Some(s)) => s.2,
                _ => Ty::Str,
            };
            e.value = j.get(wrong_type(ty)).to_string();
            vec![e.key.clone(), format!("line {}", lines[k])]
        }
        DocEdit::BadValue(i, j) => {
            let k = in_doc(i);
            let n: usize = doc
                .entries
                .iter()
                .find(|e| e.key == "n" && e.section == "array")
                .map_or(10, |e| e.value.parse().unwrap());
            let Some(e) = d.entries.get_mut(k) else {
                return (doc.render().0, None);
            };
            if e.key == "position" {
                e.value = if j.index(2) == 0 {
                    "0".into()
                } else {
                    (n + 1).to_string()
                };
                vec![format!("[[shell]] #{} position", e.shell + 1)]
            } else {
                let Some(s) = e.schema else {
                    return (doc.render().0, None);
                };
                if s.4.is_empty() {
                    return (doc.render().0, None);
                }
                e.value = j.get(s.4).to_string();
                if e.section == "shell" {
                    s.5.iter()
                        .map(|x| {
                            if x.starts_with('\'') {
                                x.to_string()
                            } else {
                                format!("[[shell]] #{} {x}", e.shell + 1)
                            }
                        })
                        .collect()
                } else {
                    strings(s.5)
                }
            }
        }
        DocEdit::Duplicate(i) => {
            let k = in_doc(i);
            let Some(e) = d.entries.get(k).cloned() else {
                return (doc.render().0, None);
            };
            d.entries.push(e.clone());
            vec![e.key.clone(), "duplicate".into()]
        }
        DocEdit::Syntax(i, s) => {
            let k = in_doc(i);
            let Some(e) = d.entries.get_mut(k) else {
                return (doc.render().0, None);
            };
            e.value = s.to_string();
            vec![format!("line {}", lines[k])]
        }
        DocEdit::NoPosition => {
            if doc.shells == 0 {
                return (doc.render().0, None);
            }
            d.entries
                .retain(|e| !(e.section == "shell" && e.shell == 0 && e.key == "position"));
            vec!["position".into()]
        }
    };
    (d.render().0, Some(needles))
}

/// Random documents: schema keys (and a few others) with values of any
/// type, in any section.
fn random_doc() -> impl Strategy<Value = String> {
    let keys: Vec<&str> = SCHEMA
        .iter()
        .chain(SHELL_SCHEMA)
        .map(|s| s.1)
        .chain(["position", "description", "zz", "n "])
        .collect();
    let value = prop_oneof![
        select(
            SCHEMA
                .iter()
                .chain(SHELL_SCHEMA)
                .flat_map(|s| s.3.iter().chain(s.4.iter()))
                .copied()
                .chain(Q_BAD.iter().copied())
                .chain(wrong_type(Ty::Int).iter().copied())
                .chain(wrong_type(Ty::Qty).iter().copied())
                .collect::<Vec<_>>()
        )
        .prop_map(String::from),
        any::<i64>().prop_map(|x| x.to_string()),
        any::<f64>().prop_map(|x| {
            if x.is_finite() {
                format!("{x:e}")
            } else {
                "nan".into()
            }
        }),
        quantity_text().prop_map(|q| format!("{q:?}")),
    ];
    let line = prop_oneof![
        8 => (select(keys), value).prop_map(|(k, v)| format!("{k} = {v}")),
        2 => select(vec!["[array]", "[drive]", "[solver]", "[[shell]]", "[zz]", "[array.x]", "[[array]]"])
            .prop_map(String::from),
        1 => ".{0,20}",
    ];
    prop::collection::vec(line, 0..30).prop_map(|l| l.join("\n"))
}

proptest! {
    #![proptest_config(config(cases()))]

    /// Valid documents parse and build.
    #[test]
    fn scenario_valid_documents_build(doc in valid_doc()) {
        let (text, _) = doc.render();
        let f = ScenarioFile::parse(&text, "fuzz.toml");
        prop_assert!(f.is_ok(), "{text}\n{:#}", f.unwrap_err());
        let sc = f.unwrap().build();
        prop_assert!(sc.is_ok(), "{text}\n{:#}", sc.unwrap_err());
    }

    /// One mistake: refused, naming the key, section or line.
    #[test]
    fn scenario_edited_documents_name_the_key(doc in valid_doc(), edit in doc_edit()) {
        let (text, needles) = apply_edit(&doc, &edit);
        let got = ScenarioFile::parse(&text, "fuzz.toml").and_then(|f| f.build());
        match (needles, got) {
            (None, got) => prop_assert!(got.is_ok(), "{text}\n{:#}", got.unwrap_err()),
            (Some(needles), Ok(_)) => prop_assert!(false, "{edit:?} accepted, expected {needles:?}:\n{text}"),
            (Some(needles), Err(e)) => {
                let msg = format!("{e:#}");
                prop_assert!(
                    names_one(&msg, &needles),
                    "{edit:?}: {msg:?} names none of {needles:?}\n{text}"
                );
            }
        }
    }

    /// Anything shaped like a scenario file: no panic.
    #[test]
    fn scenario_random_documents_never_panic(text in random_doc()) {
        if let Ok(f) = ScenarioFile::parse(&text, "fuzz.toml") {
            let _ = f.build();
        }
    }
}

#[test]
fn regression_scenario_huge_n_is_refused() {
    // n = 10^12 tried to allocate the shells and aborted the process
    for n in ["1000000000000", "1000001"] {
        let text = format!("[array]\nn = {n}\n");
        let e = ScenarioFile::parse(&text, "big.toml")
            .and_then(|f| f.build())
            .unwrap_err();
        let msg = format!("{e:#}");
        assert!(
            msg.contains("[array] n") && msg.contains("at most"),
            "{msg}"
        );
    }
    let r = run_cli(&strings(&["chain", "--n=1000000000000", "--t-end=1ms"]));
    assert_eq!(r.code, Some(1), "{}", r.stderr);
    assert!(r.stderr.contains("[array] n"), "{}", r.stderr);
}

#[test]
fn regression_scenario_shell_polarity_is_read_without_a_landscape() {
    // a [[shell]]'s polarity was read only with a landscape of its own:
    // "up" was accepted, "backward" ignored
    let doc = |p: &str| {
        format!(
            "[array]\nn = 3\nlandscape = \"builtin:tunable-standin\"\n\
             [[shell]]\nposition = 2\npolarity = \"{p}\"\n"
        )
    };
    let e = ScenarioFile::parse(&doc("up"), "p.toml")
        .and_then(|f| f.build())
        .unwrap_err();
    assert!(format!("{e:#}").contains("[[shell]] #1 polarity"), "{e:#}");
    let sc = ScenarioFile::parse(&doc("backward"), "p.toml")
        .unwrap()
        .build()
        .unwrap();
    let (one, two) = (&sc.shells[0].landscape, &sc.shells[1].landscape);
    assert!(one.energy_difference() < 0.0, "the array's: forward");
    assert!(two.energy_difference() > 0.0, "shell 2: backward");
}

#[test]
fn regression_scenario_values_replaced_later_are_still_checked() {
    // a value that a later [[shell]] (or every [[shell]]) replaces never
    // reached the model's validation
    let cases = [
        (
            "[array]\nn = 2\n[[shell]]\nposition = 1\nmass = -1\n\
             [[shell]]\nposition = 1\nmass = \"30 g\"\n",
            "[[shell]] #1 mass",
        ),
        (
            "[array]\nn = 2\n[[shell]]\nposition = 1\nbeta = -1\n\
             [[shell]]\nposition = 1\nbeta = 1\n",
            "[[shell]] #1 beta",
        ),
        (
            "[array]\nn = 2\nmass = -0.03\n[[shell]]\nposition = 1\nmass = \"30 g\"\n\
             [[shell]]\nposition = 2\nmass = \"30 g\"\n",
            "[array] mass",
        ),
        (
            "[array]\nn = 1\nbeta = -2\n[drive]\nexcite = \"none\"\n\
             [[shell]]\nposition = 1\nbeta = 1\n",
            "[array] beta",
        ),
    ];
    for (text, needle) in cases {
        let e = ScenarioFile::parse(text, "v.toml")
            .and_then(|f| f.build())
            .unwrap_err();
        assert!(format!("{e:#}").contains(needle), "{text}\n{e:#}");
    }
}

// ---------------------------------------------------------------------------
// map grid and mesh specs, meridian CSVs

fn range_part() -> impl Strategy<Value = String> {
    prop_oneof![
        quantity_text(),
        select(vec![
            "10mm", "20mm", "0.39", "0.78", "2mm", "6mm", "-1mm", "0", "1e-300", "1e308", "3kg",
        ])
        .prop_map(String::from),
        any::<u64>().prop_map(|x| x.to_string()),
        select(vec![
            "1", "2", "10", "1000", "1001", "0", "-1", "1.5", "", " 3 "
        ])
        .prop_map(String::from),
    ]
}

fn range_text() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (range_part(), range_part(), range_part()).prop_map(|(a, b, c)| format!("{a}:{b}:{c}")),
        1 => prop::collection::vec(range_part(), 0..5).prop_map(|v| v.join(":")),
        1 => ".{0,20}",
    ]
}

fn meridian_table() -> impl Strategy<Value = String> {
    (
        select(vec![
            "r_m,z_m",
            "r_mm,z_mm",
            "z_m,r_m",
            "r_m",
            "r,z",
            "",
            "r_mm,z_mm,extra",
        ]),
        prop::collection::vec(
            (
                prop_oneof![4 => 0.0f64..0.03, 1 => any::<f64>()],
                prop_oneof![4 => 0.0f64..0.02, 1 => any::<f64>()],
                prop::option::weighted(0.05, select(BAD_CELLS.to_vec())),
                prop_oneof![20 => Just(0i8), 1 => Just(-1i8), 1 => Just(1i8)],
            ),
            0..30,
        ),
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(|(header, rows, sorted, comment)| {
            let mut rows = rows;
            if sorted {
                rows.sort_by(|a, b| a.0.total_cmp(&b.0));
                if let Some(r) = rows.first_mut() {
                    r.0 = 0.0;
                }
            }
            let mut lines = vec![header.to_string()];
            if comment {
                lines.insert(0, "# a meridian".into());
            }
            for (r, z, bad, len) in rows {
                let mut cells = vec![format!("{r}"), format!("{z}")];
                if let Some(b) = bad {
                    cells[1] = b.to_string();
                }
                match len {
                    1 => cells.push("0".into()),
                    -1 => {
                        cells.pop();
                    }
                    _ => {}
                }
                lines.push(cells.join(","));
            }
            lines.join("\n")
        })
}

/// The map flags, each valid (`Ok`) or with one mistake.
#[derive(Debug, Clone)]
struct MapFlags {
    ratio: bool,
    values: Vec<(&'static str, String)>,
    broken: Option<(&'static str, String, Vec<String>)>,
}

/// (flag, valid values, refused values).
const MAP_FLAGS: &[(&str, &[&str], &[&str])] = &[
    ("kind", &["single", "double", "Double"], &["triple", ""]),
    (
        "r",
        &["25.4mm", "0.03"],
        &["abc", "-1mm", "0", "3kg", "nan"],
    ),
    ("s", &["20mm", "0"], &["-1mm", "abc", "3 s"]),
    ("mu", &["83kPa", "1e5"], &["0", "-1kPa", "3mm", "inf"]),
    (
        "mesh",
        &["12,2", "32,4,0.5"],
        &["1,1", "a,b", "5000,4", "12,2,1.5", "12", "12,2,nan"],
    ),
    ("threads", &["1", "2"], &["0"]),
    (
        "h",
        &["10mm:20mm:3", "15mm:15mm:1"],
        &[
            "1:2",
            "abc:2mm:3",
            "2mm:1mm:3",
            "1mm:2mm:0",
            "1mm:2mm:5000",
            "-1mm:2mm:3",
            "1mm:2mm:1",
            "1kg:2kg:3",
            "1mm:2mm:x",
        ],
    ),
    (
        "t",
        &["2mm:6mm:2", "4mm:4mm:1"],
        &["2mm:6mm", "0:6mm:2", "6mm:2mm:2", "2mm:6mm:1001"],
    ),
    (
        "h-over-r",
        &["0.39:0.78:2", "0.5:0.5:1"],
        &[
            "0.39:0.78",
            "0.78:0.39:2",
            "0:0.5:2",
            "0.1mm:0.2mm:2",
            "0.39:0.78:-2",
        ],
    ),
    (
        "t-over-r",
        &["0.04:0.2:2", "0.1:0.1:1"],
        &["x:0.2:2", "0.04:0.2:0", "-0.04:0.2:2"],
    ),
];

fn map_flags() -> impl Strategy<Value = MapFlags> {
    (
        any::<bool>(),
        any::<bool>(),
        prop::collection::vec((any::<bool>(), any::<Index>()), MAP_FLAGS.len()),
        prop::option::weighted(0.9, (any::<Index>(), any::<Index>())),
    )
        .prop_map(|(double, ratio, picks, broken)| {
            let axes: &[&str] = if ratio {
                &["h-over-r", "t-over-r"]
            } else {
                &["h", "t"]
            };
            let mut values = Vec::new();
            for ((name, ok, _), (on, pick)) in MAP_FLAGS.iter().zip(&picks) {
                let include = match *name {
                    "kind" => true,
                    "h" | "t" => !ratio && *on,
                    // both ratio axes or neither (clap's `requires`)
                    "h-over-r" | "t-over-r" => ratio,
                    _ => *on,
                };
                if include {
                    let v = if *name == "kind" {
                        if double { "double" } else { "single" }.to_string()
                    } else {
                        pick.get(ok).to_string()
                    };
                    values.push((*name, v));
                }
            }
            let broken = broken.map(|(which, pick)| {
                let candidates: Vec<&(&str, &[&str], &[&str])> = MAP_FLAGS
                    .iter()
                    .filter(|(n, _, _)| {
                        !["h", "t", "h-over-r", "t-over-r"].contains(n) || axes.contains(n)
                    })
                    .collect();
                let (name, _, bad) = **which.get(&candidates);
                let v = pick.get(bad).to_string();
                values.retain(|(n, _)| *n != name);
                (name, v, vec![format!("--{name}")])
            });
            MapFlags {
                ratio,
                values,
                broken,
            }
        })
}

impl MapFlags {
    fn args(&self, out: &Path) -> MapArgs {
        let get = |name: &str| -> Option<String> {
            match &self.broken {
                Some((n, v, _)) if *n == name => Some(v.clone()),
                _ => self
                    .values
                    .iter()
                    .find(|(n, _)| *n == name)
                    .map(|(_, v)| v.clone()),
            }
        };
        MapArgs {
            kind: get("kind").unwrap_or_else(|| "single".into()),
            h_over_r: get("h-over-r"),
            t_over_r: get("t-over-r"),
            h: get("h"),
            t: get("t"),
            r: get("r").unwrap_or_else(|| "25.4mm".into()),
            s: get("s").unwrap_or_else(|| "20mm".into()),
            mu: get("mu").unwrap_or_else(|| "83kPa".into()),
            mesh: get("mesh"),
            support: Support::ClampedRim,
            out: out.to_path_buf(),
            threads: get("threads").and_then(|t| t.parse().ok()),
            retry_failed: false,
            harmonics: 0,
            json: false,
        }
    }

    fn argv(&self, out: &Path) -> Vec<String> {
        let mut v = vec!["map".to_string()];
        for (n, x) in &self.values {
            v.push(format!("--{n}={x}"));
        }
        if let Some((n, x, _)) = &self.broken {
            v.push(format!("--{n}={x}"));
        }
        v.push(format!("--out={}", out.display()));
        v
    }
}

proptest! {
    #![proptest_config(config(cases()))]

    /// START:END:COUNT: COUNT positive, increasing values, or an error
    /// naming the flag.
    #[test]
    fn map_range_values_or_the_flag(text in range_text(), ratio in any::<bool>()) {
        let (flag, d) = if ratio {
            ("--h-over-r", Dimension::Dimensionless)
        } else {
            ("--h", Dimension::Length)
        };
        match parse_range(flag, "height", &text, d) {
            Ok(axis) => {
                let n: usize = text.rsplit(':').next().unwrap().trim().parse().unwrap();
                prop_assert_eq!(axis.values.len(), n);
                prop_assert!((1..=1000).contains(&n));
                prop_assert!(axis.values.iter().all(|v| v.is_finite() && *v > 0.0), "{:?}", axis.values);
                prop_assert!(axis.values.windows(2).all(|w| w[0] <= w[1]), "{:?}", axis.values);
            }
            Err(e) => {
                let msg = format!("{e:#}");
                prop_assert!(msg.contains(flag), "{msg}");
            }
        }
    }

    /// `--mesh`: counts in range, a grading in [0, 1), or an error naming
    /// the flag.
    #[test]
    fn map_mesh_in_range_or_the_flag(
        text in prop_oneof![
            (any::<u32>(), any::<u32>(), prop::option::of(any::<f64>()))
                .prop_map(|(a, t, g)| match g {
                    Some(g) => format!("{}, {},{g}", a % 3000, t % 300),
                    None => format!("{},{}", a % 3000, t % 300),
                }),
            "[0-9,. a-z-]{0,12}",
        ]
    ) {
        match parse_mesh(&text) {
            Ok(m) => {
                prop_assert!(m.n_along <= 2000 && m.n_through <= 200, "{m:?}");
                prop_assert!((0.0..1.0).contains(&m.grading), "{m:?}");
            }
            Err(e) => prop_assert!(format!("{e:#}").contains("--mesh"), "{e:#}"),
        }
    }

    /// The map's flags with one mistake: the plan is refused naming it;
    /// without: a grid of positive points.
    #[test]
    fn map_plan_names_the_flag(flags in map_flags()) {
        let out = std::env::temp_dir().join("shellwave-fuzz-map-never-written");
        match (&flags.broken, plan(&flags.args(&out))) {
            (None, Ok(p)) => {
                prop_assert!(!p.points.is_empty() && p.points.len() <= 1_000_000);
                prop_assert!(p
                    .points
                    .iter()
                    .all(|x| x.h > 0.0 && x.t > 0.0 && x.h.is_finite() && x.t.is_finite()));
            }
            (None, Err(e)) => prop_assert!(false, "{flags:?}: {e:#}"),
            (Some((_, _, needles)), Ok(_)) => prop_assert!(false, "{flags:?} accepted, expected {needles:?}"),
            (Some((_, _, needles)), Err(e)) => {
                let msg = format!("{e:#}");
                prop_assert!(names_one(&msg, needles), "{flags:?}: {msg:?}");
            }
        }
    }

    /// Meridian files: random bytes and tables never panic; errors name
    /// the file.
    #[test]
    fn meridian_files_never_panic(
        content in prop_oneof![
            prop::collection::vec(any::<u8>(), 0..1500),
            meridian_table().prop_map(String::into_bytes),
        ]
    ) {
        let d = dir("meridian");
        let file = fresh(&d, "csv");
        std::fs::write(&file, &content).unwrap();
        if let Err(e) = read_meridian(&file) {
            let msg = format!("{e:#}");
            prop_assert!(msg.contains(&file.display().to_string()), "{msg}");
        }
        let _ = std::fs::remove_file(&file);
    }
}

#[test]
fn regression_map_range_near_the_largest_float_stays_finite() {
    // (END - START) * i overflowed: 10mm:1e308:4 gave an infinite point
    let axis = parse_range("--h", "height H", "10mm:1e308:4", Dimension::Length).unwrap();
    assert_eq!(axis.values.len(), 4);
    assert!(
        axis.values.iter().all(|v| v.is_finite()),
        "{:?}",
        axis.values
    );
    // ordinary ranges keep their values bit for bit (the map keys)
    let axis = parse_range("--h", "height H", "10mm:20mm:10", Dimension::Length).unwrap();
    for (i, v) in axis.values.iter().enumerate().take(9) {
        assert_eq!(*v, 0.01 + (0.02 - 0.01) * i as f64 / 9.0);
    }
}

// ---------------------------------------------------------------------------
// the command line, end to end

/// Valid values of `chain` flags (all quick with a tiny array).
const CHAIN_VALID: &[(&str, &[&str])] = &[
    ("m", &["30g", "0.03", "20 g"]),
    ("beta", &["2.5kg/s", "0", "5"]),
    ("lt", &["28mm", "22mm", "0.03"]),
    ("r", &["25.4mm", "2cm"]),
    ("pitch", &["28mm", "30mm"]),
    (
        "landscape",
        &[
            "builtin:default",
            "builtin:paper-standin",
            "builtin:double-h12.5-t3",
            "quartic:ks=250N/m,h=15mm,a=1.1e-3m2",
            "biased:ks=250,h=15mm,a=1.1e-3,release=2mJ,polarity=backward",
        ],
    ),
    ("interp", &["spline", "linear-force"]),
    ("excite", &["tanh", "pressure", "none"]),
    ("f", &["43.4", "20Hz", "100 1/s"]),
    ("t0", &["0.136s", "0s", "-1ms", "0.5ms"]),
    ("dp", &["10psi", "69kPa", "-5kPa"]),
    ("pulse", &["100ms", "0.5ms"]),
    ("pulse-start", &["0s", "0.2ms"]),
    ("from", &["left", "right"]),
    ("coupling", &["paper", "work"]),
    ("mass-model", &["constant"]),
    ("outlet", &["vented", "sealed"]),
    ("orientation", &["initial-state", "as-tabulated"]),
    ("rtol", &["1e-6", "1e-9"]),
    ("atol", &["1e-9", "1e-12"]),
    ("dt-out", &["0.1ms", "0.05ms"]),
    (
        "tunable",
        &[
            "1",
            "2:forward",
            "2:backward:builtin:tunable-standin",
            "1:face",
        ],
    ),
    (
        "scenario",
        &[
            "n10-forward",
            "n10-backward",
            "p10psi-forward",
            "n12-backward",
            "n10-lt22",
            "n10-172kpa",
        ],
    ),
];

/// Flags only the 1-DOF chain reads (refused with `--model fe`).
const REDUCED_ONLY: &[&str] = &[
    "landscape",
    "coupling",
    "interp",
    "orientation",
    "rtol",
    "atol",
    "dt-out",
    "pitch",
    "tunable",
];

/// Refused values of `chain` flags and what the error names.
const CHAIN_BROKEN: &[(&str, &[&str], &[&str])] = &[
    (
        "n",
        &["0", "abc", "-1", "1.5", "1000000000000", ""],
        &["--n", "[array] n"],
    ),
    (
        "t-end",
        &["abc", "-1ms", "0", "3kg", "nan", "3furlongs"],
        &["[solver] t_end", "'t_end'"],
    ),
    (
        "m",
        &["3furlongs", "abc", "nan", "3mm", "-30g", "0", ""],
        &["[array] mass", "'m (shell"],
    ),
    (
        "beta",
        &["3furlongs", "nan", "3mm", "-1", "inf"],
        &["[array] beta", "'beta (shell"],
    ),
    (
        "lt",
        &["3furlongs", "3kg", "-1mm", "0", "1000", "1e999"],
        &["[array] lt", "'lt'"],
    ),
    (
        "r",
        &["abc", "3kg", "-1mm", "0", "nan"],
        &["[array] r", "'r'"],
    ),
    (
        "pitch",
        &["abc", "3kg", "-1mm", "1000"],
        &["[array] pitch", "'pitch'"],
    ),
    (
        "landscape",
        &[
            "builtin:zz",
            "quartic:ks=250",
            "file:/nonexistent/zz.csv",
            "zz",
            "quartic:ks=-1,h=1mm,a=1",
            "biased:ks=250,h=15mm,a=1.1e-3,release=2mJ,polarity=up",
        ],
        &["[array] landscape"],
    ),
    ("interp", &["cubic", ""], &["[array] interp"]),
    ("excite", &["sideways", ""], &["[drive] excite"]),
    ("f", &["3furlongs", "abc", "3kg", "nan", ""], &["[drive] f"]),
    ("t0", &["3furlongs", "3kg", "inf"], &["[drive] t0"]),
    ("dp", &["3furlongs", "3s", "nan"], &["[drive] dp"]),
    ("pulse", &["abc", "3kg"], &["[drive] pulse"]),
    ("pulse-start", &["abc", "3kg"], &["[drive] pulse_start"]),
    ("from", &["up", ""], &["[drive] from"]),
    ("coupling", &["zz"], &["[array] coupling"]),
    ("mass-model", &["zz"], &["[array] mass_model"]),
    ("outlet", &["zz"], &["[array] outlet"]),
    ("orientation", &["zz"], &["[array] orientation"]),
    (
        "rtol",
        &["abc", "-1", "0", "nan", "inf"],
        &["--rtol", "'rtol'"],
    ),
    ("atol", &["abc", "-1", "0", "nan"], &["--atol", "'atol'"]),
    (
        "dt-out",
        &["abc", "-1ms", "1e-12s", "3kg"],
        &["[solver] dt_out", "'dt_out'"],
    ),
    (
        "tunable",
        &["abc", "0", "99", "1:up", "1:forward:builtin:zz", ""],
        &["--tunable", "[[shell]]"],
    ),
    ("model", &["zz", ""], &["--model"]),
    ("kind", &["double"], &["--kind"]),
    ("h", &["15mm"], &["--h"]),
    ("mesh", &["32,4"], &["--mesh"]),
    ("density", &["1g/cm3"], &["--density"]),
    ("alpha", &["1"], &["--alpha"]),
    ("beta-k", &["0"], &["--beta-k"]),
    ("rho-inf", &["0.9"], &["--rho-inf"]),
    ("dt-max", &["1ms"], &["--dt-max"]),
    ("tol", &["1e-5"], &["--tol"]),
    ("spacing", &["30mm"], &["--spacing"]),
    ("scenario", &["zz-none", "/nonexistent/zz.toml"], &["zz"]),
    ("zz-bogus", &["1"], &["--zz-bogus"]),
];

/// A `chain` command line: valid flags, and the refused ones with what
/// the error may name (any of them, when several are refused).
#[derive(Debug, Clone)]
struct ChainLine {
    args: Vec<String>,
    needles: Vec<String>,
}

fn chain_line() -> impl Strategy<Value = ChainLine> {
    (
        2usize..=4,
        select(vec!["0.5ms", "1ms", "2ms"]),
        prop::collection::vec((any::<Index>(), any::<Index>()), 0..7),
        prop_oneof![
            3 => Just(0usize),
            5 => Just(1usize),
            1 => Just(2usize),
        ],
        prop::collection::vec((any::<Index>(), any::<Index>()), 2),
        any::<[bool; 3]>(),
        prop::option::weighted(0.08, any::<Index>()),
    )
        .prop_map(|(n, t_end, valid, broken_count, broken, flags, fe)| {
            let mut seen: Vec<&str> = Vec::new();
            let mut args = vec!["chain".to_string()];
            let mut needles = Vec::new();
            for (which, pick) in broken.iter().take(broken_count) {
                let (name, bad, names) = *which.get(CHAIN_BROKEN);
                if seen.contains(&name) {
                    continue;
                }
                seen.push(name);
                args.push(format!("--{name}={}", pick.get(bad)));
                needles.extend(strings(names));
            }
            if let Some(which) = fe {
                // the FE array refuses the chain's own flags, before any FE work
                let flag = *which.get(REDUCED_ONLY);
                if !seen.contains(&"model") && !seen.contains(&flag) {
                    seen.extend(["model", flag]);
                    args.push("--model=fe".into());
                    let value = CHAIN_VALID.iter().find(|v| v.0 == flag).unwrap().1[0];
                    args.push(format!("--{flag}={value}"));
                    needles.extend(REDUCED_ONLY.iter().map(|f| format!("--{f}")));
                }
            }
            for (which, pick) in valid {
                let (name, ok) = *which.get(CHAIN_VALID);
                if seen.contains(&name) {
                    continue;
                }
                seen.push(name);
                args.push(format!("--{name}={}", pick.get(ok)));
            }
            if !seen.contains(&"n") {
                args.push(format!("--n={n}"));
            }
            if !seen.contains(&"t-end") {
                args.push(format!("--t-end={t_end}"));
            }
            if flags[0] {
                args.push("--json".into());
            }
            if flags[1] {
                args.push("--no-energy".into());
            }
            ChainLine { args, needles }
        })
}

/// The argument vector with its order shuffled (the flags are named).
fn shuffled(mut v: Vec<String>, order: &Order) -> Vec<String> {
    let mut rest = v.split_off(1);
    order.apply(&mut rest);
    v.extend(rest);
    v
}

proptest! {
    #![proptest_config(config(cli_cases()))]

    /// `shellwave chain` with random flag sets: valid sets run (exit 0),
    /// a refused flag exits 1 or 2 naming it; never a panic.
    #[test]
    fn cli_chain_flag_sets(
        line in chain_line(),
        order in any::<u64>().prop_map(Order),
        out in any::<bool>(),
    ) {
        let mut args = shuffled(line.args.clone(), &order);
        let out = (out && line.needles.is_empty()).then(|| fresh(&dir("chain-out"), "d"));
        if let Some(o) = &out {
            args.push(format!("--out={}", o.display()));
        }
        let r = run_cli(&args);
        if line.needles.is_empty() {
            check_exit(&args, &r)?;
            prop_assert_eq!(r.code, Some(0), "shellwave {:?}\n{}", args, r.stderr);
            if let Some(o) = &out {
                prop_assert!(o.join("result.json").exists(), "no result in {}", o.display());
            }
        } else {
            check_refused(&args, &r, &line.needles)?;
        }
    }

    /// `shellwave chain -s FILE` with a valid scenario (runs) or one
    /// mistake in it (refused, naming the key or line).
    #[test]
    fn cli_chain_scenario_files(doc in valid_doc(), edit in prop::option::weighted(0.7, doc_edit())) {
        let d = dir("chain-scenario");
        let file = fresh(&d, "toml");
        let (text, needles) = match &edit {
            Some(e) => apply_edit(&doc, e),
            None => (doc.render().0, None),
        };
        std::fs::write(&file, &text).unwrap();
        let args = vec!["chain".to_string(), "-s".into(), file.display().to_string(), "--json".into()];
        let r = run_cli(&args);
        match needles {
            None => {
                check_exit(&args, &r)?;
                prop_assert_eq!(r.code, Some(0), "{}\n{}", text, r.stderr);
            }
            Some(n) => check_refused(&args, &r, &n)?,
        }
        let _ = std::fs::remove_file(&file);
    }

    /// `shellwave chain --landscape file:PATH` with random and edited
    /// tables: never a panic; a refused table is named.
    #[test]
    fn cli_chain_table_landscapes(text in prop_oneof![edited_table(), random_table()]) {
        let d = dir("chain-table");
        let file = fresh(&d, "csv");
        std::fs::write(&file, &text).unwrap();
        let args = vec![
            "chain".to_string(),
            format!("--landscape=file:{}", file.display()),
            "--n=2".into(),
            "--t-end=0.5ms".into(),
        ];
        let r = run_cli(&args);
        check_exit(&args, &r)?;
        if r.code != Some(0) {
            prop_assert!(r.stderr.contains(&file.display().to_string()), "{}", r.stderr);
        }
        let _ = std::fs::remove_file(&file);
    }
}

/// A `--set` value of `shellwave sweep`.
fn set_spec() -> impl Strategy<Value = String> {
    let name = select(vec![
        "n",
        "m",
        "beta",
        "lt",
        "r",
        "pitch",
        "f",
        "t0",
        "dp",
        "pulse",
        "pulse_start",
        "t_end",
        "t-end",
        "pulse-start",
        " f ",
        "zz",
        "",
    ]);
    let value = select(vec![
        "1", "1mm", "2mm", "abc", "", "nan", "-2", "1e999", "3kg", "0.5", "2",
    ]);
    let count = select(vec![
        "0",
        "1",
        "3",
        "1000",
        "100001",
        "1000000000000",
        "18446744073709551615",
        "abc",
        "-1",
        "1.5",
        "",
    ]);
    prop_oneof![
        (name.clone(), prop::collection::vec(value.clone(), 0..4))
            .prop_map(|(n, v)| format!("{n}={}", v.join(","))),
        (name.clone(), value.clone(), value, count)
            .prop_map(|(n, a, b, c)| format!("{n}={a}:{b}:{c}")),
        // (an argument cannot hold a NUL)
        (name, "[^\\x00]{0,12}").prop_map(|(n, rest)| format!("{n}{rest}")),
    ]
}

/// Refused `shell` flags (kind single): each fails before any FE work,
/// also because `--mesh=0,0` (checked last) is always given otherwise.
const SHELL_BROKEN: &[(&str, &[&str], &[&str])] = &[
    ("mass", &["abc", "-1g", "0", "3mm"], &["--mass"]),
    ("t", &["abc", "3kg", "inf"], &["--t"]),
    ("s", &["abc", "3kg", "nan"], &["--s"]),
    ("r", &["abc", "3kg"], &["--r"]),
    ("h", &["abc", "3 s"], &["--h"]),
    ("mu", &["abc", "0", "-1kPa", "3mm"], &["--mu"]),
    ("mesh", &["0,0", "a,b", "5000,4", "12,2,1.5"], &["--mesh"]),
    ("refine", &["32,4"], &["--refine"]),
    ("support", &["zz"], &["--support"]),
    ("kind", &["zz"], &["--kind"]),
    ("harmonics", &["-1", "abc"], &["--harmonics"]),
];

proptest! {
    #![proptest_config(config(cli_cases()))]

    /// `shellwave sweep` with random `--set` specs (and a missing
    /// scenario, so nothing runs): refused naming `--set` or the scenario.
    #[test]
    fn cli_sweep_set_specs(sets in prop::collection::vec(set_spec(), 1..4)) {
        let d = dir("sweep");
        let out = fresh(&d, "d");
        let mut args = vec!["sweep".to_string(), "-s".into(), "/nonexistent/zz.toml".into()];
        for s in &sets {
            args.push(format!("--set={s}"));
        }
        args.push(format!("--out={}", out.display()));
        let r = run_cli(&args);
        check_refused(&args, &r, &strings(&["--set", "zz.toml"]))?;
        prop_assert!(!out.exists(), "a refused sweep wrote {}", out.display());
    }

    /// `shellwave map` with one mistake: refused naming the flag, before
    /// any analysis (nothing written).
    #[test]
    fn cli_map_flags(
        flags in map_flags().prop_filter("one mistake", |f| f.broken.is_some()),
        clap_error in prop::option::weighted(0.15, 0usize..4),
    ) {
        let d = dir("map");
        let out = fresh(&d, "d");
        let mut args = flags.argv(&out);
        let mut needles = flags.broken.as_ref().unwrap().2.clone();
        match clap_error {
            Some(0) => { args.push("--zz-bogus".into()); needles.push("--zz-bogus".into()); }
            Some(1) => { args.push("--support=zz".into()); needles.push("--support".into()); }
            Some(2) => { args.push("--harmonics=-1".into()); needles.push("--harmonics".into()); }
            Some(_) => {
                // one ratio axis alone, or mixed with a length axis
                args.push(if flags.ratio { "--h=10mm:20mm:2".into() } else { "--h-over-r=0.4:0.5:2".into() });
                needles.extend(strings(&["--h", "--t-over-r", "--h-over-r"]));
            }
            None => {}
        }
        let r = run_cli(&args);
        check_refused(&args, &r, &needles)?;
        prop_assert!(!out.exists(), "a refused map wrote {}", out.display());
    }

    /// `shellwave shell` with refused flags (or a random meridian file):
    /// exit 1 or 2 naming one, before any FE work.
    #[test]
    fn cli_shell_refused_before_any_analysis(
        broken in prop::collection::vec((any::<Index>(), any::<Index>()), 1..3),
        meridian in prop::option::weighted(
            0.3,
            prop_oneof![
                meridian_table().prop_map(String::into_bytes),
                prop::collection::vec(any::<u8>(), 0..500),
            ],
        ),
        double in any::<bool>(),
    ) {
        let d = dir("shell");
        let mut args = vec!["shell".to_string()];
        let mut needles = Vec::new();
        let mut seen = Vec::new();
        for (which, pick) in &broken {
            let (name, bad, names) = *which.get(SHELL_BROKEN);
            if seen.contains(&name) { continue; }
            seen.push(name);
            args.push(format!("--{name}={}", pick.get(bad)));
            needles.extend(strings(names));
        }
        if double && !seen.contains(&"kind") && !seen.contains(&"refine") {
            // a meridian is refused with a double shell before the analysis
            args.push("--kind=double".into());
            args.push("--meridian=/nonexistent/m.csv".into());
            needles.push("--meridian".into());
        } else if let Some(bytes) = &meridian {
            if !seen.contains(&"h") && !seen.contains(&"r") {
                let file = fresh(&d, "csv");
                std::fs::write(&file, bytes).unwrap();
                args.push(format!("--meridian={}", file.display()));
                needles.push(file.display().to_string());
            }
        }
        if !seen.contains(&"mesh") {
            args.push("--mesh=0,0".into());
            needles.push("--mesh".into());
        }
        let out = fresh(&d, "d");
        args.push(format!("--out={}", out.display()));
        let r = run_cli(&args);
        check_refused(&args, &r, &needles)?;
    }

    /// `shellwave theory` with one refused flag: named, before the theory
    /// is computed.
    #[test]
    fn cli_theory_flags(
        which in any::<Index>(),
        pick in any::<Index>(),
        extra in prop::option::of((
            select(vec!["e-in", "fit-range"]),
            select(vec!["abc", "3kg", "nan", "-"]),
        )),
    ) {
        // the chain's flags that `theory` shares
        let shared: Vec<&(&str, &[&str], &[&str])> = CHAIN_BROKEN
            .iter()
            .filter(|b| {
                ![
                    "model", "kind", "h", "mesh", "density", "alpha", "beta-k", "rho-inf",
                    "dt-max", "tol", "spacing", "t-end", "dt-out", "rtol", "atol",
                ]
                .contains(&b.0)
            })
            .collect();
        let mut args = vec!["theory".to_string()];
        let needles: Vec<String> = match extra {
            Some((flag, bad)) => {
                args.push(format!("--{flag}={bad}"));
                vec![format!("--{flag}")]
            }
            None => {
                let (name, bad, names) = **which.get(&shared);
                args.push(format!("--{name}={}", pick.get(bad)));
                strings(names)
            }
        };
        if !args.iter().any(|a| a.starts_with("--n=")) {
            args.push("--n=2".into());
        }
        let r = run_cli(&args);
        check_refused(&args, &r, &needles)?;
    }

    /// Help, version, unknown subcommands and flags, unknown figures.
    #[test]
    fn cli_help_and_unknowns(
        sub in select(vec!["chain", "theory", "sweep", "figure", "shell", "map", "reproduce", "verify"]),
        what in 0usize..5,
        word in "zz[a-z0-9-]{0,8}",
    ) {
        let (args, code, needles): (Vec<String>, i32, Vec<String>) = match what {
            0 => (vec![sub.to_string(), "--help".into()], 0, vec!["Usage".into()]),
            1 => (vec![sub.to_string(), format!("--{word}")], 2, vec![format!("--{word}")]),
            2 => (vec![word.clone()], 2, vec![word.clone()]),
            3 => {
                let out = dir("figure").display().to_string();
                (vec!["figure".into(), word.clone(), "--out".into(), out], 1, vec![word.clone()])
            }
            _ => (vec!["--version".into()], 0, vec!["shellwave".into()]),
        };
        let r = run_cli(&args);
        check_exit(&args, &r)?;
        prop_assert_eq!(r.code, Some(code), "shellwave {:?}\n{}{}", args, r.stdout, r.stderr);
        let text = format!("{}{}", r.stdout, r.stderr);
        prop_assert!(names_one(&text, &needles), "shellwave {args:?}: {text}");
    }
}

#[test]
fn regression_sweep_huge_counts_are_refused_before_allocating() {
    // --set f=1:2:100000000000 tried to allocate the values and aborted
    let d = dir("sweep-huge");
    for sets in [
        vec!["--set=f=1:2:100000000000"],
        vec!["--set=f=1:2:18446744073709551615"],
        vec!["--set=f=1:2:1000", "--set=beta=0:1:1000"],
    ] {
        let mut args = strings(&["sweep", "-s", "/nonexistent/zz.toml"]);
        args.extend(strings(&sets));
        args.push(format!("--out={}", d.join("out").display()));
        let r = run_cli(&args);
        assert_eq!(r.code, Some(1), "{sets:?}: {}", r.stderr);
        assert!(r.stderr.contains("--set"), "{sets:?}: {}", r.stderr);
    }
}

#[test]
fn regression_sweep_range_in_two_units_is_refused() {
    // 1mm:0.002m:3 was read as 1 mm to 0.002 mm
    let d = dir("sweep-units");
    let args = vec![
        "sweep".to_string(),
        "-s".into(),
        "/nonexistent/zz.toml".into(),
        "--set=lt=1mm:0.002m:3".into(),
        format!("--out={}", d.join("out").display()),
    ];
    let r = run_cli(&args);
    assert_eq!(r.code, Some(1), "{}", r.stderr);
    assert!(
        r.stderr.contains("--set") && r.stderr.contains("different units"),
        "{}",
        r.stderr
    );
}
