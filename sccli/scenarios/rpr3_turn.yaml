# yaml-language-server: $schema=../spec/scenario.schema.json
# Planar 3-RPR (symmetric example geometry): the platform moves along x while its angle
# goes linearly from 0 to 30 deg over the first 0.1 m.
name: rpr3_turn
description: Planar 3-RPR on a line along x, turning from 0 to 30 deg over 0.1 m
mechanism: rpr3_symmetric
path:
  type: line
  start: [0.0, 0.0, 0.0]
  direction: [1.0, 0.0]
  orientation: {to: 30deg, at: 0.1}
  s_range: [-0.05, 0.15]
start:
  s: 0.0
run:
  duration: 10.0
  b: {profile: constant, value: 1.0, sign: -1}   # nu_0 < 0 here: sign -1 runs towards +s
  gain: 10.0
  rate: 1000.0
  integrator: rk4
