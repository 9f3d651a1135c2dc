# yaml-language-server: $schema=../schemas/lsystem.schema.json
name: levy-c-curve
title: Lévy C curve
description: >-
  Paul Lévy's curve (1938): every segment becomes the two legs of a right isosceles triangle
  built on it. Two copies at 1/sqrt(2) of the size make the whole, so its similarity dimension
  is exactly 2, though it overlaps itself.
axiom: F
rules:
  F: +F--F+
angle: 45
scale: 1/sqrt(2)
iterations: 12
render:
  stroke: "#e85d04"
expect:
  length_ratio: sqrt(2)
  segments: 2^n
  similarity_dimension: 2
  closed: false
