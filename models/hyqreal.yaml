# Nominal standing pose of hyqreal (source: the robot reference, "default pose").
nominal_joint_angles:   # [rad] HAA, HFE, KFE per leg
  LF: [0.0, 0.9, -1.8]
  RF: [0.0, 0.9, -1.8]
  LH: [0.0, 0.9, -1.8]
  RH: [0.0, 0.9, -1.8]
