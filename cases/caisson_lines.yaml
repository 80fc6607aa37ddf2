# Probes for the caisson (cases/caisson.yaml): run `post cases/caisson_lines.yaml` after
# `gencase cases/caisson.yaml && solver out/caisson`. The wave reflects from the caisson's
# face at x = 8 m; Mansard & Funke's three-gauge split of the gauges at x = 5.0, 5.6 and 6.5 m
# gives the reflection coefficient over 12-20 s (after the reflected wave is back at the
# gauges, before it returns from the paddle). The loads are in gauges/forces.csv; post
# analyses them per wave over the same window (loads.csv: mean, max, F1/3, amplitude; plots of
# Fx, Fz and the moment with the peaks marked), with the pressure sensors on the caisson's
# seaward face (x = 8 m, from the bed to 1.8 m; offsets from the caisson's centre (8.5, 1))
# integrated into a second estimate of Fx (face_p_force.csv).
times: {from: 0}
probes:
  - name: gauges
    kind: elevation
    x: [5.0, 5.6, 6.5]
  - name: surface
    kind: elevation
    x_range: [0.2, 7.9]
    spacing: 0.02
  - name: face_p
    kind: face
    body: caisson
    start: [-0.5, -1.0]
    end: [-0.5, 0.8]
    spacing: 0.01
waves:
  probes: gauges
  window: [12, end]
  crossing: down
  reflection: {x: [5.0, 5.6, 6.5], band: [0.5, 1.5]}
loads: {window: [12, end], smooth: 0.05}
