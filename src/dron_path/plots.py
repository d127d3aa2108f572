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
