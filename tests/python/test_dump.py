"""The dump reader (bedload.readers.DumpFile) against files LAMMPS itself wrote: text and .gz, changing
atom counts, lazy index, and specific errors for a truncated file and a wrong header."""

import gzip

import numpy as np
import pytest

from bedload import runner
from bedload.readers import DumpFile, DumpHeaderError, TruncatedDumpError, read_frames
from scenes import D, script, write_data

SCRIPT = script("""dump txt all custom 10 out.dump id type x y vx vy
dump_modify txt format float %.17g
dump gz all custom 10 out.dump.gz id type x y vx vy
dump_modify gz format float %.17g
timestep 1e-3
fix fluid all bedload/drag fluid 1.0 0.01 drag off
run 20
region cut block 0 5 0 20 -0.25 0.25
delete_atoms region cut
run 20
""", data="grains.data")


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    folder = tmp_path_factory.mktemp("dump")
    rng = np.random.default_rng(1)
    n = 60
    xy = rng.uniform(0.5, 19.5, (n, 2))
    vel = rng.normal(0, 5, (n, 2))
    order = rng.permutation(n)    # ids in the data file in shuffled order
    write_data(folder / "grains.data", "grains", ((0, 20), (0, 20), (-D / 2, D / 2)), xy[order],
               vel[order], ids=order + 1)
    (folder / "in.dump").write_text(SCRIPT)
    runner.run("lmp_bedload", folder / "in.dump")
    return folder, xy, vel


def test_round_trip_text_and_gz(written):
    folder, xy, vel = written
    text, packed = DumpFile(folder / "out.dump"), DumpFile(folder / "out.dump.gz")
    assert len(text) == len(packed) == 5
    assert text.timesteps == packed.timesteps == [0, 10, 20, 30, 40]
    first = text[0]
    assert first.columns == ["id", "type", "x", "y", "vx", "vy"]
    np.testing.assert_array_equal(first["id"], np.arange(1, 61))    # sorted by id
    np.testing.assert_array_equal(first["x"], xy[:, 0])
    np.testing.assert_array_equal(first["vy"], vel[:, 1])
    np.testing.assert_array_equal(first.box[0], [0.0, 20.0])
    for a, b in zip(text, packed):
        assert a.timestep == b.timestep
        np.testing.assert_array_equal(a.data, b.data)


def test_changing_atom_count_and_negative_index(written):
    folder, xy, _ = written
    dump = DumpFile(folder / "out.dump")
    kept = np.sum(xy[:, 0] >= 5.0)
    assert [f.natoms for f in dump] == [60, 60, 60, kept, kept]
    last = dump[-1]
    assert last.timestep == 40 and last.data.shape == (kept, 6)
    assert np.all(np.diff(last["id"]) > 0)
    assert len(read_frames(folder / "out.dump")) == 5
    with pytest.raises(KeyError, match="column 'z' not in dump"):
        last["z"]


def test_truncated_file_is_a_specific_error(written, tmp_path):
    folder, _, _ = written
    text = (folder / "out.dump").read_text().splitlines()
    cut = tmp_path / "cut.dump"
    cut.write_text("\n".join(text[:len(text) - 5]) + "\n")    # last frame loses 5 atoms
    with pytest.raises(TruncatedDumpError, match="atoms announced"):
        len(DumpFile(cut))
    header_only = tmp_path / "header.dump"
    header_only.write_text("ITEM: TIMESTEP\n0\n")
    with pytest.raises(TruncatedDumpError, match="cut short"):
        len(DumpFile(header_only))
    packed = tmp_path / "cut.dump.gz"
    with gzip.open(packed, "wt") as stream:
        stream.write("\n".join(text[:20]) + "\n")
    with pytest.raises(TruncatedDumpError):
        len(DumpFile(packed))


def test_wrong_header_is_a_specific_error(written, tmp_path):
    folder, _, _ = written
    text = (folder / "out.dump").read_text()
    wrong = tmp_path / "wrong.dump"
    wrong.write_text(text.replace("ITEM: NUMBER OF ATOMS", "ITEM: NUMBER OF GRAINS", 1))
    with pytest.raises(DumpHeaderError, match="expected 'ITEM: NUMBER OF ATOMS'"):
        len(DumpFile(wrong))
    not_a_dump = tmp_path / "log.lammps"
    not_a_dump.write_text("LAMMPS (29 Sep 2021)\nunits cgs\n")
    with pytest.raises(DumpHeaderError, match="expected 'ITEM: TIMESTEP'"):
        DumpFile(not_a_dump).timesteps
