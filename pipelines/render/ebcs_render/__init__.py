"""ebcs-render: pictures and HTML reports of ebcs runs and sweeps (SVG, no plotting library)."""
