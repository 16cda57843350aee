"""Commands loaded on first use, so ``scp --help`` and ``scp --version`` import no numpy or rich.

A command is named by ``"module:function"`` (a module of :mod:`sccli.cli`). The app's help lists
each command's first docstring paragraph, read from the module's source with :mod:`ast` without
importing it; running a command (or asking for its ``--help``) imports only its own module.
"""

from __future__ import annotations

import ast
import gc
import importlib
import importlib.util
import inspect
from collections.abc import Mapping, MutableMapping

import typer
from typer.core import TyperCommand, TyperGroup


def docstring(target: str) -> str:
    """The docstring of ``"module:function"``, read from the module's source (not imported)."""
    module, name = target.split(":")
    spec = importlib.util.find_spec(module)
    with open(spec.origin, encoding="utf-8") as handle:
        tree = ast.parse(handle.read(), spec.origin)
    for node in tree.body:
        if isinstance(node, ast.FunctionDef) and node.name == name:
            return ast.get_docstring(node) or ""
    raise LookupError(f"{target}: no such function")


def load(name: str, target: str, settings: dict, options=None):
    """The click command for ``"module:function"``, built as ``app.command(name, **options)``
    would (``options(name, docstring) -> dict``). The docstring is the imported function's
    (what :func:`docstring` reads from the source, without parsing the module again: 3 ms);
    from the source under ``python -OO``, which drops docstrings."""
    module, function = target.split(":")
    single = typer.Typer(**{**settings, "add_completion": False})
    command = getattr(importlib.import_module(module), function)
    doc = inspect.cleandoc(command.__doc__) if command.__doc__ else docstring(target)
    extra = {} if options is None else options(name, doc)
    single.command(name, **extra)(command)
    if not gc.isenabled():  # (sccli.cli.main turned it off for the imports)
        gc.freeze()
        gc.enable()
    return typer.main.get_command(single)


class LazyCommands(MutableMapping):
    """Commands by name: the lazy ones (name -> ``"module:function"``) are built on first
    access, so listing the names (for help or "Did you mean") imports nothing."""

    def __init__(self, lazy: Mapping[str, str], settings: dict, loaded: dict, options=None):
        self.lazy, self.settings, self.loaded = dict(lazy), settings, dict(loaded)
        self.options = options

    def __getitem__(self, name: str):
        if name not in self.loaded and name in self.lazy:
            self.loaded[name] = load(name, self.lazy[name], self.settings, self.options)
        return self.loaded[name]

    def __setitem__(self, name: str, command) -> None:
        self.loaded[name] = command

    def __delitem__(self, name: str) -> None:
        self.loaded.pop(name, None)
        self.lazy.pop(name, None)

    def __iter__(self):
        yield from self.lazy
        yield from (n for n in self.loaded if n not in self.lazy)

    def __len__(self) -> int:
        return sum(1 for _ in self)

    def short_help(self, name: str, limit: int) -> str | None:
        """The command's one-line help (None if hidden), without importing a lazy command."""
        if name in self.loaded:
            command = self.loaded[name]
        else:
            doc = docstring(self.lazy[name])
            extra = {} if self.options is None else self.options(name, doc)
            command = TyperCommand(name, help=doc, **extra)
        return None if command.hidden else command.get_short_help_str(limit)


class LazyGroup(TyperGroup):
    """A typer group whose commands :attr:`LAZY` (name -> ``"module:function"``) are imported
    when first looked up; commands added eagerly work as usual and are listed after them."""

    #: Commands in the order ``scp --help`` lists them; set by :func:`lazy_app`.
    LAZY: Mapping[str, str] = {}
    #: Typer settings of the single-command apps the commands are built with.
    SETTINGS: dict = {}
    #: ``options(name, docstring) -> dict``: keyword arguments of ``app.command``, or None.
    OPTIONS = None

    def __init__(self, **attrs):
        super().__init__(**attrs)
        self.commands = LazyCommands(self.LAZY, self.SETTINGS, self.commands, self.OPTIONS)

    def list_commands(self, ctx) -> list[str]:
        return list(self.commands)

    def format_commands(self, ctx, formatter) -> None:
        names = self.list_commands(ctx)
        limit = formatter.width - 6 - max(map(len, names), default=0)
        rows = [(n, self.commands.short_help(n, limit)) for n in names]
        rows = [row for row in rows if row[1] is not None]
        if rows:
            with formatter.section("Commands"):
                formatter.write_dl(rows)


def lazy_app(commands: Mapping[str, str], settings: dict, options=None, **app) -> typer.Typer:
    """A :class:`typer.Typer` whose ``commands`` (name -> ``"module:function"``) load lazily.

    ``settings`` apply to the app and to every command's (``context_settings``, ...);
    ``options(name, docstring) -> dict`` gives each command's ``app.command`` keywords
    (``short_help``, ``epilog``); ``app`` (``name``, ``help``, ...) is for the app alone."""
    attrs = {"LAZY": dict(commands), "SETTINGS": dict(settings), "OPTIONS": staticmethod(options)}
    return typer.Typer(cls=type("Group", (LazyGroup,), attrs), **settings, **app)
