# yaml-language-server: $schema=../schemas/lsystem.schema.json
name: koch-curve
title: Koch curve
description: >-
  Helge von Koch's curve of 1904. Every segment is split in three and the middle third is
  replaced by the two sides of an equilateral triangle, so each step multiplies the length by
  4/3 while the span stays the same: the length grows without bound on a bounded curve.
axiom: F
rules:
  F: F+F--F+F
angle: 60
scale: 1/3
iterations: 5
render:
  stroke: "#1d3557"
  stroke_width: 1.5
expect:
  length_ratio: 4/3
  segments: 4^n
  similarity_dimension: log(4)/log(3)
  box_dimension: {value: log(4)/log(3), tolerance: 0.02, iterations: 7}
  closed: false
