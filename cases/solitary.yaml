# A solitary wave, H/d = 0.2, made by Goring's (1978) piston trajectory (docs/physics.md
# §8.6.4) on 0.5 m of still water; it runs 8 m along the flat bed and up a 1:10 beach.
# c = sqrt(g (d + H)) = 2.43 m/s: the crest passes the paddle's rest position at t0 = 2.0 s
# and reaches the beach's toe at about 5.3 s. Probes: cases/solitary_lines.yaml.
name: solitary
dp: 0.02
constants:
  cfl: 0.1
  alpha: 0.01
run:
  tmax: 10.0
  tout: 0.05
gauges:
  interval: 0.01
  elevation: [1.0, 2.5, 4.0, 5.5, 7.0, 8.5, 10.0]
flume:
  depth: 0.5
  flat_length: 8.0
  beach: {slope: 0.1, length: 8.0}
  paddle:
    height: 0.9
    wave:
      kind: solitary
      height: 0.1
