"""The coverage-against-cycle plot, drawn one way for the mission's record, the offline bench and
the tables (the thesis's Figures 5.1-5.5 layout: points seen [%] over cycles)."""


def coverage_plot(path, curves, title, size=(6, 4), bands=()):
    """Write a PNG to ``path``: each curve ``(label, cycles, fractions seen, line style)`` starts at
    (0, 0 %); a legend when more than one curve or a labelled one is drawn.  Each of ``bands``,
    ``(cycles, lowest fractions, highest fractions)``, shades the range of the curve of its index."""
    import matplotlib

    matplotlib.use("Agg")  # headless: no display is needed or wanted
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=size)
    for index, (label, cycles, fractions, style) in enumerate(curves):
        line, = ax.plot([0] + list(cycles), [0.0] + [100 * f for f in fractions], style, label=label)
        if index < len(bands):
            band_cycles, low, high = bands[index]
            ax.fill_between([0] + list(band_cycles), [0.0] + [100 * f for f in low], [0.0] + [100 * f for f in high],
                            color=line.get_color(), alpha=0.2, linewidth=0)
    ax.set(title=title, xlabel="cycle", ylabel="points seen [%]", ylim=(0, 101))
    ax.grid(alpha=0.3)
    if len(curves) > 1:
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def _figure(size):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt, *plt.subplots(figsize=size)


def levels_plot(path, series, title, size=(6, 4)):
    """The thesis's Figure 5.5 layout: cycles (y) against the share of the map seen (x: 25, 50, 75,
    100 %), a line per ``series`` entry ``(label, cycles at each level (None: not reached), lows,
    highs)``; lows and highs (or None) draw the replicates' range as error bars."""
    plt, fig, ax = _figure(size)
    levels = [25, 50, 75, 100]
    for label, cycles, lows, highs in series:
        shown = [(lv, c) for lv, c in zip(levels, cycles) if c is not None]
        if not shown:
            continue
        xs, ys = zip(*shown)
        line, = ax.plot(xs, ys, "o-", label=label)
        if lows is not None and highs is not None:
            bars = [(lv, c, lo, hi) for lv, c, lo, hi in zip(levels, cycles, lows, highs) if None not in (c, lo, hi)]
            if bars:
                bx, by, blo, bhi = zip(*bars)
                ax.errorbar(bx, by, yerr=[[y - lo for y, lo in zip(by, blo)], [hi - y for y, hi in zip(by, bhi)]],
                            fmt="none", ecolor=line.get_color(), capsize=3)
    ax.set(title=title, xlabel="points seen [%]", ylabel="cycles", xticks=levels)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def pose_sequence_plot(path, walls, poses, coverages, title, count=8, size=(5, 5)):
    """The thesis's Figures 5.6-5.7: the first ``count`` poses (x, y, z, yaw) a method chose, seen
    from above in the room's ``walls`` (segments with .start and .end), each an arrow along its
    heading, numbered, with the share of the map seen after it."""
    import numpy as np

    plt, fig, ax = _figure(size)
    for wall in walls:
        ax.plot([wall.start[0], wall.end[0]], [wall.start[1], wall.end[1]], "k-", linewidth=2)
    poses = np.asarray(poses, dtype=float)[:count]
    for number, (pose, seen) in enumerate(zip(poses, coverages), start=1):
        x, y, z, yaw = pose
        ax.annotate("", xy=(x + 0.4 * np.cos(yaw), y + 0.4 * np.sin(yaw)), xytext=(x, y),
                    arrowprops={"arrowstyle": "->", "color": "tab:blue"})
        ax.plot(x, y, "o", color="tab:blue", markersize=4)
        ax.text(x + 0.05, y + 0.08, f"{number}: {100 * seen:.2f} % (z {z:.2f})", fontsize=7)
    ax.set(title=title, xlabel="x [m]", ylabel="y [m]", aspect="equal")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
