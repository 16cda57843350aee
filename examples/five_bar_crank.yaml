# yaml-language-server: $schema=../sccli/spec/scenario.schema.json
# The paper's five-bar on a line at 122 deg through the paper's start. The line passes
# 0.053 m from chain 2's base, inside the small circle |p - B_2| < m - l = 0.12 m that chain 2
# cannot reach, so along the closed curve chain 2 goes from fully extended to fully folded
# and back on the other side: its arm turns a full revolution every cycle (theta_2 grows by
# 2 pi), like a crank. The curve is closed in (s, theta mod 2 pi); `scp track` finds the
# return to the start with the angles compared modulo 2 pi.
name: five_bar_crank
description: Five-bar on a 122 deg line whose chain 2 arm turns fully every cycle
mechanism: five_bar_paper
path:
  type: line
  start: [0.0, -1.5]
  angle: 122deg
start:
  s: 0.0
  theta: [-pi/2, -pi/2]
run:
  duration: 14.0
  b: 1.0
  gain: 10.0
  rate: 1000.0
  integrator: rk4
