"""Signatures of the built _native module and of its stub, in one comparable form.

A signature is (parameter names, keyword-only names, defaults). The module's are read from
the first line of each docstring, which pybind11 writes as "name(a: T, *, b: U = d) -> R";
the stub's from its syntax tree (stdlib ast)."""

import ast
import types
from typing import Dict, List, NamedTuple, Tuple


class Signature(NamedTuple):
    names: Tuple[str, ...]
    keyword_only: Tuple[str, ...]
    defaults: Dict[str, object]


def _normal(value):
    """Lists and tuples compare alike (pybind11 prints a std::array default as a list)."""
    return tuple(_normal(v) for v in value) if isinstance(value, (list, tuple)) else value


def _default(text: str):
    try:
        return _normal(ast.literal_eval(text))
    except (ValueError, SyntaxError):
        return text.strip()


def _top_level_split(text: str, separator: str) -> List[str]:
    pieces, depth, quote, start = [], 0, None, 0
    for i, c in enumerate(text):
        if quote:
            quote = None if c == quote else quote
        elif c in "'\"":
            quote = c
        elif c in "([{":
            depth += 1
        elif c in ")]}":
            depth -= 1
        elif depth == 0 and text.startswith(separator, i):
            pieces.append(text[start:i])
            start = i + len(separator)
    return pieces + [text[start:]]


def from_docstring(doc: str) -> Signature:
    """The signature on the first line of a pybind11 docstring (self left out)."""
    line = doc.splitlines()[0]
    inner = line[line.index("(") + 1:]
    depth = 0
    for end, c in enumerate(inner):  # the parenthesis that closes the parameters
        depth += c in "([{"
        if c in ")]}":
            if depth == 0:
                break
            depth -= 1
    names, keyword_only, defaults, after_star = [], [], {}, False
    for piece in filter(None, (p.strip() for p in _top_level_split(inner[:end], ","))):
        if piece == "*":
            after_star = True
            continue
        name_and_type, *default = _top_level_split(piece, " = ")
        name = name_and_type.split(":")[0].strip()
        if name == "self":
            continue
        names.append(name)
        if after_star:
            keyword_only.append(name)
        if default:
            defaults[name] = _default(default[0])
    return Signature(tuple(names), tuple(keyword_only), defaults)


def from_ast(fn: ast.FunctionDef, method: bool) -> Signature:
    a = fn.args
    positional = a.posonlyargs + a.args
    if method:
        positional = positional[1:]
    defaults = {}
    for arg, value in zip(positional[len(positional) - len(a.defaults):], a.defaults):
        defaults[arg.arg] = value
    for arg, value in zip(a.kwonlyargs, a.kw_defaults):
        if value is not None:
            defaults[arg.arg] = value
    text = {k: ast.unparse(v) for k, v in defaults.items()}
    return Signature(tuple(x.arg for x in positional + a.kwonlyargs), tuple(x.arg for x in a.kwonlyargs),
                     {k: _default(v) for k, v in text.items()})


def _public(name: str) -> bool:
    return not name.startswith("_") or name == "__init__"


def _decorators(fn: ast.FunctionDef) -> set:
    return {d.id for d in fn.decorator_list if isinstance(d, ast.Name)}


def stub_model(source: str) -> Dict[str, tuple]:
    """{public name: (kind, detail)}: ("function", Signature), ("constant", None),
    ("class", {member: Signature or None for an attribute}), ("namespace", {name: Signature})."""
    tree = ast.parse(source)
    classes = {node.name: node for node in tree.body if isinstance(node, ast.ClassDef)}

    def members(node: ast.ClassDef) -> dict:
        out = {}
        for base in node.bases:  # the stub's own private bases (such as _Record) lend members
            if isinstance(base, ast.Name) and base.id in classes:
                out.update(members(classes[base.id]))
        for item in node.body:
            if isinstance(item, ast.AnnAssign) and _public(item.target.id):
                out[item.target.id] = None
            elif isinstance(item, ast.FunctionDef) and _public(item.name):
                kinds = _decorators(item)
                out[item.name] = None if "property" in kinds else from_ast(item, "staticmethod" not in kinds)
        return out

    model = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef) and _public(node.name):
            model[node.name] = ("function", from_ast(node, method=False))
        elif isinstance(node, ast.ClassDef) and _public(node.name):
            functions = [i for i in node.body if isinstance(i, ast.FunctionDef)]
            namespace = bool(functions) and all("staticmethod" in _decorators(f) for f in functions)
            model[node.name] = ("namespace" if namespace else "class", members(node))
        elif isinstance(node, ast.AnnAssign) and _public(node.target.id):
            model[node.target.id] = ("constant", None)
        elif isinstance(node, ast.Assign):
            model.update({t.id: ("constant", None) for t in node.targets if _public(t.id)})
    return model


def module_model(module) -> Dict[str, tuple]:
    """The same form as stub_model, read from the built module."""
    model = {}
    for name, value in vars(module).items():
        if not _public(name) or name == "__init__":
            continue
        if isinstance(value, types.ModuleType):
            model[name] = ("namespace", {k: from_docstring(v.__doc__) for k, v in vars(value).items()
                                         if _public(k) and callable(v)})
        elif isinstance(value, type):
            body = {}
            for member, attr in vars(value).items():
                if not _public(member):
                    continue
                if isinstance(attr, property):
                    body[member] = None
                elif type(attr).__name__ == "instancemethod":  # a bound method or constructor
                    body[member] = from_docstring(attr.__func__.__doc__)
            model[name] = ("class", body)
        elif callable(value):
            model[name] = ("function", from_docstring(value.__doc__))
        else:
            model[name] = ("constant", None)
    return model


def _compare_signatures(where: str, stub: Signature, built: Signature) -> List[str]:
    out = []
    if stub.names != built.names:
        out.append(f"{where}: parameters {stub.names} in the stub, {built.names} in the module")
    if stub.keyword_only != built.keyword_only:
        out.append(f"{where}: keyword-only {stub.keyword_only} in the stub, {built.keyword_only} in the module")
    if stub.defaults != built.defaults:
        out.append(f"{where}: defaults {stub.defaults} in the stub, {built.defaults} in the module")
    return out


def differences(stub: Dict[str, tuple], built: Dict[str, tuple]) -> List[str]:
    """Every way the stub and the module disagree, as sentences; empty when they agree."""
    out = [f"{n}: in the module, not in the stub" for n in sorted(set(built) - set(stub))]
    out += [f"{n}: in the stub, not in the module" for n in sorted(set(stub) - set(built))]
    for name in sorted(set(stub) & set(built)):
        (kind_s, s), (kind_b, b) = stub[name], built[name]
        if kind_s != kind_b:
            out.append(f"{name}: a {kind_s} in the stub, a {kind_b} in the module")
        elif kind_s == "function":
            out += _compare_signatures(name, s, b)
        elif kind_s in ("class", "namespace"):
            out += [f"{name}.{m}: in the module, not in the stub" for m in sorted(set(b) - set(s))]
            out += [f"{name}.{m}: in the stub, not in the module" for m in sorted(set(s) - set(b))]
            for m in sorted(set(s) & set(b)):
                if (s[m] is None) != (b[m] is None):
                    out.append(f"{name}.{m}: an attribute in one, a method in the other")
                elif s[m] is not None:
                    out += _compare_signatures(f"{name}.{m}", s[m], b[m])
    return out
