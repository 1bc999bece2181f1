#!/usr/bin/env python3
"""Prints one setting of a wasm build variant from wasm-pack.toml.

    tools/variant.py VARIANT KEY     e.g. tools/variant.py solver features

Lists are printed comma-separated (as cargo's --features takes them).
"""
import pathlib
import sys
import tomllib

root = pathlib.Path(__file__).resolve().parent.parent
variants = tomllib.loads((root / "wasm-pack.toml").read_text())["variants"]
if len(sys.argv) != 3:
    sys.exit(__doc__)
name, key = sys.argv[1:]
if name not in variants:
    sys.exit(f"wasm-pack.toml has no variant {name!r}; it has {', '.join(variants)}")
if key not in variants[name]:
    sys.exit(f"variant {name!r} in wasm-pack.toml has no {key!r}")
value = variants[name][key]
print(",".join(value) if isinstance(value, list) else value)
