# yaml-language-server: $schema=../schemas/lsystem.schema.json
name: monopodial-tree
title: Monopodial tree
description: >-
  After ABOP Fig. 1.39 (Honda's model of monopodial trees), drawn in the plane: the trunk
  apex A puts out a lateral branch B alternately to either side (s flips between 1 and -1,
  where the book rolls the apex by the divergence angle), branches fork into C and B
  apices with contraction ratios 0.9 and 0.6, and each segment's width !(w) tapers by
  0.707 a step. A rule applies only while its segment is at least 0.15 long, so growth
  stops by itself; a spent apex becomes a leaf, a polygon in the palette's second colour.
axiom: A(1, 10, 1)
rules:
  "A(l, w, s) : l >= 0.15": "!(w) F(l) [ +(45 * s) B(l * 0.6, w * 0.707) ] A(l * 0.9, w * 0.707, -s)"
  "B(l, w) : l >= 0.15": "!(w) F(l) [ -(45) C(l * 0.6, w * 0.707) ] C(l * 0.9, w * 0.707)"
  "C(l, w) : l >= 0.15": "!(w) F(l) [ +(45) B(l * 0.6, w * 0.707) ] B(l * 0.9, w * 0.707)"
  "B(l, w) : l < 0.15": "' { . +(25) f(0.15) . -(50) f(0.15) . }"
  "C(l, w) : l < 0.15": "' { . -(25) f(0.15) . +(50) f(0.15) . }"
heading: 90
step: 1
iterations: 30
render:
  stroke: "#5c4033"
  stroke_width: 0.6
  palette: ["#5c4033", "#52b788"]
expect:
  segments: {"20": 324, "30": 324}
  closed: false
