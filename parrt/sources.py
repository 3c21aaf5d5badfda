"""Sources the parameter and law declarations cite."""

PAPER_002 = ("Braghin, Cheli, Melzi, Resta (2006), Tyre wear model: validation and sensitivity "
             "analysis")
