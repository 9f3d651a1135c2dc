name: python-tag
axiom: !!python/object/apply:os.system ["echo pwned"]
rules: {F: F}
