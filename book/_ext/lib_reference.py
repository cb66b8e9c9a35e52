"""The lib reference (book/appendix/lib_reference.md): Sphinx autodoc with numpydoc over every
module of lib, and every public name of each in it.

autodoc documents a module's functions and classes, and the module-level data that carry a
doc-comment (``#:``) or a docstring after them; a constant with neither (``D1 = 0.07``, or
one with a plain trailing comment) it leaves out, even with ``:undoc-members:``. Here the data
documenter (autodoc's public extension point, ``app.add_autodocumenter``) also takes every
public name that the module itself assigns at its top level, read from its source (a name it
imports stays with the module that defines it), with that line's trailing comment as its text
and its value when the value is short.
"""

import ast
import functools
import importlib
import inspect
import io
import re
import tokenize

from sphinx.ext.autodoc import DataDocumenter, ModuleDocumenter
from sphinx.util.inspect import object_description

MAX_VALUE = 120  # a longer value (a script, a table of worlds) is left to the source [chars]


@functools.cache
def assigned(modname):
    """name -> the trailing comment ('' if none) of every name the module ``modname`` assigns
    at its top level (``X = ...``, ``X: T = ...``), in its source."""
    source = inspect.getsource(importlib.import_module(modname))
    comments = {}
    for token in tokenize.generate_tokens(io.StringIO(source).readline):
        if token.type == tokenize.COMMENT:
            comments.setdefault(token.start[0], token.string.lstrip("#").strip())
    found = {}
    for node in ast.parse(source).body:
        if isinstance(node, ast.Assign):
            targets = [n for t in node.targets for n in ast.walk(t) if isinstance(n, ast.Name)]
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            targets = [node.target]
        else:
            continue
        for target in targets:
            found[target.id] = comments.get(node.lineno, "")
    return found


def literal(text):
    """``text`` as reStructuredText that reads as the text: every mark escaped."""
    return re.sub(r"([^\w\s])", r"\\\1", text)


class ModuleDataDocumenter(DataDocumenter):
    """autodoc's data documenter, which also takes a module's undocumented constants."""

    priority = DataDocumenter.priority + 1

    @classmethod
    def can_document_member(cls, member, membername, isattr, parent):
        if not isinstance(parent, ModuleDocumenter):
            return False
        return isattr or (not membername.startswith("_") and membername in assigned(parent.modname))

    def check_module(self):
        # an object whose class names its module (a compiled pattern says "re") is still
        # this module's own when this module assigns it
        return self.objpath[-1] in assigned(self.modname) or super().check_module()

    def get_doc(self):
        doc = self.get_module_comment(self.objpath[-1])
        if doc:
            return [doc]
        comment = assigned(self.modname).get(self.objpath[-1], "")
        return [[literal(comment), ""]] if comment else []

    def should_suppress_value_header(self):
        if super().should_suppress_value_header():
            return True
        try:
            return len(object_description(self.object)) > MAX_VALUE
        except ValueError:
            return True


def setup(app):
    app.setup_extension("sphinx.ext.autodoc")
    app.setup_extension("numpydoc")
    app.add_autodocumenter(ModuleDataDocumenter, override=True)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
