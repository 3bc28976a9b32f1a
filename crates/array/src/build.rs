//! The FE array as one [`Problem`]: N shells, glued double shells (spec
//! 1.2) by default or single shells, each a full FE shell with its rim
//! held as the shell crate holds it, side by side along the tube axis
//! (`x` = each shell's `z`), and the air between them as [`GasChamber`]s.
//! Any shell the crate builds can sit in the array through a
//! [`Template`]: its problem, its two stable states, its pole cap and its
//! two faces.
//!
//! Orientation (spec 4): every shell starts in its down state (`u = 0`;
//! the double shell's pole at `-H_d`, pointing to `-x`; the single shell
//! inverted) and switches to the up state (`u = 2 H_d`; the single shell
//! as made, its cavity below). Shells `j = 0..N` (0-based here, 1-based in messages);
//! tube `j = 0..=N` lies below shell `j` and above shell `j - 1`: tube 0
//! is the inlet, tube N the outlet. A shell's lower face (`cavity`)
//! bounds the tube below it, its upper face (`upper`) the tube above it;
//! with `V_c = int pi r^2 dz` along a face (foot to pole), the tube below
//! gains `V_cavity` and the tube above loses `V_upper`, so tube `j` holds
//!
//! `V_j = V0 + [V_cavity,j - V_cavity,j(0)] - [V_upper,j-1 - V_upper,j-1(0)]`,
//!
//! the exact enclosed-volume functionals of its two faces. Closed tubes
//! obey Boyle's law (their pressures are unknowns, [`GasChamber`]); the
//! driven tube's pressure is the control of the problem; a vented end, or
//! the inlet under a prescribed pole motion, carries no load. One sparse
//! system holds every shell and tube: the tubes couple neighbouring
//! shells only through the rows of their pressures.

use chain::{Direction, Excitation, Outlet};
use shell::assembly::{Control, GasChamber};
use shell::dynamics::reference_volume;
use shell::mesh::shell::names;
use shell::mesh::Mesh;
use shell::shells::double::{double_names, DoubleShell, DoubleShellParams};
use shell::solver::NewtonParams;
use shell::{NeoHookean, Problem, SingleShell, SingleShellParams, State};

use crate::error::ArrayError;

/// What the array is made of and how it is driven (SI units).
#[derive(Debug, Clone, PartialEq)]
pub struct ArrayParams {
    /// Number of shells (>= 1).
    pub n: usize,
    /// Every shell.
    pub shell: ArrayShell,
    /// Tube length `L_t` between neighbouring shells (m).
    pub tube_length: f64,
    /// Tube radius `R` (m): `V0 = pi R^2 L_t`.
    pub tube_radius: f64,
    /// Atmospheric pressure (Pa).
    pub p_atm: f64,
    /// Density (kg/m^3); `None`: chosen so that one whole shell (dome and
    /// flange) weighs `shell_mass`.
    pub density: Option<f64>,
    /// Mass of one whole shell when the density is not given (kg).
    pub shell_mass: f64,
    /// Far end.
    pub outlet: Outlet,
    /// Which end is driven.
    pub direction: Direction,
    /// The drive.
    pub excitation: Excitation,
    /// Axial distance between the clamp planes of neighbouring shells (m),
    /// for the check that no two shells touch; `None`: no check. The study
    /// gives the tube volume `V0 = pi R^2 L_t`, not its fixtures: with the
    /// clamp planes `L_t` apart, a switched shell next to an unswitched one
    /// would overlap by `2 H_d - L_t` (about 1 mm at `L_t` = 28 mm), so the
    /// published arrays must have had more room than `L_t`.
    pub spacing: Option<f64>,
}

impl Default for ArrayParams {
    /// The study's array: 10 double shells, `L_t` = 28 mm, `R` = 25.4 mm,
    /// 30 g each, vented outlet, the 69 kPa, 100 ms pulse from the left.
    fn default() -> Self {
        Self {
            n: 10,
            shell: ArrayShell::default(),
            tube_length: 28e-3,
            tube_radius: 25.4e-3,
            p_atm: gas::P_ATM,
            density: None,
            shell_mass: 0.03,
            outlet: Outlet::Vented,
            direction: Direction::Forward,
            excitation: Excitation::Pressure {
                dp: 68_947.6,
                start: 0.0,
                duration: 0.1,
            },
            spacing: None,
        }
    }
}

/// The shell every place of the array holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ArrayShell {
    /// The glued double shell (the study's array).
    Double(DoubleShellParams),
    /// A single shell, rim as its support says.
    Single(SingleShellParams),
}

impl Default for ArrayShell {
    fn default() -> Self {
        Self::Double(DoubleShellParams::default())
    }
}

impl ArrayShell {
    /// `"double"` or `"single"`.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Double(_) => "double",
            Self::Single(_) => "single",
        }
    }
}

/// One shell as the array needs it: built once, replicated N times.
#[derive(Debug, Clone)]
pub struct Template {
    /// The shell alone, its supports fixed (any control).
    pub problem: Problem<NeoHookean>,
    /// The state it starts a forward wave in (`u = 0`).
    pub down: State,
    /// The other stable state (`u = 2 H_d`).
    pub up: State,
    /// Pole-cap nodes and weights: the pole coordinate `sum w u_z`.
    pub pole_nodes: Vec<usize>,
    /// Their weights (summing to one).
    pub pole_weights: Vec<f64>,
    /// Surface curve and radius (m) of the pole cap: the area mean of `u_z`
    /// over `r <= radius` of that curve is the pole coordinate and the
    /// prescribed motion (the exact cap, whatever the mesh).
    pub pole_cap: (&'static str, f64),
    /// Curve of the face toward the tube below (foot to pole).
    pub lower_face: &'static str,
    /// Curve of the face toward the tube above (foot to pole).
    pub upper_face: &'static str,
    /// Thickness of the clamped rim (m).
    pub rim_thickness: f64,
}

impl Template {
    /// The template of `shell`.
    pub fn new(shell: &ArrayShell, newton: &NewtonParams) -> Result<Self, ArrayError> {
        match shell {
            ArrayShell::Double(params) => {
                let mut one = DoubleShell::with_newton(*params, newton)?;
                let (up, down, _) = one.stable_states(newton)?;
                let cap = (double_names::BOND_CURVE, params.profile.thickness);
                let (pole_nodes, pole_weights) = one.problem.cap_weights(cap.0, cap.1)?;
                Ok(Self {
                    pole_nodes,
                    pole_weights,
                    problem: one.problem,
                    down,
                    up,
                    pole_cap: cap,
                    lower_face: double_names::CAVITY,
                    upper_face: double_names::UPPER,
                    rim_thickness: 2.0 * params.profile.thickness,
                })
            }
            ArrayShell::Single(params) => {
                let one = SingleShell::new(*params)?;
                let analysis = shell::AnalysisParams {
                    newton: *newton,
                    ..shell::AnalysisParams::default()
                };
                let search = shell::analysis::find_inverted_state(&one, &analysis);
                let down = search.state.ok_or_else(|| {
                    ArrayError::Input(format!(
                        "this single shell has no inverted state to start from ({:?}): it is \
                         not bistable",
                        search.verdict
                    ))
                })?;
                let cap = (names::CAVITY, params.profile.thickness);
                let (pole_nodes, pole_weights) = one.problem.cap_weights(cap.0, cap.1)?;
                Ok(Self {
                    pole_nodes,
                    pole_weights,
                    up: one.problem.reference_state(),
                    problem: one.problem,
                    down,
                    pole_cap: cap,
                    lower_face: names::CAVITY,
                    upper_face: names::OUTER_SURFACE,
                    rim_thickness: params.profile.thickness,
                })
            }
        }
    }

    /// The pole coordinate `sum w u_z` of `state`.
    pub fn pole(&self, state: &State) -> f64 {
        self.pole_nodes
            .iter()
            .zip(&self.pole_weights)
            .map(|(&a, &w)| w * state.displacement[a][1])
            .sum()
    }
}

/// Node sets of the template's fixed dofs (component 0 and 1).
const FIXED_R: &str = "array_fixed_r";
const FIXED_Z: &str = "array_fixed_z";

/// One shell's place in the array problem.
#[derive(Debug, Clone, PartialEq)]
pub struct ShellSlot {
    /// First node of the shell in the array mesh.
    pub node_offset: usize,
    /// Pole-cap nodes (array numbering) and weights: the pole height
    /// `sum w u_z` above the flat configuration.
    pub pole_nodes: Vec<usize>,
    /// Their weights.
    pub pole_weights: Vec<f64>,
    /// Curve names of the lower and upper faces.
    pub lower_face: String,
    /// Upper face.
    pub upper_face: String,
}

/// What each tube is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tube {
    /// Closed: Boyle's law, chamber `k` of the problem.
    Closed(usize),
    /// The driven inlet: its pressure is the control.
    Driven,
    /// Open to the atmosphere, or the inlet of a prescribed pole motion.
    Open,
}

/// The array, built.
#[derive(Debug, Clone)]
pub struct FeArray {
    /// The parameters it was built from.
    pub params: ArrayParams,
    /// All shells and tubes as one problem.
    pub problem: Problem<NeoHookean>,
    /// Its state at rest before the drive (every shell in its start state,
    /// every tube at `p_atm`).
    pub initial: State,
    /// Each shell.
    pub shells: Vec<ShellSlot>,
    /// Each tube `0..=N`.
    pub tubes: Vec<Tube>,
    /// Half travel `H_d` of one shell (m): half the distance between the
    /// pole coordinates of its two states.
    pub half_travel: f64,
    /// The pole coordinate of the down state (m): `u = pole - pole_down`.
    pub pole_down: f64,
    /// Density (kg/m^3).
    pub density: f64,
    /// Mass of one whole shell (kg).
    pub shell_mass: f64,
    /// Tube volume `V0` (m^3).
    pub tube_volume: f64,
    /// Total thickness of one shell's clamped rim (m): the shell pitch is
    /// `L_t` plus this.
    pub rim_thickness: f64,
    /// The driven shell of a prescribed pole motion.
    pub prescribed: Option<usize>,
    /// Angular frequency of one shell's lowest vibration about its start
    /// state, alone with no air (rad/s).
    pub shell_omega: f64,
}

fn check(name: &str, v: f64, ok: bool) -> Result<(), ArrayError> {
    if v.is_finite() && ok {
        Ok(())
    } else {
        Err(ArrayError::Input(format!("{name} = {v} is not valid")))
    }
}

impl ArrayParams {
    /// Checks the parameters, naming the first bad one.
    pub fn validate(&self) -> Result<(), ArrayError> {
        if self.n == 0 {
            return Err(ArrayError::Input(
                "the array needs at least one shell (n = 0)".into(),
            ));
        }
        check("tube length", self.tube_length, self.tube_length > 0.0)?;
        check("tube radius", self.tube_radius, self.tube_radius > 0.0)?;
        check("atmospheric pressure", self.p_atm, self.p_atm > 0.0)?;
        check("shell mass", self.shell_mass, self.shell_mass > 0.0)?;
        if let Some(d) = self.density {
            check("density", d, d > 0.0)?;
        }
        if let Some(d) = self.spacing {
            check("spacing", d, d > 0.0)?;
        }
        match self.excitation {
            Excitation::Pressure {
                dp,
                start,
                duration,
            } => {
                check("pulse pressure", dp, dp > -self.p_atm)?;
                check("pulse start", start, start >= 0.0)?;
                check("pulse duration", duration, duration > 0.0)?;
            }
            Excitation::Tanh { f, t0 } => {
                check("tanh steepness f", f, f > 0.0)?;
                check("tanh centre t0", t0, true)?;
                if self.n < 2 {
                    return Err(ArrayError::Input(
                        "a prescribed pole motion needs at least two shells".into(),
                    ));
                }
            }
            Excitation::None => {}
        }
        Ok(())
    }
}

/// The array mesh: `n` copies of `one`, names prefixed `s{j}/`, and each
/// upper face `upper` also reversed (`s{j}/upper_rev`, volume `-V_upper`).
fn replicate(one: &Mesh, upper: &str, n: usize) -> Mesh {
    let nn = one.nodes.len();
    let mut m = Mesh {
        nodes: Vec::with_capacity(n * nn),
        elements: Vec::with_capacity(n * one.elements.len()),
        node_sets: Default::default(),
        curves: Default::default(),
        element_reference: one.element_reference.as_ref().map(|_| Vec::new()),
    };
    for j in 0..n {
        let off = j * nn;
        m.nodes.extend(one.nodes.iter().copied());
        m.elements
            .extend(one.elements.iter().map(|e| e.map(|a| a + off)));
        if let (Some(all), Some(r)) = (m.element_reference.as_mut(), &one.element_reference) {
            all.extend(r.iter().copied());
        }
        for (name, set) in &one.node_sets {
            m.node_sets.insert(
                format!("s{j}/{name}"),
                set.iter().map(|a| a + off).collect(),
            );
        }
        for (name, curve) in &one.curves {
            m.curves.insert(
                format!("s{j}/{name}"),
                curve.iter().map(|seg| seg.map(|a| a + off)).collect(),
            );
        }
        let rev: Vec<[usize; 3]> = one
            .curve(upper)
            .iter()
            .rev()
            .map(|seg| [seg[2] + off, seg[1] + off, seg[0] + off])
            .collect();
        m.curves.insert(format!("s{j}/upper_rev"), rev);
    }
    m
}

impl FeArray {
    /// Which shell of a failed Newton solve is most out of balance: "; the
    /// largest residual, F N, is at shell j (node at r = .., z = .. mm)",
    /// shells counted from 1 at the inlet (`None` without a residual).
    pub fn where_out_of_balance(&self, failure: &shell::solver::NewtonFailure) -> Option<String> {
        let (i, g) = failure.worst(self.problem.free_displacements())?;
        let Some(shell::Unknown::Displacement { node, component }) = self.problem.locate(i) else {
            return None;
        };
        let j = self
            .shells
            .iter()
            .rposition(|s| s.node_offset <= node)
            .unwrap_or(0);
        let x = self.problem.mesh.nodes.get(node)?;
        Some(format!(
            "; the largest residual, {:.3e} N ({}), is at shell {} (node at r = {:.2} mm, z = {:.2} mm \
             of the reference)",
            g.abs(),
            if component == 0 { "radial" } else { "axial" },
            j + 1,
            x[0] * 1e3,
            x[1] * 1e3
        ))
    }

    /// Builds the array: one double shell (flattened, glued, its stable
    /// states found), replicated `n` times, with its tubes and drive.
    pub fn build(params: ArrayParams, newton: &NewtonParams) -> Result<Self, ArrayError> {
        params.validate()?;
        let one = Template::new(&params.shell, newton)?;
        let (up, down) = (&one.up, &one.down);
        let (pole_down, pole_up) = (one.pole(down), one.pole(up));
        let half_travel = 0.5 * (pole_up - pole_down);
        let n = params.n;
        let single = &one.problem;
        let vol = reference_volume(&single.mesh)?;
        let density = params.density.unwrap_or(params.shell_mass / vol);
        let shell_mass = density * vol;
        let alone = single.clone().with_pressure_control();
        let start_one = if params.direction == Direction::Backward {
            up
        } else {
            down
        };
        let shell_omega = shell::dynamics::lowest_mode(
            &alone,
            start_one,
            0.0,
            &shell::dynamics::MassMatrix::consistent(&alone, density)?,
        )?
        .omega();
        // the template's supports as two node sets, replicated with it
        let mut template_mesh = single.mesh.clone();
        for (name, comp) in [(FIXED_R, 0), (FIXED_Z, 1)] {
            let set = (0..template_mesh.nodes.len())
                .filter(|&a| single.equation(a, comp).is_none())
                .collect();
            template_mesh.node_sets.insert(name.to_string(), set);
        }
        let mesh = replicate(&template_mesh, one.upper_face, n);
        let nn = single.mesh.nodes.len();
        let mut fixed_names = Vec::new();
        for j in 0..n {
            for (set, comp) in [(FIXED_R, 0), (FIXED_Z, 1)] {
                fixed_names.push((format!("s{j}/{set}"), comp));
            }
        }
        let fixed: Vec<(&str, usize)> = fixed_names.iter().map(|(s, c)| (s.as_str(), *c)).collect();
        let backward = params.direction == Direction::Backward;
        let (first, last) = (0, n - 1);
        let driven_shell = if backward { last } else { first };
        let cavity_curve = if backward {
            format!("s{driven_shell}/upper_rev")
        } else {
            format!("s{driven_shell}/{}", one.lower_face)
        };
        let mut problem = Problem::new(mesh, single.material, &fixed, &cavity_curve)?;
        // the start state: every shell down (forward) or up (backward)
        let start = if backward { up } else { down };
        let mut initial = problem.reference_state();
        for j in 0..n {
            for a in 0..nn {
                initial.displacement[j * nn + a] = start.displacement[a];
            }
            let ne = start.element_pressure.len();
            for e in 0..ne {
                initial.element_pressure[j * ne + e] = start.element_pressure[e];
            }
        }
        let shells: Vec<ShellSlot> = (0..n)
            .map(|j| ShellSlot {
                node_offset: j * nn,
                pole_nodes: one.pole_nodes.iter().map(|a| a + j * nn).collect(),
                pole_weights: one.pole_weights.clone(),
                lower_face: format!("s{j}/{}", one.lower_face),
                upper_face: format!("s{j}/{}", one.upper_face),
            })
            .collect();
        // the tubes
        let inlet = if backward { n } else { 0 };
        let v0 =
            std::f64::consts::PI * params.tube_radius * params.tube_radius * params.tube_length;
        let mut tubes = vec![Tube::Open; n + 1];
        let mut prescribed = None;
        let mut chambers = 0;
        for (j, tube) in tubes.iter_mut().enumerate() {
            let role_inlet = j == inlet && !matches!(params.excitation, Excitation::None);
            let open_end = (j == 0 || j == n) && !role_inlet && params.outlet == Outlet::Vented;
            if role_inlet {
                match params.excitation {
                    Excitation::Pressure { .. } => *tube = Tube::Driven,
                    _ => *tube = Tube::Open,
                }
                continue;
            }
            if open_end {
                continue;
            }
            let mut faces = Vec::new();
            if j >= 1 {
                faces.push((shells[j - 1].upper_face.clone(), -1.0));
            }
            if j < n {
                faces.push((shells[j].lower_face.clone(), 1.0));
            }
            let here = problem.curves_volume(&faces, &initial);
            problem = problem.with_gas_chamber(GasChamber {
                name: format!("tube {j}"),
                faces,
                offset: v0 - here,
                air_volume: v0,
                atmospheric_pressure: params.p_atm,
            })?;
            *tube = Tube::Closed(chambers);
            chambers += 1;
        }
        initial.chamber_pressure = vec![0.0; chambers];
        problem = match params.excitation {
            Excitation::Pressure { .. } | Excitation::None => problem.with_pressure_control(),
            Excitation::Tanh { .. } => {
                prescribed = Some(driven_shell);
                problem.with_cap_mean_displacement_control(
                    &format!("s{driven_shell}/{}", one.pole_cap.0),
                    one.pole_cap.1,
                    1,
                )?
            }
        };
        if let Control::MeanDisplacement { nodes, .. } = problem.control() {
            if nodes.is_empty() {
                return Err(ArrayError::Input("the driven shell has no pole cap".into()));
            }
        }
        Ok(Self {
            rim_thickness: one.rim_thickness,
            params,
            problem,
            initial,
            shells,
            tubes,
            half_travel,
            pole_down,
            density,
            shell_mass,
            tube_volume: v0,
            prescribed,
            shell_omega,
        })
    }

    /// Pole coordinate of shell `j`, `sum w u_z` over its pole cap (m): the
    /// double shell's pole height above its flat configuration, the single
    /// shell's pole displacement from its natural state.
    pub fn pole_height(&self, j: usize, state: &State) -> f64 {
        let s = &self.shells[j];
        s.pole_nodes
            .iter()
            .zip(&s.pole_weights)
            .map(|(&a, &w)| w * state.displacement[a][1])
            .sum()
    }

    /// The chain's coordinate of shell `j`: `u = 0` in the down state,
    /// `2 H_d` in the up state (m).
    pub fn u(&self, j: usize, state: &State) -> f64 {
        self.pole_height(j, state) - self.pole_down
    }

    /// Shell `j`'s pole coordinate from the midpoint between its two
    /// states (m): its sign says which state's side the pole is on.
    pub fn from_midpoint(&self, j: usize, state: &State) -> f64 {
        self.u(j, state) - self.half_travel
    }

    /// Volume shell `j` has swept since `initial` (m^3): the mean of what
    /// its lower face added to the tube below and its upper face took from
    /// the tube above (equal for an incompressible shell with its rim
    /// fixed; nearly equal with the dilatation penalty), so that a mirror
    /// image sweeps the same.
    pub fn swept_volume(&self, j: usize, state: &State) -> f64 {
        let f = [
            (self.shells[j].lower_face.clone(), 0.5),
            (self.shells[j].upper_face.clone(), 0.5),
        ];
        self.problem.curves_volume(&f, state) - self.problem.curves_volume(&f, &self.initial)
    }

    /// Gauge pressure of every tube (Pa): closed tubes from the state, the
    /// driven one at `drive`, open ones zero.
    pub fn tube_pressures(&self, state: &State, drive: f64) -> Vec<f64> {
        self.tubes
            .iter()
            .map(|t| match t {
                Tube::Closed(k) => state.chamber_pressure[*k],
                Tube::Driven => drive,
                Tube::Open => 0.0,
            })
            .collect()
    }

    /// The gap between the faces of each interior tube along the axis (m):
    /// shell `j`'s lower pole above shell `j - 1`'s upper pole, with the
    /// clamp planes [`ArrayParams::spacing`] apart (empty when no spacing
    /// is given). Shells touch where it reaches zero.
    pub fn gaps(&self, state: &State) -> Vec<f64> {
        let Some(spacing) = self.params.spacing else {
            return Vec::new();
        };
        let pole_z = |curve: &str| -> f64 {
            let c = self.problem.mesh.curve(curve);
            c.last().map_or(0.0, |seg| {
                let a = seg[2];
                self.problem.mesh.nodes[a][1] + state.displacement[a][1]
            })
        };
        let pitch = spacing + self.rim_thickness;
        (1..self.params.n)
            .map(|j| {
                pitch + pole_z(&self.shells[j].lower_face) - pole_z(&self.shells[j - 1].upper_face)
            })
            .collect()
    }
}
