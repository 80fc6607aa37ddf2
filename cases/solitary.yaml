# A non-breaking solitary wave, H/d = 0.06, made by Goring's (1978) piston trajectory
# (docs/physics.md §8.6.4) on 0.15 m of still water; it runs 0.45 m (3 depths) along the flat
# bed to the toe of a 1:10 beach at x = 0.45 m and runs up it. Synolakis' (1987) criterion
# puts breaking on 1:10 at H/d = 0.818 (cot beta)^(-10/9) = 0.0633: this wave stays under it,
# and his non-breaking law gives the maximum run-up R/d = 2.831 sqrt(cot beta) (H/d)^(5/4)
# = 0.266 (R = 0.040 m), which post reports beside the measured one (`runup:` in
# cases/solitary_lines.yaml; docs/physics.md §9.10).
# c = sqrt(g (d + H)) = 1.25 m/s; with xi_edge 3.0 (sech^2 3 = 1 % of H at the motion's ends)
# the crest passes the paddle's rest position at t0 = 1.73 s, the toe at 2.1 s and x = 1.8 m
# (near the still shoreline, x = 1.95 m) at 3.7 s; the run-up peaks at 4.1 s. dp = 0.003 m is gencase's coarsest for this
# wave (H = 3 dp): 23,744 particles, 63 min of solver on the shared 2-core VM; it measured
# R/d = 0.158, 0.59 of the law (docs/results/README.md, "Solitary wave run-up").
name: solitary
dp: 0.003
constants:
  cfl: 0.2
  alpha: 0.01
run:
  tmax: 5.2
  tout: 0.025
gauges:
  interval: 0.01
  elevation: [0.2, 0.45, 0.9, 1.35, 1.8]
flume:
  depth: 0.15
  flat_length: 0.45
  beach: {slope: 0.1, length: 2.0}
  paddle:
    height: 0.25
    wave:
      kind: solitary
      height: 0.009
      xi_edge: 3.0
