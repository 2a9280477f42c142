# Beam scenario of the thesis' Fig. 5.7: wooden beams of 20 x 120 x 15 cm at different
# heights and orientations. A beam lies either flat (15 cm high, 20 cm along the walking
# direction x) or on its edge (20 cm high, 15 cm along x), 120 cm across, yawed by
# -0.3..0.3 rad. Centres 0.65 m apart from x = 1.2 m to 5.1 m: the obstacles span about
# 1.0..5.3 m, so a trot at 0.4 m/s crosses them in about 10 s. The robot starts at x = 0
# facing +x; the corridor is flat ground otherwise. With yaw 0.3 a beam reaches 0.27 m along
# x from its centre, and neighbours stay at least 16 cm apart along x.
#
# Run:
#   trotlab rollout --scenario examples/scenario_beams.yaml --robot hyq --vf 0.4 --out out/beams
#
# Units m, rad. 2 cm cells tile the extent; outside it the border height continues.
resolution: 0.02
extent: [-1.0, -1.5, 7.0, 1.5]
ground: 0.0
obstacles:
  - {type: beam, x: 1.20, y:  0.00, yaw:  0.00, length: 0.20, width: 1.20, height: 0.15}  # flat
  - {type: beam, x: 1.85, y:  0.05, yaw:  0.30, length: 0.15, width: 1.20, height: 0.20}  # on edge
  - {type: beam, x: 2.50, y: -0.05, yaw: -0.20, length: 0.20, width: 1.20, height: 0.15}  # flat
  - {type: beam, x: 3.15, y:  0.00, yaw:  0.15, length: 0.15, width: 1.20, height: 0.20}  # on edge
  - {type: beam, x: 3.80, y:  0.05, yaw: -0.30, length: 0.20, width: 1.20, height: 0.15}  # flat
  - {type: beam, x: 4.45, y: -0.05, yaw:  0.25, length: 0.15, width: 1.20, height: 0.20}  # on edge
  - {type: beam, x: 5.10, y:  0.00, yaw: -0.10, length: 0.20, width: 1.20, height: 0.15}  # flat
