# yaml-language-server: $schema=../schemas/lsystem.schema.json
name: quadratic-koch-curve
title: Quadratic Koch curve (type 1)
description: >-
  The Koch construction on a square grid: the middle third of every segment is pushed out
  into three sides of a square, so one segment becomes five a third as long. Its length grows
  by 5/3 per step and its dimension is log 5 / log 3.
axiom: F
rules:
  F: F+F-F-F+F
angle: 90
scale: 1/3
iterations: 4
render:
  stroke: "#d00000"
expect:
  length_ratio: 5/3
  segments: 5^n
  similarity_dimension: log(5)/log(3)
  # A lattice curve's box counts come to the slope slowly: 0.065 under it at n = 6,
  # 0.043 at 7, 0.041 at 8.
  box_dimension: {value: log(5)/log(3), tolerance: 0.05, iterations: 8}
  closed: false
