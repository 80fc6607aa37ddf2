# Probes for cases/solitary.yaml (a solitary wave H/d = 0.2 on 0.5 m, a 1:10 beach from
# x = 8 m): run `post cases/solitary_lines.yaml`.
# Coordinates: x = 0 at the paddle's face at rest, z = 0 on the flat bed's surface, still water at z = 0.5 m.
# The wave is no regular one: there is no waves or report section (their targets and windows
# are a regular wave's); the gauges' series give the crest's height and arrival time (the
# celerity sqrt(g (d + H)) = 2.43 m/s), the surface line its shape and its run-up on the beach.
times: {from: 0}
interp:
  threshold: 0.5
  surface_threshold: 0.5
  step_dp: 0.25
  crossing: first
probes:
  # elevation gauges every 1.5 m along the flat bed and up the beach
  - name: gauges
    kind: elevation
    x_range: [1, 10]
    spacing: 1.5
  # the surface from the paddle to the beach's top every 5 cm
  - name: surface
    kind: elevation
    x_range: [0.5, 15.5]
    spacing: 0.05
  # a vertical line through the flat bed's water half way along
  - name: mid_vertical
    kind: vertical
    x: [4.0]
    z_range: [0, 0.7]
    spacing: 0.02
    variables: [u, w, p]
