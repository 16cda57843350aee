# yaml-language-server: $schema=../sccli/spec/scenario.schema.json
# The paper's five-bar (section 4, 6.1) written as equations instead of the built-in leg
# model: eta_i = 1/2 (|p - b_i|^2 - m^2) (eq. 11), b_i the elbow of chain i.
# Same line and start as the built-in scenario five_bar_paper; the explicit start theta is
# refined onto eta = 0 by Newton's method (the built-in scenario starts off the manifold).
name: five_bar_equations
description: Paper's five-bar as equations - 135 deg line, b = 1 for 14 s
mechanism:
  type: equations
  description: Planar five-bar of the paper as constraint equations
  source: Paper section 4, eq. 11
  outputs: [x, y]
  actuators: [t1, t2]
  params: {a: 1.0, l: 1.0, m: 1.12}
  constraints:
    - 0.5*((x - a - l*cos(t1))**2 + (y - l*sin(t1))**2 - m**2)
    - 0.5*((x + a - l*cos(t2))**2 + (y - l*sin(t2))**2 - m**2)
  scale: 1.0          # length per radian of actuator motion (the arm length l)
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
