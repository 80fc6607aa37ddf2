# Resolved case written by gencase: every default filled in, and the derived constants.
# The solver reads this file; edit the source case and run gencase again instead of editing it.
format: openflume-resolved-case
version: 1
name: flume
source: flume.yaml
dp: 0.02
constants:
  g: 9.81
  rho0: 1000.0
  gamma: 7.0
  coefsound: 10.0
  coefh: 1.2
  hdp: 1.6970562748477138
  cfl: 0.1
  alpha: 0.01
  density_diffusion: none
  delta: 0.1
  hswl: 1.4
  boundary: dbc
  slip: wall
  mdbc_form: extrapolated
derived:
  h: 0.03394112549695428
  hdp: 1.6970562748477138
  support: 0.06788225099390856
  c0: 37.05941176003742
  b: 196199.99999999997
  mass: 0.4
  dt_initial: 0.00009158571030950441
  dt_min: 0.000045792855154752205
  steps_estimate: 185619
run:
  tmax: 17.0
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
  interval: 0.005
  elevation:
  - 1.0
  - 2.0
  - 2.67
  - 3.0
  - 4.0
  - 5.0
  - 5.34
  - 6.0
  - 7.0
  - 8.0
  - 9.0
  - 10.0
  points: []
  interp:
    threshold: 0.5
    surface_threshold: 0.5
    step_dp: 0.25
    crossing: first
domain:
  min:
  - -0.26788225099390855
  - -0.16788225099390858
  max:
  - 28.067882250993907
  - 3.05
paddle:
  x0: 0.0
  law:
    stroke: 0.10210164821835031
    e2: -0.0008967330512695862
    omega: 4.79632466196915
    phase: 0.0
    ramp_time: 1.31
  wave_height: 0.2
  period: 1.31
  depth: 1.4
  wavelength: 2.6719687541963086
  k: 2.351519005344612
still_water_level: 1.4
counts:
  fluid: 63000
  fixed: 5640
  moving: 400
  total: 69040
estimates:
  memory_mb: 8.2848
  frame_mb: 3.65912
  frames: 171
  disk_mb: 625.70952
particles: initial.vtk
conventions: 2-D in the x-z plane (VTK points are (x, 0, z)); x = 0 at the paddle's face at rest, z = 0 on the flat bed's surface, still water at z = depth; a wall's interface lies dp/2 beyond its outermost particle layer; SI units (m, s, kg/m^3, Pa; mass per unit width kg/m)
