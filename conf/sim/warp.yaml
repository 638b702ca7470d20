defaults:
  - auto
  - _self_

name: warp
backend: warp
