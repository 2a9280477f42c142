# The swing gains and the capture gain of the foothold prediction tuned for C5 on the beam
# course of study_terrain.yaml (HyQ by default), 2 trials; validation on 3 other trials.
#   trotlab tune --config examples/tune_swing.yaml --out out/tune_swing
settings:
  robot: hyq
  controller: C5
  scenario: scenario_beams.yaml   # relative to this file
  command: {vf: 0.4}
  gait: {step_frequency: 1.4, duty_factor: 0.6, step_height: 0.15}
  rollout: {duration: 18.0, line_gain: 1.0, heading_gain: 1.0, finish_x: 5.8}
  mpc: {attitude_gain: 0.0}
  footholds: {margin: 2}
seeds: [1, 2]
parameters:
  - {key: legs.swing_frequency, min: 15, max: 80, scale: log}
  - {key: legs.swing_damping_ratio, min: 0.3, max: 2, scale: log}
  - {key: legs.capture_gain, min: 0, max: 2}
objective:
  metrics: {rms_verr: 1, rms_pitch: 0.5, rms_pred_error: 1, max_pred_error: 0.5}
  fall_penalty: 10
algorithm: {name: LN_BOBYQA, max_evals: 30, seed: 1}
validation:
  seeds: [3, 4, 5]
