# yaml-language-server: $schema=../spec/scenario.schema.json
# The paper's HEXA simulation (section 6.2) on a HEXA-type geometry (mechanisms.yaml:
# hexa_paper, described in docs/mechanisms.md; not the paper's own dimensions).
# Start: platform origin at z = -0.704 m on the vertical axis, yaw +0.128 rad (rotation
# vector (0, 0, 0.128)); straight path parallel to the x axis at constant orientation.
# Working modes: all +1 (every arm "outside" its rod, as seen along its actuator axis:
# arms hang near vertical, theta = 85.1 / 86.3 deg). Then nu_0 = prod d_ii > 0, so b > 0
# moves s up first. Sampling the induced curve (tests/test_family_hexa.py) gives only S1
# points, each on one chain: chain 6 at s = +0.0902 m (the maximum of s), then chain 2 at
# s = -0.0905 m (the minimum), as in the paper's Fig. 7; no S2 on any branch
# (min |j_s| measure 0.36).
name: hexa_paper
description: Paper section 6.2 - HEXA-type 6-RUS, line parallel to x, b = 3e6 with quintic ramps, 10 s
mechanism: hexa_paper
path:
  type: line
  start: [0.0, 0.0, -0.704, 0.0, 0.0, 0.128]
  direction: [1.0, 0.0, 0.0]
start:
  s: 0.0
  modes: [1, 1, 1, 1, 1, 1]
run:
  duration: 10.0
  b: {profile: quintic, value: 3.0e6, ramp: [2.0, 2.0]}
  gain: 10.0
  rate: 1000.0
  integrator: rk4
