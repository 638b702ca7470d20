# Physics settings shared by both backends. backend: auto picks warp when CUDA is visible, else cpu.
name: auto
backend: auto
timestep: 0.008333333   # s (1/120): two substeps per 1/60 s control step
substeps: 2
integrator: implicitfast
solver: newton
cone: pyramidal
iterations: 20
ls_iterations: 10
scene:
  floor: true             # plane at z = 0 (collides with the object only)
  support:                # the fixed box the object starts on (reference: 0.2 x 0.2 x 0.1 m, top at 0.95 m)
    enabled: true
    xy: [0.0, -0.08]      # m, centre of the footprint
    top: 0.95             # m, height of the top face
    size: [0.2, 0.2, 0.1] # m, full extents x, y, z
    friction: 1.0
    sizes:                # per object, instead of size (reference: the notebook's support is smaller)
      notebook: [0.15, 0.15, 0.1]
  object_pos: [0.0, 0.0, 0.0]   # m, where the object's free joint starts (episodes set it from the demo)
  hand_gravcomp: 0.8      # body gravity compensation of the hands (reference 0.8; 1 holds a floating hand still)
  hand_armature: 0.1      # on every hand DoF, wrist included (reference: its simulator ignores the URDF's
  hand_damping: 1.0       # dynamics and sets these); null: the hand model's own (assets/hands/*.xml)
collision:                # hand geoms always touch the object; these add more pairs (slower)
  hand_self: true         # contacts between links of one hand (reference: on; adjacent and palm-proximal pairs excluded)
  hand_hand: true         # contacts between the left and the right hand (reference: on)
  hand_world: true        # contacts of the hands with the floor and the support (reference: on)
warp:                     # MuJoCo Warp buffers per world: too small drops contacts or constraint rows (such a
                          # world is reset as unstable), too large costs speed; check `overflow` in the bench
  nconmax: 64             # contacts per world (a pool: one world may use more)
  njmax: null             # constraint rows per world (hard limit); null: 4 nconmax + 2 nv + 6 neq (pyramidal
                          # cones make 4 rows per contact, joint limits 2 per DoF, each weld 6)
  compile_workers: auto   # processes compiling the kernels before the first step (auto: one per core up to
                          # 16 on a GPU, 0 on the CPU); they only fill Warp's kernel cache
