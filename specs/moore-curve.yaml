# yaml-language-server: $schema=../schemas/lsystem.schema.json
name: moore-curve
title: Moore curve
description: >-
  E. H. Moore's variant of the Hilbert curve: four Hilbert curves arranged so that the path
  ends one step from where it began, a loop but for its last edge. At depth n it visits all
  4^(n+1) cells of a square grid.
axiom: LFL+F+LFL
rules:
  L: -RF+LFL+FR-
  R: +LF-RFR-FL+
angle: 90
scale: 1/2
iterations: 5
render:
  stroke: "#40916c"
expect:
  segments: 4^(n+1) - 1
  # It fills the square: dimension 2. A count averaged over the grid's offsets sees the
  # square's edge too (about (k + 1)^2 boxes for k a side), so the fit comes up to 2
  # slowly: 1.94 at n = 6, 1.984 at n = 8.
  box_dimension: {value: 2, tolerance: 0.02, iterations: 8}
  closed: false
