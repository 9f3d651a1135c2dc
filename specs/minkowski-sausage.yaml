# yaml-language-server: $schema=../schemas/lsystem.schema.json
name: minkowski-sausage
title: Minkowski sausage
description: >-
  Minkowski's curve, also called the quadratic Koch curve of type 2: each segment becomes eight
  segments a quarter as long, stepping up and down in right angles. The length doubles at every
  step and the dimension is log 8 / log 4 = 3/2.
axiom: F
rules:
  F: F+F-F-FF+F+F-F
angle: 90
scale: 1/4
iterations: 4
render:
  stroke: "#b5179e"
expect:
  length_ratio: 2
  segments: 8^n
  similarity_dimension: 3/2
  # A lattice curve's box counts come to the slope slowly: 0.045 under it at n = 5,
  # 0.018 at 6.
  box_dimension: {value: 3/2, tolerance: 0.02, iterations: 6}
  closed: false
