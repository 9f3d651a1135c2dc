# yaml-language-server: $schema=../schemas/sweep.schema.json
name: koch-length
title: The Koch curve's length at each depth
description: >-
  The Koch curve at depths 0 to 7: each iteration replaces a segment by four of a third of
  its length, so the drawn length is (4/3)^n of the first.
spec: ../specs/koch-curve.yaml
vary:
  iterations: {from: 0, to: 7, step: 1}
measure: [segments, length]
expect:
  segments: {value: "4^iterations"}
  length: {value: "(4/3)^iterations"}
