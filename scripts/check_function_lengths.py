#!/usr/bin/env python3
"""Lists C++ functions longer than a limit (default 80 lines, signature to closing brace).

Our own brace counter, since Debian has no C++ function-length tool: comments, strings and
preprocessor lines are blanked first; namespace, class, struct, union and enum bodies are
containers, and any other brace block at container level is a function (or initialiser) body.
    scripts/check_function_lengths.py [--limit N] FILE...   exits 1 when any is longer
"""
import argparse
import re
import sys


def _blank(text: str) -> str:
    """text with comments, string and char literals and preprocessor lines as spaces (newlines kept)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i) or (c == "#" and (i == 0 or text[i - 1] == "\n")):
            j = text.find("\n", i)
            j = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
        elif c == '"' or (c == "'" and not (i > 0 and text[i - 1].isalnum())):  # 1'000 is a digit separator
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            j += 1
        else:
            out.append(c)
            i += 1
            continue
        out.append(re.sub(r"[^\n]", " ", text[i:j]))
        i = j
    return "".join(out)


def function_lengths(text: str):
    """(lines, first line, name) of every function body in C++ source text."""
    text = _blank(text)
    stack, found, statement_start, line = [], [], 0, 1
    for i, c in enumerate(text):
        at_container = not stack or stack[-1][0] == "container"
        if c == "\n":
            line += 1
        elif c == ";" and at_container:
            statement_start = i + 1
        elif c == "{":
            head = " ".join(text[statement_start:i].split())
            if not at_container:
                stack.append(("block", line, ""))
            elif not head or re.search(r"\b(namespace|class|struct|union|enum)\b[^()]*$", head) or head.endswith('extern "C"'):
                stack.append(("container", line, head))
            elif "(" in head:
                raw = text[statement_start:i]
                first = text.count("\n", 0, statement_start + len(raw) - len(raw.lstrip())) + 1
                stack.append(("function", first, head.split("(")[0].split(" ")[-1]))
            else:
                stack.append(("block", line, head))
            if at_container:
                statement_start = i + 1
        elif c == "}" and stack:
            kind, first, name = stack.pop()
            if kind == "function":
                found.append((line - first + 1, first, name))
            if not stack or stack[-1][0] == "container":
                statement_start = i + 1
    return found


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--limit", type=int, default=80)
    parser.add_argument("files", nargs="+")
    args = parser.parse_args(argv)
    long = []
    for path in args.files:
        with open(path, encoding="utf-8") as fh:
            long += [f"{path}:{first}: {name} is {n} lines" for n, first, name in function_lengths(fh.read()) if n > args.limit]
    print("\n".join(long) if long else f"no function over {args.limit} lines in {len(args.files)} files")
    return 1 if long else 0


if __name__ == "__main__":
    sys.exit(main())
