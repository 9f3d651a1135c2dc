# yaml-language-server: $schema=../schemas/lsystem.schema.json
name: sierpinski-triangle
title: Sierpiński triangle
description: >-
  Wacław Sierpiński's triangle (1915), drawn as one path: F traces the inner triangles while G,
  doubling at each step, traces their sides. Three copies at half the size make the whole, so
  its dimension is log 3 / log 2.
axiom: F-G-G
rules:
  F: F-G+F+G-F
  G: GG
angle: 120
scale: 1/2
iterations: 6
render:
  stroke: "#9d0208"
expect:
  length_ratio: 3/2
  segments: 3^(n+1)
  box_dimension: {value: log(3)/log(2), tolerance: 0.02, iterations: 7}
  closed: true
