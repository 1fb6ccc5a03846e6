"""Writing files so that an interruption never leaves half of one: :func:`atomic_write`."""
from __future__ import annotations

import contextlib
import os
import pathlib
import tempfile
from typing import IO, Any, Iterator, Union

PathLike = Union[str, "os.PathLike[str]"]

#: Temporary files are ``.<name>.<random>.tmp`` beside their target (hidden, same file system,
#: so the final rename is atomic). A run killed outright may leave one behind; nothing reads them.
TEMP_SUFFIX = ".tmp"


def temp_pattern(name: str) -> str:
    """The glob pattern of the temporary files :func:`atomic_write` makes for ``name``."""
    return f".{name}.*{TEMP_SUFFIX}"


def _default_file_mode() -> int:
    # What open() would give a new file: 0o666 less the umask (mkstemp makes 0o600 files).
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


@contextlib.contextmanager
def atomic_write(path: PathLike, mode: str = "wb") -> Iterator[IO[Any]]:
    """Open a temporary file beside ``path`` for writing; on a clean exit it is flushed to disk
    and renamed onto ``path`` (``os.replace``: readers see the old file or the new one, never a
    part); on an exception it is removed and ``path`` is left as it was."""
    path = pathlib.Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=TEMP_SUFFIX, dir=path.parent)
    try:
        with os.fdopen(fd, mode) as handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(tmp, _default_file_mode())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise
