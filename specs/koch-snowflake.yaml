# yaml-language-server: $schema=../schemas/lsystem.schema.json
name: koch-snowflake
title: Koch snowflake
description: >-
  Three Koch curves on the sides of an equilateral triangle, bumps pointing outwards. The
  perimeter grows by 4/3 at every step and is infinite in the limit, yet the enclosed area
  converges to 8/5 of the first triangle's.
axiom: F--F--F
rules:
  F: F+F--F+F
angle: 60
scale: 1/3
iterations: 4
render:
  stroke: "#0077b6"
  stroke_width: 1.5
expect:
  length_ratio: 4/3
  segments: 3*4^n
  similarity_dimension: log(4)/log(3)
  box_dimension: {value: log(4)/log(3), tolerance: 0.02, iterations: 6}
  closed: true
  area_ratio: 8/5
