# yaml-language-server: $schema=../sccli/spec/scenario.schema.json
# The paper's five-bar with coupled actuator coordinates u = A theta, A = [[2, 1], [1, 1]]
# (det A = 1), so theta_1 = u1 - u2 and theta_2 = 2 u2 - u1. Each motor now moves both arms:
# J_theta = D_theta phi A^-1 is full and the cofactor null space (eq. 8) is used. The
# singular points along the path are those of five_bar_equations, and of the same kinds.
name: five_bar_coupled
description: Five-bar with coupled actuators u = A theta (full J_theta), 135 deg line
mechanism:
  type: equations
  description: Paper's five-bar driven through a coupling u = A theta, A = [[2, 1], [1, 1]]
  outputs: [x, y]
  actuators: [u1, u2]
  params: {a: 1.0, l: 1.0, m: 1.12}
  constraints:
    - 0.5*((x - a - l*cos(u1 - u2))**2 + (y - l*sin(u1 - u2))**2 - m**2)
    - 0.5*((x + a - l*cos(2*u2 - u1))**2 + (y - l*sin(2*u2 - u1))**2 - m**2)
path:
  type: line
  start: [0.0, -1.5]
  angle: 135deg
start:
  s: 0.0
  theta: [-270deg, -180deg]      # u = A (-90deg, -90deg)
run:
  duration: 14.0
  b: 1.0
  gain: 10.0
  rate: 1000.0
  integrator: rk4
