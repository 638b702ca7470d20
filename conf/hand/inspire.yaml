# Inspire RH56: 12 finger joints, 6 motors (6 mimic couplings). Left and right hand, each on a floating 6-DoF wrist.
# Sources (reference data, not committed): ../shared/hands/inspire/ from the repository root, or
# $DEXMACHINA_HANDS_SRC/inspire/ (URDFs from dex-urdf via DexMachina, retarget_config.yaml), HANDS.md in that
# hands folder and section 3 of reference-implementation-facts.md.
# The MJCF files below are generated from the URDFs by `python -m src.sim.hands build hand=inspire`.
name: inspire
source:  # read only by `build`; runs use the MJCF below
  root: ../shared/hands  # relative to the repository; DEXMACHINA_HANDS_SRC overrides it
  dir: inspire
gains:  # reference hand_cfgs (inspire.py); kp [N m/rad | N/m], kv [N m s/rad | N s/m], force limit [N m | N]
  finger: {kp: 20, kv: 1, force: 50}
  wrist_rot: {kp: 80, kv: 5, force: 50}
  wrist_trans: {kp: 350, kv: 12, force: 50}
retarget:  # retarget_config.yaml
  scaling: 1.2
  low_pass_alpha: 0.6
left:
  mjcf: assets/hands/inspire/inspire_left.xml
  urdf: left_xyz_copy.urdf
  add_wrist: false  # the URDF already has the six wrist joints
  wrist_link: base_link  # the hand base, child of the last wrist joint
  wrist_trans: [L_forearm_tx_link_joint, L_forearm_ty_link_joint, L_forearm_tz_link_joint]
  wrist_rot: [L_forearm_roll_link_joint, L_forearm_pitch_link_joint, L_forearm_yaw_link_joint]
  finger_joints: [L_TH_J1, L_TH_J2, L_FF_J1, L_MF_J1, L_RF_J1, L_LF_J1]
  mimic:  # child: [parent, multiplier, offset], from the URDF <mimic> tags
    L_TH_J3: [L_TH_J2, 1, 0]
    L_TH_J4: [L_TH_J2, 1.13, 0]
    L_FF_J2: [L_FF_J1, 1.13, 0]
    L_MF_J2: [L_MF_J1, 1.13, 0]
    L_RF_J2: [L_RF_J1, 1.08, 0]
    L_LF_J2: [L_LF_J1, 1.13, 0]
  tip_links: [L_TH_Tip, L_FF_Tip, L_MF_Tip, L_RF_Tip, L_LF_Tip]  # thumb, index, middle, ring, pinky
  keypoint_links: [L_TH_Tip, L_FF_Tip, L_MF_Tip, L_RF_Tip, L_LF_Tip, base_link, L_TH_L1, L_TH_L2, L_TH_L3,
                   L_TH_L4, L_FF_L1, L_FF_L2, L_MF_L1, L_MF_L2, L_RF_L1, L_RF_L2, L_LF_L1, L_LF_L2]  # tips, then the collision links
  collision_links: [base_link, L_TH_L1, L_TH_L2, L_TH_L3, L_TH_L4, L_FF_L1, L_FF_L2, L_MF_L1, L_MF_L2,
                    L_RF_L1, L_RF_L2, L_LF_L1, L_LF_L2]  # K = 13: links with URDF collision geometry
  retarget:
    origin_link: base_link
    target_links: [L_TH_Tip, L_FF_Tip, L_MF_Tip, L_RF_Tip, L_LF_Tip]
    human_idx: [16, 17, 18, 19, 20]  # MANO joints, ARCTIC order (facts table)
right:
  mjcf: assets/hands/inspire/inspire_right.xml
  urdf: right_xyz_copy.urdf
  add_wrist: false  # the URDF already has the six wrist joints
  wrist_link: base_link  # the hand base, child of the last wrist joint
  wrist_trans: [R_forearm_tx_link_joint, R_forearm_ty_link_joint, R_forearm_tz_link_joint]
  wrist_rot: [R_forearm_roll_link_joint, R_forearm_pitch_link_joint, R_forearm_yaw_link_joint]
  finger_joints: [R_TH_J1, R_TH_J2, R_FF_J1, R_MF_J1, R_RF_J1, R_LF_J1]
  mimic:  # child: [parent, multiplier, offset], from the URDF <mimic> tags
    R_TH_J3: [R_TH_J2, 1, 0]
    R_TH_J4: [R_TH_J2, 1.13, 0]
    R_FF_J2: [R_FF_J1, 1.13, 0]
    R_MF_J2: [R_MF_J1, 1.13, 0]
    R_RF_J2: [R_RF_J1, 1.08, 0]
    R_LF_J2: [R_LF_J1, 1.13, 0]
  tip_links: [R_TH_Tip, R_FF_Tip, R_MF_Tip, R_RF_Tip, R_LF_Tip]  # thumb, index, middle, ring, pinky
  keypoint_links: [R_TH_Tip, R_FF_Tip, R_MF_Tip, R_RF_Tip, R_LF_Tip, base_link, R_TH_L1, R_TH_L2, R_TH_L3,
                   R_TH_L4, R_FF_L1, R_FF_L2, R_MF_L1, R_MF_L2, R_RF_L1, R_RF_L2, R_LF_L1, R_LF_L2]  # tips, then the collision links
  collision_links: [base_link, R_TH_L1, R_TH_L2, R_TH_L3, R_TH_L4, R_FF_L1, R_FF_L2, R_MF_L1, R_MF_L2,
                    R_RF_L1, R_RF_L2, R_LF_L1, R_LF_L2]  # K = 13: links with URDF collision geometry
  retarget:
    origin_link: base_link
    target_links: [R_TH_Tip, R_FF_Tip, R_MF_Tip, R_RF_Tip, R_LF_Tip]
    human_idx: [16, 17, 18, 19, 20]  # MANO joints, ARCTIC order (facts table)
