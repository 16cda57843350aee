# An atlas of the paper's five-bar (section 6.1): the straight line through the paper's
# start (0, -1.5) m, its angle swept from 0 to 180 deg in half degrees (361 cases), each
# case classified as `scp classify five_bar_paper --set path.angle=...` would.
#
#   scp sweep examples/sweep_five_bar_angles.yaml --locate --out scp-out/angles
#
# --locate bisects on the angle wherever the curve's topology changes between two
# neighbouring cases, and minimises the smallest measures where they dip between cases.
# docs/sweep.md shows the atlas and checks the located angles against the geometry:
# the line is tangent to a chain's inner circle |p - base| = m - l = 0.12 m (an S3, the
# curve pinches and splits) at 52.493, 60.127, 119.873 and 127.507 deg, and passes the point
# where both chains are fully extended, (0, -sqrt(2.12^2 - 1)), at exactly 90 deg (an S4).
name: sweep_five_bar_angles
description: The paper's five-bar, line angle 0..180 deg through the paper's start
scenario: five_bar_paper
vary:
  path.angle: {from: 0deg, to: 180deg, num: 361}
run: classify
