# Probes for the caisson (cases/caisson.yaml): run `post cases/caisson_lines.yaml` after
# `gencase cases/caisson.yaml && solver out/caisson`. The wave reflects from the caisson's
# face at x = 8 m; Mansard & Funke's three-gauge split of the gauges at x = 5.0, 5.6 and 6.5 m
# gives the reflection coefficient over 12-20 s (after the reflected wave is back at the
# gauges, before it returns from the paddle). The loads are in gauges/forces.csv.
times: {from: 0}
probes:
  - name: gauges
    kind: elevation
    x: [5.0, 5.6, 6.5]
  - name: surface
    kind: elevation
    x_range: [0.2, 7.9]
    spacing: 0.02
waves:
  probes: gauges
  window: [12, end]
  crossing: down
  reflection: {x: [5.0, 5.6, 6.5], band: [0.5, 1.5]}
