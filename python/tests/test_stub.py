# SPDX-License-Identifier: GPL-3.0-or-later
"""rimu.pyi describes the module that is built: the same functions, the same parameters in
the same order with the same defaults; every function has a docstring."""
import ast
import pathlib
import re

import rimu

STUB = pathlib.Path(__file__).resolve().parent.parent / "rimu.pyi"


def stub_functions():
    tree = ast.parse(STUB.read_text())
    out = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            args = node.args.args
            defaults = [None] * (len(args) - len(node.args.defaults)) + [ast.literal_eval(d) for d in node.args.defaults]
            out[node.name] = [(a.arg, d) for a, d in zip(args, defaults)]
    return out


def module_functions():
    out = {}
    for name in dir(rimu):
        fn = getattr(rimu, name)
        if name.startswith("_") or not callable(fn) or isinstance(fn, type):
            continue
        # pybind11's first docstring line: name(a: T, b: T = default, ...) -> R
        sig = fn.__doc__.splitlines()[0]
        params = re.match(rf"{name}\((.*)\) ->", sig).group(1)
        parsed = []
        for p in re.split(r",\s*(?![^\[]*\])", params):
            pname, _, rest = p.partition(":")
            default = rest.split("=", 1)[1].strip() if "=" in rest else None
            parsed.append((pname.strip(), None if default is None else ast.literal_eval(default)))
        out[name] = parsed
    return out


def test_stub_matches_module():
    assert stub_functions() == module_functions()


def test_docstrings():
    for name in module_functions():
        doc = getattr(rimu, name).__doc__
        assert len(doc.splitlines()) > 5, name
    assert rimu.Error.__doc__ and "command line" in rimu.Error.__doc__
