# A flat flume that ends in a vertical wall behind a damping zone: the regular waves the piston
# makes run into the zone and die out there instead of reflecting from the wall
# (docs/physics.md §8.7). Still water 0.25 m, H = 0.05 m, T = 1.0 s (linear wavelength 1.31 m,
# kd = 1.2); the zone rises from x = 2.6 m (no damping) to the wall at x = 4.6 m (full damping),
# one and a half wavelengths. The gauges at x = 1.0 and 1.35 m (0.27 wavelengths apart) split
# the incident and the reflected wave (run `post cases/damping_lines.yaml`): without the zone
# the wall reflects nearly all of the wave.
name: damping
dp: 0.02
constants:
  alpha: 0.01
  cfl: 0.2
run: {tmax: 14.0, tout: 0.05}
gauges:
  interval: 0.02
  elevation: [1.0, 1.35, 2.0]
flume:
  depth: 0.25
  flat_length: 4.6
  beach: {slope: 0.1, length: 0.0}   # no beach: the flat bed ends in the end wall
  paddle:
    height: 0.4
    wave: {height: 0.05, period: 1.0, order: 2, ramp_periods: 2.0}
damping:
  x: [2.6, 4.6]
  strength: 10.0
