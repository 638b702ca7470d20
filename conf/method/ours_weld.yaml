# @package _global_
# The project's former `ours` (until 2026-12-21), kept as a named preset, not the method: mass-normalised
# welds that carry the object (src/sim/weld_controller.py), a paced curriculum and episodes ended on the
# object and keypoint errors. docs/results.md has what it measured (its result sets are recipe `weld`).
defaults:
  - ours
  - _self_

method:
  name: ours_weld
  curriculum:
    kp_init: 2500.0       # 1/s^2, mass-normalised weld stiffness
    kv_init: 100.0        # 1/s
    decay: [0.8, 0.8, 1.0]
    lower: [0.8, 0.8, 1.0]
    zero_kp: 50.0         # 2 % of kp_init
    zero_lower_kp: 0.0
    wait: 20
    gap: 10
    timing_epochs: 2000   # the former defaults were for 2000 iterations ...
    zero_epochs: 600      # ... with the hard stop at 70 % of the budget
    pace: true
env:
  virtual_controller:
    kind: weld
  terminations:
    early_task: 0.5
    max_keypoint_error: 0.08
    max_object_error: 0.05
  rewards:
    mask_zero_contact: false
