# A standing wave sloshing in a closed basin, damped by a laminar viscosity: the first mode of a
# basin 1 m long and 0.5 m deep (wavelength 2 m, period 1.18 s by linear theory), starting at rest
# with its surface raised 2 cm at the left wall and lowered 2 cm at the right (a = 0.02 m,
# ka = 0.063). With nu = 8.86e-3 m^2/s the wave Reynolds number sqrt(g lambda^3) / nu is 1,000
# and linear theory damps the amplitude as exp(-2 nu k^2 t), 0.175 per second
# (docs/physics.md §4.2.1). The walls are mDBC with free slip, so that the viscous boundary
# layers on the bed and the walls add little damping of their own.
name: standing_wave
dp: 0.02
constants:
  viscosity: laminar
  nu: 8.86e-3
  alpha: 0.0
  density_diffusion: fourtakas
  boundary: mdbc
  slip: free_slip
  cfl: 0.2
run: {tmax: 4.0, tout: 0.5}
gauges:
  interval: 0.01
  # near both walls, at the antinodes (the wave is antisymmetric about x = 0.5 m)
  elevation: [0.1, 0.9]
geometry:
  fluid:
    # the surface 0.5 + 0.02 cos(pi x) as a polygon (vertices 5 cm apart), the initial
    # density hydrostatic under the still level
    - polygon: [[0.0, 0.0], [1.0, 0.0], [1.0, 0.48], [0.95, 0.48025],
        [0.9, 0.48098], [0.85, 0.48218], [0.8, 0.48382], [0.75, 0.48586],
        [0.7, 0.48824], [0.65, 0.49092], [0.6, 0.49382], [0.55, 0.49687],
        [0.5, 0.5], [0.45, 0.50313], [0.4, 0.50618], [0.35, 0.50908],
        [0.3, 0.51176], [0.25, 0.51414], [0.2, 0.51618], [0.15, 0.51782],
        [0.1, 0.51902], [0.05, 0.51975], [0.0, 0.52]]
      surface: 0.5
  walls:
    # walked left wall down, bed, right wall up: the wall on the right of the direction of travel
    - polyline: [[0.0, 0.8], [0.0, 0.0], [1.0, 0.0], [1.0, 0.8]]
