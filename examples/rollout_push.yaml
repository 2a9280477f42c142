# HyQReal trotting under C1 with three 700 N, 0.1 s pushes along trunk x:
#   trotlab rollout --config examples/rollout_push.yaml --out out/rollout_push_config
robot: hyqreal
controller: C1
command:
  vf: 0.5          # [m/s]
rollout:
  duration: 10.0   # [s] walking time after settle
  settle: 0.5      # [s]
gait:
  sequence: trot
  step_frequency: 1.4   # [Hz]
  duty_factor: 0.6      # [-]
  step_height: 0.10     # [m]
pushes:
  - 700@3.0+0.1
  - 700@5.0+0.1
  - 700@7.0+0.1
