"""Growth and rewriting: the growth matrix (exact counts for any depth), the budgets known
before any work, and the rewriting of words.
"""
