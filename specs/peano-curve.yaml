# yaml-language-server: $schema=../schemas/lsystem.schema.json
name: peano-curve
title: Peano curve
description: >-
  Giuseppe Peano's curve of 1890, the first space-filling curve. The square is divided into
  nine and visited in a serpentine order, every ninth a smaller copy; at depth n the curve
  takes 9^n - 1 steps through a 3^n by 3^n grid.
axiom: X
rules:
  X: XFYFX+F+YFXFY-F-XFYFX
  Y: YFXFY-F-XFYFX+F+YFXFY
angle: 90
scale: 1/3
iterations: 4
render:
  stroke: "#1b4332"
expect:
  segments: 9^n - 1
  closed: false
