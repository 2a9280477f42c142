# Nominal standing pose of hyq (source: the robot reference, "default pose").
nominal_joint_angles:   # [rad] HAA, HFE, KFE per leg
  LF: [-0.2, 0.75, -1.5]
  RF: [-0.2, 0.75, -1.5]
  LH: [-0.2, -0.75, 1.5]
  RH: [-0.2, -0.75, 1.5]
