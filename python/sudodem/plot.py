"""Collecting and plotting data during a simulation, in the spirit of YADE's ``yade.plot``.

::

    from sudodem import plot
    plot.plots = {"i": ("unbalanced",), "t": ("Ek", "Ep")}   # x name -> y names
    O.engines += [PyRunner(command="plot.addData(i=O.iter, t=O.time, unbalanced=utils.unbalancedForce(), "
                                   "Ek=utils.kineticEnergy(), Ep=...)", iterPeriod=100)]
    ...
    plot.saveDataTxt("out/data.txt")
    plot.plot("out/plot.png")        # needs matplotlib

``data`` maps each name to the list of its values; a name missing from an ``addData`` call gets NaN
for that row (and a new name is back-filled with NaN), so every column has one value per row.
A y name prefixed with ``"|"`` goes on a second axis on the right (YADE uses ``None`` as the
separator in the tuple; that works too).
"""
import math as _math
import os as _os

__all__ = ["data", "plots", "labels", "addData", "reset", "saveDataTxt", "plot", "rows"]

#: Collected columns: name -> list of values (one per ``addData`` call).
data = {}
#: What to plot: x name -> tuple of y names (one subplot per x).
plots = {}
#: Axis labels for names (optional).
labels = {}
_rows = 0


def rows():
    """Number of rows (``addData`` calls) collected."""
    return _rows


def reset():
    """Forget the data, the plot definitions and the labels."""
    global _rows
    data.clear()
    plots.clear()
    labels.clear()
    _rows = 0


def addData(*dicts, **kw):
    """Append one row: ``addData(i=O.iter, t=O.time, ...)`` (dicts as positional arguments are
    merged in too). Values must be numbers (or convertible by ``float``)."""
    global _rows
    row = {}
    for d in dicts:
        row.update(d)
    row.update(kw)
    for k, v in row.items():
        try:
            row[k] = float(v)
        except (TypeError, ValueError):
            raise TypeError(f"addData: {k} = {v!r} is not a number") from None
    for k in row:
        if k not in data:
            data[k] = [_math.nan] * _rows
    for k, col in data.items():
        col.append(row.get(k, _math.nan))
    _rows += 1


def saveDataTxt(fileName, vars=None):
    """Write the columns (all, or the names in ``vars``) as whitespace-separated text with a
    ``# name1 name2 ...`` header; ``.gz`` or ``.bz2`` file names are compressed."""
    names = list(vars) if vars is not None else sorted(data)
    missing = [n for n in names if n not in data]
    if missing:
        raise KeyError(f"saveDataTxt: no data named {', '.join(missing)} (have: {', '.join(sorted(data))})")
    d = _os.path.dirname(fileName)
    if d:
        _os.makedirs(d, exist_ok=True)
    if fileName.endswith(".gz"):
        import gzip
        f = gzip.open(fileName, "wt")
    elif fileName.endswith(".bz2"):
        import bz2
        f = bz2.open(fileName, "wt")
    else:
        f = open(fileName, "w")
    with f:
        f.write("# " + " ".join(names) + "\n")
        for r in range(_rows):
            f.write(" ".join(repr(data[n][r]) for n in names) + "\n")


def _split(ys):
    left, right, on_right = [], [], False
    for y in ys:
        if y is None:
            on_right = True
            continue
        if isinstance(y, str) and y.startswith("|"):
            right.append(y[1:])
        elif on_right:
            right.append(y)
        else:
            left.append(y)
    return left, right


def plot(fileName=None, noShow=True, subPlots=True):
    """Plot ``plots`` (one subplot per x name, y names as lines; right-axis names as described in
    the module docs) with matplotlib and write a PNG to ``fileName`` if given. Returns the figure.
    Raises ``ImportError`` with an install hint when matplotlib is missing."""
    try:
        import matplotlib
        if noShow:
            matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise ImportError("sudodem.plot.plot needs matplotlib: pip install matplotlib (or sudodem[plot])") from None
    if not plots:
        raise ValueError("sudodem.plot.plots is empty: set e.g. plot.plots = {'i': ('unbalanced',)}")
    for x, ys in plots.items():
        for n in [x, *[y.lstrip("|") for y in ys if y is not None]]:
            if n not in data:
                raise KeyError(f"plot: no data named {n!r} (have: {', '.join(sorted(data))})")
    n = len(plots)
    fig, axes = plt.subplots(n if subPlots else 1, 1, figsize=(7, 3.2 * (n if subPlots else 1)), squeeze=False)
    for k, (x, ys) in enumerate(plots.items()):
        ax = axes[k if subPlots else 0][0]
        left, right = _split(ys)
        for y in left:
            ax.plot(data[x], data[y], label=labels.get(y, y))
        ax.set_xlabel(labels.get(x, x))
        if left:
            ax.legend(loc="upper left")
        if right:
            ax2 = ax.twinx()
            for y in right:
                ax2.plot(data[x], data[y], linestyle="--", label=labels.get(y, y))
            ax2.legend(loc="upper right")
    fig.tight_layout()
    if fileName:
        d = _os.path.dirname(fileName)
        if d:
            _os.makedirs(d, exist_ok=True)
        fig.savefig(fileName, dpi=110)
    return fig
