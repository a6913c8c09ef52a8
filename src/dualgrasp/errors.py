"""The one exception hierarchy of dualgrasp.

Every error a user can cause (a bad file, a bad shape, an argument out of range) is a
:class:`DualGraspError`; the command line turns it into one line on stderr and exit status 2.

Nothing from an input file is echoed
------------------------------------
An error about an input file names the file, the place (line, column, grasp, key) and the
problem, and never quotes the file's content: a file may be a link to a secret, and the
message reaches the terminal and audit records. Where a value from a file helps (an unknown
``kind``, a grasp's name), it is shown only through :func:`token`: at most 16 characters,
control characters and other non-printables escaped, ``…`` when cut. A third-party
parser's exception text (json, trimesh, svgelements, Pillow, NumPy) may quote the file, so
it is never passed on: the message says what the parser reported in our own words (the
position, the exception's type). Every message is also escaped by :class:`DualGraspError`
itself, so a path typed on the command line cannot carry a terminal escape sequence or a
line break either.
"""

from __future__ import annotations

from typing import Any

__all__ = [
    "DualGraspError",
    "ShapeError",
    "InputError",
    "ContactError",
    "SolverError",
    "token",
    "json_problem",
    "USER_CODE_ERRORS",
]

#: The longest token :func:`token` shows by default (the "…" included).
TOKEN_LIMIT = 16

#: What a call of the user's code (a method under audit) may raise and still count as its
#: answer, a failure on those contacts: any exception, and ``SystemExit`` too, since a
#: ``sys.exit()`` in their function must not end the audit with the code it chose (a
#: ``SystemExit(0)`` ended ``check`` silently with status 0, a green gate on code that never
#: answered). ``KeyboardInterrupt`` still stops the run.
USER_CODE_ERRORS: tuple[type[BaseException], ...] = (Exception, SystemExit)


def token(value: Any, limit: int | None = TOKEN_LIMIT) -> str:
    r"""``value`` as a short, printable token, safe to put in a one-line message.

    Characters that are not printable (control characters such as a newline or an escape,
    format characters such as a zero-width space or a bidirectional override) are written
    as Python escapes (``\n``, ``\x1b``, ``\u202e``); the result is cut to ``limit``
    characters, the last being ``…`` when anything was cut. A non-string is shown by its
    ``repr``.

    Parameters
    ----------
    value : object
        A value from an input file (or a name the user typed).
    limit : int or None
        At most this many characters (``None``: no cut, only escaping: for paths and names
        typed on the command line, which are not file content).

    Returns
    -------
    str

    Examples
    --------
    >>> token("polgon")
    'polgon'
    >>> token("SECRET-7f3a9c-TOKEN-0042")
    'SECRET-7f3a9c-T…'
    >>> token("a\x1b[2Jb\n")
    'a\\x1b[2Jb\\n'
    >>> token([1, 2])
    '[1, 2]'
    """
    text = value if isinstance(value, str) else repr(value)
    if limit is not None:
        text = text[: limit + 1]  # nothing past the cut is looked at (a large value is cheap)
    pieces = [ch if ch.isprintable() else ascii(ch)[1:-1] for ch in text]
    out = "".join(pieces)
    if limit is None or len(out) <= limit:
        return out
    kept, size = [], 0
    for piece in pieces:  # cut between escapes, never inside one
        if size + len(piece) > limit - 1:
            break
        kept.append(piece)
        size += len(piece)
    return "".join(kept) + "…"


def json_problem(exc: Any) -> str:
    r"""Where and why ``json`` refused a document, in words that quote none of it.

    ``exc`` is a :class:`json.JSONDecodeError`: its position and its ``msg`` (one of the
    decoder's fixed phrases, which holds at most one escaped character of the document) are
    used; the document itself (``exc.doc``) never is.

    Examples
    --------
    >>> import json
    >>> try:
    ...     json.loads('{"a": 1,\n "SECRET": ]}')
    ... except json.JSONDecodeError as exc:
    ...     json_problem(exc)
    'line 2, column 12 (Expecting value)'
    """
    return f"line {exc.lineno}, column {exc.colno} ({token(exc.msg, 48)})"


class DualGraspError(Exception):
    """Base class of every error dualgrasp raises on purpose.

    Every string argument is escaped by :func:`token` (without a cut), so the message is one
    line of printable characters whatever a path or a value put into it: the command line
    prints it and audit records store it as it is.
    """

    def __init__(self, *args: Any) -> None:
        super().__init__(*(token(a, None) if isinstance(a, str) else a for a in args))


class InputError(DualGraspError, ValueError):
    """A file or argument that cannot be read or is out of range."""


class ShapeError(InputError):
    """A contour that is not a valid simple closed shape."""


class ContactError(InputError):
    """A contact or contact pair that cannot be used (zero normal, non-finite number)."""


class SolverError(DualGraspError):
    """A solver could not be set up (not a per-pair failure: those are `inconclusive`)."""
