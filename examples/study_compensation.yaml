# Leg-inertia compensation study (thesis 5.5): HyQ and HyQReal trotting on flat ground at
# 0.5 m/s, f_s = 1.4 Hz, D_f = 0.6, under C1-C8 (separate 10 s runs) and the switching
# protocol C1 -> C6 (5 s each):
#   trotlab study compensation --config examples/study_compensation.yaml --out out/compensation
robot: all
command:
  vf: 0.5
gait:
  sequence: trot
  step_frequency: 1.4
  duty_factor: 0.6
  step_height: 0.10
rollout:
  duration: 10.0
study:
  segment: 5.0
  transition: 1.0
mpc:
  formulation: condensed
  samples: 20
  horizon_cycles: 2
  rate: 25
