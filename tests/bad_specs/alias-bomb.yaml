name: alias-bomb
axiom: F
rules: {F: F}
lol1: &a ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]
lol2: [*a, *a, *a, *a, *a, *a, *a, *a, *a]
