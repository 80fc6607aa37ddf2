# Probes for cases/irregular.yaml (JONSWAP, Hs = 0.1 m, Tp = 1.3 s in the paper's flume):
# run `post cases/irregular_lines.yaml`.
# Coordinates: x = 0 at the paddle's face at rest, z = 0 on the flat bed's surface, still water at z = 1.4 m.
# The sea is irregular: post's zero-crossing statistics per gauge (H, T, crests) are given
# without a target (the paddle's Hs and Tp are no regular wave's H and T), and there is no
# report section (it compares with a regular wave). Times relative to the run's end fit a
# short test run too: a window the run does not reach is skipped with a warning.
times: {from: 0}
interp:
  threshold: 0.5
  surface_threshold: 0.5
  step_dp: 0.25
  crossing: first
probes:
  # elevation gauges along the flat bed, every 2 m from x = 2 to 10 m
  - name: gauges
    kind: elevation
    x_range: [2, 10]
    spacing: 2
  # the surface along the flat bed every 5 cm
  - name: surface
    kind: elevation
    x_range: [0.5, 10.5]
    spacing: 0.05
waves:
  probes: gauges
  window: [8, end]                # after the ramp (2.6 s) and the slowest components' travel
  crossing: down
