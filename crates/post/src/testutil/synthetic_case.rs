//! A resolved case built in code, for the crate's unit tests (`testutil`), its integration
//! tests and its bench example (which include this file with `#[path]`); it uses only
//! flume_core, so it compiles in each of them.

use flume_core::case::{BoxSpec, CaseFile, Constants, GaugeSpec, RunSettings};
use flume_core::resolve::{
    Counts, Derived, Estimates, CONVENTIONS, RESOLVED_FORMAT, RESOLVED_VERSION,
};
use flume_core::ResolvedCase;

/// A resolved case with spacing `dp`, still water `depth`, coefh 1.2 and `domain`, that
/// passes [`ResolvedCase::validate`]: its counts say one fluid particle (set the frames' own
/// counts before saving it for a program to read).
pub fn case(dp: f64, depth: f64, domain: BoxSpec) -> ResolvedCase {
    let mut constants = Constants {
        coefh: Some(1.2),
        hswl: Some(depth),
        ..Default::default()
    };
    let cf = CaseFile {
        name: "synthetic".into(),
        output: None,
        dp,
        constants: constants.clone(),
        run: RunSettings::default(),
        gauges: GaugeSpec::default(),
        flume: None,
        geometry: None,
        domain: Some(domain),
        damping: None,
    };
    let derived = Derived::compute(&cf, 1.2, depth);
    constants.hdp = Some(derived.hdp);
    ResolvedCase {
        format: RESOLVED_FORMAT.into(),
        version: RESOLVED_VERSION,
        name: "synthetic".into(),
        source: "synthetic.yaml".into(),
        dp,
        constants,
        derived,
        run: RunSettings::default(),
        gauges: GaugeSpec::default(),
        domain,
        paddle: None,
        still_water_level: Some(depth),
        damping: None,
        bodies: Vec::new(),
        beach: None,
        counts: Counts {
            fluid: 1,
            fixed: 0,
            moving: 0,
            total: 1,
        },
        estimates: Estimates::compute(0, &RunSettings::default()),
        particles: "initial.vtk".into(),
        conventions: CONVENTIONS.into(),
    }
}
