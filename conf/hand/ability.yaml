# Ability Hand (PSYONIC): 10 finger joints, 6 motors (4 mimic couplings). Left and right hand, each on a floating 6-DoF wrist.
# Sources (reference data, not committed): ../shared/hands/ability/ from the repository root, or
# $DEXMACHINA_HANDS_SRC/ability/ (URDFs from dex-urdf via DexMachina, retarget_config.yaml), HANDS.md in that
# hands folder and section 3 of reference-implementation-facts.md.
# The MJCF files below are generated from the URDFs by `python -m src.sim.hands build hand=ability`.
name: ability
source:  # read only by `build`; runs use the MJCF below
  root: ../shared/hands  # relative to the repository; DEXMACHINA_HANDS_SRC overrides it
  dir: ability
gains:  # reference hand_cfgs (ability.py); kp [N m/rad | N/m], kv [N m s/rad | N s/m], force limit [N m | N]
  finger: {kp: 40, kv: 3, force: 50}
  wrist_rot: {kp: 80, kv: 4.5, force: 50}
  wrist_trans: {kp: 300, kv: 4, force: 100}
retarget:  # retarget_config.yaml
  scaling: 1.0
  low_pass_alpha: 1.0
left:
  mjcf: assets/hands/ability/ability_left.xml
  urdf: ability_hand_left_6dof.urdf
  add_wrist: false  # the URDF already has the six wrist joints
  wrist_link: base  # the hand base, child of the last wrist joint
  wrist_trans: [L_forearm_tx_link_joint, L_forearm_ty_link_joint, L_forearm_tz_link_joint]
  wrist_rot: [L_forearm_roll_link_joint, L_forearm_pitch_link_joint, L_forearm_yaw_link_joint]
  finger_joints: [thumb_q1, thumb_q2, index_q1, middle_q1, ring_q1, pinky_q1]
  mimic:  # child: [parent, multiplier, offset], from the URDF <mimic> tags
    index_q2: [index_q1, 1.05851325, 0.72349796]
    middle_q2: [middle_q1, 1.05851325, 0.72349796]
    ring_q2: [ring_q1, 1.05851325, 0.72349796]
    pinky_q2: [pinky_q1, 1.05851325, 0.72349796]
  tip_links: [thumb_tip, index_tip, middle_tip, ring_tip, pinky_tip]  # thumb, index, middle, ring, pinky
  keypoint_links: [thumb_tip, index_tip, middle_tip, ring_tip, pinky_tip, base, thumb_base, thumb_L1,
                   thumb_L2, index_L1, index_L2, middle_L1, middle_L2, ring_L1, ring_L2, pinky_L1, pinky_L2]  # tips, then the collision links (the *_L1 among them)
  collision_links: [base, thumb_base, thumb_L1, thumb_L2, index_L1, index_L2, middle_L1, middle_L2, ring_L1,
                    ring_L2, pinky_L1, pinky_L2]  # K = 12: links with URDF collision geometry
  retarget:
    origin_link: base
    target_links: [thumb_tip, index_tip, middle_tip, ring_tip, pinky_tip, thumb_L1, index_L1, middle_L1, ring_L1,
                   pinky_L1]
    human_idx: [16, 17, 18, 19, 20, 14, 1, 4, 10, 7]  # MANO joints, ARCTIC order (facts table)
right:
  mjcf: assets/hands/ability/ability_right.xml
  urdf: ability_hand_right_6dof.urdf
  add_wrist: false  # the URDF already has the six wrist joints
  wrist_link: base  # the hand base, child of the last wrist joint
  wrist_trans: [R_forearm_tx_link_joint, R_forearm_ty_link_joint, R_forearm_tz_link_joint]
  wrist_rot: [R_forearm_roll_link_joint, R_forearm_pitch_link_joint, R_forearm_yaw_link_joint]
  finger_joints: [thumb_q1, thumb_q2, index_q1, middle_q1, ring_q1, pinky_q1]
  mimic:  # child: [parent, multiplier, offset], from the URDF <mimic> tags
    index_q2: [index_q1, 1.05851325, 0.72349796]
    middle_q2: [middle_q1, 1.05851325, 0.72349796]
    ring_q2: [ring_q1, 1.05851325, 0.72349796]
    pinky_q2: [pinky_q1, 1.05851325, 0.72349796]
  tip_links: [thumb_tip, index_tip, middle_tip, ring_tip, pinky_tip]  # thumb, index, middle, ring, pinky
  keypoint_links: [thumb_tip, index_tip, middle_tip, ring_tip, pinky_tip, base, thumb_base, thumb_L1,
                   thumb_L2, index_L1, index_L2, middle_L1, middle_L2, ring_L1, ring_L2, pinky_L1, pinky_L2]  # tips, then the collision links (the *_L1 among them)
  collision_links: [base, thumb_base, thumb_L1, thumb_L2, index_L1, index_L2, middle_L1, middle_L2, ring_L1,
                    ring_L2, pinky_L1, pinky_L2]  # K = 12: links with URDF collision geometry
  retarget:
    origin_link: base
    target_links: [thumb_tip, index_tip, middle_tip, ring_tip, pinky_tip, thumb_L1, index_L1, middle_L1, ring_L1,
                   pinky_L1]
    human_idx: [16, 17, 18, 19, 20, 14, 1, 4, 10, 7]  # MANO joints, ARCTIC order (facts table)
