# yaml-language-server: $schema=../schemas/lsystem.schema.json
name: stochastic-plant
title: Stochastic plant
description: >-
  Each stem segment picks one of three successors at random: a branch on both sides, on the
  left only, or on the right only. Every seed grows a different plant of the same species; the
  seed fixes which one, identically on every machine.
axiom: F
rules:
  F:
    - {successor: "F[+F]F[-F]F", weight: 0.33}
    - {successor: "F[+F]F", weight: 0.33}
    - {successor: "F[-F]F", weight: 0.34}
angle: 25.7
heading: 90
scale: 1/3
iterations: 5
seed: 7
render:
  stroke: "#4f772d"
expect:
  closed: false
