# Schunk SVH: 20 finger joints driven by 9 motors (11 mimic couplings). Left and right hand, each on a floating 6-DoF wrist.
# Sources (reference data, not committed): ../shared/hands/schunk/ from the repository root, or
# $DEXMACHINA_HANDS_SRC/schunk/ (URDFs from dex-urdf via DexMachina, retarget_config.yaml), HANDS.md in that
# hands folder and section 3 of reference-implementation-facts.md.
# The MJCF files below are generated from the URDFs by `python -m src.sim.hands build hand=schunk`.
name: schunk
source:  # read only by `build`; runs use the MJCF below
  root: ../shared/hands  # relative to the repository; DEXMACHINA_HANDS_SRC overrides it
  dir: schunk
gains:  # reference hand_cfgs (schunk.py); kp [N m/rad | N/m], kv [N m s/rad | N s/m], force limit [N m | N]
  finger: {kp: 80, kv: 4.5, force: 80}
  wrist_rot: {kp: 80, kv: 5, force: 100}
  wrist_trans: {kp: 350, kv: 8, force: 100}
retarget:  # retarget_config.yaml
  scaling: 1.3
  low_pass_alpha: 1.0
left:
  mjcf: assets/hands/schunk/schunk_left.xml
  urdf: schunk_hand_left_6dof.urdf
  add_wrist: false  # the URDF already has the six wrist joints
  wrist_link: left_hand_base_link  # the hand base, child of the last wrist joint
  wrist_trans: [L_forearm_tx_link_joint, L_forearm_ty_link_joint, L_forearm_tz_link_joint]
  wrist_rot: [L_forearm_roll_link_joint, L_forearm_pitch_link_joint, L_forearm_yaw_link_joint]
  finger_joints: [left_hand_Thumb_Opposition, left_hand_Thumb_Flexion, left_hand_Ring_Finger,
                  left_hand_Finger_Spread, left_hand_Pinky, left_hand_Index_Finger_Proximal,
                  left_hand_Index_Finger_Distal, left_hand_Middle_Finger_Proximal,
                  left_hand_Middle_Finger_Distal]
  mimic:  # child: [parent, multiplier, offset], from the URDF <mimic> tags
    left_hand_j3: [left_hand_Thumb_Flexion, 1.01511, 0]
    left_hand_j4: [left_hand_Thumb_Flexion, 1.44889, 0]
    # The left URDF says multiplier +1, which drives j5 out of its own range [-0.988, 0]; the right hand
    # (j5 range [0, 0.988]) and the mirror symmetry say -1. Corrected here; the converter warns about it.
    left_hand_j5: [left_hand_Thumb_Opposition, -1, 0]
    left_hand_ring_spread: [left_hand_Finger_Spread, 0.5, 0]
    left_hand_j12: [left_hand_Ring_Finger, 1.3588, 0]
    left_hand_j16: [left_hand_Ring_Finger, 1.42093, 0]
    left_hand_j13: [left_hand_Pinky, 1.3588, 0]
    left_hand_j17: [left_hand_Pinky, 1.42307, 0]
    left_hand_index_spread: [left_hand_Finger_Spread, 0.5, 0]
    left_hand_j14: [left_hand_Index_Finger_Distal, 1.045, 0]
    left_hand_j15: [left_hand_Middle_Finger_Distal, 1.0454, 0]
  tip_links: [thtip, fftip, mftip, rftip, lftip]  # thumb, index, middle, ring, pinky
  keypoint_links: [thtip, fftip, mftip, rftip, lftip, left_hand_base_link, left_hand_e1, left_hand_z,
                   left_hand_a, left_hand_b, left_hand_c, left_hand_e2, left_hand_virtual_j, left_hand_j,
                   left_hand_n, left_hand_r, left_hand_virtual_i, left_hand_i, left_hand_m, left_hand_q,
                   left_hand_virtual_l, left_hand_l, left_hand_p, left_hand_t, left_hand_virtual_k,
                   left_hand_k, left_hand_o, left_hand_s]  # tips, then the collision links (b, p, o, n, i among them)
  collision_links: [left_hand_base_link, left_hand_e1, left_hand_z, left_hand_a, left_hand_b, left_hand_c,
                    left_hand_e2, left_hand_virtual_j, left_hand_j, left_hand_n, left_hand_r,
                    left_hand_virtual_i, left_hand_i, left_hand_m, left_hand_q, left_hand_virtual_l,
                    left_hand_l, left_hand_p, left_hand_t, left_hand_virtual_k, left_hand_k, left_hand_o,
                    left_hand_s]  # K = 23: links with URDF collision geometry
  retarget:
    origin_link: left_hand_base_link
    target_links: [thtip, fftip, mftip, rftip, lftip, left_hand_b, left_hand_p, left_hand_o, left_hand_n, left_hand_i]
    human_idx: [16, 17, 18, 19, 20, 14, 2, 5, 11, 8]  # MANO joints, ARCTIC order (facts table)
right:
  mjcf: assets/hands/schunk/schunk_right.xml
  urdf: schunk_hand_right_6dof.urdf
  add_wrist: false  # the URDF already has the six wrist joints
  wrist_link: right_hand_base_link  # the hand base, child of the last wrist joint
  wrist_trans: [R_forearm_tx_link_joint, R_forearm_ty_link_joint, R_forearm_tz_link_joint]
  wrist_rot: [R_forearm_roll_link_joint, R_forearm_pitch_link_joint, R_forearm_yaw_link_joint]
  finger_joints: [right_hand_Thumb_Opposition, right_hand_Thumb_Flexion, right_hand_Ring_Finger,
                  right_hand_Finger_Spread, right_hand_Pinky, right_hand_Index_Finger_Proximal,
                  right_hand_Index_Finger_Distal, right_hand_Middle_Finger_Proximal,
                  right_hand_Middle_Finger_Distal]
  mimic:  # child: [parent, multiplier, offset], from the URDF <mimic> tags
    right_hand_j3: [right_hand_Thumb_Flexion, 1.01511, 0]
    right_hand_j4: [right_hand_Thumb_Flexion, 1.44889, 0]
    right_hand_j5: [right_hand_Thumb_Opposition, 1, 0]
    right_hand_ring_spread: [right_hand_Finger_Spread, 0.5, 0]
    right_hand_j12: [right_hand_Ring_Finger, 1.3588, 0]
    right_hand_j16: [right_hand_Ring_Finger, 1.42093, 0]
    right_hand_j13: [right_hand_Pinky, 1.3588, 0]
    right_hand_j17: [right_hand_Pinky, 1.42307, 0]
    right_hand_index_spread: [right_hand_Finger_Spread, 0.5, 0]
    right_hand_j14: [right_hand_Index_Finger_Distal, 1.045, 0]
    right_hand_j15: [right_hand_Middle_Finger_Distal, 1.0454, 0]
  tip_links: [thtip, fftip, mftip, rftip, lftip]  # thumb, index, middle, ring, pinky
  keypoint_links: [thtip, fftip, mftip, rftip, lftip, right_hand_base_link, right_hand_e1, right_hand_z,
                   right_hand_a, right_hand_b, right_hand_c, right_hand_e2, right_hand_virtual_j,
                   right_hand_j, right_hand_n, right_hand_r, right_hand_virtual_i, right_hand_i,
                   right_hand_m, right_hand_q, right_hand_virtual_l, right_hand_l, right_hand_p,
                   right_hand_t, right_hand_virtual_k, right_hand_k, right_hand_o, right_hand_s]  # tips, then the collision links (b, p, o, n, i among them)
  collision_links: [right_hand_base_link, right_hand_e1, right_hand_z, right_hand_a, right_hand_b,
                    right_hand_c, right_hand_e2, right_hand_virtual_j, right_hand_j, right_hand_n,
                    right_hand_r, right_hand_virtual_i, right_hand_i, right_hand_m, right_hand_q,
                    right_hand_virtual_l, right_hand_l, right_hand_p, right_hand_t, right_hand_virtual_k,
                    right_hand_k, right_hand_o, right_hand_s]  # K = 23: links with URDF collision geometry
  retarget:
    origin_link: right_hand_base_link
    target_links: [thtip, fftip, mftip, rftip, lftip, right_hand_b, right_hand_p, right_hand_o, right_hand_n, right_hand_i]
    human_idx: [16, 17, 18, 19, 20, 14, 2, 5, 11, 8]  # MANO joints, ARCTIC order (facts table)
