# Probes for cases/focused.yaml (a NewWave group focused at x = 5 m, t = 10 s, linear crest
# A = 0.06 m on 0.5 m): run `post cases/focused_lines.yaml`.
# Coordinates: x = 0 at the paddle's face at rest, z = 0 on the flat bed's surface, still water at z = 0.5 m.
# The group is no regular wave: there is no waves or report section. The gauges' series show
# the group gathering towards the focus; the surface line its shape at the focus time; the
# vertical line at the focus the crest's velocities.
times: {from: 0}
interp:
  threshold: 0.5
  surface_threshold: 0.5
  step_dp: 0.25
  crossing: first
probes:
  # elevation gauges along the flat bed, the focus among them
  - name: gauges
    kind: elevation
    x: [1.0, 3.0, 4.0, 5.0, 6.0, 7.0]
  # the surface from the paddle to the beach's toe every 5 cm
  - name: surface
    kind: elevation
    x_range: [0.5, 8.0]
    spacing: 0.05
  # a vertical line through the focus
  - name: focus_vertical
    kind: vertical
    x: [5.0]
    z_range: [0, 0.65]
    spacing: 0.02
    variables: [u, w, p]
