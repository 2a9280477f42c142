# Leg-inertia wrench study (thesis 5.4.4), as run by `make demo`:
#   trotlab leg-inertia --config examples/leg_inertia.yaml --out out
robot: all          # hyq, hyqreal, all, or a URDF path
gait: trot
leg_inertia:
  vf: 0.5           # [m/s] forward velocity V_f
  vy: 0.0           # [m/s]
  fs: 1.4           # [Hz] step frequency f_s
  df: 0.6           # [-] duty factor D_f
  hs: 0.10          # [m] step height h_s
  rate: 250         # [Hz] task rate
  cycles: 3         # gait cycles
