# yaml-language-server: $schema=../spec/scenario.schema.json
# Stewart-Gough 6-UPS (symmetric example geometry) moving its platform centre on a
# horizontal circle of radius 0.1 m at z = 0.6 m while the platform turns about z at
# 1 rad per metre of arc.
name: stewart_arc
description: Stewart-Gough 6-UPS on a horizontal arc, turning about z
mechanism: stewart_6ups
path:
  type: arc
  center: [0.0, 0.0, 0.6]
  start: [0.1, 0.0, 0.6, 0.0, 0.0, 0.0]
  axis: [0.0, 0.0, 1.0]
  orientation: {axis: [0.0, 0.0, 1.0], rate: 1.0}
  s_range: [0.0, 0.6283]     # one turn of the 0.1 m arc
start:
  s: 0.0
  modes: [1, 1, 1, 1, 1, 1]
run:
  duration: 10.0
  b: 1.0
  gain: 10.0
  rate: 1000.0
  integrator: rk4
