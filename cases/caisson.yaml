# A vertical breakwater (caisson) on the flat bed of the paper's flume (cases/flume.yaml): the
# regular wave reflects from its face, and the solver writes the loads on it every gauge
# interval to gauges/forces.csv (Fx, Fz per metre width, and the moment about its heel, the
# seaward foot). Run:
#   gencase cases/caisson.yaml && solver out/caisson && post cases/caisson_lines.yaml
# The caisson is a named body (docs/case_format.md, `flume.bodies`): gencase fills it with
# fixed boundary particles and leaves the flume's water out of it (the water behind it, on
# the flat bed and the beach, stays at rest). It stands on the bed, whose wall carries part of
# the corner at its foot: on still water that made the horizontal force 3.6 % low at
# dp / d = 0.05 (docs/physics.md §6.6).
name: caisson
dp: 0.02
constants:
  cfl: 0.1
  alpha: 0.01
run:
  tmax: 20.0
  tout: 0.1
gauges:
  interval: 0.005
  elevation: [2.0, 4.0, 5.0, 5.6, 6.5, 7.5]
  # the moment about the caisson's heel (its seaward foot); the default is its centre
  moments: [{body: caisson, about: [8.0, 0.0]}]
flume:
  depth: 1.4
  flat_length: 11.0
  beach: {slope: 0.1, length: 17.0}
  paddle:
    height: 2.0
    wave: {height: 0.2, period: 1.31, order: 2, phase: 0.0, ramp_periods: 1.0}
  bodies:
    - name: caisson
      box: {min: [8.0, 0.0], max: [9.0, 2.0]}
      motion: fixed
