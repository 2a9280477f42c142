# Leg-inertia compensation study (thesis 5.5): HyQ and HyQReal trotting on flat ground at
# 0.5 m/s, f_s = 1.4 Hz, D_f = 0.6, under C1-C6 (separate 10 s runs) and the switching
# protocol C1 -> C6 (5 s each):
#   trotlab study compensation --config examples/study_compensation.yaml --out out/compensation
#   gnuplot -e "csvs='out/compensation/hyq_C1_rollout.csv out/compensation/hyq_C5_rollout.csv'; names='C1 C5'; title='hyq'; out='c.png'" plots/compensation.gp
robot: all
gait: trot
mpc_formulation: condensed
study:
  vf: 0.5
  fs: 1.4
  df: 0.6
  hs: 0.10
  duration: 10.0
  segment: 5.0
  transition: 1.0
mpc:
  samples: 20
  horizon_cycles: 2
  rate: 25
