//! The host mirrors of the WGSL structs in `shaders/common.wgsl` (same field order, 4-byte
//! scalars, `#[repr(C)]`), and the conversions between f64 positions and cell + f32 offset.

use crate::step::{Consts, Grid, SimParams};
use bytemuck::{Pod, Zeroable};
use flume_core::case::{BoundaryCondition, DensityDiffusion, Slip};
use flume_core::particles::Kind;

/// Tag value of a fluid particle (the top two bits of `tag`).
pub const FLUID: u32 = 0;
/// Tag value of a fixed boundary particle.
pub const FIXED: u32 = 1;
/// Tag value of a moving boundary particle.
pub const MOVING: u32 = 2;
/// Tag value of a removed fluid particle.
pub const REMOVED: u32 = 3;
/// The id bits of `tag`.
pub const ID_MASK: u32 = 0x3fff_ffff;

/// `Consts.boundary` of DBC (WGSL `BC_DBC`).
pub const BC_DBC: u32 = 0;
/// `Consts.boundary` of mDBC (WGSL `BC_MDBC`).
pub const BC_MDBC: u32 = 1;
/// `Consts.slip` of [`Slip::Wall`] (WGSL `SLIP_WALL`).
pub const SLIP_WALL: u32 = 0;
/// `Consts.slip` of [`Slip::NoSlip`] (WGSL `SLIP_NO_SLIP`).
pub const SLIP_NO_SLIP: u32 = 1;
/// `Consts.slip` of [`Slip::FreeSlip`] (WGSL `SLIP_FREE_SLIP`).
pub const SLIP_FREE_SLIP: u32 = 2;

/// The tag of a particle: `id | kind << 30`.
pub fn tag(id: u32, kind: Kind) -> u32 {
    let k = match kind {
        Kind::Fluid => FLUID,
        Kind::Fixed => FIXED,
        Kind::Moving => MOVING,
    };
    (id & ID_MASK) | (k << 30)
}

/// The kind bits of a tag.
pub fn tag_kind(tag: u32) -> u32 {
    tag >> 30
}

/// The run's constants (WGSL `Consts`): [`crate::step::Consts`] and the GPU's own, in WGSL order.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
#[allow(missing_docs)]
pub struct ConstsUniform {
    pub alpha_d: f32,
    pub grad_coef: f32,
    pub inv_h: f32,
    pub support2: f32,
    pub eta2: f32,
    pub mass: f32,
    pub visc: f32,
    pub cell: f32,
    pub ddt: f32,
    pub rho0: f32,
    pub kg: f32,
    pub inv_gamma: f32,
    pub b: f32,
    pub gamma7: u32,
    pub gamma: f32,
    pub diffusion: u32,
    pub nx: i32,
    pub nz: i32,
    pub max_cell_x: i32,
    pub max_cell_z: i32,
    pub max_off_x: f32,
    pub max_off_z: f32,
    pub drho_min: f32,
    pub drho_max: f32,
    pub g: f32,
    pub removed_key: u32,
    pub boundary: u32,
    pub slip: u32,
    pub mdbc_clone: u32,
    pub dp: f32,
    pub lam: f32,
    pub shift_a: f32,
    pub shift_surface: f32,
    pub lam_form: u32,
    pub damp_start: f32,
    pub damp_inv_len: f32,
    pub damp_rate: f32,
    pub kgc_lo: f32,
    pub kgc_hi: f32,
    pub _c6: u32,
}

impl ConstsUniform {
    /// The constants of `p` on the grid `grid`: the passes' f32 constants from
    /// [`Consts::new`] (the CPU backend's, bit for bit), the rest from `p` and `grid`.
    pub fn new(p: &SimParams, grid: &Grid) -> Self {
        let c = Consts::new(p, grid);
        let k = c.kernel;
        let span = [
            p.domain.max[0] - p.domain.min[0],
            p.domain.max[1] - p.domain.min[1],
        ];
        let (mcx, mox) = grid.split(span[0]);
        let (mcz, moz) = grid.split(span[1]);
        Self {
            alpha_d: k.alpha_d,
            grad_coef: k.grad_coef,
            inv_h: k.inv_h,
            support2: c.support2,
            eta2: c.eta2,
            mass: c.mass,
            visc: c.visc,
            cell: c.cell,
            ddt: c.ddt,
            rho0: c.rho0,
            kg: c.kg,
            inv_gamma: c.inv_gamma,
            b: p.b as f32,
            gamma7: (p.gamma == 7.0) as u32,
            gamma: p.gamma as f32,
            diffusion: match p.diffusion {
                DensityDiffusion::None => 0,
                DensityDiffusion::Molteni => 1,
                DensityDiffusion::Fourtakas => 2,
                DensityDiffusion::FourtakasFull => 3,
            },
            nx: grid.nx as i32,
            nz: grid.nz as i32,
            max_cell_x: mcx,
            max_cell_z: mcz,
            max_off_x: mox,
            max_off_z: moz,
            drho_min: (p.rho_min - p.rho0) as f32,
            drho_max: (p.rho_max - p.rho0) as f32,
            g: p.g as f32,
            removed_key: (2 * grid.nx * grid.nz) as u32,
            boundary: match p.boundary {
                BoundaryCondition::Dbc => BC_DBC,
                BoundaryCondition::Mdbc => BC_MDBC,
            },
            slip: match p.slip {
                Slip::Wall => SLIP_WALL,
                Slip::NoSlip => SLIP_NO_SLIP,
                Slip::FreeSlip => SLIP_FREE_SLIP,
            },
            mdbc_clone: (p.mdbc_form == flume_core::case::MdbcForm::Clone) as u32,
            dp: p.dp as f32,
            lam: c.lam,
            shift_a: c.shift_a,
            shift_surface: c.shift_surface,
            lam_form: c.lam_form as u32,
            damp_start: c.damp_start,
            damp_inv_len: c.damp_inv_len,
            damp_rate: c.damp_rate,
            kgc_lo: c.kgc_lo,
            kgc_hi: c.kgc_hi,
            _c6: 0,
        }
    }
}

/// What changes per step (WGSL `Step`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, Pod, Zeroable)]
#[allow(missing_docs)]
pub struct StepUniform {
    pub dt: f32,
    pub half_dt: f32,
    pub n_slots: u32,
    pub n_alive: u32,
    pub half_cell: i32,
    pub half_off: f32,
    pub half_vel: f32,
    /// The paddle's velocity at t, the state's time (mDBC's wall velocity before the predictor).
    pub start_vel: f32,
    pub full_cell: i32,
    pub full_off: f32,
    pub full_vel: f32,
    /// The paddle's acceleration at t and at t + dt/2 (mDBC's `clone` form).
    pub start_acc: f32,
    pub half_acc: f32,
    /// 1 for a flap (docs/physics.md §8.6.2): then `half_off`/`full_off` carry its angle [rad],
    /// `half_vel`/`full_vel` its angular velocity [rad/s] and the cells are 0; 0 for a piston.
    pub flap: u32,
    /// The flap's hinge as cell + offset (0 for a piston).
    pub hinge_cx: i32,
    pub hinge_cz: i32,
    pub hinge_ox: f32,
    pub hinge_oz: f32,
    /// A flap's angle at t [rad] (mDBC rotates its normals by it before the predictor; 0 for a
    /// piston).
    pub start_off: f32,
    /// The settling's relaxation rate [1/s] (docs/physics.md §5.4; 0 outside the settling).
    pub settle_rate: f32,
    pub _p7: u32,
    pub _p8: u32,
    pub _p9: u32,
    pub _p10: u32,
}

/// Which half step a pass serves (WGSL `Stage`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, Pod, Zeroable)]
pub struct StageUniform {
    /// 0: predictor, 1: corrector.
    pub stage: u32,
    /// Padding to 16 bytes.
    pub _p: [u32; 3],
}

/// One particle (WGSL `Particle`, 80 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, Pod, Zeroable)]
#[allow(missing_docs)]
pub struct Particle {
    pub cell: [i32; 2],
    pub off: [f32; 2],
    pub vel: [f32; 2],
    /// rho - rho0 [kg/m^3].
    pub rho: f32,
    pub tag: u32,
    pub pre_cell: [i32; 2],
    pub pre_off: [f32; 2],
    pub pre_vel: [f32; 2],
    pub pre_rho: f32,
    pub _pad: u32,
    pub rest_cell: [i32; 2],
    pub rest_off: [f32; 2],
}

/// A removal record (WGSL `Record`, 32 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, Pod, Zeroable)]
#[allow(missing_docs)]
pub struct Record {
    pub id: u32,
    pub reason: u32,
    pub cell: [i32; 2],
    pub off: [f32; 2],
    pub rho: f32,
    pub _pad: u32,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// (name, offset, size) of each named field of a host struct, in declaration order.
    macro_rules! host_fields {
        ($t:ty; $($f:ident),* $(,)?) => {{
            let z = <$t as Zeroable>::zeroed();
            vec![$((
                stringify!($f).to_string(),
                std::mem::offset_of!($t, $f) as u32,
                std::mem::size_of_val(&z.$f) as u32,
            )),*]
        }};
    }

    /// (name, offset, size) of each field of the WGSL struct `name` not starting with `_`
    /// (padding), and the struct's size.
    fn wgsl_fields(
        module: &naga::Module,
        layouter: &naga::proc::Layouter,
        name: &str,
    ) -> (Vec<(String, u32, u32)>, u32) {
        let (_, ty) = module
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some(name))
            .unwrap_or_else(|| panic!("no struct {name} in the WGSL"));
        let naga::TypeInner::Struct { members, span } = &ty.inner else {
            panic!("{name} is not a struct");
        };
        let fields = members
            .iter()
            .filter_map(|m| {
                let n = m.name.clone().unwrap_or_default();
                (!n.starts_with('_')).then(|| (n, m.offset, layouter[m.ty].size))
            })
            .collect();
        (fields, *span)
    }

    /// Every host mirror has its WGSL struct's fields by name, in the same order, at the same
    /// offsets and with the same sizes, and the same total size (naga's layout of the structs in
    /// `shaders/common.wgsl` and `shaders/remove.wgsl`).
    #[test]
    fn struct_layouts_match_wgsl_by_name() {
        let src = crate::equations::integration::gpu::REMOVE_SOURCE;
        let module = naga::front::wgsl::parse_str(src).expect("remove.wgsl parses");
        let mut layouter = naga::proc::Layouter::default();
        layouter.update(module.to_ctx()).expect("layout");
        let cases = [
            (
                "Consts",
                host_fields!(ConstsUniform; alpha_d, grad_coef, inv_h, support2, eta2, mass,
                    visc, cell, ddt, rho0, kg, inv_gamma, b, gamma7, gamma, diffusion, nx, nz,
                    max_cell_x, max_cell_z, max_off_x, max_off_z, drho_min, drho_max, g,
                    removed_key, boundary, slip, mdbc_clone, dp, lam, shift_a, shift_surface,
                    lam_form, damp_start, damp_inv_len, damp_rate, kgc_lo, kgc_hi),
                std::mem::size_of::<ConstsUniform>(),
            ),
            (
                "Step",
                host_fields!(StepUniform; dt, half_dt, n_slots, n_alive, half_cell, half_off,
                    half_vel, start_vel, full_cell, full_off, full_vel, start_acc, half_acc, flap,
                    hinge_cx, hinge_cz, hinge_ox, hinge_oz, start_off, settle_rate),
                std::mem::size_of::<StepUniform>(),
            ),
            (
                "Stage",
                host_fields!(StageUniform; stage),
                std::mem::size_of::<StageUniform>(),
            ),
            (
                "Particle",
                host_fields!(Particle; cell, off, vel, rho, tag, pre_cell, pre_off, pre_vel,
                    pre_rho, rest_cell, rest_off),
                std::mem::size_of::<Particle>(),
            ),
            (
                "Record",
                host_fields!(Record; id, reason, cell, off, rho),
                std::mem::size_of::<Record>(),
            ),
        ];
        for (name, host, host_size) in cases {
            let (wgsl, span) = wgsl_fields(&module, &layouter, name);
            assert_eq!(
                host, wgsl,
                "{name}: host fields (name, offset, size) against WGSL"
            );
            assert_eq!(host_size as u32, span, "{name}: size");
        }
    }

    /// The sizes the buffers are allocated with (`gpu::setup`) and the WGSL strides.
    #[test]
    fn struct_sizes_match_wgsl() {
        assert_eq!(std::mem::size_of::<ConstsUniform>(), 160);
        assert_eq!(std::mem::size_of::<StepUniform>(), 96);
        assert_eq!(std::mem::size_of::<StageUniform>(), 16);
        assert_eq!(std::mem::size_of::<Particle>(), 80);
        assert_eq!(std::mem::size_of::<Record>(), 32);
    }
}
