"""Input decks shipped with pretwist: the NREL 5-MW reference turbine's ElastoDyn files.

The files are NREL's own (OpenFAST's regression tests, Apache-2.0; ``NOTICE.md`` beside them
gives each file's source and commit), unchanged, in r-test's folder layout: the main file names
its blade file as ``../5MW_Baseline/...`` and its tower file beside itself.  They are package
data, so a clone and an installed wheel both have them; :func:`nrel_5mw` gives their paths and
``pretwist datasets`` lists them (``--copy DIR`` copies them out, layout kept).
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path

from ..errors import InvalidInputError

__all__ = ["Deck", "nrel_5mw", "DECKS", "copy_deck"]

_HERE = Path(__file__).resolve().parent


@dataclass(frozen=True, kw_only=True)
class Deck:
    """One turbine's ElastoDyn files: the main file and the blade and tower files it names.

    Examples
    --------
    >>> deck = nrel_5mw()
    >>> deck.main.name, deck.blade.name, deck.tower.name
    ('NRELOffshrBsline5MW_Onshore_ElastoDyn.dat', 'NRELOffshrBsline5MW_Blade.dat', \
'NRELOffshrBsline5MW_Onshore_ElastoDyn_Tower.dat')
    >>> all(p.is_file() for p in deck.files)
    True
    """

    name: str  # the key of DECKS and of ``pretwist datasets``
    description: str
    folder: Path  # the deck's root: every file lies below it
    main: Path  # the ElastoDyn main file
    blade: Path  # the blade file that the main file names (BldFile(1))
    tower: Path  # the tower file that the main file names (TwrFile)
    notice: Path  # source, commit and licence of each file

    @property
    def files(self) -> tuple[Path, ...]:
        """Every file of the deck: main, blade, tower, notice and licence."""
        return (self.main, self.blade, self.tower, self.notice, self.folder / "LICENSE-Apache-2.0.txt")

    def to_dict(self) -> dict[str, str]:
        """The deck's name, description and the absolute paths of its files."""
        return {
            "name": self.name, "description": self.description, "main": str(self.main),
            "blade": str(self.blade), "tower": str(self.tower), "notice": str(self.notice),
        }  # fmt: skip


def nrel_5mw() -> Deck:
    """The NREL 5-MW land-based reference turbine (TipRad 63 m, HubRad 1.5 m, RotSpeed 12.1 rpm).

    Returns
    -------
    Deck
        The paths of its ElastoDyn main, blade and tower files, inside the installed package.

    Examples
    --------
    >>> from pretwist.io.elastodyn import read_main_file
    >>> main = read_main_file(nrel_5mw().main)
    >>> main.length, main.rotor_speed_rpm
    (61.5, 12.1)
    """
    folder = _HERE / "nrel_5mw"
    return Deck(
        name="nrel-5mw",
        description="NREL 5-MW reference wind turbine, land-based (OpenFAST r-test, Apache-2.0)",
        folder=folder,
        main=folder / "5MW_Land_DLL_WTurb" / "NRELOffshrBsline5MW_Onshore_ElastoDyn.dat",
        blade=folder / "5MW_Baseline" / "NRELOffshrBsline5MW_Blade.dat",
        tower=folder / "5MW_Land_DLL_WTurb" / "NRELOffshrBsline5MW_Onshore_ElastoDyn_Tower.dat",
        notice=folder / "NOTICE.md",
    )


#: Every shipped deck by name.
DECKS = {"nrel-5mw": nrel_5mw}


def copy_deck(deck: Deck, destination: str | Path) -> Deck:
    """Copy ``deck`` into the folder ``destination`` (created if missing), keeping its layout.

    Existing files of the same names are not overwritten: the copy is refused instead, naming
    the first one, so a user's edited deck is never replaced.

    Parameters
    ----------
    deck
        A shipped deck (:func:`nrel_5mw`).
    destination
        The folder to copy into.

    Returns
    -------
    Deck
        The same deck, its paths in ``destination``.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     copied = copy_deck(nrel_5mw(), folder)
    ...     copied.main.read_bytes() == nrel_5mw().main.read_bytes()
    True
    """
    target = Path(destination)
    if target.exists() and not target.is_dir():
        raise InvalidInputError("--copy", str(destination), "a folder (this path is a file)")
    relative = [path.relative_to(deck.folder) for path in deck.files]
    for rel in relative:
        if (target / rel).exists():
            raise InvalidInputError("--copy", str(target / rel), "a folder without this file (nothing is overwritten)")
    try:
        for rel in relative:
            (target / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(deck.folder / rel, target / rel)
    except OSError as exc:
        raise InvalidInputError("--copy", str(destination), f"a writable folder ({exc.strerror})") from None

    def moved(path: Path) -> Path:
        return target.resolve() / path.relative_to(deck.folder)

    return Deck(
        name=deck.name, description=deck.description, folder=target.resolve(), main=moved(deck.main),
        blade=moved(deck.blade), tower=moved(deck.tower), notice=moved(deck.notice),
    )  # fmt: skip
