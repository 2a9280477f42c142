# Leg-inertia wrench study (thesis 5.4.4), as run by `make demo`:
#   trotlab leg-inertia --config examples/leg_inertia.yaml --out out
robot: all            # hyq, hyqreal, all, or a URDF path
control_rate: 250     # [Hz] task rate: the sampling of the study
command:
  vf: 0.5             # [m/s] forward velocity V_f
  vy: 0.0             # [m/s]
gait:
  sequence: trot
  step_frequency: 1.4 # [Hz] f_s
  duty_factor: 0.6    # [-] D_f
  step_height: 0.10   # [m] h_s
leg_inertia:
  cycles: 3           # gait cycles
