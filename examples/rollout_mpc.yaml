# HyQReal under C5 (MPC + leg inertia compensation) with the MPC log for Fig. 5.4-style plots
# and one exported QP instance:
#   trotlab rollout --config examples/rollout_mpc.yaml --mpc-log --export-qp 2.0 --out out/mpc
robot: hyqreal
controller: C5
command:
  vf: 0.5
rollout:
  duration: 10.0
mpc:
  formulation: condensed
  samples: 20          # N
  horizon_cycles: 2    # 8 footholds, 16 stance changes
  rate: 25             # [Hz]
  weight_orientation: 1
  weight_position: 1
  weight_height: 1
  weight_angular_velocity: 1
  weight_velocity: 1
  weight_input: 1.0e-9
