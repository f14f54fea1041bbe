"""The stage files through the C++ readers: what a run wrote reads back; a damaged, foreign or
unfinished file is refused with a message naming it."""
import os
import shutil

import numpy as np
import pytest

import ebcs


def test_every_stage_file_reads_back(small_run):
    out = small_run.out
    s = ebcs.read_samples(os.path.join(out, "samples.h5"))
    assert len(s["x"]) == small_run.summary["parameters"]["samples"]
    assert s["content_sha256"] == small_run.summary["stage_files"]["samples.h5"]["content_sha256"]
    c = ebcs.read_complex(os.path.join(out, "complex.h5"))
    assert c["tetrahedra"].shape[1] == 4 and c["vertex_position"].shape[1] == 3
    assert c["content_sha256"] == small_run.summary["stage_files"]["complex.h5"]["content_sha256"]
    f = ebcs.read_filtration(os.path.join(out, "filtration-0.h5"))
    n = sum(len(v) for v in f["directions"][0]["value"])
    assert len(f["directions"][0]["order"]) == n
    cages = ebcs.read_stage_file(os.path.join(out, "cages-0.h5"))
    d = cages["directions"][0]
    assert cages["format"] == ebcs.FORMATS["cages"][0]
    assert [c["escape_energy"] for c in d["cages"]] == \
        [c.escape_energy for c in small_run.directions[0].cages]
    assert np.array_equal(d["status"], small_run.directions[0].status)
    assert set(np.unique(d["status"])) <= set(ebcs.PAIR_STATUS)


def test_damaged_and_foreign_files_are_refused(tmp_path, small_run):
    src = os.path.join(small_run.out, "cages-0.h5")
    cut = tmp_path / "cages-0.h5"
    data = open(src, "rb").read()
    cut.write_bytes(data[: len(data) // 2])
    with pytest.raises(ebcs.InputError, match=str(cut)):
        ebcs.read_cages(cut)
    text = tmp_path / "samples.h5"
    text.write_text("not hdf5")
    with pytest.raises(ebcs.InputError, match=str(text)):
        ebcs.read_samples(text)
    # A stage file of another kind: its format is named.
    with pytest.raises(ebcs.InputError, match="ebcs-samples|format"):
        ebcs.read_cages(os.path.join(small_run.out, "samples.h5"))
    with pytest.raises(ebcs.InputError):
        ebcs.read_stage_file(tmp_path / "other.h5")
