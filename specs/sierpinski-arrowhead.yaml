# yaml-language-server: $schema=../schemas/lsystem.schema.json
name: sierpinski-arrowhead
title: Sierpiński arrowhead curve
description: >-
  A single unbroken curve that approaches the Sierpiński triangle. A and B both draw; their
  rules mirror each other, so the curve folds back and forth in 60-degree zigzags. At even
  depths the triangle stands on the starting line.
axiom: A
rules:
  A: B-A-B
  B: A+B+A
angle: 60
scale: 1/2
iterations: 8
actions:
  A: draw
  B: draw
render:
  stroke: "#6a040f"
expect:
  length_ratio: 3/2
  segments: 3^n
  similarity_dimension: log(3)/log(2)
  box_dimension: {value: log(3)/log(2), tolerance: 0.02, iterations: 10}
  closed: false
