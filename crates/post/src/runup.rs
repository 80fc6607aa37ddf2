//! Run-up on a plane slope (docs/physics.md §9.10): each frame's shoreline, the highest point
//! the water body reaches along the slope, found from the fluid particles that wet the slope's
//! surface and joined to the water without a gap (splashes left out); the run-up R above the
//! still water; Synolakis' (1987) law for a non-breaking solitary wave and his breaking
//! criterion.

/// A plane slope rising landward (+x) from its toe.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slope {
    /// The toe `[x, z]` [m].
    pub toe: [f64; 2],
    /// Rise/run (0.1 for 1:10).
    pub slope: f64,
}

impl Slope {
    /// Distance [m] of the point `p` above the slope's surface, along its normal (negative
    /// below it).
    pub fn normal_distance(&self, p: [f64; 2]) -> f64 {
        let (dx, dz) = (p[0] - self.toe[0], p[1] - self.toe[1]);
        (dz - self.slope * dx) / (1.0 + self.slope * self.slope).sqrt()
    }
    /// Distance [m] of the point `p`'s foot on the surface from the toe, up the slope.
    pub fn along(&self, p: [f64; 2]) -> f64 {
        let (dx, dz) = (p[0] - self.toe[0], p[1] - self.toe[1]);
        (dx + self.slope * dz) / (1.0 + self.slope * self.slope).sqrt()
    }
    /// x [m] where the surface reaches the height `z` [m].
    pub fn x_at(&self, z: f64) -> f64 {
        self.toe[0] + (z - self.toe[1]) / self.slope
    }
}

/// The shoreline rule's settings, in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShorelineRule {
    /// The slope.
    pub slope: Slope,
    /// A fluid particle wets the slope when its normal distance from the surface is at most
    /// this [m] (either side: one pushed into the wall still wets it).
    pub band: f64,
    /// Wetting particles further apart than this along the slope [m] are not joined.
    pub gap: f64,
    /// The particle spacing [m]: the water reaches dp/2 above the highest particle's centre.
    pub dp: f64,
}

/// One frame's shoreline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shoreline {
    /// The highest level the water reaches on the slope, z of the highest joined wetting
    /// particle plus dp/2 [m].
    pub z: f64,
    /// Where the slope's surface reaches that level [m].
    pub x: f64,
    /// The highest joined wetting particle `[x, z]` [m].
    pub particle: [f64; 2],
}

/// The shoreline among the fluid particles at `pos` [m]: the wetting particles (within
/// `band` of the surface, at or above the toe along the slope) ordered up the slope form a
/// chain from the toe while each is within `gap` of the one before; the chain's last
/// particle is the shoreline's. None when no wetting particle lies within `gap` of the toe
/// (the toe is dry). Particles further up, across a wider gap, are splashes and left out.
pub fn shoreline(pos: &[[f64; 2]], rule: &ShorelineRule) -> Option<Shoreline> {
    let s = &rule.slope;
    let mut wet: Vec<(f64, [f64; 2])> = pos
        .iter()
        .filter(|p| s.normal_distance(**p).abs() <= rule.band)
        .map(|p| (s.along(*p), *p))
        .filter(|(a, _)| *a >= 0.0)
        .collect();
    wet.sort_by(|a, b| a.0.total_cmp(&b.0));
    let first = wet.first()?;
    if first.0 > rule.gap {
        return None;
    }
    let mut last = *first;
    for w in &wet[1..] {
        if w.0 - last.0 > rule.gap {
            break;
        }
        last = *w;
    }
    let z = last.1[1] + 0.5 * rule.dp;
    Some(Shoreline {
        z,
        x: s.x_at(z),
        particle: last.1,
    })
}

/// Synolakis' (1987) run-up law for a non-breaking solitary wave of height H on still water
/// of depth d, climbing a plane beach of slope `slope` (rise/run): R/d =
/// 2.831 sqrt(cot beta) (H/d)^(5/4).
pub fn synolakis_runup(h_over_d: f64, slope: f64) -> f64 {
    2.831 * (1.0 / slope).sqrt() * h_over_d.powf(1.25)
}

/// Synolakis' (1987) criterion: a solitary wave breaks on the run-up (or the run-down) of a
/// plane beach of slope `slope` when H/d exceeds 0.818 (cot beta)^(-10/9); below it the law
/// of [`synolakis_runup`] applies.
pub fn breaking_limit(slope: f64) -> f64 {
    0.818 * (1.0 / slope).powf(-10.0 / 9.0)
}

/// The shoreline over the frames.
#[derive(Debug, Clone, PartialEq)]
pub struct RunupSeries {
    /// Output times [s].
    pub times: Vec<f64>,
    /// Each frame's shoreline (None: the toe was dry).
    pub shore: Vec<Option<Shoreline>>,
    /// The still-water level R is measured from [m].
    pub still_level: f64,
}

impl RunupSeries {
    /// R [m] at frame `i` (NaN without a shoreline).
    pub fn runup(&self, i: usize) -> f64 {
        self.shore[i].map_or(f64::NAN, |s| s.z - self.still_level)
    }
    /// The largest R [m] and its frame's index (None without any shoreline).
    pub fn max(&self) -> Option<(f64, usize)> {
        (0..self.times.len())
            .map(|i| (self.runup(i), i))
            .filter(|(r, _)| r.is_finite())
            .max_by(|a, b| a.0.total_cmp(&b.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DP: f64 = 0.01;

    fn rule() -> ShorelineRule {
        ShorelineRule {
            slope: Slope {
                toe: [2.0, 0.0],
                slope: 0.1,
            },
            band: 2.0 * DP,
            gap: 2.0 * 1.2 * 2f64.sqrt() * DP,
            dp: DP,
        }
    }

    /// Fluid on a lattice of spacing DP over the flat bed from x = 0 and up the slope, below
    /// `surface` (z), at least dp/2 above the bed's and the slope's surface.
    fn water(surface: f64) -> Vec<[f64; 2]> {
        let s = rule().slope;
        let mut pos = Vec::new();
        for i in 0..((4.0 / DP) as usize) {
            for k in 0..((surface / DP) as usize + 1) {
                let p = [(i as f64 + 0.5) * DP, (k as f64 + 0.5) * DP];
                if p[1] < surface && s.normal_distance(p) >= 0.5 * DP && p[1] >= 0.5 * DP {
                    pos.push(p);
                }
            }
        }
        pos
    }

    #[test]
    fn still_water_on_the_slope_has_its_shoreline_at_the_still_level() {
        let d = 0.1;
        let pos = water(d);
        let sh = shoreline(&pos, &rule()).expect("the toe is wet");
        // the shoreline of still water at z = d lies at x = 2 + d / 0.1 = 3 m
        assert!((sh.z - d).abs() <= DP, "z {} against {d}", sh.z);
        assert!((sh.x - 3.0).abs() <= DP / 0.1, "x {}", sh.x);
    }

    #[test]
    fn a_splash_up_the_slope_is_left_out_and_a_joined_film_is_not() {
        let d = 0.1;
        let mut pos = water(d);
        let base = shoreline(&pos, &rule()).unwrap();
        // a lone particle resting on the slope 0.3 m further up: a splash
        let s = rule().slope;
        let up = s.x_at(d + 0.03);
        pos.push([up, s.toe[1] + s.slope * (up - s.toe[0]) + 0.5 * DP]);
        // and one flying above the slope's surface, outside the band
        pos.push([base.x + 0.05, d + 0.2]);
        let sh = shoreline(&pos, &rule()).unwrap();
        assert_eq!(sh, base);
        // a film of particles one dp apart from the shoreline up to the splash joins it
        let mut x = base.particle[0];
        while x < up {
            x += DP;
            pos.push([x, s.toe[1] + s.slope * (x - s.toe[0]) + 0.5 * DP]);
        }
        let sh = shoreline(&pos, &rule()).unwrap();
        assert!(sh.z > d + 0.029, "the film's top {}", sh.z);
    }

    #[test]
    fn a_dry_toe_has_no_shoreline() {
        assert_eq!(shoreline(&[], &rule()), None);
        // a particle only high on the slope
        let s = rule().slope;
        assert_eq!(shoreline(&[[3.0, s.slope + 0.5 * DP]], &rule()), None);
    }

    #[test]
    fn synolakis_law_and_criterion_against_hand_values() {
        // 1:10, H/d = 0.05: 2.831 sqrt(10) 0.05^1.25 = 2.831 x 3.16228 x 0.0236435
        let r = synolakis_runup(0.05, 0.1);
        assert!((r - 0.211666).abs() < 1e-5, "{r}");
        // 1:19.85 (Synolakis' experiments), H/d = 0.0185: R/d = 0.08606
        let r = synolakis_runup(0.0185, 1.0 / 19.85);
        assert!((r - 0.086057).abs() < 1e-5, "{r}");
        // 0.818 x 10^(-10/9) = 0.063335
        assert!((breaking_limit(0.1) - 0.063335).abs() < 1e-5);
    }

    #[test]
    fn the_series_maximum_skips_frames_without_a_shoreline() {
        let at = |z: f64| {
            Some(Shoreline {
                z,
                x: 0.0,
                particle: [0.0, z],
            })
        };
        let s = RunupSeries {
            times: vec![0.0, 0.1, 0.2, 0.3],
            shore: vec![at(0.5), None, at(0.56), at(0.52)],
            still_level: 0.5,
        };
        let (r, i) = s.max().unwrap();
        assert!((r - 0.06).abs() < 1e-12 && i == 2);
        assert!(s.runup(1).is_nan());
    }
}
