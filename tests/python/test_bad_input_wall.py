"""fix bedload/wall given bad input (issue 13): a table of one-mistake scripts, each of which
must stop with a LAMMPS ERROR that names the style, the keyword and the value, with LAMMPS's
error exit (no crash, no hang), a few of them on 2 MPI ranks; the file checks (events and
bed files that cannot be written, coeffs files with bad lines); the accepted edge cases; and
the event times of a restarted run, which continue those of the run that wrote the file."""

import resource
import signal
import subprocess
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from bedload import runner
from bedload.readers import read_wall_events
from conftest import assert_clear_lammps_error
from scenes import script

TIMEOUT = 60    # seconds for every run
WORKERS = 6     # table runs at once: a run mostly waits for MPI to start, not for the CPU

# A small valid scene: two grains dropped onto the regular bed, weight from fix bedload/drag.
WALL = "fix bed all bedload/wall regular diameter 0.5 restitution 0.7 0.4 events ev.txt 10"
DRAG = "fix fluid all bedload/drag fluid 1.0 0.01 weight 980 0 -1 0"
BASE = script(DRAG, WALL, """fix 2d all enforce2d
timestep 1e-3
thermo 100
thermo_style custom step time f_bed[1] f_bed[2] f_bed[12]
run 300
print "BEDLOAD contacts $(f_bed[1]:%.0f) hops $(f_bed[2]:%.0f)"
""", grains=[(5, 2), (2, 3)], box=(0, 10, -1, 10), boundary="p f p")
S = "fix bedload/wall"
RW = "restitution 0.7 0.4"


def wall(args):
    """Replace the fix bedload/wall line by one with these arguments."""
    return [(WALL, f"fix bed all bedload/wall {args}")]


def line(old, new):
    return [(old, new)]


def script(edits):
    text = BASE
    for old, new in edits:
        assert old in text, old
        text = text.replace(old, new)
    return text


# coeffs files the cases refer to (written next to the script)
COEFFS = {
    "nan.coeffs": "# e f\nregular nan 0.4\n",
    "missing.coeffs": "regular 0.7    # f forgotten\n",
    "extra.coeffs": "regular 0.7 0.4 0.3\n",
    "e_big.coeffs": "random 0.55 0.4\nregular 1.5 0.4\n",
    "f_negative.coeffs": "regular 0.7 -0.2\n",
    "inf.coeffs": "regular 0.7 inf\n",
    "huge.coeffs": "regular 1e400 0.4\n",
    "word.coeffs": "regular abc 0.4\n",
    "twice.coeffs": "regular 0.7 0.4\nrandom 0.55 0.4\nregular 0.6 0.4\n",
    "empty.coeffs": "",
    "comments.coeffs": "# only comments\n# regular 0.7 0.4\n",
}

# (id, edits of BASE, fragment of the ERROR line)
CASES = [
    # bed style and the random bed's seed
    ("no-bed-style", wall(""), f"{S} needs a bed style: flat, regular or random"),
    ("unknown-bed-style", wall(f"wavy diameter 0.5 {RW}"), "unknown bed style 'wavy'"),
    ("random-no-seed", wall("random"), "bed style random needs a seed first, an integer from 1 to "
     "2147483647 ('random <seed> diameter <d_b> ...'), got nothing"),
    ("random-keyword-for-seed", wall(f"random diameter 0.5 {RW}"),
     "bed style random needs a seed first, an integer from 1 to 2147483647 ('random <seed> "
     "diameter <d_b> ...'), got 'diameter'"),
    ("random-seed-zero", wall(f"random 0 diameter 0.5 {RW}"),
     f"{S}: random seed must be an integer from 1 to 2147483647, got '0'"),
    ("random-seed-negative", wall(f"random -3 diameter 0.5 {RW}"),
     f"{S}: random seed must be an integer from 1 to 2147483647, got '-3'"),
    ("random-seed-overflow", wall(f"random 99999999999 diameter 0.5 {RW}"),
     f"{S}: random seed must be an integer from 1 to 2147483647, got '99999999999'"),
    ("random-seed-huge-overflow", wall(f"random 99999999999999999999999 diameter 0.5 {RW}"),
     "random seed must be an integer from 1 to 2147483647, got '99999999999999999999999'"),
    ("random-seed-fraction", wall(f"random 3.5 diameter 0.5 {RW}"),
     "bed style random needs a seed first, an integer from 1 to 2147483647 ('random <seed> "
     "diameter <d_b> ...'), got '3.5'"),
    ("random-seed-nan", wall(f"random nan diameter 0.5 {RW}"), "needs a seed first"),
    # diameter
    ("diameter-zero", wall(f"regular diameter 0 {RW}"),
     f"{S}: diameter d_b must be a finite number > 0, got '0'"),
    ("diameter-negative", wall(f"regular diameter -0.5 {RW}"),
     f"{S}: diameter d_b must be a finite number > 0, got '-0.5'"),
    ("diameter-nan", wall(f"regular diameter nan {RW}"),
     f"{S}: diameter d_b must be a finite number > 0, got 'nan'"),
    ("diameter-inf", wall(f"regular diameter inf {RW}"),
     f"{S}: diameter d_b must be a finite number > 0, got 'inf'"),
    ("diameter-1e400", wall(f"regular diameter 1e400 {RW}"),
     f"{S}: diameter d_b must be a finite number > 0, got '1e400'"),
    ("diameter-word", wall(f"regular diameter big {RW}"),
     f"{S}: diameter d_b must be a finite number > 0, got 'big'"),
    ("diameter-trailing-junk", wall(f"regular diameter 0.5cm {RW}"),
     f"{S}: diameter d_b must be a finite number > 0, got '0.5cm'"),
    ("diameter-missing-value", wall("regular diameter"),
     f"{S}: keyword 'diameter' needs 1 value(s): d_b"),
    ("regular-without-diameter", wall(f"regular {RW}"),
     f"{S}: bed style regular needs keyword 'diameter d_b'"),
    ("diameter-not-whole", wall(f"regular diameter 0.3 {RW}"),
     "must be a whole number of bed grain diameters d_b (0.3): L/d_b = 33.33"),
    ("diameter-too-many-grains", wall(f"regular diameter 1e-7 {RW}"),
     "the bed would have L/d_b = 100000000 grains (periodic length L = 10, diameter d_b = "
     "1e-07); at most 10000000"),
    ("diameter-too-many-grains-just", wall(f"regular diameter 9.99999e-7 {RW}"),
     "the bed would have L/d_b = 10000010.00001 grains"),
    ("diameter-denormal", wall(f"regular diameter 4.9e-324 {RW}"),
     f"{S}: diameter d_b must be a finite number > 0, got '4.9e-324'"),
    ("diameter-larger-than-box", wall(f"regular diameter 1e300 {RW}"),
     "must be a whole number of bed grain diameters d_b (1e+300)"),
    # contact law (keyword contact)
    ("contact-no-law", wall("regular diameter 0.5 contact"),
     f"{S}: keyword 'contact' needs a contact law: restitution or walton"),
    ("contact-unknown-law", wall("regular diameter 0.5 contact hertz 0.5 0.4 0"),
     f"{S}: keyword 'contact' needs a contact law (restitution or walton), got 'hertz'"),
    ("contact-walton-two-values", wall("regular diameter 0.5 contact walton 0.5 0.4"),
     f"{S}: keyword 'contact walton' needs 3 value(s): e_n mu beta0"),
    ("contact-walton-en-above-1", wall("regular diameter 0.5 contact walton 1.5 0.4 0"),
     f"{S}: keyword 'contact walton' e_n (normal restitution) must be a number from 0 to 1, "
     "got '1.5'"),
    ("contact-walton-mu-negative", wall("regular diameter 0.5 contact walton 0.5 -0.4 0"),
     f"{S}: keyword 'contact walton' mu (friction coefficient) must be a finite number >= 0, "
     "got '-0.4'"),
    ("contact-walton-mu-inf", wall("regular diameter 0.5 contact walton 0.5 inf 0"),
     f"{S}: keyword 'contact walton' mu (friction coefficient) must be a finite number >= 0, "
     "got 'inf'"),
    ("contact-walton-beta0-above-1", wall("regular diameter 0.5 contact walton 0.5 0.4 1.2"),
     f"{S}: keyword 'contact walton' beta0 (tangential restitution) must be a number from -1 "
     "to 1, got '1.2'"),
    ("contact-walton-beta0-text", wall("regular diameter 0.5 contact walton 0.5 0.4 rough"),
     f"{S}: keyword 'contact walton' beta0 (tangential restitution) must be a number from -1 "
     "to 1, got 'rough'"),
    ("contact-restitution-e-nan", wall("regular diameter 0.5 contact restitution nan 0.4"),
     f"{S}: keyword 'contact restitution' e (tangential restitution) must be a number from 0 "
     "to 1, got 'nan'"),
    ("contact-and-restitution", wall(f"regular diameter 0.5 {RW} contact walton 0.5 0.4 0"),
     f"{S}: keyword 'contact' sets the bed's contact law; give it without 'restitution' or "
     "'coeffs'"),
    ("contact-walton-without-pair", wall("regular diameter 0.5 contact walton 0.5 0.4 0"),
     f"{S}: 'contact walton' needs pair bedload/restitution with the walton law"),
    # side walls (keyword sides; the 3d cases are in test_friction.py)
    ("sides-one-value", wall("regular diameter 0.5 contact walton 0.5 0.4 0 sides 1"),
     f"{S}: keyword 'sides' needs 2 value(s): zlo zhi and a contact law"),
    ("sides-no-law", wall("regular diameter 0.5 contact walton 0.5 0.4 0 sides -1 1"),
     f"{S}: keyword 'sides' needs a contact law: restitution or walton"),
    ("sides-unknown-law", wall("regular diameter 0.5 contact walton 0.5 0.4 0 sides -1 1 hertz"),
     f"{S}: keyword 'sides' needs a contact law (restitution or walton), got 'hertz'"),
    ("sides-zlo-nan", wall("regular diameter 0.5 contact walton 0.5 0.4 0 sides nan 1 walton "
                           "0.5 0.4 0"), f"{S}: sides zlo must be a finite number, got 'nan'"),
    ("sides-walton-mu-negative", wall("regular diameter 0.5 contact walton 0.5 0.4 0 sides -1 1 "
                                      "walton 0.5 -1 0"),
     f"{S}: keyword 'sides walton' mu (friction coefficient) must be a finite number >= 0"),
    ("sides-2d", wall("regular diameter 0.5 contact walton 0.5 0.4 0 sides -1 1 walton 0.5 0.4 0"),
     f"{S}: keyword 'sides' (walls z = zlo and z = zhi) needs 3d"),
    # restitution
    ("e-above-1", wall("regular diameter 0.5 restitution 1.3 0.4"),
     f"{S}: restitution e (tangential) must be a number from 0 to 1, got '1.3'"),
    ("f-below-0", wall("regular diameter 0.5 restitution 0.7 -0.1"),
     f"{S}: restitution f (normal) must be a number from 0 to 1, got '-0.1'"),
    ("e-nan", wall("regular diameter 0.5 restitution nan 0.4"),
     f"{S}: restitution e (tangential) must be a number from 0 to 1, got 'nan'"),
    ("f-inf", wall("regular diameter 0.5 restitution 0.7 inf"),
     f"{S}: restitution f (normal) must be a number from 0 to 1, got 'inf'"),
    ("e-1e400", wall("regular diameter 0.5 restitution 1e400 0.4"),
     f"{S}: restitution e (tangential) must be a number from 0 to 1, got '1e400'"),
    ("restitution-one-value", wall("regular diameter 0.5 restitution 0.7"),
     f"{S}: keyword 'restitution' needs 2 value(s): e f"),
    ("restitution-keyword-for-f", wall("regular diameter 0.5 restitution 0.7 rest 0.1"),
     f"{S}: restitution f (normal) must be a number from 0 to 1, got 'rest'"),
    ("no-restitution", wall("regular diameter 0.5 rest 0.1"),
     f"{S}: give the restitution coefficients"),
    ("restitution-twice", wall(f"regular diameter 0.5 {RW} restitution 0.6 0.4"),
     f"{S}: keyword 'restitution' is given twice"),
    ("restitution-and-coeffs", wall("regular diameter 0.5 restitution 1.0 1.0 coeffs "
                                    f"{runner.REPO}/potentials/bedload_wall.coeffs regular"),
     f"{S}: keywords 'restitution' and 'coeffs' both set the restitution coefficients "
     "(restitution 1 1, coeffs"),
    # coeffs files
    ("coeffs-unknown-set", wall("regular diameter 0.5 coeffs "
                                f"{runner.REPO}/potentials/bedload_wall.coeffs wavy"),
     f"{S}: no coefficient set 'wavy' in coeffs file"),
    ("coeffs-no-file", wall("regular diameter 0.5 coeffs nofile.coeffs regular"),
     f"{S}: cannot open coeffs file nofile.coeffs: No such file or directory"),
    ("coeffs-directory", wall("regular diameter 0.5 coeffs . regular"),
     f"{S}: coeffs file . is a directory, not a file of lines 'name e f'"),
    ("coeffs-nan", wall("regular diameter 0.5 coeffs nan.coeffs regular"),
     f"{S}: coeffs file nan.coeffs line 2: coefficient set 'regular': e (tangential "
     "restitution) must be a number from 0 to 1, got 'nan'"),
    ("coeffs-missing-value", wall("regular diameter 0.5 coeffs missing.coeffs regular"),
     f"{S}: coeffs file missing.coeffs line 1: coefficient set 'regular' needs 2 values 'e f', "
     "got 1"),
    ("coeffs-extra-value", wall("regular diameter 0.5 coeffs extra.coeffs regular"),
     "coeffs file extra.coeffs line 1: coefficient set 'regular' needs 2 values 'e f', got 3"),
    ("coeffs-e-above-1", wall("regular diameter 0.5 coeffs e_big.coeffs regular"),
     "coeffs file e_big.coeffs line 2: coefficient set 'regular': e (tangential restitution) "
     "must be a number from 0 to 1, got '1.5'"),
    ("coeffs-f-negative", wall("regular diameter 0.5 coeffs f_negative.coeffs regular"),
     "coeffs file f_negative.coeffs line 1: coefficient set 'regular': f (normal restitution) "
     "must be a number from 0 to 1, got '-0.2'"),
    ("coeffs-inf", wall("regular diameter 0.5 coeffs inf.coeffs regular"),
     "f (normal restitution) must be a number from 0 to 1, got 'inf'"),
    ("coeffs-1e400", wall("regular diameter 0.5 coeffs huge.coeffs regular"),
     "e (tangential restitution) must be a number from 0 to 1, got '1e400'"),
    ("coeffs-word", wall("regular diameter 0.5 coeffs word.coeffs regular"),
     "e (tangential restitution) must be a number from 0 to 1, got 'abc'"),
    ("coeffs-set-twice", wall("regular diameter 0.5 coeffs twice.coeffs regular"),
     f"{S}: coeffs file twice.coeffs has coefficient set 'regular' twice, lines 1 and 3"),
    ("coeffs-empty-file", wall("regular diameter 0.5 coeffs empty.coeffs regular"),
     f"{S}: no coefficient set 'regular' in coeffs file empty.coeffs"),
    ("coeffs-commented-out", wall("regular diameter 0.5 coeffs comments.coeffs regular"),
     f"{S}: no coefficient set 'regular' in coeffs file comments.coeffs"),
    ("coeffs-no-name", wall("regular diameter 0.5 coeffs nan.coeffs"),
     f"{S}: keyword 'coeffs' needs 2 value(s): file name"),
    # plane
    ("plane-above-box", wall(f"flat plane 12 {RW}"),
     f"{S}: the bed plane y = 12 is not below the top of the box (10)"),
    ("plane-below-box", wall(f"flat plane -3 {RW}"),
     f"{S}: the bed plane y = -3 is below the bottom of the box (-1)"),
    ("plane-nan", wall(f"flat plane nan {RW}"), f"{S}: plane y_b must be a finite number, got 'nan'"),
    ("plane-inf", wall(f"flat plane -inf {RW}"), f"{S}: plane y_b must be a finite number, got '-inf'"),
    ("plane-missing-value", wall("flat plane"), f"{S}: keyword 'plane' needs 1 value(s): y"),
    ("bed-top-above-box", wall(f"regular diameter 0.5 plane 9.9 {RW}"),
     f"{S}: the top of the bed (y = 10.15"),
    # origin
    ("origin-1e20", wall(f"regular diameter 0.5 origin 1e20 {RW}"),
     f"{S}: origin x0 (within 10 box lengths of the box, so that the bed grain positions keep "
     "their precision) must be a number from -100 to 110, got '1e20'"),
    ("origin-just-beyond", wall(f"regular diameter 0.5 origin -100.5 {RW}"),
     "must be a number from -100 to 110, got '-100.5'"),
    ("origin-nan", wall(f"regular diameter 0.5 origin nan {RW}"),
     "must be a number from -100 to 110, got 'nan'"),
    ("origin-inf", wall(f"regular diameter 0.5 origin inf {RW}"),
     "must be a number from -100 to 110, got 'inf'"),
    ("origin-flat", wall(f"flat origin 1.0 {RW}"),
     f"{S}: keyword 'origin' applies to bed styles regular and random only"),
    # sigma
    ("sigma-regular", wall(f"regular diameter 0.5 sigma 0.1 {RW}"),
     f"{S}: keyword 'sigma' applies to bed style random only"),
    ("sigma-negative", wall(f"random 5 diameter 0.5 sigma -1 {RW}"),
     f"{S}: sigma must be a finite number >= 0, got '-1'"),
    ("sigma-nan", wall(f"random 5 diameter 0.5 sigma nan {RW}"),
     f"{S}: sigma must be a finite number >= 0, got 'nan'"),
    ("sigma-1e400", wall(f"random 5 diameter 0.5 sigma 1e400 {RW}"),
     f"{S}: sigma must be a finite number >= 0, got '1e400'"),
    ("sigma-above-diameter", wall(f"random 5 diameter 0.5 sigma 0.6 {RW}"),
     f"{S}: sigma must be at most the bed grain diameter d_b = 0.5"),
    # rest
    ("rest-negative", wall("regular diameter 0.5 restitution 0.7 0.4 rest -1"),
     f"{S}: rest (auto or a normal speed v_rest) must be a finite number >= 0, got '-1'"),
    ("rest-nan", wall("regular diameter 0.5 restitution 0.7 0.4 rest nan"),
     f"{S}: rest (auto or a normal speed v_rest) must be a finite number >= 0, got 'nan'"),
    ("rest-inf", wall("regular diameter 0.5 restitution 0.7 0.4 rest inf"),
     "must be a finite number >= 0, got 'inf'"),
    ("rest-word", wall("regular diameter 0.5 restitution 0.7 0.4 rest fast"),
     "must be a finite number >= 0, got 'fast'"),
    ("rest-auto-without-weight", line(DRAG, ""),
     f"{S}: 'rest auto' needs a fix bedload/drag with weight on"),
    # maxcontacts
    ("maxcontacts-zero", wall(f"regular diameter 0.5 {RW} maxcontacts 0"),
     f"{S}: maxcontacts must be an integer from 1 to 1000000, got '0'"),
    ("maxcontacts-negative", wall(f"regular diameter 0.5 {RW} maxcontacts -1"),
     f"{S}: maxcontacts must be an integer from 1 to 1000000, got '-1'"),
    ("maxcontacts-fraction", wall(f"regular diameter 0.5 {RW} maxcontacts 2.5"),
     f"{S}: maxcontacts must be an integer from 1 to 1000000, got '2.5'"),
    ("maxcontacts-overflow", wall(f"regular diameter 0.5 {RW} maxcontacts 99999999999"),
     f"{S}: maxcontacts must be an integer from 1 to 1000000, got '99999999999'"),
    # histogram: sizes bounded, ranges finite
    ("histogram-2e9-bins", wall(f"regular diameter 0.5 {RW} histogram 2000000000 100 10 10"),
     f"{S}: histogram nbins must be an integer from 1 to 10000000, got '2000000000'"),
    ("histogram-1e8-bins", wall(f"regular diameter 0.5 {RW} histogram 100000000 100 10 10"),
     f"{S}: histogram nbins must be an integer from 1 to 10000000, got '100000000'"),
    ("histogram-overflow-bins", wall(f"regular diameter 0.5 {RW} "
                                     "histogram 99999999999999999999 100 10 10"),
     "histogram nbins must be an integer from 1 to 10000000, got '99999999999999999999'"),
    ("histogram-zero-bins", wall(f"regular diameter 0.5 {RW} histogram 0 1 1 1"),
     f"{S}: histogram nbins must be an integer from 1 to 10000000, got '0'"),
    ("histogram-fraction-bins", wall(f"regular diameter 0.5 {RW} histogram 10.5 1 1 1"),
     "histogram nbins must be an integer from 1 to 10000000, got '10.5'"),
    ("histogram-vmax-negative", wall(f"regular diameter 0.5 {RW} histogram 10 -1 1 1"),
     f"{S}: histogram vmax must be a number from 1e-100 to 1e+100, got '-1'"),
    ("histogram-lmax-zero", wall(f"regular diameter 0.5 {RW} histogram 10 1 0 1"),
     f"{S}: histogram lmax must be a number from 1e-100 to 1e+100, got '0'"),
    ("histogram-hmax-nan", wall(f"regular diameter 0.5 {RW} histogram 10 1 1 nan"),
     f"{S}: histogram hmax must be a number from 1e-100 to 1e+100, got 'nan'"),
    ("histogram-vmax-1e400", wall(f"regular diameter 0.5 {RW} histogram 10 1e400 1 1"),
     "histogram vmax must be a number from 1e-100 to 1e+100, got '1e400'"),
    ("histogram-vmax-1e308", wall(f"regular diameter 0.5 {RW} histogram 10 1e308 1 1"),
     "histogram vmax must be a number from 1e-100 to 1e+100, got '1e308'"),
    ("histogram-lmax-denormal", wall(f"regular diameter 0.5 {RW} histogram 10 1 1e-310 1"),
     "histogram lmax must be a number from 1e-100 to 1e+100, got '1e-310'"),
    ("histogram-three-values", wall(f"regular diameter 0.5 {RW} histogram 10 1 1"),
     f"{S}: keyword 'histogram' needs 4 value(s): nbins vmax lmax hmax"),
    # events and bed files
    ("events-every-zero", wall(f"regular diameter 0.5 {RW} events ev.txt 0"),
     f"{S}: events every must be an integer from 1 to 2147483647, got '0'"),
    ("events-every-negative", wall(f"regular diameter 0.5 {RW} events ev.txt -5"),
     f"{S}: events every must be an integer from 1 to 2147483647, got '-5'"),
    ("events-every-overflow", wall(f"regular diameter 0.5 {RW} events ev.txt 3000000000"),
     f"{S}: events every must be an integer from 1 to 2147483647, got '3000000000'"),
    ("events-every-missing", wall(f"regular diameter 0.5 {RW} events ev.txt"),
     f"{S}: keyword 'events' needs 2 value(s): file every"),
    ("events-dev-full", wall(f"regular diameter 0.5 {RW} events /dev/full 10"),
     f"{S}: cannot write events file /dev/full: No space left on device"),
    ("events-no-folder", wall(f"regular diameter 0.5 {RW} events nofolder/ev.txt 10"),
     f"{S}: cannot open events file nofolder/ev.txt: No such file or directory"),
    ("events-directory", wall(f"regular diameter 0.5 {RW} events . 10"),
     f"{S}: cannot open events file .: Is a directory"),
    ("events-twice", wall(f"regular diameter 0.5 {RW} events a.txt 10 events b.txt 10"),
     f"{S}: keyword 'events' is given twice"),
    ("bedfile-is-events-file", wall(f"regular diameter 0.5 {RW} bedfile ev.txt events ev.txt 10"),
     f"{S}: keywords 'bedfile' and 'events' name the same file ev.txt"),
    ("bedfile-dev-full", wall(f"regular diameter 0.5 {RW} bedfile /dev/full"),
     f"{S}: cannot write bedfile /dev/full: No space left on device"),
    ("bedfile-no-folder", wall(f"regular diameter 0.5 {RW} bedfile nofolder/bed.txt"),
     f"{S}: cannot open bedfile nofolder/bed.txt: No such file or directory"),
    ("bedfile-flat", wall(f"flat {RW} bedfile bed.txt"),
     f"{S}: keyword 'bedfile' applies to bed styles regular and random only"),
    ("bedfile-missing", wall(f"regular diameter 0.5 {RW} bedfile"),
     f"{S}: keyword 'bedfile' needs 1 value(s): file"),
    # keywords, scene and references
    ("unknown-keyword", wall(f"regular diameter 0.5 {RW} friction 0.3"),
     f"{S}: unknown keyword 'friction' (valid: plane, diameter, origin, sigma, restitution"),
    ("keyword-case", wall(f"regular Diameter 0.5 {RW}"), f"{S}: unknown keyword 'Diameter'"),
    ("atom-style-atomic", line("atom_style sphere", "atom_style atomic") +
     line("set type 1 diameter 0.5\nset type 1 density 2.6", "mass 1 0.17") + line(DRAG, ""),
     f"{S} requires per-atom radius and mass (atom_style sphere), atom_style atomic has none"),
    ("regular-in-3d", line("dimension 2", "dimension 3") + line("-0.25 0.25", "0 10") +
     line("fix 2d all enforce2d", ""),
     f"{S}: bed style regular is 2d only"),
    ("x-not-periodic", line("boundary p f p", "boundary f f p"),
     f"{S}: bed style regular/random needs a periodic x boundary"),
    ("triclinic-box", line("region box block 0 10 -1 10 -0.25 0.25",
                           "region box prism 0 10 -1 10 -0.25 0.25 1 0 0"),
     f"{S} requires an orthogonal box"),
    ("unknown-group", line("fix bed all", "fix bed grains"), "Could not find fix group ID"),
]

# cases run again on 2 MPI ranks: the error paths of files read or written on rank 0 alone
MPI_CASES = ["random-keyword-for-seed", "histogram-2e9-bins", "coeffs-nan", "coeffs-directory",
             "coeffs-missing-value", "events-dev-full", "bedfile-dev-full", "origin-1e20"]


def write_scene(folder, text):
    for name, content in COEFFS.items():
        (folder / name).write_text(content)
    path = folder / "in.wall"
    path.write_text(text)
    return path


def run_case(folder, text, nprocs):
    """The finished run, or the exception (a timeout: a hang) that stopped it."""
    try:
        return runner.run("lmp_bedload", write_scene(folder, text), nprocs=nprocs, check=False,
                          timeout=TIMEOUT)
    except Exception as exc:    # reported by the case's own test
        return exc


@pytest.fixture(scope="module")
def table(request, tmp_path_factory):
    """Every case of the table run once (several at a time), by (id, ranks); the 2-rank
    runs only where their tests are selected (pytest -m "not mpi" leaves them out)."""
    jobs = [(case[0], 1, script(case[1])) for case in CASES]
    two_ranks = any(item.module is request.module and
                    item.name.startswith("test_bad_input_on_two_ranks")
                    for item in request.session.items)
    jobs += [(name, 2, script(next(c[1] for c in CASES if c[0] == name)))
             for name in (MPI_CASES if two_ranks else ())]
    folders = [tmp_path_factory.mktemp(f"{name}-np{nprocs}") for name, nprocs, _ in jobs]
    with ThreadPoolExecutor(max_workers=WORKERS) as pool:
        futures = [pool.submit(run_case, folder, text, nprocs)
                   for folder, (_, nprocs, text) in zip(folders, jobs)]
        return {(name, nprocs): future.result()
                for (name, nprocs, _), future in zip(jobs, futures)}


def check_case(result, fragment):
    if isinstance(result, Exception):
        raise result
    assert_clear_lammps_error(result, fragment)


def test_table_is_large_and_ids_unique():
    ids = [case[0] for case in CASES]
    assert len(ids) == len(set(ids)) and len(ids) >= 70
    assert set(MPI_CASES) <= set(ids)


def test_base_script_runs_cleanly(tmp_path):
    proc = runner.run("lmp_bedload", write_scene(tmp_path, BASE), timeout=TIMEOUT)
    assert "ERROR" not in proc.stdout and "fix bedload" not in proc.stdout
    contacts, hops = read_wall_events(tmp_path / "ev.txt")
    assert len(contacts["time"]) >= 2 and np.all(np.isfinite(contacts["u_out"]))
    assert "BEDLOAD contacts" in proc.stdout


@pytest.mark.parametrize("case", CASES, ids=[case[0] for case in CASES])
def test_bad_input_is_a_clear_error(table, case):
    check_case(table[case[0], 1], case[2])


@pytest.mark.mpi
@pytest.mark.parametrize("name", MPI_CASES)
def test_bad_input_on_two_ranks_stops_without_hanging(table, name):
    check_case(table[name, 2], next(case[2] for case in CASES if case[0] == name))


# ---------------------------------------------------------------------------
# failures only a limit on the process can provoke: a file that fills up during the run,
# and memory that runs out

def run_limited(folder, text, limit, value, nprocs=1):
    """Run the scene with resource `limit` set to `value` (SIGXFSZ ignored, so that a write
    beyond RLIMIT_FSIZE fails with EFBIG instead of killing LAMMPS)."""
    path = write_scene(folder, text)

    def limited():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(limit, (value, value))

    # Open MPI's PMIx keeps its data in shared-memory files, which RLIMIT_FSIZE would stop
    env = dict(runner.mpi_environment(), PMIX_MCA_gds="hash")
    return subprocess.run(runner.command("lmp_bedload", path, nprocs, None, ("-log", "none")),
                          cwd=folder, env=env, capture_output=True,
                          text=True, timeout=TIMEOUT, stdin=subprocess.DEVNULL,
                          preexec_fn=limited)


def test_events_file_filling_up_during_the_run_is_an_error(tmp_path):
    """The header fits in the file, the events of the run do not: the write at the end of
    the run fails, which must be an error naming the file, not 13 lost lines."""
    text = script(wall(f"regular diameter 0.5 {RW} events ev.txt 1000"))
    proc = run_limited(tmp_path, text, resource.RLIMIT_FSIZE, 300)
    assert_clear_lammps_error(proc, f"{S}: cannot write events file ev.txt: File too large")
    assert (tmp_path / "ev.txt").stat().st_size <= 300


def test_histogram_out_of_memory_is_an_error(tmp_path):
    """10^7 bins (the most allowed) under a 1 GB address space: the histograms do not fit,
    which must be a LAMMPS error, not std::bad_alloc."""
    limit = 1 << 30
    plain = run_limited(tmp_path, BASE, resource.RLIMIT_AS, limit)
    if plain.returncode != 0:
        pytest.skip("LAMMPS does not start in a 1 GB address space here")
    text = script(wall(f"regular diameter 0.5 {RW} histogram 10000000 100 10 10"))
    proc = run_limited(tmp_path, text, resource.RLIMIT_AS, limit)
    assert_clear_lammps_error(proc, f"{S}: out of memory for the histograms of keyword 'histogram' "
                             "with nbins 10000000 (1280 MB per rank); use fewer bins")


def test_restart_with_other_histogram_bins_is_an_error(tmp_path):
    write_scene(tmp_path, BASE.replace("run 300", "run 50\nwrite_restart half.restart"))
    runner.run("lmp_bedload", tmp_path / "in.wall", timeout=TIMEOUT)
    second = f"""units cgs
read_restart half.restart
neigh_modify delay 0 every 1 check yes
{DRAG}
fix bed all bedload/wall regular diameter 0.5 {RW} histogram 10 100 10 10
fix 2d all enforce2d
run 10
"""
    (tmp_path / "in.second").write_text(second)
    proc = runner.run("lmp_bedload", tmp_path / "in.second", check=False, timeout=TIMEOUT)
    assert_clear_lammps_error(proc, f"{S}: restart file has 50 histogram bins, the command 10: give "
                             "'histogram 50 ...'")


# ---------------------------------------------------------------------------
# accepted edge cases: values at the ends of their ranges give the sensible result

def run_ok(folder, text, nprocs=1):
    proc = runner.run("lmp_bedload", write_scene(folder, text), nprocs=nprocs, timeout=TIMEOUT)
    assert "ERROR" not in proc.stdout
    return proc


def counts(proc):
    words = next(l for l in proc.stdout.splitlines() if l.startswith("BEDLOAD contacts")).split()
    return int(words[2]), int(words[4])


@pytest.mark.parametrize("e,f", [(0.0, 0.0), (1.0, 1.0), (0.0, 1.0)])
def test_restitution_at_the_ends_of_its_range(tmp_path, e, f):
    run_ok(tmp_path, script(wall(f"regular diameter 0.5 restitution {e} {f} rest 0 "
                                 "events ev.txt 10")))
    contacts, _ = read_wall_events(tmp_path / "ev.txt")
    assert len(contacts["time"]) >= 1
    energy_in = contacts["u_in"] ** 2 + contacts["v_in"] ** 2
    energy_out = contacts["u_out"] ** 2 + contacts["v_out"] ** 2
    assert np.all(energy_out <= energy_in * (1 + 1e-12))
    if e == f == 1.0:
        np.testing.assert_allclose(energy_out, energy_in, rtol=1e-12)


def test_coeffs_file_set_found_past_comments_and_long_lines(tmp_path):
    (tmp_path / "long.coeffs").write_text("# " + "x" * 2000 + "\nrandom 0.55 0.4\n"
                                          "regular 0.7 0.4   # " + "y" * 1000)
    same = run_ok(tmp_path, script(wall("regular diameter 0.5 coeffs long.coeffs regular "
                                             "events ev.txt 10")))
    reference = run_ok(tmp_path, BASE)
    assert counts(same) == counts(reference)


def test_origin_at_the_end_of_its_range_keeps_the_bed(tmp_path):
    """origin 10 box lengths below the box (-100) is the same bed as the default origin
    0.25 shifted by 201 spacings: every centre within rounding of 0.25 + 0.5 k."""
    run_ok(tmp_path, script(wall(f"regular diameter 0.5 origin -100 {RW} bedfile bed.txt")))
    bed = np.loadtxt(tmp_path / "bed.txt")
    assert len(bed) == 20
    assert np.all(np.abs((bed[:, 1] + 100.0) / 0.5 - np.round((bed[:, 1] + 100.0) / 0.5)) < 1e-12)


def test_sigma_at_the_diameter_and_zero_are_accepted(tmp_path):
    run_ok(tmp_path, script(wall(f"random 7 diameter 0.5 sigma 0.5 plane 0 {RW} bedfile bed.txt"))
           .replace("-1 10", "-3 10"))
    assert np.std(np.loadtxt(tmp_path / "bed.txt")[:, 2]) > 0.0
    run_ok(tmp_path, script(wall(f"random 7 diameter 0.5 sigma 0 {RW} bedfile bed.txt")))
    assert np.all(np.loadtxt(tmp_path / "bed.txt")[:, 2] == 0.0)


def test_largest_seed_and_bounds_of_counts_are_accepted(tmp_path):
    run_ok(tmp_path, script(wall(f"random 2147483647 diameter 0.5 {RW} maxcontacts 1000000 "
                                 "histogram 1 1e100 1e-100 1e100 events ev.txt 2147483647")))
    # events every 2^31 - 1 steps: written at the end of the run
    contacts, _ = read_wall_events(tmp_path / "ev.txt")
    assert len(contacts["time"]) >= 1


def test_maxcontacts_one_still_keeps_grains_above_the_bed(tmp_path):
    proc = run_ok(tmp_path, script(wall(f"regular diameter 0.5 {RW} maxcontacts 1")))
    assert counts(proc)[0] >= 2


# ---------------------------------------------------------------------------
# restart: the event times of the second part continue those of the first

MANY = BASE.replace("create_atoms 1 single 2 3 0", "".join(
    f"create_atoms 1 single {0.4 + 0.5 * i:.2f} {1.0 + 0.13 * (i % 7):.2f} 0\n"
    for i in range(1, 19))).replace(
    DRAG, DRAG + " flow log 13.6 0.4 0.5 0.0").replace(
    "events ev.txt 10", "events ev.txt 100").replace(
    "neigh_modify delay 0 every 1 check yes", "neigh_modify delay 0 every 1 check yes\n"
    "comm_modify cutoff 1.0").replace("timestep 1e-3", "timestep 5e-4")
SECOND = f"""units cgs
read_restart half.restart
neigh_modify delay 0 every 1 check yes
comm_modify cutoff 1.0
{DRAG} flow log 13.6 0.4 0.5 0.0
{WALL.replace("ev.txt 10", "second.txt 100")}
fix 2d all enforce2d
timestep 5e-4
run 1000
"""


def event_lines(path, after_step=-1):
    return [l for l in path.read_text().splitlines()
            if not l.startswith("#") and int(l.split()[1]) > after_step]


@pytest.mark.parametrize("nprocs", [1, 2])
def test_restarted_run_event_times_continue_the_first_part(tmp_path, nprocs):
    whole = tmp_path / "whole"
    parts = tmp_path / "parts"
    whole.mkdir()
    parts.mkdir()
    run_ok(whole, MANY.replace("run 300", "run 1000\nrun 1000"), nprocs=nprocs)
    run_ok(parts, MANY.replace("run 300", "run 1000\nwrite_restart half.restart"), nprocs=nprocs)
    (parts / "in.second").write_text(SECOND)
    runner.run("lmp_bedload", parts / "in.second", nprocs=nprocs, timeout=TIMEOUT)
    second = event_lines(parts / "second.txt")
    assert len(second) > 20
    # the same events, the same times (the time column starts at 0.5, not at 0 again)
    assert second == event_lines(whole / "ev.txt", after_step=1000)
    assert event_lines(parts / "ev.txt") == [l for l in event_lines(whole / "ev.txt")
                                            if int(l.split()[1]) <= 1000]
    times = np.array([float(l.split()[2]) for l in second])
    assert times.min() > 1000 * 5e-4
