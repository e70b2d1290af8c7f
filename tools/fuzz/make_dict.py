#!/usr/bin/env python3
"""Writes a libFuzzer dictionary for the scene loader to stdout: every key and
enum value of schemas/scene.schema.json as `KEY: ` tokens, plus YAML syntax the
loader must survive (anchors, aliases, tags, flow collections, documents).
tools/sanitize.sh passes it with -dict, so mutations splice in real keys instead
of waiting to guess them byte by byte."""
import json
import pathlib
import sys

schema = json.loads((pathlib.Path(__file__).resolve().parents[2] / "schemas" / "scene.schema.json").read_text())
keys, values = set(), set()


def walk(node):
    if isinstance(node, dict):
        for name in node.get("properties", {}):
            keys.add(name)
        for value in node.get("enum", []):
            if isinstance(value, str):
                values.add(value)
        for child in node.values():
            walk(child)
    elif isinstance(node, list):
        for child in node:
            walk(child)


walk(schema)
syntax = ["- ", ": ", "[", "]", "{", "}", ", ", "&a ", "*a", "<<: ", "!!str ", "!!float ", "---\n", "...\n",
          "? ", "|\n", ">\n", "'", '"', "#", "\n  ", ".nan", ".inf", "-.inf", "1e308", "-0", "0x10", "~", "null"]
tokens = [f"{k}: " for k in sorted(keys)] + sorted(values) + syntax


def quoted(token):
    """libFuzzer's dictionary syntax: printable ASCII, with \\, \" and \xAB escapes."""
    out = ""
    for c in token:
        if c in '\\"':
            out += "\\" + c
        elif " " <= c <= "~":
            out += c
        else:
            out += f"\\x{ord(c):02X}"
    return '"' + out + '"'


for token in tokens:
    sys.stdout.write(quoted(token) + "\n")
