# Probes for the still tank (cases/still_tank.yaml): run `post cases/still_tank_lines.yaml`.
# Coordinates: the tank from x = 0 to 1 m, z = 0 on its floor, still water at z = 0.5 m.
# The hydrostatic check: p = rho g (0.5 - z) on the vertical, eta = 0 at the gauges. Every
# output time of the run is used, so the file fits the shipped 2 s run and a shorter one.
# Without `case:` post uses the case gencase last wrote from the current directory.
times: {from: 0}                  # every frame
probes:
  # the hydrostatic profile at the middle of the tank, floor to above the surface
  - name: hydrostatic
    kind: vertical
    x: [0.5]
    z_range: [0.02, 0.56]
    spacing: 0.02
    variables: [p, u, w]
  # the surface at a quarter, the middle and three quarters of the tank
  - name: gauges
    kind: elevation
    x: [0.25, 0.5, 0.75]
  # the solver's own gauge points (cases/still_tank.yaml `gauges.points`), for comparison
  - name: points
    kind: points
    points: [[0.5, 0.0339], [0.5, 0.2], [0.5, 0.4]]
    variables: [p]
