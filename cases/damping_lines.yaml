# Probes for the flume with a damping zone (cases/damping.yaml): run `post cases/damping_lines.yaml`
# after `gencase cases/damping.yaml && solver`. The report's two-gauge reflection analysis
# (Goda & Suzuki) over the gauges at x = 1.0 and 1.35 m gives Kr, the reflected wave's height
# over the incident one's; its window starts at 8 s, after the waves reflected by the zone and
# the wall (if any) have come back to the gauges.
times: {from: 0}
probes:
  - name: gauges
    kind: elevation
    x: [1.0, 1.35, 2.0]
  - name: surface
    kind: elevation
    x_range: [0.2, 4.5]
    spacing: 0.02
waves:
  probes: gauges
  window: [8, end]
  crossing: down
  # Mansard & Funke's three-gauge split (for irregular waves; for this regular wave it agrees
  # with the report's two-gauge Kr at the wave's frequency)
  reflection: {x: [1.0, 1.35, 2.0], band: [0.5, 1.5]}
report:
  time: end
  x_range: [0.2, 2.6]
  gauges: gauges
  window: [8, end]
