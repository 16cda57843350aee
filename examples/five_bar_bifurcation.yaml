# yaml-language-server: $schema=../sccli/spec/scenario.schema.json
# A path a CI gate should refuse: the five-bar's line passes the point where both chains
# are fully extended at once, (0, -sqrt(2.12^2 - 1)) = (0, -1.8693) m, an S4 bifurcation
# (Type B: nu = 0, tracking stalls there).
#   scp classify examples/five_bar_bifurcation.yaml --fail-on B     # exits 1
name: five_bar_bifurcation
description: Five-bar line through the double full extension (S4, Type B)
mechanism: five_bar_paper
path:
  type: line
  start: [0.3, -1.2]
  direction: [-0.3, -0.6693314312876679]     # towards (0, -sqrt(2.12^2 - 1))
start:
  s: 0.0
  modes: [-1, 1]
