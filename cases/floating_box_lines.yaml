# Probes for the floating box (cases/floating_box.yaml): run `post cases/floating_box_lines.yaml`
# after `gencase cases/floating_box.yaml && solver out/floating_box`. The incident wave at the
# gauges before the box, the transmitted wave behind it, and the free surface along the flat
# part of the flume; the box's own motion is in gauges/bodies.csv.
times: {from: 0}
probes:
  - name: gauges
    kind: elevation
    x: [4.0, 5.0, 5.5, 7.5, 8.5]
  - name: surface
    kind: elevation
    x_range: [0.2, 5.9]
    spacing: 0.02
waves:
  probes: gauges
  window: [8, end]
  crossing: down
