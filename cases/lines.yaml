# Probes for the paper's flume (Nguyen, Dinh & Basu 2021; docs/physics.md §10):
# run `post cases/lines.yaml`.
# Coordinates: x = 0 at the paddle's face at rest, z = 0 on the flat bed's surface, still water at z = 1.4 m.
# Without `case:` post uses the case gencase last wrote from the current directory.
# Times are relative to the run's end (`end`, `end - 0.22`) or `steady` (each gauge's steady
# part), so this file fits the paper's 17 s run and a short test run (`--tmax 2`) alike: on a
# short run the sections it cannot support are skipped with one warning each.
times: {from: 0}                  # every frame; the wave analysis below uses its own window
interp:
  threshold: 0.5                  # kernel sum below which a point has no fluid (empty CSV cell)
  surface_threshold: 0.5          # 0.5: on the true surface on a lattice; MeasureTool's 0.4: ~0.22 dp above
  step_dp: 0.25                   # vertical step of the elevation search, in dp
  crossing: first                 # first crossing from below (ignores spray); `highest` as MeasureTool
probes:
  # elevation gauges along the flat bed, every metre from x = 1 to 10 m
  - name: gauges
    kind: elevation
    x_range: [1, 10]
    spacing: 1
  # the surface along the flat bed every 2 cm (for the paper's Table 1 at any time)
  - name: surface
    kind: elevation
    x_range: [0.5, 10.5]
    spacing: 0.02
  # vertical line under the first crest of the paper's snapshot (x = 2.56 m), bed to above the surface
  - name: crest1_vertical
    kind: vertical
    x: [2.56]
    z_range: [0, 1.6]
    spacing: 0.02
    variables: [u, w, p]
  # bed line at the bed's interface + h from the first crest (2.56 m) to the first trough (3.84 m)
  - name: bed_crest1_trough1
    kind: bed
    x_range: [2.56, 3.84]
    spacing: 0.02
    height_h: 1
    variables: [u, w, p]
waves:
  probes: gauges
  window: [8, end]                # after the ramp and the front have passed the gauges (8 to 17 s
                                  # of the paper's run; a run shorter than 8 s: skipped, warned)
  crossing: down
crests:
  # the paper's snapshot: crests at 2.56, 5.18, 7.98 m, troughs at 3.84, 6.64, 9.30 m
  - time: end - 0.22              # 16.78 s of the paper's 17 s run
    x_range: [0.5, 10.5]
    profile_count: 40
    bed_count: 40
# The paper-reproduction report: <case>/post/report/report.md with its plots, report.json,
# checks.csv, extrema.csv, gauges.csv. Against the exact steady nonlinear wave (Fourier stream
# function for the paddle's H, T and d; H nominal and H measured locally) and Stokes-2.
report:
  time: end - 0.22                # the paper's snapshot, 16.78 s of 17 (the nearest output time is used)
  x_range: [0.5, 10.5]            # the flat bed: crests, troughs and the phase fit
  gauges: gauges                  # H, T per gauge over its steady window; generation check; reflection
  current: mass_transport         # the exact wave's convention: no net flux (closed flume); or eulerian
  modes: 24                       # Fourier modes of the stream function
  reflection_x: 11                # the beach's toe: the front's reflection starts here
  paper:                          # the paper's Table 1 at t = 16.78 s
    crests: [2.56, 5.18, 7.98]
    troughs: [3.84, 6.64, 9.30]
  profile_count: 40               # points per profile under a crest or trough
  bed_count: 40                   # points per bed line, crest to trough
  height_h: 1                     # bed lines at the bed's interface + 1 h
  spacing_h: 2                    # Constantin's trends sampled at least 2 h apart
  min_fraction: 0.9               # fraction of consecutive samples in order for a trend to hold
  v_tolerance: 0.1                # v = 0 holds when RMS(v) < 0.1 (H/2) omega
  p_surface_tolerance: 0.1        # surface pressure within 0.1 rho g H of 0
  phase_average:                  # profiles phase-averaged over the steady window at a fixed x
    x: 5.0                        # window: steady (default), 8.75 to 16.4 s here (5.8 periods, 76 frames at tout 0.1 s)
    count: 40
  # label: dp 0.02                # this run's label in the comparison (default: its directory's name)
  # Other runs on the same plots and in one table (report.md section 5, compare.csv):
  # scripts/convergence.sh makes them (or gencase cases/flume.yaml --dp 0.04 --out
  # out/flume_dp004, solver out/flume_dp004, post cases/lines.yaml --case out/flume_dp004).
  # Paths relative to the current directory; a run not made yet is listed with how to make it.
  # --set 'report.compare=[]' leaves them out.
  compare:
    - {dir: out/flume_dp004, label: dp 0.04}
    - {dir: out/flume_dp003, label: dp 0.03}
