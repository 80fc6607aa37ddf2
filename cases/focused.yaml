# A focused wave group (NewWave, Tromans et al. 1991; docs/physics.md §8.6.5): the linear
# components of a JONSWAP spectrum (Tp = 1.2 s, gamma 3.3) with their phases chosen so that
# their crests meet at x = 5 m, t = 10 s, where linear theory puts a crest of A = 0.06 m (the
# group's height 2A = 0.12 m). Still water 0.5 m on an 8 m flat bed ending in a 1:10 beach.
# Nonlinearity moves the focus a little downstream and later and raises the crest above A.
# gencase writes the paddle's signal to <case>/paddle_signal.csv. Probes: cases/focused_lines.yaml.
name: focused
dp: 0.02
constants:
  cfl: 0.2
  alpha: 0.01
run:
  tmax: 14.0
  tout: 0.05
gauges:
  interval: 0.01
  elevation: [1.0, 3.0, 4.0, 5.0, 6.0, 7.0]
flume:
  depth: 0.5
  flat_length: 8.0
  beach: {slope: 0.1, length: 8.0}
  paddle:
    height: 0.9
    wave:
      kind: focused
      spectrum: jonswap
      amplitude: 0.06
      tp: 1.2
      gamma: 3.3
      components: 64
      focus_x: 5.0
      focus_t: 10.0
      duration: 14.0
      ramp: 1.0
