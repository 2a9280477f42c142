# C1's trunk PD gains (2.15)-(2.16) and the stance leg impedance (LI) tuned (HyQReal by
# default; --set robot=hyq for HyQ), on the scenarios of tune_mpc_weights.yaml, from 1/10 to
# 10 times the defaults.
#   trotlab tune --config examples/tune_pd_gains.yaml --out out/tune_pd_hyqreal
settings:
  robot: hyqreal
  controller: C1
  command: {vf: 0.5}
  rollout: {duration: 6.0}
scenarios:
  - name: flat
  - name: push
    set: {pushes: ["700@2.5+0.1", "700@4+0.1", "700@5.5+0.1"]}
seeds: [1]
parameters:
  - {key: trunk.kp_xy, min: 1, max: 100, scale: log}
  - {key: trunk.kd_xy, min: 1.5, max: 150, scale: log}
  - {key: trunk.kp_z, min: 40, max: 4000, scale: log}
  - {key: trunk.kd_z, min: 4, max: 400, scale: log}
  - {key: trunk.kp_rp, min: 80, max: 8000, scale: log}
  - {key: trunk.kd_rp, min: 8, max: 800, scale: log}
  - {key: legs.stance_kp, min: 6, max: 600, scale: log}
  - {key: legs.stance_kd, min: 0.4, max: 40, scale: log}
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
