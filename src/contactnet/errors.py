"""The one exception hierarchy of contactnet.

Every error the toolkit raises on purpose derives from :class:`ContactnetError`,
so ``except contactnet.errors.ContactnetError`` catches all of them.  The
subclasses also derive from the matching builtin (``ValueError``,
``ImportError``, ...) so that generic handlers keep working.

Messages say which input is wrong, where (array and index, or file and line)
and what was expected, so that a user can fix the input without reading the
source.
"""

from __future__ import annotations

__all__ = [
    "ContactnetError",
    "ValidationError",
    "FormatError",
    "SchemaError",
    "TruncatedFileWarning",
    "EmptyFileWarning",
    "StroboscopicFramesWarning",
    "InputFileError",
    "InputFileNotFoundError",
    "InputIsADirectoryError",
    "InputPermissionError",
    "input_file_error",
    "SimulationError",
    "ConfigError",
    "MissingDependencyError",
]


class ContactnetError(Exception):
    """Base class of every error raised by contactnet.

    See Also
    --------
    ValidationError, FormatError, ConfigError, SimulationError : its subclasses
    """


class ValidationError(ContactnetError, ValueError):
    """An array or argument has the wrong shape, dtype, range or content.

    Parameters
    ----------
    message : str
        What is wrong and what was expected.
    name : str, optional
        Name of the offending array or argument.
    index : int or tuple, optional
        First offending index, when there is one.

    See Also
    --------
    ContactnetError : the base class
    FormatError : for files
    """

    def __init__(self, message: str, name: str | None = None, index=None):
        super().__init__(message)
        self.name = name
        self.index = index

    def __reduce__(self):
        # keep name and index across pickling (worker processes, Dask)
        return (type(self), (self.args[0] if self.args else "", self.name, self.index))


class FormatError(ContactnetError, ValueError):
    """A file does not follow the format it claims to be in.

    Parameters
    ----------
    message : str
        What was found and what was expected.
    path : str, optional
        The file.
    line : int, optional
        1-based line number (text formats) where the problem was found.

    See Also
    --------
    ContactnetError : the base class
    TruncatedFileWarning : a file cut inside a frame
    """

    def __init__(self, message: str, path=None, line: int | None = None):
        where = ""
        if path is not None:
            where = f"{path}"
            if line is not None:
                where += f", line {line}"
            where += ": "
        super().__init__(where + message)
        self.path = None if path is None else str(path)
        self.line = line
        self.detail = message

    def __reduce__(self):
        # keep path and line across pickling (worker processes, Dask)
        return (type(self), (self.detail, self.path, self.line))


class SchemaError(FormatError):
    """An HDF5 store was written with a schema this version cannot read.

    See Also
    --------
    FormatError : the base class
    """


class TruncatedFileWarning(UserWarning):
    """A file ended in the middle of a frame; the complete frames were kept.

    See Also
    --------
    FormatError : what strict readers raise instead
    """


class EmptyFileWarning(TruncatedFileWarning):
    """A file holds no frame at all (0 bytes, only blank lines, or a header without any snapshot block).

    Readers that take ``strict=True`` raise :class:`FormatError` instead.
    It subclasses :class:`TruncatedFileWarning`: an empty output file is
    most often one that a run never got to write (killed before its first
    frame) or the wrong path.

    See Also
    --------
    TruncatedFileWarning : a file cut inside a frame
    """


class StroboscopicFramesWarning(UserWarning):
    """A run's frames sample a periodic motion of the system at (nearly) one phase only.

    Raised by the ``bumpy_shear3d`` LAMMPS scene when its frame interval is
    close to a whole number of passages of the planes' bump lattice (or to a
    half): time averages over such frames (profiles, stresses) see one phase
    of the oscillation that passage drives and are biased by it.

    See Also
    --------
    contactnet.simulators.lammps.BumpyShear3D.frame_phase_gap : the measure behind it
    """


class InputFileError(ContactnetError, OSError):
    """A file cannot be opened or read (missing, a directory, no permission, an I/O error).

    Also an :class:`OSError`, and each case below also the matching builtin
    subclass (``FileNotFoundError``, ``IsADirectoryError``,
    ``PermissionError``), so ``except FileNotFoundError`` keeps working.
    ``errno``, ``strerror`` and ``filename`` are set as for the builtin.

    Parameters
    ----------
    message : str
        What could not be done and why.
    path : str or os.PathLike, optional
        The file.
    errno : int, optional
        The operating system's error number.

    See Also
    --------
    input_file_error : converts a builtin OSError
    FormatError : a file that opens but is not in its format
    """

    def __init__(self, message: str, path=None, errno: int | None = None):
        super().__init__(errno, message, None if path is None else str(path))
        self.path = None if path is None else str(path)
        self.line = None
        self.detail = message

    def __str__(self):
        return f"{self.path}: {self.detail}" if self.path is not None else self.detail

    def __reduce__(self):
        return (type(self), (self.detail, self.path, self.errno))


class InputFileNotFoundError(InputFileError, FileNotFoundError):
    """The file does not exist.

    See Also
    --------
    InputFileError : the family
    """


class InputIsADirectoryError(InputFileError, IsADirectoryError):
    """A directory was given where a file was expected.

    See Also
    --------
    InputFileError : the family
    """


class InputPermissionError(InputFileError, PermissionError):
    """The file exists but may not be read.

    See Also
    --------
    InputFileError : the family
    """


def input_file_error(exc: OSError, path, what: str = "file") -> InputFileError:
    """The :class:`InputFileError` for a builtin ``OSError`` raised while opening or reading ``path``.

    Parameters
    ----------
    exc : OSError
        The builtin error.
    path : str or os.PathLike
        The file the user gave.
    what : str
        What the file should have been, for the message (``"LAMMPS dump"``).

    Returns
    -------
    InputFileError
        :class:`InputFileNotFoundError`, :class:`InputIsADirectoryError`,
        :class:`InputPermissionError` or :class:`InputFileError`; raise it
        ``from None``.

    See Also
    --------
    InputFileError : the family

    Examples
    --------
    >>> try:
    ...     open("/nonexistent/dump.lammpstrj", "rb")
    ... except OSError as exc:
    ...     err = input_file_error(exc, "/nonexistent/dump.lammpstrj", "LAMMPS dump")
    >>> isinstance(err, FileNotFoundError), str(err)
    (True, '/nonexistent/dump.lammpstrj: cannot open the LAMMPS dump: no such file')
    """
    if isinstance(exc, InputFileError):
        return exc
    if isinstance(exc, FileNotFoundError):
        cls, reason = InputFileNotFoundError, "no such file"
    elif isinstance(exc, IsADirectoryError):
        cls, reason = InputIsADirectoryError, f"is a directory (expected a {what})"
    elif isinstance(exc, PermissionError):
        cls, reason = InputPermissionError, "permission denied (the file may not be read)"
    else:
        cls, reason = InputFileError, exc.strerror or str(exc)
    return cls(f"cannot open the {what}: {reason}", path, exc.errno)


class SimulationError(ContactnetError, RuntimeError):
    """A simulation could not continue (diverged, inconsistent state, ...).

    See Also
    --------
    ContactnetError : the base class
    """


class ConfigError(ContactnetError, ValueError):
    """A simulation or workflow configuration is invalid.

    See Also
    --------
    ContactnetError : the base class
    """


class MissingDependencyError(ContactnetError, ImportError):
    """An optional dependency needed for this feature is not installed.

    See Also
    --------
    require : imports an optional dependency or raises this
    """

    def __init__(self, package: str, feature: str, extra: str | None = None):
        hint = f"pip install {package}" if extra is None else f"pip install 'contactnet[{extra}]'"
        super().__init__(f"{feature} needs the optional package '{package}': {hint}")
        self.package = package


def require(module: str, feature: str, extra: str | None = None):
    """Import an optional dependency or raise :class:`MissingDependencyError`.

    Parameters
    ----------
    module : str
        Importable module name, e.g. ``"meshio"``.
    feature : str
        What the user asked for, used in the message.
    extra : str, optional
        The contactnet extra that installs it.

    Returns
    -------
    module
        The imported module.
    """
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError as exc:  # pragma: no cover - depends on environment
        raise MissingDependencyError(module.split(".")[0], feature, extra) from exc
