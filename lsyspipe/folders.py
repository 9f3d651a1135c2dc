"""The folders lsyspipe reads and writes unless told otherwise, relative to the current
folder: one home for their names (the commands' defaults, the API's and the gallery's). It
imports nothing, so that ``lsyspipe --help`` can say them."""

__all__ = ["FRACTINT", "GALLERY", "PLOTS", "RENDERS", "SPECS", "SWEEPS", "SWEPT"]

#: Where the specs are: one YAML file a fractal.
SPECS = "specs"
#: The gallery, the regression baseline (``lsyspipe gallery`` rebuilds it as a whole).
GALLERY = "outputs"
#: Where ``render`` and ``animate`` write (never the gallery's folder).
RENDERS = "renders"
#: Where ``import fractint`` writes the specs it makes.
FRACTINT = "fractint"
#: Where ``plot`` writes its pages.
PLOTS = "plots"
#: The bundled sweeps: one YAML file a family of fractals.
SWEEPS = "sweeps"
#: Where ``sweep`` writes each sweep's rows and page.
SWEPT = "swept"
