# yaml-language-server: $schema=../schemas/lsystem.schema.json
name: row-of-trees
title: Row of trees
description: >-
  ABOP §1.10.3: a parametric edge-rewriting curve. Each edge of length x is replaced by
  four of lengths p·x, h·x, h·x and q·x, with q = 1 − p and h = √(pq), so the four fit
  between the ends of the old edge; at 86° the bumps grow into a row of ever smaller
  trees. The drawn length grows by 1 + 2√(pq) each step.
axiom: F(1)
rules:
  "F(x)": F(x * 0.3) + F(x * sqrt(0.3 * 0.7)) - - F(x * sqrt(0.3 * 0.7)) + F(x * 0.7)
angle: 86
iterations: 6
render:
  stroke: "#3a5a40"
expect:
  segments: 4^n
  length_ratio: 1 + 2 * sqrt(0.3 * 0.7)
  closed: false
