//! How finely a figure is computed ([`Detail`]) and what drawing it left
//! behind ([`Made`]: the image files, the captions drawn into them and a
//! few key numbers, which `shellwave reproduce` puts on its index page).

use std::path::{Path, PathBuf};

use anyhow::Result;
use plot::{Figure, Waterfall};
use serde::{Deserialize, Serialize};
use shell::mesh::shell::ShellMeshParams;
use shell::shells::DoubleShellParams;

/// The study's grids and meshes ([`Detail::Full`]) or a coarse version of
/// everything ([`Detail::Quick`], `shellwave reproduce --quick`): coarser
/// FE meshes, smaller maps, fewer and shorter kink runs. The array figures
/// (8, 9, 12, 14) are cheap and identical in both.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Detail {
    /// The figures as documented.
    #[default]
    Full,
    /// A coarse smoke version (minutes, not tens of minutes).
    Quick,
}

impl Detail {
    /// `Quick` if `quick`, else `Full` (the `--quick` flags).
    pub fn from_quick(quick: bool) -> Self {
        if quick {
            Self::Quick
        } else {
            Self::Full
        }
    }

    /// Mesh of the single-shell figures (1; maps 2 and 6).
    pub fn single_mesh(self) -> ShellMeshParams {
        match self {
            Self::Full => ShellMeshParams::default(),
            Self::Quick => ShellMeshParams {
                n_along: 16,
                n_through: 2,
                ..ShellMeshParams::default()
            },
        }
    }

    /// Mesh of each half of the double-shell figures (3, 5; maps 4 and 6).
    pub fn double_mesh(self) -> ShellMeshParams {
        let full = DoubleShellParams::default().mesh;
        match self {
            Self::Full => full,
            Self::Quick => ShellMeshParams {
                n_along: 12,
                n_through: 2,
                ..full
            },
        }
    }

    /// `"32x4"`: a mesh as the captions write it (record names use
    /// [`ShellMeshParams::tag`]).
    pub fn mesh_text(m: &ShellMeshParams) -> String {
        format!("{}x{}", m.n_along, m.n_through)
    }

    /// Picks the full or the quick value.
    pub fn pick<T>(self, full: T, quick: T) -> T {
        match self {
            Self::Full => full,
            Self::Quick => quick,
        }
    }

    /// Suffix of record folders that depend on the detail (`""`, `"-quick"`).
    pub fn suffix(self) -> &'static str {
        self.pick("", "-quick")
    }

    /// Shells of the kink runs of figures 11 and 13.
    pub fn kink_shells(self) -> usize {
        self.pick(500, 150)
    }

    /// Drive rates of figure 11, 1/s.
    pub fn kink_rates(self) -> Vec<f64> {
        self.pick(super::KINK_RATES.to_vec(), vec![12.0, 40.0, 135.0])
    }

    /// Drive rates of figure 11's FE panel, 1/s: fast enough to launch
    /// pulses above E_min on the FE tables.
    pub fn fe_kink_rates(self) -> Vec<f64> {
        self.pick(super::FE_KINK_RATES.to_vec(), vec![800.0, 3200.0])
    }

    /// Drive rates of figure 13, 1/s.
    pub fn nstop_rates(self) -> Vec<f64> {
        self.pick(super::NSTOP_RATES.to_vec(), vec![18.0, 40.0, 90.0])
    }

    /// Damping values of figure 13, kg/s.
    pub fn nstop_betas(self) -> Vec<f64> {
        self.pick(super::NSTOP_BETAS.to_vec(), vec![0.05, 0.2])
    }
}

/// What drawing one figure wrote.
#[derive(Debug, Clone, Default, Serialize)]
pub struct Made {
    /// Image files (PNG and SVG of each panel or plot).
    pub files: Vec<PathBuf>,
    /// Captions (or titles) of the images, in drawing order.
    pub captions: Vec<String>,
    /// Key numbers behind the figure, by name.
    pub numbers: serde_json::Map<String, serde_json::Value>,
}

impl Made {
    /// Draws one figure and keeps its caption.
    pub fn draw(&mut self, fig: &Figure, stem: &Path) -> Result<()> {
        self.keep_caption(fig);
        self.files.extend(plot::render(fig, stem)?);
        Ok(())
    }

    /// Draws figures as panels of one image and keeps their captions.
    pub fn draw_grid(
        &mut self,
        figs: &[Figure],
        cols: usize,
        title: Option<&str>,
        stem: &Path,
    ) -> Result<()> {
        for f in figs {
            self.keep_caption(f);
        }
        self.files
            .extend(plot::render_grid(figs, cols, title, stem)?);
        Ok(())
    }

    /// Draws a waterfall plot and keeps its title.
    pub fn draw_waterfall(&mut self, w: &Waterfall, stem: &Path) -> Result<()> {
        self.captions.push(w.title.clone());
        self.files.extend(plot::render_waterfall(w, stem)?);
        Ok(())
    }

    /// Records a key number.
    pub fn number(&mut self, name: &str, value: impl Serialize) {
        if let Ok(v) = serde_json::to_value(value) {
            self.numbers.insert(name.to_string(), v);
        }
    }

    /// Adds the files, captions and numbers of another part.
    pub fn extend(&mut self, other: Made) {
        self.files.extend(other.files);
        self.captions.extend(other.captions);
        self.numbers.extend(other.numbers);
    }

    fn keep_caption(&mut self, fig: &Figure) {
        let text = match &fig.caption {
            Some(c) => format!("{}: {c}", fig.title),
            None => fig.title.clone(),
        };
        self.captions.push(text);
    }
}
