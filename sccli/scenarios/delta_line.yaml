# yaml-language-server: $schema=../spec/scenario.schema.json
# Delta robot (Williams' ABB FlexPicker dimensions, mechanisms.yaml: delta_williams) on a
# horizontal line through (0, 0, -1.0) m along x; knee-out working modes.
name: delta_line
description: Delta (Williams / FlexPicker dimensions) on a horizontal line at z = -1 m
mechanism: delta_williams
path:
  type: line
  start: [0.0, 0.0, -1.0]
  direction: [1.0, 0.0, 0.0]
start:
  s: 0.0
  modes: [1, 1, 1]
payload: {mass: 1.0}   # the IRB 360-1/1130 rated payload (ABB)
run:
  duration: 10.0
  b: 1.0
  gain: 10.0
  rate: 1000.0
  integrator: rk4
