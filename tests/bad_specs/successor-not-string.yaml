name: successor-not-string
axiom: F
rules:
  F: 7
