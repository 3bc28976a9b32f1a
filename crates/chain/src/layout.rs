//! Indexing of shells and tubes (spec section 4).
//!
//! Shells `s = 0..N-1` (the spec's `j = s + 1`). Tube `t = 0..=N` lies left
//! of shell `t` and right of shell `t - 1`: tube 0 is in front of the first
//! shell, tube N behind the last. A tube is
//! * `Enclosed`: a closed air volume obeying Boyle's law,
//!   `V_t = V0 + dV~(u_t) - dV~(u_{t-1})` with `dV~(u) = dV(u) - dV(u^0)`
//!   measured from each shell's initial state (so every tube holds `p_atm`
//!   in the initial configuration; for the spec's cases this is exactly its
//!   convention, including the sealed end of a backward wave);
//! * `Vented`: held at atmospheric pressure;
//! * `Driven`: the inlet, at the prescribed pressure history;
//! * `Unused`: beside a prescribed (kinematically driven) shell, where the
//!   pressure does not matter.

use crate::params::{Direction, Excitation, Outlet};

/// Role of one tube.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TubeKind {
    /// Boyle's law
    Enclosed,
    /// dp = 0
    Vented,
    /// prescribed inlet pressure
    Driven,
    /// irrelevant (beside the prescribed shell)
    Unused,
}

/// Which shells are integrated and what each tube is.
#[derive(Debug, Clone)]
pub struct Layout {
    /// number of shells
    pub n: usize,
    /// index of the kinematically prescribed shell, if any
    pub prescribed: Option<usize>,
    /// integrated shells in increasing order (always contiguous:
    /// `first_free..first_free + n_free()`)
    pub free: Vec<usize>,
    /// first integrated shell
    pub first_free: usize,
    /// kind of tubes 0..=N
    pub tubes: Vec<TubeKind>,
}

impl Layout {
    /// Layout for `n` shells.
    pub fn new(n: usize, direction: Direction, excitation: &Excitation, outlet: Outlet) -> Self {
        let outlet_kind = match outlet {
            Outlet::Vented => TubeKind::Vented,
            Outlet::Sealed => TubeKind::Enclosed,
        };
        let mut tubes = vec![TubeKind::Enclosed; n + 1];
        let (inlet, far) = match direction {
            Direction::Forward => (0, n),
            Direction::Backward => (n, 0),
        };
        let prescribed = match excitation {
            Excitation::Tanh { .. } => {
                tubes[inlet] = TubeKind::Unused;
                tubes[far] = outlet_kind;
                Some(match direction {
                    Direction::Forward => 0,
                    Direction::Backward => n - 1,
                })
            }
            Excitation::Pressure { .. } => {
                tubes[inlet] = TubeKind::Driven;
                tubes[far] = outlet_kind;
                None
            }
            Excitation::None => {
                tubes[0] = outlet_kind;
                tubes[n] = outlet_kind;
                None
            }
        };
        let free: Vec<usize> = (0..n).filter(|&s| Some(s) != prescribed).collect();
        Layout {
            n,
            prescribed,
            first_free: free.first().copied().unwrap_or(0),
            free,
            tubes,
        }
    }

    /// Number of integrated shells.
    pub fn n_free(&self) -> usize {
        self.free.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forward_tanh() {
        let l = Layout::new(
            4,
            Direction::Forward,
            &Excitation::Tanh { f: 1.0, t0: 0.0 },
            Outlet::Vented,
        );
        assert_eq!(l.prescribed, Some(0));
        assert_eq!(l.free, vec![1, 2, 3]);
        assert_eq!(l.first_free, 1);
        use TubeKind::*;
        assert_eq!(l.tubes, vec![Unused, Enclosed, Enclosed, Enclosed, Vented]);
    }

    #[test]
    fn backward_pressure_sealed() {
        let l = Layout::new(
            3,
            Direction::Backward,
            &Excitation::Pressure {
                dp: 1.0,
                start: 0.0,
                duration: 1.0,
            },
            Outlet::Sealed,
        );
        assert_eq!(l.prescribed, None);
        assert_eq!(l.free, vec![0, 1, 2]);
        use TubeKind::*;
        assert_eq!(l.tubes, vec![Enclosed, Enclosed, Enclosed, Driven]);
    }
}
