# Active absorption at the piston (docs/physics.md §8.8): a flat flume that ends in a vertical
# wall, which reflects the waves back to the paddle. The paddle absorbs them: its velocity is
# corrected from the elevation it measures half a depth in front of its face, so the flume
# holds the incident wave and the wall's reflection and nothing re-reflected. Still water
# 0.25 m, H = 0.05 m, T = 1.0 s (linear wavelength 1.31 m, kd = 1.2), the wall at x = 4.6 m.
# Compare `cases/damping.yaml`, where a damping zone in front of the wall takes the waves out
# instead. Probes: cases/absorption_lines.yaml.
name: absorption
dp: 0.02
constants:
  alpha: 0.01
  cfl: 0.2
run: {tmax: 20.0, tout: 0.1}
gauges:
  interval: 0.02
  elevation: [1.0, 1.35, 2.0, 3.0]
flume:
  depth: 0.25
  flat_length: 4.6
  beach: {slope: 0.1, length: 0.0}   # no beach: the flat bed ends in the end wall
  paddle:
    height: 0.45
    wave: {height: 0.05, period: 1.0, order: 2, ramp_periods: 2.0}
    absorption: {}                    # the defaults: offset d/2, interval T/50, drift 5 T
