# yaml-language-server: $schema=../schemas/lsystem.schema.json
name: hilbert-curve
title: Hilbert curve
description: >-
  David Hilbert's space-filling curve (1891). The square is split into four quadrants visited
  in a U-shaped order, each holding a smaller, turned copy; at depth n the curve passes through
  the centres of a 2^n by 2^n grid with 4^n - 1 unit steps.
axiom: A
rules:
  A: +BF-AFA-FB+
  B: -AF+BFB+FA-
angle: 90
scale: 1/2
iterations: 6
render:
  stroke: "#2d6a4f"
expect:
  segments: 4^n - 1
  # It fills the square: dimension 2. A count averaged over the grid's offsets sees the
  # square's edge too (about (k + 1)^2 boxes for k a side), so the fit comes up to 2
  # slowly: 1.94 at n = 7, 1.984 at n = 9.
  box_dimension: {value: 2, tolerance: 0.02, iterations: 9}
  closed: false
