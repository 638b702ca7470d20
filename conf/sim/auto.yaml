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
