"""A small SVG writer. Shapes are drawn in world coordinates inside one group whose transform
flips y (world y up, SVG y down), so every coordinate in a picture is a world coordinate that
a test or a script can read back; stroke widths are set in world units per picture."""
from __future__ import annotations

from xml.sax.saxutils import escape, quoteattr


def f(v: float) -> str:
    return f"{v:.5g}"


class Svg:
    def __init__(self, box, width=520, margin=0.06, title="", header_px=0):
        xmin, ymin, xmax, ymax = box
        # A floor for a flat box, relative to the coordinates (a scene scaled by k draws the same).
        tiny = 1e-9 * (max(abs(xmin), abs(xmax), abs(ymin), abs(ymax)) or 1.0)
        dx, dy = max(xmax - xmin, tiny), max(ymax - ymin, tiny)
        xmin, xmax = xmin - margin * dx, xmax + margin * dx
        ymin, ymax = ymin - margin * dy, ymax + margin * dy
        self.box = (xmin, ymin, xmax, ymax)
        self.scale = width / (xmax - xmin)
        self.width = width
        self.height = (ymax - ymin) * self.scale
        self.header_h = header_px
        self.world, self.overlay, self.title = [], [], title

    # World-coordinate elements.
    def polygons(self, polygons, cls, ident=None, **attrs):
        d = []
        for poly in polygons:
            for ring in poly:
                d.append("M" + " L".join(f"{f(x)} {f(y)}" for x, y in ring) + " Z")
        a = "".join(f" {k.replace('_', '-')}={quoteattr(str(v))}" for k, v in attrs.items())
        i = f" id={quoteattr(ident)}" if ident else ""
        self.world.append(f'<path{i} class="{cls}" fill-rule="evenodd" d="{" ".join(d)}"{a}/>')

    def circles(self, centres_radii, cls):
        parts = [f'<circle cx="{f(x)}" cy="{f(y)}" r="{f(r)}"/>' for x, y, r in centres_radii]
        self.world.append(f'<g class="{cls}">' + "".join(parts) + "</g>")

    def line(self, p, q, cls, ident=None, **attrs):
        a = "".join(f" {k.replace('_', '-')}={quoteattr(str(v))}" for k, v in attrs.items())
        i = f" id={quoteattr(ident)}" if ident else ""
        self.world.append(f'<line{i} class="{cls}" x1="{f(p[0])}" y1="{f(p[1])}" '
                          f'x2="{f(q[0])}" y2="{f(q[1])}"{a}/>')

    def marker(self, p, cls, ident=None, size_px=5):
        r = size_px / self.scale
        i = f" id={quoteattr(ident)}" if ident else ""
        self.world.append(f'<circle{i} class="{cls}" cx="{f(p[0])}" cy="{f(p[1])}" r="{f(r)}"/>')

    # Screen-space text (not flipped).
    def text(self, x_px, y_px, s, cls="label", anchor="start"):
        self.overlay.append(f'<text class="{cls}" x="{x_px:.1f}" y="{y_px:.1f}" '
                            f'text-anchor="{anchor}">{escape(s)}</text>')

    def to_screen(self, p):
        xmin, ymin, xmax, ymax = self.box
        return ((p[0] - xmin) * self.scale, (ymax - p[1]) * self.scale + self.header_h)

    def render(self) -> str:
        xmin, ymin, xmax, ymax = self.box
        s = self.scale
        # screen = (x - xmin) * s, (ymax - y) * s + header
        transform = f"matrix({f(s)} 0 0 {f(-s)} {f(-xmin * s)} {f(ymax * s + self.header_h)})"
        title = f"<title>{escape(self.title)}</title>" if self.title else ""
        h = self.height + self.header_h
        return (f'<svg xmlns="http://www.w3.org/2000/svg" width="{self.width:.0f}" '
                f'height="{h:.0f}" viewBox="0 0 {self.width:.0f} {h:.0f}">'
                f"{title}<style>{style(1 / s)}</style>"
                f'<rect class="background" width="100%" height="100%"/>'
                f'<g id="world" transform="{transform}">' + "".join(self.world) + "</g>"
                + "".join(self.overlay) + "</svg>\n")


def style(px):
    """The picture's style; `px` is one screen pixel in world units, so that strokes drawn in
    world coordinates have the same width on screen in every renderer."""
    def w(v):
        return f"{v * px:.4g}"
    return (
        ".background{fill:#fff}"
        f".gripper{{fill:#8a8f98;stroke:#3b3f45;stroke-width:{w(1)}}}"
        f".part{{fill:#3b82f6;fill-opacity:.55;stroke:#1d4ed8;stroke-width:{w(1.2)}}}"
        f".corridor{{fill:#f59e0b;fill-opacity:.08;stroke:#d97706;stroke-width:{w(.6)};"
        f"stroke-dasharray:{w(3)} {w(3)}}}"
        f".force{{stroke:#dc2626;stroke-width:{w(2.5)}}}"
        ".force-head{fill:#dc2626;stroke:none}"
        ".balls circle{fill:#9ca3af;fill-opacity:.35;stroke:none}"
        ".void{fill:#22c55e;fill-opacity:.75;stroke:none}"
        f".passage{{fill:#f97316;stroke:#9a3412;stroke-width:{w(1)}}}"
        f".pose{{fill:#1d4ed8;stroke:#fff;stroke-width:{w(1.5)}}}"
        f".axis{{stroke:#6b7280;stroke-width:{w(1)}}}"
        ".label{font:12px sans-serif;fill:#111}.small{font:10px sans-serif;fill:#374151}"
    )
