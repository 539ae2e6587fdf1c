"""Estimation of stability derivatives from a configuration's geometry by the USAF Stability and Control DATCOM
methods (docs/estimation.md): the input deck reader (``deck``), the planform and body quantities the methods use
(``planform``), the methods themselves, one function each (``methods``), and the build-up of a case into its
derivatives (``estimate``). Pure Python and numpy, like ``app.dynamics``: no database, no web."""
