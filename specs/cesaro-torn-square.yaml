# yaml-language-server: $schema=../schemas/lsystem.schema.json
name: cesaro-torn-square
title: Cesàro torn square
description: >-
  Ernesto Cesàro's generalisation of the Koch curve with the peak angle opened almost to a
  slit: turn 85 degrees, back 170, then 85 again. Drawn on the sides of a square with the tears
  inwards, it looks like a square ripped from all four sides towards its centre.
constants:
  theta: 85  # the tear's angle, in degrees: a sweep varies it
axiom: F+F+F+F
rules:
  F: FlFrFlF
angle: 90
scale: 1/(2 + 2*cos(theta*pi/180))
iterations: 5
actions:
  l: {turn: theta}
  r: {turn: -2*theta}
render:
  stroke: "#264653"
expect:
  length_ratio: 4/(2 + 2*cos(theta*pi/180))
  segments: 4*4^n
  similarity_dimension: log(4)/log(2 + 2*cos(theta*pi/180))
  box_dimension: {value: log(4)/log(2 + 2*cos(theta*pi/180)), tolerance: 0.02, iterations: 8}
  closed: true
