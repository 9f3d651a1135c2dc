# yaml-language-server: $schema=../schemas/lsystem.schema.json
name: moore-curve
title: Moore curve
description: >-
  E. H. Moore's variant of the Hilbert curve: four Hilbert curves arranged so that the path
  ends one step from where it began, a loop but for its last edge. At depth n it visits all
  4^(n+1) cells of a square grid.
axiom: LFL+F+LFL
rules:
  L: -RF+LFL+FR-
  R: +LF-RFR-FL+
angle: 90
scale: 1/2
iterations: 5
render:
  stroke: "#40916c"
expect:
  segments: 4^(n+1) - 1
  closed: false
