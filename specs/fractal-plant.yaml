# yaml-language-server: $schema=../schemas/lsystem.schema.json
name: fractal-plant
title: Fractal plant
description: >-
  A weed-like plant from Lindenmayer's and Prusinkiewicz's book. X is a growing tip that sends
  out side branches 25 degrees to either side, F is stem that doubles in length each step, and
  the brackets save and restore the turtle at every fork.
axiom: X
rules:
  X: F+[[X]-X]-F[-FX]+X
  F: FF
angle: 25
heading: 65
scale: 1/2
iterations: 6
render:
  stroke: "#386641"
expect:
  segments: 3*(4^n - 2^n)/2
  closed: false
