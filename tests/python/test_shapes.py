"""Shapes from WKT, files, numpy arrays and shapely are one shape: the same canonical WKT,
hash and cages; bad shapes and options raise with the CLI's message."""
import numpy as np
import pytest

import ebcs
from conftest import GRIPPER, PART, run_cli

shapely = pytest.importorskip("shapely.geometry")

SQUARE_WITH_HOLE = "POLYGON ((0 0, 4 0, 4 4, 0 4, 0 0), (1 1, 1 3, 3 3, 3 1, 1 1))"


def test_one_shape_from_every_source(tmp_path):
    wkt = open(PART).read()
    from_file = ebcs.shape(PART)
    from_text = ebcs.shape(wkt)
    ext = from_file.polygons[0][0]
    # Clockwise (the WKT ring read backwards, first vertex kept): oriented as the CLI orients it.
    from_numpy = ebcs.shape(np.vstack([ext[:1], ext[:0:-1]]))
    from_shapely = ebcs.shape(shapely.Polygon(ext))
    assert from_text == from_file == from_numpy == from_shapely
    assert len({s.sha256 for s in (from_file, from_text, from_numpy, from_shapely)}) == 1
    results = [ebcs.synthesize(s, GRIPPER, samples=3000, seed=2, threads=1)
               for s in (from_text, from_numpy, from_shapely)]
    assert results[0].csv == results[1].csv == results[2].csv
    hashes = {r.summary["parameters"]["part_file_sha256"] for r in results}
    assert len(hashes) == 1, hashes
    # The file as given: its own bytes' hash, the same cages.
    direct = ebcs.synthesize(PART, GRIPPER, samples=3000, seed=2, threads=1)
    assert direct.csv == results[0].csv


def test_holes_and_multipolygons():
    a = ebcs.shape(SQUARE_WITH_HOLE)
    b = ebcs.shape(shapely.Polygon([(0, 0), (4, 0), (4, 4), (0, 4)],
                                   [[(1, 1), (1, 3), (3, 3), (3, 1)]]))
    c = ebcs.Shape.from_arrays(np.array([[0, 0], [4, 0], [4, 4], [0, 4]]),
                               [np.array([[1, 1], [3, 1], [3, 3], [1, 3]])])
    assert a == b == c
    m = ebcs.shape(shapely.MultiPolygon([shapely.box(0, 0, 1, 1), shapely.box(2, 0, 3, 1)]))
    assert len(m.polygons) == 2
    assert ebcs.shape(m.__geo_interface__) == m


def cli_error(*args):
    p = run_cli(*args, check=False)
    assert p.returncode != 0
    line = [l for l in p.stderr.splitlines() if "error" in l][-1]
    return p.returncode, line.split("error: ", 1)[1]


def test_a_bad_file_raises_the_clis_message(tmp_path):
    bad = tmp_path / "bowtie.wkt"
    bad.write_text("POLYGON ((0 0, 2 2, 2 0, 0 2, 0 0))")
    code, message = cli_error("--part", bad, "--gripper", GRIPPER, "--out", tmp_path / "o")
    assert code == ebcs.EXIT_CODES["bad_input"]
    with pytest.raises(ebcs.InputError) as e:
        ebcs.synthesize(str(bad), GRIPPER, out=tmp_path / "p")
    assert str(e.value) == message
    assert isinstance(e.value, ValueError)
    assert not (tmp_path / "p").exists()
    # The same shape in memory: the same message after the name of its source.
    with pytest.raises(ebcs.InputError) as e2:
        ebcs.shape(shapely.Polygon([(0, 0), (2, 2), (2, 0), (0, 2)]))
    assert str(e2.value).split(": ", 1)[1] == message.split(": ", 1)[1]


@pytest.mark.parametrize("obj", [np.zeros((2, 2)), np.zeros((3, 3)), [[0, 0], [1, 1], [2, 2]],
                                 shapely.Point(0, 0), "POLYGON ((0 0, 1 0"])
def test_shapes_that_are_no_polygon(obj):
    with pytest.raises(ebcs.InputError):
        ebcs.shape(obj)


@pytest.mark.parametrize("cli,kwargs", [
    (["--samples", "0"], {"samples": 0}),
    (["--nu", "1.5"], {"nu": 1.5}),
    (["--mode", "push", "--direction", "30"], {"mode": "push", "direction": 30}),
    (["--angles", "60,90"], {"angles": [60, 90]}),
    (["--mode", "push", "--angles", "60,420"], {"mode": "push", "angles": [60, 420]}),
    (["--min-energy", "-1"], {"min_energy": -1}),
])
def test_bad_options_raise_the_clis_message(tmp_path, cli, kwargs):
    code, message = cli_error("--part", PART, "--gripper", GRIPPER, "--out", tmp_path / "o", *cli)
    assert code == ebcs.EXIT_CODES["usage"]
    with pytest.raises(ebcs.UsageError) as e:
        ebcs.synthesize(PART, GRIPPER, out=tmp_path / "p", **kwargs)
    assert str(e.value) == message
    assert not (tmp_path / "p").exists()


def test_unknown_keyword_names_the_near_one():
    with pytest.raises(TypeError, match="did you mean 'samples'"):
        ebcs.synthesize(PART, GRIPPER, sample=10)
