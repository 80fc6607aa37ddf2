# Waves overtopping a sloping dike: a 1:3 slope from the flat bed up to a level crest 0.17 m
# above the still water, 1 m long, open at its far end (the water that overtops runs off it and
# leaves the domain). The solver counts the volume that crosses the vertical section 0.2 m into
# the crest, above the crest, every gauge interval into gauges/overtopping.csv (the discharge
# per metre width and its cumulative volume; docs/physics.md §9.8). Run:
#   gencase cases/overtopping.yaml && solver out/overtopping
name: overtopping
dp: 0.01
constants:
  cfl: 0.1
  alpha: 0.01
run:
  tmax: 20.0
  tout: 0.1
gauges:
  interval: 0.005
  elevation: [2.0, 4.0, 6.5]
  overtopping: [{x: 9.2, z_min: 0.6667}]
flume:
  depth: 0.5
  flat_length: 7.0
  beach: {slope: 0.33333, length: 2.0}
  length: 10.0
  paddle:
    height: 1.0
    wave: {height: 0.15, period: 1.6, order: 2, ramp_periods: 2.0}
