# DexMachina: task + auxiliary rewards, hybrid actions, virtual-object-controller curriculum (Algorithm 1).
name: ours
learn: true
curriculum:
  type: virtual_controller
  kp_init: 400.0        # 1/s^2, mass-normalised (src/sim/virtual_controller.py): strong enough to carry the object
  kv_init: 40.0         # 1/s: critical damping of kp_init
  decay_kp: 0.8         # phi_p per decay
  decay_kv: 0.8         # phi_v per decay
  lower_ratio: 0.8      # per-world gains sampled in [lower_ratio, 1] x gain after each decay (reference)
  thresholds: {task: 0.5, imitation: 0.01, bc: 0.01, contact: 0.01}   # sigma per term (reference: task 0.6 with its
                        # milder hinge distance; with the paper's |a - a*| the zero-action policy scores 0.68)
  window: 30            # episodes in each reward deque
  wait: 20              # iterations before the first decay
  gap: 10               # iterations between decays
  min_length_frac: 0.9  # episodes must reach this fraction of the clip
  floor: 0.02           # kp below floor * kp_init -> zero
  hard_stop: 0.7        # fraction of the training budget (iterations or minutes) after which the gains are zero
