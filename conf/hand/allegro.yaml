# Allegro Hand (Wonik Robotics): 4 fingers x 4 joints, no coupling. Left and right hand, each on a floating 6-DoF wrist.
# Sources (reference data, not committed): ../shared/hands/allegro/ from the repository root, or
# $DEXMACHINA_HANDS_SRC/allegro/ (URDFs from dex-urdf via DexMachina, retarget_config.yaml), HANDS.md in that
# hands folder and section 3 of reference-implementation-facts.md.
# The MJCF files below are generated from the URDFs by `python -m src.sim.hands build hand=allegro`.
name: allegro
source:  # read only by `build`; runs use the MJCF below
  root: ../shared/hands  # relative to the repository; DEXMACHINA_HANDS_SRC overrides it
  dir: allegro
gains:  # reference hand_cfgs (allegro.py); kp [N m/rad | N/m], kv [N m s/rad | N s/m], force limit [N m | N]
  finger: {kp: 30, kv: 2, force: 100}
  wrist_rot: {kp: 60, kv: 5, force: 100}
  wrist_trans: {kp: 350, kv: 20, force: 100}
retarget:  # retarget_config.yaml
  scaling: 1.7
  low_pass_alpha: 1.0
left:
  mjcf: assets/hands/allegro/allegro_left.xml
  urdf: allegro_hand_left_6dof.urdf
  add_wrist: false  # the URDF already has the six wrist joints
  wrist_link: base_dummy_link  # the hand base, child of the last wrist joint
  wrist_trans: [L_forearm_tx_link_joint, L_forearm_ty_link_joint, L_forearm_tz_link_joint]
  wrist_rot: [L_forearm_roll_link_joint, L_forearm_pitch_link_joint, L_forearm_yaw_link_joint]
  finger_joints: [joint_0.0, joint_1.0, joint_2.0, joint_3.0, joint_4.0, joint_5.0, joint_6.0, joint_7.0,
                  joint_8.0, joint_9.0, joint_10.0, joint_11.0, joint_12.0, joint_13.0, joint_14.0,
                  joint_15.0]
  mimic: {}
  tip_links: [link_15.0_tip, link_11.0_tip, link_7.0_tip, link_3.0_tip]  # thumb, index, middle, ring (the two sides differ)
  keypoint_links: [link_15.0_tip, link_11.0_tip, link_7.0_tip, link_3.0_tip, base_link, link_0.0, link_1.0,
                   link_2.0, link_3.0, link_4.0, link_5.0, link_6.0, link_7.0, link_8.0, link_9.0, link_10.0,
                   link_11.0, link_12.0, link_13.0, link_14.0, link_15.0]  # tips, then the collision links
  collision_links: [base_link, link_0.0, link_1.0, link_2.0, link_3.0, link_3.0_tip, link_4.0, link_5.0,
                    link_6.0, link_7.0, link_7.0_tip, link_8.0, link_9.0, link_10.0, link_11.0,
                    link_11.0_tip, link_12.0, link_13.0, link_14.0, link_15.0, link_15.0_tip]  # K = 21: links with URDF collision geometry
  retarget:
    origin_link: base_dummy_link
    target_links: [link_15.0_tip, link_11.0_tip, link_7.0_tip, link_3.0_tip]
    human_idx: [16, 17, 18, 19]  # MANO joints, ARCTIC order (facts table)
right:
  mjcf: assets/hands/allegro/allegro_right.xml
  urdf: allegro_hand_right_6dof.urdf
  add_wrist: false  # the URDF already has the six wrist joints
  wrist_link: base_dummy_link  # the hand base, child of the last wrist joint
  wrist_trans: [R_forearm_tx_link_joint, R_forearm_ty_link_joint, R_forearm_tz_link_joint]
  wrist_rot: [R_forearm_roll_link_joint, R_forearm_pitch_link_joint, R_forearm_yaw_link_joint]
  finger_joints: [joint_0.0, joint_1.0, joint_2.0, joint_3.0, joint_4.0, joint_5.0, joint_6.0, joint_7.0,
                  joint_8.0, joint_9.0, joint_10.0, joint_11.0, joint_12.0, joint_13.0, joint_14.0,
                  joint_15.0]
  mimic: {}
  tip_links: [link_15.0_tip, link_3.0_tip, link_7.0_tip, link_11.0_tip]  # thumb, index, middle, ring (the two sides differ)
  keypoint_links: [link_15.0_tip, link_3.0_tip, link_7.0_tip, link_11.0_tip, base_link, link_0.0, link_1.0,
                   link_2.0, link_3.0, link_4.0, link_5.0, link_6.0, link_7.0, link_8.0, link_9.0, link_10.0,
                   link_11.0, link_12.0, link_13.0, link_14.0, link_15.0]  # tips, then the collision links
  collision_links: [base_link, link_0.0, link_1.0, link_2.0, link_3.0, link_3.0_tip, link_4.0, link_5.0,
                    link_6.0, link_7.0, link_7.0_tip, link_8.0, link_9.0, link_10.0, link_11.0,
                    link_11.0_tip, link_12.0, link_13.0, link_14.0, link_15.0, link_15.0_tip]  # K = 21: links with URDF collision geometry
  retarget:
    origin_link: base_dummy_link
    target_links: [link_15.0_tip, link_3.0_tip, link_7.0_tip, link_11.0_tip]
    human_idx: [16, 17, 18, 19]  # MANO joints, ARCTIC order (facts table)
