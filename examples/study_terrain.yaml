# Terrain study (thesis 4.4, 5.5): both robots trot across the beam scenario of Fig. 5.7 at
# 0.4 m/s, f_s = 1.4 Hz, D_f = 0.6, with C1 and C5, three trials with seeded start offsets
# (up to 5 cm sideways, 0.05 rad in heading). Step height 15 cm: the swing apex must clear beams
# of 15-20 cm; the controller raises it further where the terrain on a swing's path needs
# it (legs.swing_clearance, legs.max_step_height).
#   trotlab study terrain --config examples/study_terrain.yaml --out out/terrain
#   trotlab study terrain --config examples/study_terrain.yaml \
#       --scenario examples/scenario_gaps.yaml --out out/gaps
robot: all
controllers: [C1, C5]
scenario: scenario_beams.yaml   # relative to this file
command:
  vf: 0.4
gait:
  step_frequency: 1.4
  duty_factor: 0.6
  step_height: 0.15
rollout:
  duration: 18.0
  # An operator keeps the robot on its start line along +x (sideways command -1/s * offset,
  # yaw rate -1/s * yaw, bounded): without it the trunk drifts sideways by up to 0.6 m and
  # walks around the ends of the 1.2 m wide beams.
  line_gain: 1.0
  heading_gain: 1.0
  # Crossed = the trunk reaches x = 5.8 m without falling: the hind feet (up to 0.44 m +
  # half a stride behind it) are past the last beam (its far edge at 5.26 m). 18 s leave
  # time for a trial that tracks 0.4 m/s a few per cent slow (16 s: 8 of 128 fell short).
  finish_x: 5.8
study:
  trials: 3
  seed: 1
# The MPC keeps the trunk level here (mpc.attitude_gain 0): on beams the plane through the
# four footholds tilts with every beam a foot stands on (it is no slope). Crossings
# (trunk to finish_x without falling), 8 trials per robot and configuration, seeds 1 and 7:
# level 61 of 64, following the plane ((5.5)-(5.8), attitude_gain 1, with the references
# smoothed over mpc.reference_smoothing) 58 of 64 (HyQReal C5 14 against 11 of 16).
mpc:
  attitude_gain: 0.0
# Uncertainty margin of the foothold evaluation (4.2.2): 2 cells (4 cm) covers the measured
# foothold prediction errors (apex error of a few mm on these courses) and leaves more
# feasible footholds on the 15-20 cm beam tops; seeds 1 and 7, not fallen within 14.5 s
# (no finish line): margin 2 63 of 64, margin 3 (the evaluation's default) 46 of 64.
footholds:
  margin: 2
