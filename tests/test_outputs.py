"""Bad output paths are refused before any work, with exit 2 and the path named
(des_auv.outputs, used by every command that writes)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from des_auv.cli import main

# (argv with {out} for the output path, whether the output is a folder)
WRITERS = [
    (["convert", "G", "{out}"], False),
    (["render", "G", "-o", "{out}"], False),
    (["synth", "G", "G", "-o", "{out}"], False),
    (["verify", "Gc", "--supervisor", "M", "--loop", "{out}"], False),
    (["simulate", "paper_two_cubes", "--no-figures", "-o", "{out}"], True),
    (["scenarios", "run", "paper_two_cubes", "-o", "{out}"], True),
]


def _bad_paths(tmp: Path, folder: bool) -> dict[str, str]:
    (tmp / "afile").write_text("x")
    (tmp / "adir").mkdir()
    ro = tmp / "readonly"
    ro.mkdir()
    ro.chmod(0o500)
    ext = "" if folder else ".yaml"
    bad = {
        "under a file": str(tmp / "afile" / f"x{ext}"),
        "read-only folder": str(ro / f"x{ext}"),
        "empty": "",
    }
    if folder:
        bad["a file where a folder is wanted"] = str(tmp / "afile")
    else:
        bad["missing folder"] = str(tmp / "missing" / "x.yaml")
        bad["a folder where a file is wanted"] = str(tmp / "adir")
    return bad


@pytest.mark.parametrize(("argv", "folder"), WRITERS, ids=[" ".join(a[:2]) for a, _ in WRITERS])
def test_bad_output_refused_before_work(argv, folder, tmp_path, capsys):
    root = os.geteuid() == 0  # root writes anywhere: read-only cannot be refused
    for why, out in _bad_paths(tmp_path, folder).items():
        if why == "read-only folder" and root:
            continue
        args = [a.replace("{out}", out) for a in argv]
        rc = main(args)
        err = capsys.readouterr().err
        assert rc == 2, (why, args, err)
        assert err.startswith("error: "), (why, err)
        assert "Traceback" not in err
        if out:
            assert out in err, (why, err)
    # nothing was made beside the bad paths (no work was done)
    assert not (tmp_path / "missing").exists()


def test_output_folder_made_with_parents(tmp_path, capsys):
    out = tmp_path / "a" / "b"
    assert main(["simulate", "paper_two_cubes", "--duration", "5", "--no-figures",
                 "-o", str(out)]) in (0, 1)
    assert (out / "metrics.json").is_file()
