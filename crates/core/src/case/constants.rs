//! The `constants:` section: physical and numerical constants, the density diffusion and
//! boundary-condition choices, with their defaults and checks.

use super::checks::{check_non_negative, check_positive};
use crate::error::CaseError;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Density diffusion term in the continuity equation (docs/physics.md §4.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DensityDiffusion {
    /// No diffusion (the paper's setting).
    #[default]
    None,
    /// Molteni & Colagrossi (2009); none for fluid particles with boundary neighbours.
    Molteni,
    /// Fourtakas et al. (2019); none for fluid particles with boundary neighbours.
    Fourtakas,
    /// Fourtakas et al. (2019), keeping the fluid-fluid part next to walls.
    FourtakasFull,
}

/// The viscosity term of the momentum equation (docs/physics.md §4.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Viscosity {
    /// Monaghan's artificial viscosity alone (strength `alpha`).
    #[default]
    Artificial,
    /// A laminar viscosity `nu` in the form of Monaghan, Cleary & Gingold (the artificial
    /// viscosity's form on every pair, with alpha c0 h = 8 nu), which damps waves at the rate
    /// of a viscous fluid with a free surface; plus the artificial term where `alpha` > 0.
    Laminar,
    /// A laminar viscosity `nu` in the form of Lo & Shao (2002), DualSPHysics' `laminar`; next
    /// to a free surface it damps waves about half as much as a fluid of viscosity `nu`.
    LaminarLoShao,
}

/// Particle shifting (docs/physics.md §5.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Shifting {
    /// No shifting.
    #[default]
    None,
    /// Fickian shifting (Lind et al. 2012, with Skillen et al. 2013's coefficient): particles
    /// move down the gradient of their concentration, along the surface only where they are at
    /// the free surface.
    Fickian,
}

/// The correction of the pressure term's kernel gradient (docs/physics.md §4.1.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GradientCorrection {
    /// The plain kernel gradient (the paper's).
    #[default]
    None,
    /// Bonet & Lok's (1999) kernel gradient correction in its symmetric form: the pressure
    /// term's gradient multiplied by the mean of the two particles' correction matrices,
    /// blended towards the identity where a particle's support is truncated.
    Kgc,
}

/// Physical and numerical constants, defaults in docs/physics.md §1.3.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Constants {
    /// A named set of scheme constants for the keys this section does not give
    /// (docs/physics.md §1.4).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub preset: Option<super::preset::Preset>,
    /// Gravity magnitude [m/s^2], acting in -z.
    pub g: f64,
    /// Reference density [kg/m^3].
    pub rho0: f64,
    /// Tait exponent.
    pub gamma: f64,
    /// c0 = coefsound sqrt(g hswl).
    pub coefsound: f64,
    /// h = coefh sqrt(2) dp (default 1.2 unless `hdp` is given).
    pub coefh: Option<f64>,
    /// h = hdp dp (alternative to coefh).
    pub hdp: Option<f64>,
    /// Courant number.
    pub cfl: f64,
    /// Artificial viscosity alpha (fluid-fluid and fluid-boundary pairs); it applies with either
    /// `viscosity` (set it to 0 for the laminar term alone).
    pub alpha: f64,
    /// The physical viscosity term: `artificial` (alpha alone, the paper's), `laminar` or
    /// `laminar_lo_shao`.
    pub viscosity: Viscosity,
    /// Kinematic viscosity nu [m^2/s] of the laminar term (water's 1e-6 by default).
    pub nu: f64,
    /// Particle shifting: none (the paper's) or fickian.
    pub shifting: Shifting,
    /// Fickian shifting's coefficient A in D = A h |v| dt.
    pub shifting_coef: f64,
    /// Fickian shifting: the position divergence below which a particle is at the free surface
    /// (and is shifted along the surface only).
    pub shifting_surface: f64,
    /// The pressure term's kernel gradient: plain (`none`, the paper's) or corrected (`kgc`).
    pub gradient_correction: GradientCorrection,
    /// The correction's blend `[lo, hi]`: a particle whose matrix M has its least eigenvalue
    /// at or above `hi` is corrected in full, at or below `lo` not at all (1 inside a full
    /// support, about 0.5 at the free surface).
    pub kgc_blend: [f64; 2],
    /// Density diffusion: none, molteni, fourtakas, fourtakas_full.
    pub density_diffusion: DensityDiffusion,
    /// Density diffusion coefficient delta.
    pub delta: f64,
    /// Still-water depth for c0 [m]; default the flume's depth, or the fluid's height.
    pub hswl: Option<f64>,
    /// Boundary condition: dynamic (dbc, the paper's) or modified dynamic (mdbc).
    pub boundary: BoundaryCondition,
    /// mDBC: how boundary particles' velocity is set.
    pub slip: Slip,
    /// mDBC: how the ghost node's density reaches the boundary particle.
    pub mdbc_form: MdbcForm,
}

/// The boundary condition (docs/physics.md §6; English et al. 2022 for mDBC).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BoundaryCondition {
    /// Dynamic boundary conditions: boundary particles obey continuity, density clamped to rho0.
    #[default]
    Dbc,
    /// Modified DBC: boundary density from a ghost node mirrored across the interface.
    Mdbc,
}

/// How mDBC carries the ghost node's value to the boundary particle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MdbcForm {
    /// English et al. (2022): the ghost's density and its gradient by the corrected
    /// interpolation, extrapolated to the particle along the fitted gradient.
    #[default]
    Extrapolated,
    /// As DualSPHysics 5.4 reformulated it: only the ghost's corrected density (where the
    /// system's scaled condition number is at most 50 and the kernel sum at least 0.1, else
    /// Shepard's), its pressure carried to the particle along the wall's momentum gradient
    /// rho0 (g - a_wall) . n. No fitted gradient is extrapolated, which keeps thin water (the
    /// swash on a beach) from giving the wall runaway densities.
    Clone,
}

/// mDBC slip modes (DualSPHysics' numbering 1, 2, 3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Slip {
    /// Boundary velocity = the wall's or paddle's velocity.
    #[default]
    Wall,
    /// No slip: v_b = 2 v_wall - v_ghost.
    NoSlip,
    /// Free slip: the ghost's tangential velocity, the normal component mirrored.
    FreeSlip,
}

impl Default for Constants {
    fn default() -> Self {
        Self {
            preset: None,
            g: 9.81,
            rho0: 1000.0,
            gamma: 7.0,
            coefsound: 10.0,
            coefh: None,
            hdp: None,
            cfl: 0.1,
            alpha: 0.01,
            viscosity: Viscosity::Artificial,
            nu: 1.0e-6,
            shifting: Shifting::None,
            shifting_coef: 2.0,
            shifting_surface: 1.5,
            gradient_correction: GradientCorrection::None,
            kgc_blend: [0.5, 0.75],
            density_diffusion: DensityDiffusion::None,
            delta: 0.1,
            hswl: None,
            boundary: BoundaryCondition::Dbc,
            slip: Slip::Wall,
            mdbc_form: MdbcForm::default(),
        }
    }
}

impl Constants {
    /// The coefficient of h = coefh sqrt(2) dp the case asks for: `coefh`, else the one `hdp`
    /// implies, else the default 1.2.
    pub fn resolved_coefh(&self) -> f64 {
        match (self.coefh, self.hdp) {
            (Some(v), _) => v,
            (None, Some(hdp)) => hdp / std::f64::consts::SQRT_2,
            (None, None) => 1.2,
        }
    }

    /// Checks the constants' values (the fields' paths start with `constants.`). Whether both
    /// `coefh` and `hdp` are given is not checked here: the resolved case holds both.
    pub fn validate(&self, file: &Path, text: &str) -> Result<(), CaseError> {
        let positive = |field: &str, v: f64| check_positive(file, text, field, v);
        positive("constants.g", self.g)?;
        positive("constants.rho0", self.rho0)?;
        positive("constants.gamma", self.gamma)?;
        positive("constants.coefsound", self.coefsound)?;
        positive("constants.cfl", self.cfl)?;
        if let Some(v) = self.coefh {
            positive("constants.coefh", v)?;
        }
        if let Some(v) = self.hdp {
            positive("constants.hdp", v)?;
        }
        if let Some(v) = self.hswl {
            positive("constants.hswl", v)?;
        }
        check_non_negative(file, text, "constants.alpha", self.alpha)?;
        check_non_negative(file, text, "constants.nu", self.nu)?;
        check_non_negative(file, text, "constants.shifting_coef", self.shifting_coef)?;
        check_positive(
            file,
            text,
            "constants.shifting_surface",
            self.shifting_surface,
        )?;
        check_non_negative(file, text, "constants.delta", self.delta)?;
        let [lo, hi] = self.kgc_blend;
        if !(lo.is_finite() && hi.is_finite() && 0.0 <= lo && lo < hi) {
            return Err(CaseError::at_field(
                file,
                text,
                "constants.kgc_blend",
                format!("needs 0 <= lo < hi (least eigenvalues of the correction matrix, 1 in a full support), got [{lo}, {hi}]"),
            ));
        }
        Ok(())
    }
}
