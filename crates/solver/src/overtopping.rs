//! Overtopping sections (`gauges.overtopping`, docs/physics.md §9.8): the fluid volume per metre
//! width that crosses a vertical section at x above z_min, counted on the host from the fluid
//! particles the gauges read back at each sample (both backends alike). A particle crosses when
//! its side of the section (x < x_s or x >= x_s) differs from its side at the previous sample
//! and it is above z_min now; it counts its volume m / rho, positive towards +x. The discharge
//! is the volume counted since the last sample over the time since it.

use crate::step::backend::HostParticles;
use flume_core::case::OvertoppingSection;

/// Side of a section: not seen yet, upstream (x < x_s) or downstream.
const UNSEEN: u8 = 0;
const UP: u8 = 1;
const DOWN: u8 = 2;

/// The count of one section.
#[derive(Debug, Clone)]
pub struct Section {
    spec: OvertoppingSection,
    /// Each particle's side at the previous sample, by id.
    side: Vec<u8>,
    /// The cumulative volume [m^3/m].
    pub volume: f64,
}

/// One sample of a section: the discharge since the previous sample (None at the first) and
/// the cumulative volume.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Discharge per metre width [m^2/s].
    pub q: Option<f64>,
    /// Cumulative volume per metre width [m^3/m].
    pub volume: f64,
}

impl Section {
    /// A section over particles with ids below `ids`.
    pub fn new(spec: OvertoppingSection, ids: usize) -> Self {
        Self {
            spec,
            side: vec![UNSEEN; ids],
            volume: 0.0,
        }
    }

    /// The cumulative volume [m^3/m] and each particle's side at the last sample, by id (for a
    /// checkpoint).
    pub fn state(&self) -> (f64, &[u8]) {
        (self.volume, &self.side)
    }

    /// Continues from [`Section::state`] (a restart).
    pub fn restore(&mut self, volume: f64, side: &[u8]) {
        self.volume = volume;
        self.side = side.to_vec();
    }

    /// Counts the crossings since the last call from the fluid particles `fluid` (mass `mass`
    /// each); `dt` is the time since the last call (None at the first).
    pub fn sample(&mut self, fluid: &HostParticles, mass: f64, dt: Option<f64>) -> Sample {
        let s = &fluid.set;
        let mut crossed = 0.0;
        for i in 0..s.len() {
            let id = s.id[i] as usize;
            if id >= self.side.len() {
                self.side.resize(id + 1, UNSEEN);
            }
            let now = if s.pos[i][0] < self.spec.x { UP } else { DOWN };
            let before = self.side[id];
            if before != UNSEEN && before != now && s.pos[i][1] > self.spec.z_min {
                let v = mass / s.rho[i] as f64;
                crossed += if now == DOWN { v } else { -v };
            }
            self.side[id] = now;
        }
        self.volume += crossed;
        Sample {
            q: dt.filter(|d| *d > 0.0).map(|d| crossed / d),
            volume: self.volume,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use flume_core::particles::Kind;

    fn at(xs: &[(f64, f64)]) -> HostParticles {
        let mut h = HostParticles::default();
        for (i, &(x, z)) in xs.iter().enumerate() {
            h.push([x, z], [0.0; 2], 1000.0, Kind::Fluid, i as u32, 0.0);
        }
        h
    }

    /// Two particles cross downstream above z_min, one below it, one back upstream: the
    /// volume is (2 - 1) m / rho, the discharge that over the interval.
    #[test]
    fn counts_signed_crossings_above_z_min() {
        let spec = OvertoppingSection { x: 1.0, z_min: 0.5 };
        let mut s = Section::new(spec, 4);
        let first = s.sample(
            &at(&[(0.9, 0.6), (0.95, 0.7), (0.9, 0.2), (1.1, 0.8)]),
            1.0,
            None,
        );
        assert_eq!(
            first,
            Sample {
                q: None,
                volume: 0.0
            }
        );
        let next = s.sample(
            &at(&[(1.05, 0.6), (1.02, 0.7), (1.1, 0.2), (0.99, 0.8)]),
            1.0,
            Some(0.5),
        );
        assert!((next.volume - 1e-3).abs() < 1e-15, "{next:?}");
        assert!((next.q.unwrap() - 2e-3).abs() < 1e-15);
    }
}
