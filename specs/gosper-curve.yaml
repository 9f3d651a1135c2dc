# yaml-language-server: $schema=../schemas/lsystem.schema.json
name: gosper-curve
title: Gosper curve
description: >-
  Bill Gosper's flowsnake (1973), a space-filling curve on the hexagonal lattice. Seven copies
  at 1/sqrt(7) of the size make the whole, and the curve fills the Gosper island, a tile whose
  own boundary is a fractal.
axiom: A
rules:
  A: A-B--B+A++AA+B-
  B: +A-AA--B-A++A+B
angle: 60
scale: 1/sqrt(7)
iterations: 4
actions:
  A: draw
  B: draw
render:
  stroke: "#3a0ca3"
expect:
  length_ratio: sqrt(7)
  segments: 7^n
  similarity_dimension: 2
  closed: false
