"""Drawing: the geometry, the strategies that draw (the pen, the vectorised turtle and its
operations, composition) and the one place that chooses among them and plans a drawing.
"""
