#!/usr/bin/env python3
"""Writes the online demo as a static site, from the package built in pkg/.

    python3 tools/static_site.py [OUT]   (default: target/site; after tools/build.py)
    python3 tools/build.py --site OUT  (builds the package, then this)

OUT then holds the demo page (www/), the package as a user's page finds it
(node_modules/pde-face/: exactly the files the tarball carries) and the
three.js modules the benchmark page compares against
(node_modules/three/build/). Every URL in it is relative, so any static
host serves it as it is, from its root or a sub-path. A `.nojekyll` file
keeps GitHub Pages from dropping the node_modules folder. The host should
send `.wasm` as `application/wasm` (most do; without it the wasm still
loads, a little slower, with a console warning).
"""
import json
import pathlib
import shutil
import sys

root = pathlib.Path(__file__).resolve().parent.parent
THREE_FILES = ["build/three.module.js", "build/three.core.js", "LICENSE"]


def package_files(pkg):
    """The files of the package folder that `npm pack` puts in the tarball."""
    meta = json.loads((pkg / "package.json").read_text())
    found = [pkg / "package.json"]
    for listed in meta["files"]:
        path = pkg / listed
        if path.is_dir():
            found += [f for f in sorted(path.rglob("*")) if f.is_file()]
        elif path.exists():
            found.append(path)
        else:
            sys.exit(f"site: {path} is listed in the package's files but missing: run tools/build.py first")
    return found


def write_site(out, pkg=root / "pkg"):
    if not (pkg / "package.json").exists():
        sys.exit(f"site: no package in {pkg}: run tools/build.py first")
    if out.exists():
        shutil.rmtree(out)
    shutil.copytree(root / "www", out)
    for f in package_files(pkg):
        dest = out / "node_modules" / "pde-face" / f.relative_to(pkg)
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(f, dest)
    three = root / "node_modules" / "three"
    for name in THREE_FILES:
        dest = out / "node_modules" / "three" / name
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(three / name, dest)
    (out / ".nojekyll").write_text("")
    files = [f for f in out.rglob("*") if f.is_file()]
    size = sum(f.stat().st_size for f in files)
    print(f"site: wrote {out} ({len(files)} files, {size / 1e6:.1f} MB); serve it from any static host")


if __name__ == "__main__":
    write_site((pathlib.Path.cwd() / (sys.argv[1] if len(sys.argv) > 1 else root / "target" / "site")).resolve())
