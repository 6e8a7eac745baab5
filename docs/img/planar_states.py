#!/usr/bin/env python3
"""Draws docs/img/planar-states.svg: one configuration of each contact state of the planar peg
(ports/linux/som/planar_peg.hpp, default geometry), its contacts and their normals.
Usage: python3 docs/img/planar_states.py > docs/img/planar-states.svg"""
import math

A, L, B, D = 10.0, 30.0, 10.5, 20.0  # peg half-width and length, hole half-width and depth (mm)
S = 4.0                                # px a mm
W, H = 62.0, 64.0                      # panel size (mm)


def axes(t):
    r = math.radians(t)
    return (math.cos(r), math.sin(r)), (-math.sin(r), math.cos(r))


def add(p, q, k=1.0):
    return (p[0] + k * q[0], p[1] + k * q[1])


def peg(p, t):
    ex, ez = axes(t)
    bl, br = add(p, ex, -A), add(p, ex, A)
    return [bl, br, add(br, ez, L), add(bl, ez, L)], ex, ez


def pose(n):
    """A configuration of state n: the peg's corners and the contacts (point, normal)."""
    el, er = (-B, 0.0), (B, 0.0)
    if n == 1:
        t = -8.0; ex, ez = axes(t); p = add(el, ex, 5.0); c = [(el, ez)]
    elif n == 2:
        t = -1.0; ex, ez = axes(t); p = add((-B, -8.0), ex, A); c = [(add(p, ex, -A), (1, 0))]
    elif n == 3:
        t = 1.5; ex, ez = axes(t); p = add((-10.3, -D), ex, A); c = [(add(p, ex, -A), (0, 1))]
    elif n == 4:
        t = -8.0; ex, ez = axes(t); p = add((B + 4.0, 0.0), ex, -A); c = [(add(p, ex, A), (0, 1))]
    elif n == 5:
        t = -10.0; ex, ez = axes(t); p = add(add(er, ex, -A), ez, -6.0); c = [(er, (-ex[0], -ex[1]))]
    else:
        d = 10.0
        r, phi = math.hypot(2 * B, d), math.atan2(d, 2 * B)
        t = math.degrees(phi - math.acos(2 * A / r)); ex, ez = axes(t); p = add((-B, -d), ex, A)
        c = [(add(p, ex, -A), (1, 0)), (er, (-ex[0], -ex[1]))]
    corners, _, _ = peg(p, t)
    return corners, c, t


def svg():
    out = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" font-size="12">'
           % (3 * W * S, 2 * H * S)]
    out.append('<defs><marker id="arrow" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="6" markerHeight="6" '
               'orient="auto-start-reverse"><path d="M 0 0 L 10 5 L 0 10 z" fill="#c00"/></marker></defs>')
    for n in range(1, 7):
        ox, oy = ((n - 1) % 3) * W, ((n - 1) // 3) * H
        cx, cy = ox + W / 2, oy + 40.0  # the hole's top centre in the panel

        def px(q):
            return "%.1f,%.1f" % ((cx + q[0]) * S, (cy - q[1]) * S)
        part = [(-W / 2 + 1, 0), (-B, 0), (-B, -D), (B, -D), (B, 0), (W / 2 - 1, 0), (W / 2 - 1, -22), (-W / 2 + 1, -22)]
        out.append('<polygon points="%s" fill="#ccc" stroke="#555"/>' % " ".join(px(q) for q in part))
        corners, contacts, t = pose(n)
        out.append('<polygon points="%s" fill="#9cf" fill-opacity="0.8" stroke="#036"/>' % " ".join(px(q) for q in corners))
        top = ((corners[2][0] + corners[3][0]) / 2, (corners[2][1] + corners[3][1]) / 2)
        out.append('<rect x="%.1f" y="%.1f" width="8" height="8" fill="#036"/>' % ((cx + top[0]) * S - 4, (cy - top[1]) * S - 4))
        for q, nrm in contacts:
            out.append('<circle cx="%.1f" cy="%.1f" r="4" fill="#c00"/>' % ((cx + q[0]) * S, (cy - q[1]) * S))
            tip = add(q, nrm, 8.0)
            out.append('<line x1="%.1f" y1="%.1f" x2="%.1f" y2="%.1f" stroke="#c00" stroke-width="2" marker-end="url(#arrow)"/>'
                       % ((cx + q[0]) * S, (cy - q[1]) * S, (cx + tip[0]) * S, (cy - tip[1]) * S))
        out.append('<text x="%.1f" y="%.1f" font-weight="bold">p%d</text>' % ((ox + 2) * S, (oy + 5) * S, n))
        out.append('<text x="%.1f" y="%.1f">angle %.1f deg</text>' % ((ox + 2) * S, (oy + 9) * S, t))
    out.append('<text x="8" y="%d">The planar peg (20 x 30 mm, sensor: dark square) at the hole (21 mm wide, 20 deep): '
               'red, the contacts and the normals that push the peg. Primed states are the mirror images.</text>'
               % (2 * H * S - 8))
    out.append("</svg>")
    return "\n".join(out)


if __name__ == "__main__":
    print(svg())
