# Uncertainty-margin study (thesis 4.2.2, Remark 2, Fig. 4.8): HyQ's LF leg, 400 generated
# obstacle maps (bars, gaps, steps, pallets; seed 1) plus maps cut every 10 cm along the beam
# corridor of scenario_beams.yaml, margins 0..7 cells. Paths are relative to this file.
#   trotlab study margin --config examples/study_margin.yaml --out out/margin
# With measured prediction errors (a rollout's touchdowns.csv), the margin they call for:
#   trotlab rollout --robot hyq --duration 10 --out out/ro
#   trotlab study margin --config examples/study_margin.yaml --touchdowns out/ro/touchdowns.csv \
#       --out out/margin
robot: hyq
leg: LF
scenario: scenario_beams.yaml
margin_inputs:
  path: 0.5,0.0,5.5,0.0   # [m] x0,y0,x1,y1
margin:
  maps: 400
  seed: 1
  max_margin: 7
  quantile: 0.95     # of error_apex[m]
  map_drift: 0.025   # [m] short-term map drift over a swing (thesis 4.2.2)
  tracking: 0.01     # [m] swing tracking error
  path_step: 0.1
gait:
  step_height: 0.10  # [m] the swing apex of the foothold evaluation
