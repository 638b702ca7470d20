# DexMachina: task + auxiliary rewards, hybrid actions, virtual-object-controller curriculum (Algorithm 1).
name: ours
learn: true
curriculum:
  type: virtual_controller
  kp_init: 2500.0       # 1/s^2, mass-normalised weld stiffness (src/sim/virtual_controller.py): the object keeps
                        # to the demo within ~2 mm under random hand actions; 4x below where it goes unstable
  kv_init: 100.0        # 1/s: critical damping of kp_init
  decay_kp: 0.8         # phi_p per decay
  decay_kv: 0.8         # phi_v per decay
  lower_ratio: 0.8      # per-world gains sampled in [lower_ratio, 1] x gain after each decay (reference)
  thresholds: {task: 0.6, imitation: 0.01, bc: 0.01, contact: 0.01}   # sigma per term (reference); at full
                        # strength the zero-action policy scores 0.9 on the task term
  window: 30            # episodes in each reward deque
  wait: 20              # iterations before the first decay
  gap: 10               # iterations between decays
  min_length_frac: 0.9  # episodes must reach this fraction of the clip
  floor: 0.02           # kp below floor * kp_init -> zero
  pace: true            # also decay whenever behind an even schedule that reaches the floor at hard_stop, so a
                        # short budget ends in small steps, not a cliff (false: the reference's behaviour)
  hard_stop: 0.7        # fraction of the training budget (iterations or minutes) after which the gains are zero
