# Gap scenario of the thesis' Fig. 4.12 (vision-based foothold adaptation, 4.4): ten beams
# 15 cm high and 20 cm long in the walking direction, with 10 cm gaps between them, spanning
# a 2 m wide corridor; flat ground before (the robot starts at x = 0 facing +x, the first
# beam begins 1 m ahead) and after (last beam ends at x = 3.9 m).
#
# Run:
#   trotlab rollout --scenario examples/scenario_gaps.yaml --robot hyq --out out/gaps
#
# Units m, rad. Cells of 2 cm tile the extent, their centres at odd centimetres, so every
# beam edge (at even centimetres) lies on a cell border: each beam covers exactly 10 cells
# along x and each gap 5. Heights between cell centres are bilinear, so each edge is a
# 2 cm ramp centred on the true edge. Outside the extent the border height continues.
resolution: 0.02
extent: [-1.0, -1.0, 6.0, 1.0]
ground: 0.0
obstacles:
  - {type: beam, x: 1.10, y: 0.0, yaw: 0.0, length: 0.20, width: 2.0, height: 0.15}   # 1.00..1.20 m
  - {type: beam, x: 1.40, y: 0.0, yaw: 0.0, length: 0.20, width: 2.0, height: 0.15}   # 1.30..1.50 m
  - {type: beam, x: 1.70, y: 0.0, yaw: 0.0, length: 0.20, width: 2.0, height: 0.15}   # 1.60..1.80 m
  - {type: beam, x: 2.00, y: 0.0, yaw: 0.0, length: 0.20, width: 2.0, height: 0.15}   # 1.90..2.10 m
  - {type: beam, x: 2.30, y: 0.0, yaw: 0.0, length: 0.20, width: 2.0, height: 0.15}   # 2.20..2.40 m
  - {type: beam, x: 2.60, y: 0.0, yaw: 0.0, length: 0.20, width: 2.0, height: 0.15}   # 2.50..2.70 m
  - {type: beam, x: 2.90, y: 0.0, yaw: 0.0, length: 0.20, width: 2.0, height: 0.15}   # 2.80..3.00 m
  - {type: beam, x: 3.20, y: 0.0, yaw: 0.0, length: 0.20, width: 2.0, height: 0.15}   # 3.10..3.30 m
  - {type: beam, x: 3.50, y: 0.0, yaw: 0.0, length: 0.20, width: 2.0, height: 0.15}   # 3.40..3.60 m
  - {type: beam, x: 3.80, y: 0.0, yaw: 0.0, length: 0.20, width: 2.0, height: 0.15}   # 3.70..3.90 m
