# yaml-language-server: $schema=../sccli/spec/scenario.schema.json
# The S4 point of five_bar_bifurcation (both chains fully extended at (0, -1.8693) m), with
# its branches. The line enters the lens where both chains reach, so two branches cross
# there (both at the turning point of s); beside the lens the point would be isolated.
#   scp classify examples/five_bar_s4_branches.yaml --branches --plot   # the branch graph
#   scp track examples/five_bar_s4_branches.yaml                         # passes it: switch
# run.branch: switch turns onto the other branch (one chain changes its working mode);
# continue goes straight on (both chains change); stall stops there (the default).
name: five_bar_s4_branches
description: Five-bar line through the double full extension (S4), tracked onto the other branch
mechanism: five_bar_paper
path:
  type: line
  start: [0.3, -1.2]
  direction: [-0.3, -0.6693314312876679]     # towards (0, -sqrt(2.12^2 - 1))
start:
  s: 0.0
  modes: [-1, 1]
run:
  duration: 10.0
  b: -1.0            # towards the S4 point
  gain: 10.0
  transient: 3.0
  branch: switch
