# Which MPC weights track best? A log grid of two weight groups, attitude (L_Theta and
# L_omega together) x translation (L_rdot and L_r together), for three input weights K,
# with C5 on HyQ and HyQReal trotting at 0.5 m/s, flat and under three 700 N pushes.
# Fixed latency 0 (as the thesis): reproducible byte for byte.
#   trotlab sweep --config examples/sweep_mpc_weights.yaml --out out/sweep_weights
# Figures: heatmaps sweep_rms_verr.png, sweep_rms_roll.png, sweep_rms_pitch.png,
# sweep_rms_pred_error.png (one panel per robot, scenario and K; one colour scale).
settings:
  command: {vf: 0.5}
  rollout: {duration: 6.0}
scenarios:
  - name: flat
  - name: push
    set: {pushes: ["700@2.5+0.1", "700@4+0.1", "700@5.5+0.1"]}
robots: [hyq, hyqreal]
controllers: [C5]
parameters:
  zip:
    - mpc.weight_orientation: [0.1, 1, 10, 100, 1000]
      mpc.weight_angular_velocity: [0.1, 1, 10, 100, 1000]
    - mpc.weight_velocity: [0.1, 1, 10, 100, 1000]
      mpc.weight_position: [0.1, 1, 10, 100, 1000]
  grid:
    mpc.weight_input: [1e-9, 1e-7, 1e-5]
plot:
  metrics: [rms_verr, rms_roll, rms_pitch, rms_pred_error, fall_rate]
  x: mpc.weight_orientation
  y: mpc.weight_velocity
