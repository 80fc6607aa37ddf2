# Resolved case written by gencase: every default filled in, and the derived constants.
# The solver reads this file; edit the source case and run gencase again instead of editing it.
format: openflume-resolved-case
version: 1
name: still_tank
source: still_tank.yaml
dp: 0.02
constants:
  g: 9.81
  rho0: 1000.0
  gamma: 7.0
  coefsound: 10.0
  coefh: 1.2
  hdp: 1.6970562748477138
  cfl: 0.2
  alpha: 0.01
  density_diffusion: none
  delta: 0.1
  hswl: 0.5
  boundary: dbc
  slip: wall
  mdbc_form: extrapolated
derived:
  h: 0.03394112549695428
  hdp: 1.6970562748477138
  support: 0.06788225099390856
  c0: 22.147234590350102
  b: 70071.42857142858
  mass: 0.4
  dt_initial: 0.0003065044112707684
  dt_min: 0.0000766261028176921
  steps_estimate: 6526
run:
  tmax: 2.0
  tout: 0.1
  rho_min: 700.0
  rho_max: 1300.0
  dt_min_factor: 0.05
  output_types: all
  output_arrays:
  - Vel
  - Rhop
  - Press
  - Type
  - Idp
  checkpoint_wall: 1800.0
  checkpoint_every: 0.0
  blowup_dt_floor_steps: 200
  blowup_removed_step: 0.01
  blowup_removed_total: 0.5
gauges:
  interval: 0.01
  elevation:
  - 0.5
  points:
  - - 0.5
    - 0.0339
  - - 0.5
    - 0.2
  - - 0.5
    - 0.4
  interp:
    threshold: 0.5
    surface_threshold: 0.5
    step_dp: 0.25
    crossing: first
domain:
  min:
  - -0.13788225099390855
  - -0.13788225099390855
  max:
  - 1.1378822509939086
  - 1.2200000000000002
paddle: null
still_water_level: null
counts:
  fluid: 1250
  fixed: 546
  moving: 0
  total: 1796
estimates:
  memory_mb: 0.21552
  frame_mb: 0.095188
  frames: 21
  disk_mb: 1.998948
particles: initial.vtk
conventions: 2-D in the x-z plane (VTK points are (x, 0, z)); x = 0 at the paddle's face at rest, z = 0 on the flat bed's surface, still water at z = depth; a wall's interface lies dp/2 beyond its outermost particle layer; SI units (m, s, kg/m^3, Pa; mass per unit width kg/m)
