# yaml-language-server: $schema=../schemas/lsystem.schema.json
name: gosper-island
title: Gosper island
description: >-
  The boundary of the region the Gosper curve fills. Each side of a hexagon is replaced by
  three sides a 1/sqrt(7) as long, turned off the line by atan(sqrt(3)/5), about 19.1 degrees;
  seven islands tile a larger copy of one island. Its boundary has dimension log 3 / log sqrt(7).
axiom: F+F+F+F+F+F
rules:
  F: rF+F-Fl
angle: 60
scale: 1/sqrt(7)
iterations: 5
actions:
  r: {turn: -atan(sqrt(3)/5)*180/pi}
  l: {turn: atan(sqrt(3)/5)*180/pi}
render:
  stroke: "#7209b7"
expect:
  length_ratio: 3/sqrt(7)
  segments: 6*3^n
  similarity_dimension: 2*log(3)/log(7)
  box_dimension: {value: 2*log(3)/log(7), tolerance: 0.02, iterations: 8}
  closed: true
