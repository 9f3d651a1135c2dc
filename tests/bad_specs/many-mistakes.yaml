name: many-mistakes
axiom: ""
rules:
  F: [F]
angle: sqrt(2, 3)
iterations: -1
render:
  size: 100000
expect:
  segments: 4^m
