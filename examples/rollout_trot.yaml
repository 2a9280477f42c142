# 10 s trot at 0.5 m/s on flat ground, C1:
#   trotlab rollout --config examples/rollout_trot.yaml --robot hyq --out out/trot_hyq
robot: hyqreal
controller: C1
command:
  vf: 0.5
rollout:
  duration: 10.0
gait:
  step_frequency: 1.4
  duty_factor: 0.6
