# Which MPC horizon, sampling and rate track best for the compute they cost?
# C5 (IC + MPC) on HyQ and HyQReal, trotting at 0.5 m/s on flat ground and under three
# 700 N pushes along trunk x: samples N x horizon cycles H x MPC rate. Each solve's plan is
# applied only after its own measured compute time (mpc.latency: measured; the previous
# plan holds meanwhile, and no new solve starts before the last one is done), so a horizon
# too long for its rate costs tracking, as on a robot. Timings are this machine's: the
# results are not reproducible byte for byte (settings.yaml says so). Each N is solved by
# the faster formulation for it (mpc.formulation: auto).
#   trotlab sweep --config examples/sweep_mpc_horizon.yaml --out out/sweep_horizon
# Figures: sweep_pareto.png (p99 solve time against RMS velocity error, the Pareto front of
# each robot and scenario labelled N/H/rate), sweep_rms_verr.png, sweep_fall_rate.png, ...
settings:
  command: {vf: 0.5}
  rollout: {duration: 6.0}
  mpc: {latency: measured, formulation: auto}  # condensed up to N = 30, Riccati sparse beyond
scenarios:
  - name: flat
  - name: push
    set: {pushes: ["700@2.5+0.1", "700@4+0.1", "700@5.5+0.1"]}
robots: [hyq, hyqreal]
controllers: [C5]
parameters:
  grid:
    mpc.samples: [5, 10, 15, 20, 30, 40, 60, 80, 160]
    mpc.horizon_cycles: [1, 2, 3]
    mpc.rate: [25, 50, 125]
plot:
  metrics: [rms_verr, rms_pitch, rms_pred_error, fall_rate]
