"""Pictures: libcairo, SVG and PNG, the gallery's charts, and animations."""
