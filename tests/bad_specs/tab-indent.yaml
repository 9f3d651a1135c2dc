# A tab where YAML wants spaces.
name: tab-indent
axiom: F
rules:
	F: F+F
