"""sudodem.plot: addData with missing/new names, saveDataTxt round trip, plot to a PNG."""
import math

import pytest

from sudodem import plot


@pytest.fixture(autouse=True)
def fresh():
    plot.reset()
    yield
    plot.reset()


def test_add_data_fills_missing_names_with_nan():
    plot.addData(i=0, a=1.0)
    plot.addData(i=1, b=2.0)
    plot.addData({"i": 2}, a=3, b=4)
    assert plot.rows() == 3
    assert plot.data["i"] == [0, 1, 2]
    assert plot.data["a"][0] == 1.0 and math.isnan(plot.data["a"][1]) and plot.data["a"][2] == 3.0
    assert math.isnan(plot.data["b"][0]) and plot.data["b"][1:] == [2.0, 4.0]
    with pytest.raises(TypeError, match="not a number"):
        plot.addData(i="x")


def test_save_data_txt_round_trip(tmp_path):
    for k in range(5):
        plot.addData(i=k, e=0.5 * k * k)
    f = tmp_path / "d" / "data.txt.gz"
    plot.saveDataTxt(str(f))
    import gzip
    lines = gzip.open(f, "rt").read().splitlines()
    assert lines[0] == "# e i"
    rows = [list(map(float, l.split())) for l in lines[1:]]
    assert rows == [[0.5 * k * k, k] for k in range(5)]
    with pytest.raises(KeyError, match="nope"):
        plot.saveDataTxt(str(tmp_path / "x.txt"), vars=["nope"])


def test_plot_writes_a_png(tmp_path):
    pytest.importorskip("matplotlib")
    for k in range(20):
        plot.addData(i=k, Ek=math.exp(-k / 5), Ep=k * 0.1)
    plot.plots = {"i": ("Ek", None, "Ep")}
    f = tmp_path / "p.png"
    fig = plot.plot(str(f))
    assert f.stat().st_size > 5000
    assert len(fig.axes) == 2  # the right axis for Ep
    plot.plots = {"i": ("missing",)}
    with pytest.raises(KeyError, match="missing"):
        plot.plot()
