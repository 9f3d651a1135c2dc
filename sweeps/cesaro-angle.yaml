# yaml-language-server: $schema=../schemas/sweep.schema.json
name: cesaro-angle
title: The Cesàro curves' dimension as the tear opens
description: >-
  The Cesàro torn square with its tear's angle from 60 to 80 degrees: each segment becomes
  four of 1/(2 + 2 cos θ) of it, so the similarity dimension is log 4 / log(2 + 2 cos θ),
  from 1.26 (the Koch curve's, at 60) to 1.62. The box-counting fit at n = 7 (65,536
  segments) is plotted against it, each within 0.02: its boxes are 1/(2 + 2 cos θ) of the
  next size, as the curve's pieces are, the counts averaged over 16 offsets of the grid.
  At n = 6 the tear of 80 degrees is still too coarse (0.03 over).
spec: ../specs/cesaro-torn-square.yaml
iterations: 7
vary:
  theta: {from: 60, to: 80, step: 2.5}
measure: [box_dimension, similarity_dimension, length_ratio, segments]
expect:
  similarity_dimension: {value: "log(4)/log(2 + 2*cos(theta*pi/180))"}
  length_ratio: {value: "4/(2 + 2*cos(theta*pi/180))"}
  segments: {value: "4*4^7"}
  box_dimension: {value: "log(4)/log(2 + 2*cos(theta*pi/180))", tolerance: 0.02}
