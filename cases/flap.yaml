# A flap wavemaker hinged 0.1 m above the bed (the wall below the hinge is fixed), making a
# first-order regular wave H = 0.06 m, T = 1.2 s on 0.6 m of still water through Biesel's
# transfer function (docs/physics.md §8.6.2); a 6 m flat bed and a 1:10 beach. Probes:
# cases/flap_lines.yaml.
name: flap
dp: 0.01
constants:
  cfl: 0.1
  alpha: 0.01
run:
  tmax: 12.0
  tout: 0.1
gauges:
  interval: 0.01
  elevation: [1.0, 2.0, 3.0, 4.0, 5.0]
flume:
  depth: 0.6
  flat_length: 6.0
  beach: {slope: 0.1, length: 8.0}
  paddle:
    kind: flap
    hinge: 0.1
    height: 1.0
    wave: {height: 0.06, period: 1.2, order: 1, ramp_periods: 2}
