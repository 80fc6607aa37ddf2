//! Case files the tests share, as a user writes them; each test fills in what it varies.

/// The small dam break: a 0.1 m square of water at the left of a tank 0.8 m long and 0.3 m
/// high (at dp 0.005 m 400 fluid particles), coefsound 20 and cfl 0.2 with the `constants`
/// entries after them; `settings` the top-level lines (run, gauges) before the geometry.
pub fn dam_break(name: &str, dp: f64, constants: &str, settings: &str) -> String {
    format!(
        "
name: {name}
dp: {dp}
constants: {{coefsound: 20, cfl: 0.2{constants}}}
{settings}geometry:
  fluid:
    - box: {{min: [0, 0], max: [0.1, 0.1]}}
  walls:
    - polyline: [[0, 0.3], [0, 0], [0.8, 0], [0.8, 0.3]]
"
    )
}

/// A flume at dp 0.02 m: `depth` of water over `flat_length` of flat bed up to an end wall (a
/// beach of no length), a piston 0.5 m high making `wave` (the wave's flow map); `settings`
/// the top-level lines (constants, run, gauges) before the flume. It ends with the paddle's
/// block: more paddle lines (indented 4) or top-level lines may follow.
pub fn walled_flume(
    name: &str,
    settings: &str,
    depth: f64,
    flat_length: f64,
    wave: &str,
) -> String {
    format!(
        "
name: {name}
dp: 0.02
{settings}flume:
  depth: {depth}
  flat_length: {flat_length}
  beach: {{slope: 0.1, length: 0}}
  paddle:
    height: 0.5
    wave: {wave}
"
    )
}
