# A floating box in the paper's flume (cases/flume.yaml): a rectangular pontoon 1 m long and
# 0.5 m high, of density 500 kg/m^3 (so it floats with half its height, 0.25 m, under water;
# the density is relative to the model water it displaces, so its mass is 250.111 kg/m, not
# 500 x 0.5 = 250: the weakly compressible water is 0.09 % denser than rho0 over the draft),
# moored by nothing, in the regular wave of the paper. It surges, heaves and pitches freely
# (docs/physics.md §6.7); the solver writes its motion every gauge interval to
# gauges/bodies.csv (centre x, z, angle and their rates) and the fluid's loads on it to
# gauges/forces.csv. Run:
#   gencase cases/floating_box.yaml && solver out/floating_box && post cases/floating_box_lines.yaml
# The box is a named body (docs/case_format.md, `flume.bodies`): gencase fills it with moving
# boundary particles and leaves the flume's water out of it. Floating bodies need DBC (the
# default) and do not touch walls: keep the box clear of the bed and the beach (nothing stops
# it from drifting onto them; over tmax = 20 s its drift is a fraction of a metre).
name: floating_box
dp: 0.02
constants:
  cfl: 0.1
  alpha: 0.01
run:
  tmax: 20.0
  tout: 0.1
gauges:
  interval: 0.005
  elevation: [2.0, 4.0, 5.0, 5.5, 7.5, 8.5]
flume:
  depth: 1.4
  flat_length: 11.0
  beach: {slope: 0.1, length: 17.0}
  paddle:
    height: 2.0
    wave: {height: 0.2, period: 1.31, order: 2, phase: 0.0, ramp_periods: 1.0}
  bodies:
    - name: pontoon
      box: {min: [6.0, 1.15], max: [7.0, 1.65]}
      motion: floating
      density: 500.0
      # the defaults, written out: the centroid, the inertia of the mass spread as the model
      # water's (26.0544 kg m^2/m, about m (L^2 + H^2) / 12), every degree of freedom free
      dofs: [surge, heave, pitch]
