# yaml-language-server: $schema=../spec/scenario.schema.json
# Planar 3-RRR (symmetric example geometry) on a spline through four poses (x, y, phi).
name: rrr3_spline
description: Planar 3-RRR on a spline through four poses
mechanism: rrr3_symmetric
path:
  type: spline
  waypoints:
    - [0.0, 0.0, 0.0]
    - [0.05, 0.03, 0.2]
    - [0.08, -0.02, 0.1]
    - [0.12, 0.0, -0.1]
start:
  s: 0.0
  modes: [1, 1, 1]
run:
  duration: 10.0
  b: {profile: constant, value: 1.0, sign: -1}   # nu_0 < 0 here: sign -1 runs towards +s
  gain: 10.0
  rate: 1000.0
  integrator: rk4
