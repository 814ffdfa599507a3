"""bedload.readers on files the styles and the main job really wrote (one tiny main job of
a random-bed case, both stages): every reader reads its file and agrees with what the
input script's summary says of the same run; a file cut short or of another kind raises
the reader's own error, naming the file; importing the readers loads neither LAMMPS nor
libbedload.so."""

import gzip
import io
import os
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest

from bedload import model, paths, physics, pipeline, readers
from bedload.job import QUICK
from bedload.layout import JobLayout, gz


@pytest.fixture(scope="module")
def stages(tmp_path_factory):
    """The single and multi stage folders of a tiny random-bed job."""
    out = tmp_path_factory.mktemp("readers")
    case = model.make_case({"run": 1, "bed": "random", "bed_seed": 3, "name": "rough"})
    settings = replace(QUICK, runs=(), cases=(case,), blocks=2, single_grains=20, grains=40)
    pipeline.run_all(settings, out, stream=io.StringIO())
    where = JobLayout(out)
    return {mode: where.stage(case, mode) for mode in ("single", "multi")}, case


def test_summary_and_data_file_of_stage_two(stages):
    files, case = stages
    summary = readers.read_summary(files["multi"].summary)
    assert summary["mode"] == "multi" and summary["case"] == "rough"
    data = readers.read_data(files["multi"].init)
    grains = int(summary["grains"])
    assert data.atoms["id"].tolist() == list(range(1, grains + 1))
    assert np.all(data.atoms["diameter"] == case.d)
    assert data.box[0].tolist() == [0.0, summary["length"]]
    assert data.velocities is not None and data.velocities["vx"].size == grains
    assert np.all(data.atoms["y"] > 0.0) and np.all(data.atoms["y"] < case.h)


def test_dump_frames_hold_every_grain(stages):
    files, _ = stages
    summary = readers.read_summary(files["multi"].summary)
    dump = readers.DumpFile(files["multi"].dump)
    assert len(dump) >= 2
    frame = dump[-1]
    assert frame.natoms == summary["grains"] and frame["id"].tolist() == sorted(frame["id"])
    steps, stacked = dump.stacked(("id", "y"))
    assert stacked.shape == (len(dump), frame.natoms, 2) and list(steps) == dump.timesteps


def test_wall_events_agree_with_the_wall_means(stages):
    files, _ = stages
    summary = readers.read_summary(files["single"].summary)
    contacts, hops = readers.read_wall_events(gz(files["single"].wall_events))
    assert contacts["u_in"].size > 0 and hops["length"].size > 0
    # the fix's means and the event file's rows cover the same contacts
    assert np.mean(contacts["u_in"]) == pytest.approx(summary["u_in"], rel=1e-6)
    assert np.mean(hops["length"]) == pytest.approx(summary["hop_length"], rel=1e-6)


def test_collision_events_count_the_collisions(stages):
    files, _ = stages
    summary = readers.read_summary(files["multi"].summary)
    events = readers.read_collision_events(gz(files["multi"].collision_events))
    # every binary collision has its row; those resolved in the pair's contact solve are
    # counted without one (doc/fix_bedload_collisions.rst): a few in a thousand at most
    assert 0.99 * summary["collisions"] <= events["id_a"].size <= summary["collisions"]
    assert summary["collisions"] > 100
    assert np.all(events["id_a"] != events["id_b"])


def test_profile_histogram_and_converge_files(stages):
    """fix ave/chunk's blocks (running averages of every grain), fix bedload/converge's
    rows (one per block after the first) and the wall's histogram array; the converge
    fix's changes are bedload.physics's measures of the two profile blocks (to the six
    digits its file prints)."""
    files, _ = stages
    summary = readers.read_summary(files["multi"].summary)
    blocks = readers.read_chunk_blocks(files["multi"].profile)
    assert len(blocks) == summary["blocks"] + 1
    for block in blocks:
        assert set(block.values) >= {"vx", "vy"}
        # averaged grains per bin: every grain is in a bin (the bins span the water depth)
        assert block.count.sum() == pytest.approx(summary["grains"], rel=1e-6)
    converge = readers.read_converge(files["multi"].converge)
    assert converge.shape == (summary["blocks"], len(readers.CONVERGE_COLUMNS))
    assert converge[-1, 0] == blocks[-1].step
    new, old = blocks[-1], blocks[-2]
    assert converge[-1, 2] == pytest.approx(physics.pdf_l1_change(new.count, old.count),
                                            rel=1e-5)
    assert converge[-1, 3] == pytest.approx(
        physics.weighted_profile_change(new.values["vx"], old.values["vx"], new.count), rel=1e-5)
    assert converge[-1, 2] == pytest.approx(summary["pdf_change"], rel=1e-5)
    (_, table), = readers.read_vector_blocks(files["multi"].wall_hist)[-1:]
    assert table.shape[1] == 16
    width = table[1, 0] - table[0, 0]
    assert np.sum(table[:, 1]) * width == pytest.approx(1.0, abs=1e-6)    # u_in's PDF


def test_bedfile_of_the_random_bed(stages):
    files, case = stages
    summary = readers.read_summary(files["multi"].summary)
    index, x, y, diameter = readers.read_bedfile(files["multi"].bed_file)
    assert diameter == case.d and index.tolist() == list(range(index.size))
    assert index.size == round(summary["length"] / case.d)
    assert np.ptp(y) > 0.1 * case.d and np.all(np.diff(x) > 0)


def test_log_version(stages):
    files, _ = stages
    version = readers.log_version(files["multi"].log)
    assert version and version[0].isdigit()
    assert readers.log_version(files["multi"].summary) is None


def cut(path, target, keep=0.6):
    """The first `keep` of the file's bytes (a run stopped while writing it)."""
    data = gzip.open(path).read() if str(path).endswith(".gz") else path.read_bytes()
    target.write_bytes(data[:int(len(data) * keep)])
    return target


@pytest.mark.parametrize("name,reader,error", [
    ("dump", lambda p: list(readers.DumpFile(p)), readers.TruncatedDumpError),
    ("wall_events", readers.read_wall_events, readers.EventFormatError),
    ("collision_events", readers.read_collision_events, readers.EventFormatError),
    ("profile", readers.read_chunk_blocks, readers.OutputFormatError),
    ("wall_hist", readers.read_vector_blocks, readers.OutputFormatError),
    ("init", readers.read_data, readers.OutputFormatError),
])
def test_a_file_cut_short_is_the_readers_error(stages, tmp_path, name, reader, error):
    files, _ = stages
    path = getattr(files["multi"], name)
    path = gz(path) if name.endswith("events") else path
    # cut inside a row: at 60% of the file, then at a byte that is no line end
    for keep in (0.6, 0.61, 0.62):
        target = cut(path, tmp_path / f"cut_{keep}", keep)
        try:
            reader(target)
        except error as raised:
            assert str(target) in str(raised)
            assert isinstance(raised, readers.ReaderError)
            break
        except Exception as other:    # noqa: BLE001 (any other kind is the failure)
            pytest.fail(f"{name} cut short: {type(other).__name__}: {other}")
    else:
        pytest.fail(f"{name}: no cut of the file was noticed")


@pytest.mark.parametrize("reader", [
    lambda p: len(readers.DumpFile(p)), readers.read_chunk_blocks, readers.read_vector_blocks,
    readers.read_bedfile, readers.read_converge, readers.read_data, readers.read_wall_events,
])
def test_a_foreign_file_is_the_readers_error(stages, reader):
    files, _ = stages
    with pytest.raises(readers.ReaderError, match="summary.txt"):
        reader(files["multi"].summary)


def test_importing_the_readers_loads_neither_lammps_nor_libbedload():
    code = ("import sys, bedload, bedload.readers, bedload.stats, bedload.physics, "
            "bedload.model\n"
            "maps = open('/proc/self/maps').read()\n"
            "assert 'lammps' not in sys.modules, 'lammps imported'\n"
            "assert 'libbedload' not in maps and 'liblammps' not in maps, 'library loaded'\n")
    env = dict(os.environ, PYTHONPATH=str(paths.root() / "python"))
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                          stdin=subprocess.DEVNULL, timeout=120)
    assert proc.returncode == 0, proc.stderr
