# Model-mismatch study: how much of each configuration's tracking error comes from the MPC's
# single-rigid-body model not being the robot. HyQ and HyQReal trot on flat ground at 0.5 m/s
# (f_s = 1.4 Hz, D_f = 0.6, 10 s) and under three 700 N pushes along trunk x, under C1-C6,
# once on the full multibody plant (Simbody) and once on the reduced plant (the MPC's own
# model: one rigid body with the composite inertia, massless legs; CVODE):
#   trotlab study mismatch --config examples/study_mismatch.yaml --out out/mismatch
robot: all
controllers: [C1, C2, C3, C4, C5, C6]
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
  push_force: 700
  push_duration: 0.1
  push_first: 3.0
  push_interval: 2.0
  pushes: 3
mpc:
  formulation: condensed
  samples: 20
  horizon_cycles: 2
  rate: 25
