# Probes for the dam break (cases/dam_break.yaml): run `post cases/dam_break_lines.yaml`.
# Coordinates: the tank from x = 0 (the column's back wall) to 0.8 m, z = 0 on the tank's
# floor; the water column a = 0.1 m wide and high at t = 0. Every time is an output time of
# the run itself (no absolute times), so the file fits the shipped 0.3 s run and a shorter one.
# Without `case:` post uses the case gencase last wrote from the current directory.
times: {from: 0}                  # every frame
probes:
  # the surge along the floor: elevation every 2 cm (eta above the column's height is the
  # depth minus 0.1 m; where the front has not arrived yet the cell is empty: no fluid)
  - name: surge
    kind: elevation
    x_range: [0.02, 0.78]
    spacing: 0.02
  # gauges at the column (x = 0.05 m), at 2 a, 4 a and near the far wall (Martin & Moyce's Z = x / a)
  - name: gauges
    kind: elevation
    x: [0.05, 0.2, 0.4, 0.75]
  # a vertical line through the column: velocity and pressure from the floor up
  - name: column_vertical
    kind: vertical
    x: [0.05]
    z_range: [0, 0.12]
    spacing: 0.005
    variables: [u, w, p]
  # pressure on the far wall (x = 0.8 m) where the surge hits it, a kernel's reach inside
  - name: far_wall
    kind: points
    points: [[0.79, 0.005], [0.79, 0.02], [0.79, 0.05]]
    variables: [p, u]
