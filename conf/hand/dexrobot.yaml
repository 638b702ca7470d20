# DexHand021 (DexRobot): 20 independently actuated finger joints. Left and right hand, each on a floating 6-DoF wrist.
# Sources (reference data, not committed): ../shared/hands/dexrobot/ from the repository root, or
# $DEXMACHINA_HANDS_SRC/dexrobot/ (URDFs from dex-urdf via DexMachina, retarget_config.yaml), HANDS.md in that
# hands folder and section 3 of reference-implementation-facts.md.
# The MJCF files below are generated from the URDFs by `python -m src.sim.hands build hand=dexrobot`.
name: dexrobot
source:  # read only by `build`; runs use the MJCF below
  root: ../shared/hands  # relative to the repository; DEXMACHINA_HANDS_SRC overrides it
  dir: dexrobot
gains:  # reference hand_cfgs (dexrobot.py); kp [N m/rad | N/m], kv [N m s/rad | N s/m], force limit [N m | N]
  finger: {kp: 50, kv: 3, force: 100}
  wrist_rot: {kp: 70, kv: 4, force: 100}
  wrist_trans: {kp: 300, kv: 15, force: 100}
retarget:  # retarget_config.yaml
  scaling: 1.2
  low_pass_alpha: 1.0
left:
  mjcf: assets/hands/dexrobot/dexrobot_left.xml
  urdf: dexhand021_left_6dof.urdf
  add_wrist: false  # the URDF already has the six wrist joints
  wrist_link: base_dummy  # the hand base, child of the last wrist joint
  wrist_trans: [L_forearm_tx_link_joint, L_forearm_ty_link_joint, L_forearm_tz_link_joint]
  wrist_rot: [L_forearm_roll_link_joint, L_forearm_pitch_link_joint, L_forearm_yaw_link_joint]
  finger_joints: [l_f_joint1_1, l_f_joint1_2, l_f_joint1_3, l_f_joint1_4, l_f_joint2_1, l_f_joint2_2,
                  l_f_joint2_3, l_f_joint2_4, l_f_joint3_1, l_f_joint3_2, l_f_joint3_3, l_f_joint3_4,
                  l_f_joint4_1, l_f_joint4_2, l_f_joint4_3, l_f_joint4_4, l_f_joint5_1, l_f_joint5_2,
                  l_f_joint5_3, l_f_joint5_4]
  mimic: {}
  tip_links: [l_f_link1_tip, l_f_link2_tip, l_f_link3_tip, l_f_link4_tip, l_f_link5_tip]  # thumb, index, middle, ring, pinky
  keypoint_links: [l_f_link1_tip, l_f_link2_tip, l_f_link3_tip, l_f_link4_tip, l_f_link5_tip, left_hand_base,
                   l_f_link1_1, l_f_link1_2, l_f_link1_3, l_f_link1_4, l_f_link1_pad, l_f_link2_1,
                   l_f_link2_2, l_f_link2_3, l_f_link2_4, l_f_link2_pad, l_f_link3_1, l_f_link3_2,
                   l_f_link3_3, l_f_link3_4, l_f_link3_pad, l_f_link4_1, l_f_link4_2, l_f_link4_3,
                   l_f_link4_4, l_f_link4_pad, l_f_link5_1, l_f_link5_2, l_f_link5_3, l_f_link5_4,
                   l_f_link5_pad]  # tips, then the collision links
  collision_links: [left_hand_base, l_f_link1_1, l_f_link1_2, l_f_link1_3, l_f_link1_4, l_f_link1_tip,
                    l_f_link1_pad, l_f_link2_1, l_f_link2_2, l_f_link2_3, l_f_link2_4, l_f_link2_tip,
                    l_f_link2_pad, l_f_link3_1, l_f_link3_2, l_f_link3_3, l_f_link3_4, l_f_link3_tip,
                    l_f_link3_pad, l_f_link4_1, l_f_link4_2, l_f_link4_3, l_f_link4_4, l_f_link4_tip,
                    l_f_link4_pad, l_f_link5_1, l_f_link5_2, l_f_link5_3, l_f_link5_4, l_f_link5_tip,
                    l_f_link5_pad]  # K = 31: links with URDF collision geometry
  retarget:
    origin_link: base_dummy
    target_links: [l_f_link1_tip, l_f_link2_tip, l_f_link3_tip, l_f_link4_tip, l_f_link5_tip]
    human_idx: [16, 17, 18, 19, 20]  # MANO joints, ARCTIC order (facts table)
right:
  mjcf: assets/hands/dexrobot/dexrobot_right.xml
  urdf: dexhand021_right_6dof.urdf
  add_wrist: false  # the URDF already has the six wrist joints
  wrist_link: base_dummy  # the hand base, child of the last wrist joint
  wrist_trans: [R_forearm_tx_link_joint, R_forearm_ty_link_joint, R_forearm_tz_link_joint]
  wrist_rot: [R_forearm_roll_link_joint, R_forearm_pitch_link_joint, R_forearm_yaw_link_joint]
  finger_joints: [r_f_joint1_1, r_f_joint1_2, r_f_joint1_3, r_f_joint1_4, r_f_joint2_1, r_f_joint2_2,
                  r_f_joint2_3, r_f_joint2_4, r_f_joint3_1, r_f_joint3_2, r_f_joint3_3, r_f_joint3_4,
                  r_f_joint4_1, r_f_joint4_2, r_f_joint4_3, r_f_joint4_4, r_f_joint5_1, r_f_joint5_2,
                  r_f_joint5_3, r_f_joint5_4]
  mimic: {}
  tip_links: [r_f_link1_tip, r_f_link2_tip, r_f_link3_tip, r_f_link4_tip, r_f_link5_tip]  # thumb, index, middle, ring, pinky
  keypoint_links: [r_f_link1_tip, r_f_link2_tip, r_f_link3_tip, r_f_link4_tip, r_f_link5_tip,
                   right_hand_base, r_f_link1_1, r_f_link1_2, r_f_link1_3, r_f_link1_4, r_f_link1_pad,
                   r_f_link2_1, r_f_link2_2, r_f_link2_3, r_f_link2_4, r_f_link2_pad, r_f_link3_1,
                   r_f_link3_2, r_f_link3_3, r_f_link3_4, r_f_link3_pad, r_f_link4_1, r_f_link4_2,
                   r_f_link4_3, r_f_link4_4, r_f_link4_pad, r_f_link5_1, r_f_link5_2, r_f_link5_3,
                   r_f_link5_4, r_f_link5_pad]  # tips, then the collision links
  collision_links: [right_hand_base, r_f_link1_1, r_f_link1_2, r_f_link1_3, r_f_link1_4, r_f_link1_tip,
                    r_f_link1_pad, r_f_link2_1, r_f_link2_2, r_f_link2_3, r_f_link2_4, r_f_link2_tip,
                    r_f_link2_pad, r_f_link3_1, r_f_link3_2, r_f_link3_3, r_f_link3_4, r_f_link3_tip,
                    r_f_link3_pad, r_f_link4_1, r_f_link4_2, r_f_link4_3, r_f_link4_4, r_f_link4_tip,
                    r_f_link4_pad, r_f_link5_1, r_f_link5_2, r_f_link5_3, r_f_link5_4, r_f_link5_tip,
                    r_f_link5_pad]  # K = 31: links with URDF collision geometry
  retarget:
    origin_link: base_dummy
    target_links: [r_f_link1_tip, r_f_link2_tip, r_f_link3_tip, r_f_link4_tip, r_f_link5_tip]
    human_idx: [16, 17, 18, 19, 20]  # MANO joints, ARCTIC order (facts table)
