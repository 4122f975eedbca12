# Defaults reproduce the thesis (Slonaker 2015, Chapter 2); config/README.md explains every key and every
# value the thesis leaves out. Angles in degrees only where a key ends in _deg; everything else SI.
threads_per_job: 1
chunk_size: 4000
medium: generic          # Table 1.1
gravity: 9.81

solver:
  averaging: exact       # v_avg/power_avg: settled window; the thesis window is stored beside it
  crossings: [3, 6]      # A.1 startavg = 3, endavg = 6
  periods: 4
  exact_turns: 8
  steady_rtol: 1.0e-3
  rtol: 1.0e-4           # A.1
  atol: 1.0e-7           # A.1
  max_steps: 2000000
  transient_flag: 0.01   # flag thesis-window averages more than 1% off the settled ones

stress_maps:
  beta_deg: {start: -90, stop: 90, step: 2}
  gamma_deg: {start: -90, stop: 90, step: 2}
  gamma_extended_deg: {start: -90, stop: 270, step: 2}

four_spoke:              # section 2.1.1
  bend_angle_deg: {start: 45, stop: 315, step: 5}
  omega: {start: 3.0, stop: 7.5, step: 0.2}   # MATLAB 3:0.2:7.5, 23 values (see README)
  length: 0.25
  mass: 68.0
  tread_width: 0.01
  drawbar: 0.0
  segments_per_bar: 45
  validity_deg: [90, 270]
  tangency_threshold: 0.05

length_study:            # section 2.1.2, Table 2.1
  bend_angle_deg: {start: 45, stop: 315, step: 5}
  omega: {start: 3.0, stop: 7.5, step: 0.2}
  length: [0.25, 0.35, 0.5, 0.65, 0.75, 1.0]
  mass: 68.0
  tread_width: 0.01
  drawbar: 0.0
  segments_per_bar: 45
  validity_deg: [90, 270]
  tangency_threshold: 0.05

mass_study:              # section 2.1.3, Table 2.2
  bend_angle_deg: {start: 45, stop: 315, step: 5}
  omega: {start: 3.0, stop: 7.5, step: 0.2}
  length: 0.5
  mass: [68.0, 100.0, 150.0, 200.0]
  tread_width: 0.01
  drawbar: 0.0
  segments_per_bar: 45
  validity_deg: [90, 270]
  tangency_threshold: 0.05

superball:               # section 2.2.1
  chi: {start: 0.3, stop: 3.0, step: 0.1}
  omega: {start: 3.0, stop: 7.5, step: 0.2}
  radius: 0.25
  mass: 68.0
  tread_width: 0.01
  drawbar: 0.0
  n_segments: 200
  contact_smoothing: 1.0e-4

triangle_pulled:         # sections 2.4.1-2.4.2
  height: 1.0
  width: 0.1771          # the dz Euler-Lagrange optimum for H = 1 m (docs/variational.md)
  tread_width: 0.07
  n_depths: 99
  segments_per_bar: 45

triangle_wheel:          # section 2.4.3
  vertex_depth_fraction: {start: 0.05, stop: 0.95, step: 0.025}
  omega: {start: 3.0, stop: 7.5, step: 0.2}
  height: 1.0
  width: 0.1771
  mass: 68.0
  tread_width: 0.01
  drawbar: 0.0
  segments_per_bar: 45

experiments:             # Chapter 3
  n_drawbar: 21
  n_drawbar_cylinder: 15
  fit_zeta: true
  cylinder_treatments: true

media:                   # issue 18: the four-spoke optima per medium (docs/media.md)
  media: [generic, quikrete_ms, mars_mms, poppy_lp, poppy_cp]
  bend_angle_deg: {start: 90, stop: 270, step: 10}
  omega: {start: 3.0, stop: 7.5, step: 1.5}

rate_effects:            # issue 18: RFT against dynamic RFT (docs/media.md)
  omega_ratio: {start: 0.1, stop: 2.0, step: 0.1}

animations:              # A.1, A.3
  frames: 80
  fps: 10.0
  dpi: 80.0

scaling:                 # section 2.3 (docs/scaling.md)
  tight_rtol: 1.0e-08
  tight_atol: 1.0e-11
  tight_turns: 4.0
  figure_rtol: 1.0e-07
  figure_points: 4000
  n_random: 12
  seed: 2015
  factor_range: [0.2, 5.0]
  bend_angle_deg: [90.0, 270.0]
  chi: [0.5, 2.5]
  drawbar_fraction: [-0.01, 0.02]
  four_spoke_length: 0.1
  four_spoke_omega_deg_s: 25.0
  four_spoke_mass: 50.0
  four_spoke_width: 0.2
  four_spoke_gravity: 3.71
  superball_radius: 0.1
  superball_segments: 120
  superball_omega: 1.0
  superball_mass: 5.0
  superball_width: 0.15
  superball_gravity: 9.81
  superball_smoothing: 0.001
  superball_turns: 6.0
  collapse_tight_rtol_four_spoke: 1.0e-09
  four_spoke_direction_smoothing: 0.001
  collapse_tight_rtol_superball: 1.0e-09
  tight_atol_ratio: 0.001
  zeta_factors: [0.1, 1.0, 10.0, 100.0, 1000.0]
  cylinder_radius: 0.0808
  cylinder_mass: 5.504587155963303
  cylinder_width: 0.15
  cylinder_omega: 5.0
  cylinder_gravity: 9.81
  cylinder_segments: 1600
  cylinder_turns: 3.0
  cylinder_rtol: 1.0e-05
  cylinder_atol: 1.0e-09
  cylinder_factors: [0.3781855249745158, 0.2, 0.125]

slip_curves:             # wheel-terrain interaction (docs/interaction.md); not a thesis study
  loads_N: [80.0, 130.0, 150.0, 190.0]       # Agarwal et al. 2019, J. Terramechanics
  slip: {start: -0.5, stop: 0.9, step: 0.025}
  omega: 1.0
  phase_average: 8
  contact_smoothing: 0.0
  dynamic_slips: [-0.3, 0.0, 0.2, 0.4, 0.6, 0.8]
  dynamic_contact_smoothing: 0.001
  designs:
    - {name: cylinder, design: cylinder, radius: 0.13, n_segments: 200, tread_width: 0.16}
    - {name: four_spoke_160, design: four-spoke, bend_angle_deg: 160.0, length: 0.066, tread_width: 0.16}
    - {name: superball_chi2, design: superball, chi: 2.0, radius: 0.13, n_segments: 200, tread_width: 0.16}

rft3d:                   # the 3D law of Agarwal et al. 2023 beside the 2D law (docs/rft3d.md); not a thesis study
  mu_int: 0.4            # jnskkmhr/IsaacLab's 3D-RFT media config (docs/rft3d.md)
  mu_surf: 0.4
  density: null          # kg/m^3; null: matched to `medium` (a horizontal plate pushed down meets the 2D sand)
  grousered: {radius: 0.1, n_grousers: 12, height: 0.01, thickness: 0.005, tread_width: 0.15, mass: 10.0}
  slip: {start: -0.2, stop: 0.8, step: 0.1}
  slip_angles_deg: [0.0, 10.0, 20.0]
  phase_average: 4
  four_spoke: {segments_per_bar: 15, plate_thickness: 0.002, turns: 4.0, wide_factor: 10.0}
  alpha_map_points: 61
convergence:             # thesis section 2.5: smaller segments, tighter tolerances (docs/convergence.md)
  segments_per_bar: [5, 10, 20, 45, 90, 180]   # at reference_rtol; solid wheels: a quarter of the rim's segments
  rtol: [1.0e-3, 1.0e-4, 1.0e-5, 1.0e-6, 1.0e-7, 1.0e-8]   # at thesis_segments
  reference_rtol: 1.0e-8
  atol_per_rtol: 1.0e-3  # A.1: atol 1e-7 with rtol 1e-4
  thesis_segments: 45    # A.1
  thesis_rtol: 1.0e-4    # A.1
  max_steps: 2000000
  table_2_1_length: 0.25
  table_2_1_factors: [2, 4]
  table_2_1_bend_angle_deg: {start: 90, stop: 270, step: 5}   # the validity range, where Table 2.1's optima lie
  wheels:
    - {name: mars_four_spoke, wheel: {design: four-spoke, bend_angle_deg: 150.0, length: 0.1}, omega: 0.4363323129985824, mass: 50.0, tread_width: 0.2, gravity: 3.71, drawbar: 0.5}
    - {name: four_spoke_270, wheel: {design: four-spoke, bend_angle_deg: 270.0, length: 0.25}, omega: 5.0, mass: 68.0, tread_width: 0.01}
    - {name: superball_chi2, wheel: {design: superball, chi: 2.0, radius: 0.25}, omega: 5.0, mass: 68.0, tread_width: 0.01, contact_smoothing: 1.0e-4}
    - {name: triangle, wheel: {design: triangle, height: 1.0, vertex_depth: 0.5, triangle_width: 0.1771}, omega: 5.0, mass: 68.0, tread_width: 0.01}
    - {name: grousered_cylinder, wheel: {design: grousered, radius: 0.25, n_grousers: 12, grouser_height: 0.025, grouser_thickness: 0.01}, omega: 5.0, mass: 68.0, tread_width: 0.01, contact_smoothing: 1.0e-4}
optimise:                # design optimisation against the grids (docs/design.md); not a thesis study
  omegas: [3.0, 5.2, 7.4]
  angle_budget: 20
  plane_omega: 5.2
  plane_budget: 60
  pareto_omega: 5.2
  population: 20
  generations: 10
  seed: 2015

design_map:              # the four-spoke's best angle per condition, regret of the fixed design (docs/design.md)
  omega: [3.0, 5.2, 7.4]
  mass: [30.0, 68.0, 150.0]
  drawbar_fraction: [0.0, 0.05, 0.1]
  gravity: [9.81, 3.71, 1.62]   # Earth, Mars (Table 2.3), Moon
  bend_angle_deg: [45.0, 315.0]
  fixed_bend_angle_deg: 160.0
  length: 0.25
  tread_width: 0.01
  segments_per_bar: 45
  budget: 20
  regret_threshold: 0.1

uncertainty:             # bands from chi = 1.26 +- 0.14, eq. 1.5 (docs/design.md)
  probabilities: [0.025, 0.16, 0.5, 0.84, 0.975]
  omegas: [3.0, 4.0, 5.0]
  budget: 20
  tight_rtol: 1.0e-07
  tight_atol: 1.0e-10
  tight_turns: 4.0
  chapter_3_wheels: [four_spoke_small, four_spoke_large]

wheel_sweeps:            # your own wheels over the conditions, as rft sweep writes them (docs/outlines.md)
  sweeps:
    - {name: grousered_rim, wheel: {design: outline, file: data/wheels/grousered_rim.csv}, tread_width: 0.1, omega: [1.0, 2.0, 3.0, 4.0], mass: [5.0, 10.0, 20.0]}
    # the 3D law with side slip (docs/rft3d.md), 4 mm segments: about 0.6 s a point
    - {name: grousered_rim_3d, wheel: {design: grousered, radius: 0.1, n_grousers: 12, grouser_height: 0.01, grouser_thickness: 0.005, segment_length: 0.004}, tread_width: 0.1, omega: 2.0, mass: 10.0, model: rft3d, slip_angle_deg: [0.0, 10.0, 20.0]}
