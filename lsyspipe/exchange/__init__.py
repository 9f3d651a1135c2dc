"""Exchange: Fractint's L-system files read, and a spec written as a Python turtle program."""
