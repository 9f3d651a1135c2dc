# yaml-language-server: $schema=../schemas/lsystem.schema.json
name: binary-tree
title: Binary tree
description: >-
  The simplest branching L-system: 0 is a young shoot that ends in a leaf, 1 is wood that
  doubles in length every step. At each branch point the tree turns 45 degrees left for the
  branch and 45 degrees right after it, so every fork is symmetric.
axiom: "0"
rules:
  "1": "11"
  "0": 1[0]0
angle: 45
heading: 90
scale: 1/2
iterations: 7
actions:
  "0": [draw, leaf]
  "1": draw
  "[": [push, left]
  "]": [pop, right]
render:
  stroke: "#6f4518"
  leaf_color: "#52b788"
  leaf_size: 2.5
expect:
  segments: 2^(n-1)*(n+2)
  closed: false
