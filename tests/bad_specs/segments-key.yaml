name: segments-key
axiom: F
rules:
  F: F+F
expect:
  segments: {abc: 3}
