# Probes for the flume with an absorbing paddle (cases/absorption.yaml): run
# `post cases/absorption_lines.yaml` after `gencase cases/absorption.yaml && solver`.
# The end wall reflects the waves; the two-gauge split (Goda & Suzuki) at x = 1.0 and 1.35 m
# gives the incident and the reflected wave, and with an absorbing paddle the incident wave
# keeps the target height instead of growing with each re-reflection. The window starts at
# 8 s, after the wall's reflection has come back to the paddle.
times: {from: 0}
probes:
  - name: gauges
    kind: elevation
    x: [1.0, 1.35, 2.0, 3.0]
  - name: surface
    kind: elevation
    x_range: [0.2, 4.5]
    spacing: 0.02
waves:
  probes: gauges
  window: [8, end]
  crossing: down
report:
  time: end
  x_range: [0.2, 4.5]
  gauges: gauges
  window: [8, end]
