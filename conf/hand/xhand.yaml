# XHand (Robotera): 12 independently actuated finger joints. Left and right hand, each on a floating 6-DoF wrist.
# Sources (reference data, not committed): ../shared/hands/xhand/ from the repository root, or
# $DEXMACHINA_HANDS_SRC/xhand/ (URDFs from dex-urdf via DexMachina, retarget_config.yaml), HANDS.md in that
# hands folder and section 3 of reference-implementation-facts.md.
# The MJCF files below are generated from the URDFs by `python -m src.sim.hands build hand=xhand`.
name: xhand
source:  # read only by `build`; runs use the MJCF below
  root: ../shared/hands  # relative to the repository; DEXMACHINA_HANDS_SRC overrides it
  dir: xhand
gains:  # reference hand_cfgs (xhand.py); kp [N m/rad | N/m], kv [N m s/rad | N s/m], force limit [N m | N]
  finger: {kp: 20, kv: 1.5, force: 100}
  wrist_rot: {kp: 60, kv: 3, force: 100}
  wrist_trans: {kp: 350, kv: 15, force: 100}
retarget:  # retarget_config.yaml
  scaling: 1.4
  low_pass_alpha: 0.6
left:
  mjcf: assets/hands/xhand/xhand_left.xml
  urdf: xhand_left_6dof.urdf
  add_wrist: false  # the URDF already has the six wrist joints
  wrist_link: left_hand_link  # the hand base, child of the last wrist joint
  wrist_trans: [L_forearm_tx_link_joint, L_forearm_ty_link_joint, L_forearm_tz_link_joint]
  wrist_rot: [L_forearm_roll_link_joint, L_forearm_pitch_link_joint, L_forearm_yaw_link_joint]
  finger_joints: [left_hand_thumb_bend_joint, left_hand_thumb_rota_joint1, left_hand_thumb_rota_joint2,
                  left_hand_index_bend_joint, left_hand_index_joint1, left_hand_index_joint2,
                  left_hand_mid_joint1, left_hand_mid_joint2, left_hand_ring_joint1, left_hand_ring_joint2,
                  left_hand_pinky_joint1, left_hand_pinky_joint2]
  mimic: {}
  tip_links: [left_hand_thumb_rota_tip, left_hand_index_rota_tip, left_hand_mid_tip, left_hand_ring_tip,
              left_hand_pinky_tip]  # thumb, index, middle, ring, pinky
  keypoint_links: [left_hand_thumb_rota_tip, left_hand_index_rota_tip, left_hand_mid_tip, left_hand_ring_tip,
                   left_hand_pinky_tip, left_hand_link, left_hand_thumb_bend_link,
                   left_hand_thumb_rota_link1, left_hand_thumb_rota_link2, left_hand_index_bend_link,
                   left_hand_index_rota_link1, left_hand_index_rota_link2, left_hand_mid_link1,
                   left_hand_mid_link2, left_hand_ring_link1, left_hand_ring_link2, left_hand_pinky_link1,
                   left_hand_pinky_link2]  # tips, then the collision links
  collision_links: [left_hand_link, left_hand_thumb_bend_link, left_hand_thumb_rota_link1,
                    left_hand_thumb_rota_link2, left_hand_index_bend_link, left_hand_index_rota_link1,
                    left_hand_index_rota_link2, left_hand_mid_link1, left_hand_mid_link2,
                    left_hand_ring_link1, left_hand_ring_link2, left_hand_pinky_link1, left_hand_pinky_link2]  # K = 13: links with URDF collision geometry
  retarget:
    origin_link: left_hand_link
    target_links: [left_hand_thumb_rota_tip, left_hand_index_rota_tip, left_hand_mid_tip, left_hand_ring_tip,
                   left_hand_pinky_tip]
    human_idx: [16, 17, 18, 19, 20]  # MANO joints, ARCTIC order (facts table)
right:
  mjcf: assets/hands/xhand/xhand_right.xml
  urdf: xhand_right_6dof.urdf
  add_wrist: false  # the URDF already has the six wrist joints
  wrist_link: right_hand_link  # the hand base, child of the last wrist joint
  wrist_trans: [R_forearm_tx_link_joint, R_forearm_ty_link_joint, R_forearm_tz_link_joint]
  wrist_rot: [R_forearm_roll_link_joint, R_forearm_pitch_link_joint, R_forearm_yaw_link_joint]
  finger_joints: [right_hand_thumb_bend_joint, right_hand_thumb_rota_joint1, right_hand_thumb_rota_joint2,
                  right_hand_index_bend_joint, right_hand_index_joint1, right_hand_index_joint2,
                  right_hand_mid_joint1, right_hand_mid_joint2, right_hand_ring_joint1,
                  right_hand_ring_joint2, right_hand_pinky_joint1, right_hand_pinky_joint2]
  mimic: {}
  tip_links: [right_hand_thumb_rota_tip, right_hand_index_rota_tip, right_hand_mid_tip, right_hand_ring_tip,
              right_hand_pinky_tip]  # thumb, index, middle, ring, pinky
  keypoint_links: [right_hand_thumb_rota_tip, right_hand_index_rota_tip, right_hand_mid_tip,
                   right_hand_ring_tip, right_hand_pinky_tip, right_hand_link, right_hand_thumb_bend_link,
                   right_hand_thumb_rota_link1, right_hand_thumb_rota_link2, right_hand_index_bend_link,
                   right_hand_index_rota_link1, right_hand_index_rota_link2, right_hand_mid_link1,
                   right_hand_mid_link2, right_hand_ring_link1, right_hand_ring_link2,
                   right_hand_pinky_link1, right_hand_pinky_link2]  # tips, then the collision links
  collision_links: [right_hand_link, right_hand_thumb_bend_link, right_hand_thumb_rota_link1,
                    right_hand_thumb_rota_link2, right_hand_index_bend_link, right_hand_index_rota_link1,
                    right_hand_index_rota_link2, right_hand_mid_link1, right_hand_mid_link2,
                    right_hand_ring_link1, right_hand_ring_link2, right_hand_pinky_link1,
                    right_hand_pinky_link2]  # K = 13: links with URDF collision geometry
  retarget:
    origin_link: right_hand_link
    target_links: [right_hand_thumb_rota_tip, right_hand_index_rota_tip, right_hand_mid_tip,
                   right_hand_ring_tip, right_hand_pinky_tip]
    human_idx: [16, 17, 18, 19, 20]  # MANO joints, ARCTIC order (facts table)
