# Probes for cases/solitary.yaml (a non-breaking solitary wave, H/d = 0.06 on 0.15 m, a 1:10
# beach from x = 0.45 m): run `post cases/solitary_lines.yaml`.
# Coordinates: x = 0 at the paddle's face at rest, z = 0 on the flat bed's surface, still water
# at z = 0.15 m; the still shoreline lies at x = 1.95 m.
# The wave is no regular one: there is no waves or report section (their targets and windows
# are a regular wave's); the gauges' series give the crest's height and arrival time (the
# celerity sqrt(g (d + H)) = 1.25 m/s), the surface line its shape on the beach, and the
# run-up section its shoreline over time and its maximum against Synolakis' (1987) law.
times: {from: 0}
interp:
  threshold: 0.5
  surface_threshold: 0.5
  step_dp: 0.25
  crossing: first
probes:
  # elevation gauges along the flat bed, at the toe and up the beach
  - name: gauges
    kind: elevation
    x: [0.2, 0.45, 0.9, 1.35, 1.8]
  # the surface from the paddle to past the still shoreline every 1 cm
  - name: surface
    kind: elevation
    x_range: [0.15, 2.2]
    spacing: 0.01
  # a vertical line through the flat bed's water, before the toe
  - name: mid_vertical
    kind: vertical
    x: [0.3]
    z_range: [0, 0.2]
    spacing: 0.005
    variables: [u, w, p]
# The run-up on the beach: the toe, the slope and the still water come from the case
# (case.yaml's beach and still_water_level), H from the paddle's solitary wave; each frame's
# shoreline goes to runup.csv, the maximum and Synolakis' law to summary.txt.
runup: {}
