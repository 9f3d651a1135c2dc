# yaml-language-server: $schema=../schemas/lsystem.schema.json
name: heighway-dragon
title: Heighway dragon
description: >-
  The curve of a paper strip folded in half again and again and opened to right angles, found
  by John Heighway, Bruce Banks and William Harter. Each step doubles the segments and shrinks
  them by the square root of two; the curve never crosses itself and fills a region of the
  plane.
axiom: FX
rules:
  X: X+YF+
  Y: -FX-Y
angle: 90
scale: 1/sqrt(2)
iterations: 12
render:
  stroke: "#7b2cbf"
expect:
  length_ratio: sqrt(2)
  segments: 2^n
  closed: false
