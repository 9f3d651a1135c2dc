"""Measurement: what the growth matrix predicts, the dimensions, lengths, closure and area
measured from a drawing, and the checks of a spec's expect block.
"""
