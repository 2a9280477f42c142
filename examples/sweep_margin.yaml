# How big must the foothold uncertainty margin be? Crossings of the beam course
# (scenario_beams.yaml) against footholds.margin = 0..4 cells (2 cm each), HyQ and HyQReal,
# C1 and C5, 4 trials each (seeds: start offsets in y and yaw within +-0.05): crossing rate,
# falls, feasible footholds per evaluation and the foothold prediction error the margin has
# to cover. The settings are those of examples/study_terrain.yaml.
#   trotlab sweep --config examples/sweep_margin.yaml --out out/sweep_margin
# Figures: sweep_crossed.png, sweep_fall_rate.png, sweep_mean_feasible_footholds.png,
# sweep_rms_pred_error.png.
settings:
  scenario: scenario_beams.yaml   # relative to this file
  command: {vf: 0.4}
  gait: {step_frequency: 1.4, duty_factor: 0.6, step_height: 0.15}
  rollout: {duration: 18.0, line_gain: 1.0, heading_gain: 1.0, finish_x: 5.8}
  mpc: {attitude_gain: 0.0}
robots: [hyq, hyqreal]
controllers: [C1, C5]
trials: 4
parameters:
  grid:
    footholds.margin: [0, 1, 2, 3, 4]
plot:
  metrics: [crossed, fall_rate, mean_feasible_footholds, rms_pred_error, max_pred_error]
