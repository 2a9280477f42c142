# C5's MPC weights tuned (HyQReal by default; --set robot=hyq for HyQ): the six weight
# groups of (5.21), on a log scale from 1/100 to 100 times the thesis' uniform weights (the
# input weight K from 1e-11 to 1e-5), against a 0.5 m/s trot on flat ground and under three
# 700 N pushes along trunk x. Validation on held-out runs: sideways pushes and other start
# offsets (seeds).
#   trotlab tune --config examples/tune_mpc_weights.yaml --out out/tune_mpc_hyqreal
settings:
  robot: hyqreal
  controller: C5
  command: {vf: 0.5}
  rollout: {duration: 6.0}
scenarios:
  - name: flat
  - name: push
    set: {pushes: ["700@2.5+0.1", "700@4+0.1", "700@5.5+0.1"]}
seeds: [1]
parameters:
  - {key: mpc.weight_orientation, min: 0.01, max: 100, scale: log}
  - {key: mpc.weight_position, min: 0.01, max: 100, scale: log}
  - {key: mpc.weight_height, min: 0.01, max: 100, scale: log}
  - {key: mpc.weight_angular_velocity, min: 0.01, max: 100, scale: log}
  - {key: mpc.weight_velocity, min: 0.01, max: 100, scale: log}
  - {key: mpc.weight_input, min: 1e-11, max: 1e-5, scale: log}
objective:
  metrics: {rms_verr: 1, rms_roll: 0.5, rms_pitch: 0.5, rms_pred_error: 0.5}
  fall_penalty: 10
algorithm: {name: LN_BOBYQA, max_evals: 60, seed: 1}
validation:
  scenarios:
    - name: flat
    - name: side_push
      set: {pushes: ["400@2.5+0.1@body:0,1,0", "400@4.5+0.1@body:0,-1,0"]}
  seeds: [2, 3]
