# An irregular sea in the paper's flume (cases/flume.yaml: piston paddle, 11 m flat bed, 1:10
# beach 17 m long, still water 1.4 m): JONSWAP, Hs = 0.1 m, Tp = 1.3 s, gamma 3.3, 64
# components between 0.5/Tp and 2.5/Tp (df = 0.024 Hz: the signal repeats after 41.6 s), random
# phases from seed 1, 40 s of signal with 2.6 s ramps at both ends (docs/physics.md §8.6.3).
# gencase writes the paddle's signal to <case>/paddle_signal.csv and the resolved components to
# case.yaml. Probes: cases/irregular_lines.yaml.
name: irregular
dp: 0.02
constants:
  cfl: 0.1
  alpha: 0.01
  density_diffusion: none
run:
  tmax: 40.0
  tout: 0.1
gauges:
  interval: 0.02
  elevation: [2.0, 4.0, 6.0, 8.0, 10.0]
flume:
  depth: 1.4
  flat_length: 11.0
  beach: {slope: 0.1, length: 17.0}
  paddle:
    height: 2.0
    wave:
      kind: irregular
      spectrum: jonswap
      hs: 0.1
      tp: 1.3
      gamma: 3.3
      components: 64
      seed: 1
      spacing: equal_frequency
      duration: 40.0
      ramp: 2.6
      # second_order: true  # the subharmonic correction against spurious free long waves
      #                     (docs/physics.md §8.6.8; at most 200 components)
