# Push study (thesis 5.5): HyQReal trotting at 0.5 m/s, three pushes of 700 N for 0.1 s
# along trunk x at 3, 5 and 7 s, under every configuration C1-C8:
#   trotlab study push --config examples/study_push.yaml --out out/push
robot: hyqreal
controllers: [C1, C2, C3, C4, C5, C6, C7, C8]
command:
  vf: 0.5
gait:
  step_frequency: 1.4
  duty_factor: 0.6
rollout:
  duration: 10.0
study:
  push_force: 700
  push_duration: 0.1
  push_first: 3.0
  push_interval: 2.0
  pushes: 3
