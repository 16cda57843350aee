# yaml-language-server: $schema=../spec/scenario.schema.json
# The paper's five-bar simulation (section 6.1): straight line at 135 deg through
# (0, -1.5) m, start theta_i = -pi/2 (off the manifold: eta_i = -0.0022), b = 1, 14 s.
name: five_bar_paper
description: Paper section 6.1 - five-bar on a 135 deg line, b = 1 for 14 s
mechanism: five_bar_paper
path:
  type: line
  start: [0.0, -1.5]
  angle: 135deg
start:
  s: 0.0
  theta: [-90deg, -90deg]
run:
  duration: 14.0
  b: 1.0
  gain: 10.0
  rate: 1000.0
  integrator: rk4
