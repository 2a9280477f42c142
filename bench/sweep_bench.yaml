# The sweep benchmark (bench/sweep_scaling.sh): 48 rollouts of 5 s, C1 and C5 on both
# robots, three step frequencies, four seeds.
settings:
  command: {vf: 0.5}
  rollout: {duration: 5.0}
robots: [hyq, hyqreal]
controllers: [C1, C5]
seeds: [1, 2, 3, 4]
parameters:
  grid: {gait.step_frequency: [1.4, 1.6, 1.8]}
