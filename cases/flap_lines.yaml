# Probes for cases/flap.yaml (a flap hinged 0.1 m above the bed, first-order regular wave
# H = 0.06 m, T = 1.2 s on 0.6 m): run `post cases/flap_lines.yaml`.
# Coordinates: x = 0 at the paddle's face at rest, z = 0 on the flat bed's surface, still water at z = 0.6 m.
# The wave is regular: the zero-crossing statistics compare with the paddle's H and T over
# each gauge's steady window (after the 2.4 s ramp and the front; a short run: skipped, warned).
times: {from: 0}
interp:
  threshold: 0.5
  surface_threshold: 0.5
  step_dp: 0.25
  crossing: first
probes:
  - name: gauges
    kind: elevation
    x_range: [1, 5]
    spacing: 1
  - name: surface
    kind: elevation
    x_range: [0.3, 5.5]
    spacing: 0.02
  # a vertical line 1 m from the flap
  - name: vertical_1m
    kind: vertical
    x: [1.0]
    z_range: [0, 0.7]
    spacing: 0.01
    variables: [u, w, p]
waves:
  probes: gauges
  window: steady
  crossing: down
