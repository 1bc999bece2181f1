#!/usr/bin/env python3
"""Builds the wasm variants of wasm-pack.toml and assembles the npm package.

    tools/build.py [--variants solver,webgpu,webgl2] [--out DIR] [--site DIR]

For each variant: `cargo rustc --lib --crate-type cdylib` (a cdylib-only
build, so LTO applies) with the variant's features and opt-level, then
wasm-bindgen (--target web) and wasm-opt (the npm package binaryen, from
node_modules/.bin). Then the package: the element and API modules of
src/web/js/, the built-in textures, package.json; then every JavaScript
file it wrote is minified, beside a source map (tools/minify.mjs, terser).
Last, every file's size, raw and gzip -9, against the budgets of
wasm-pack.toml; the build fails over a budget. The sizes are written to
OUT/sizes.json too.
"""
import argparse
import gzip
import json
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tomllib

root = pathlib.Path(__file__).resolve().parent.parent
config = tomllib.loads((root / "wasm-pack.toml").read_text())
build = config["build"]
variants = config["variants"]
TARGET = "wasm32-unknown-unknown"


def run(cmd, **kw):
    print("+", " ".join(str(c) for c in cmd), flush=True)
    subprocess.run(cmd, check=True, cwd=root, **kw)


def gz(path):
    return len(gzip.compress(path.read_bytes(), compresslevel=9, mtime=0))


def tool(name):
    found = shutil.which(name, path=f"{root / 'node_modules/.bin'}{os.pathsep}{os.environ.get('PATH', '')}")
    if not found:
        sys.exit(f"build: {name} not found; run `npm ci` in {root} (tools/setup.sh does)")
    return found


def crate_version():
    return tomllib.loads((root / "Cargo.toml").read_text())["package"]["version"]


def build_variant(name, out):
    v = variants[name]
    profile = build["profile"]
    level = v["opt-level"]  # cargo wants 3 as a number, "s" as a string
    level = level if level.isdigit() else json.dumps(level)
    run([
        "cargo", "rustc", "--lib", "--crate-type", "cdylib", "--quiet",
        "--target", TARGET, "--profile", profile,
        "--no-default-features", "--features", ",".join(v["features"]),
        "--config", f"profile.{profile}.opt-level={level}",
    ], env={**os.environ, "RUSTFLAGS": " ".join(build.get("rustflags", []))})
    wasm = root / "target" / TARGET / profile / "pde_face.wasm"
    dest = out / "wasm" / name
    if dest.exists():
        shutil.rmtree(dest)
    run([tool("wasm-bindgen"), "--target", "web", "--out-dir", dest, "--out-name", "pde_face", wasm])
    bg = dest / "pde_face_bg.wasm"
    run([tool("wasm-opt"), *v["wasm-opt"], *build["wasm-opt-features"], bg, "-o", bg])
    # wasm-bindgen writes a package.json-less folder; nothing else to strip.
    (dest / ".gitignore").unlink(missing_ok=True)


def assemble(out):
    js = root / "src" / "web" / "js"
    scripts = []
    for f in sorted(js.iterdir()):
        if f.is_file() and f.name != "package.json":
            shutil.copy2(f, out / f.name)
            if f.suffix == ".js":
                scripts.append(out / f.name)
    meta = json.loads((js / "package.json").read_text())
    meta["version"] = crate_version()
    (out / "package.json").write_text(json.dumps(meta, indent=2) + "\n")
    assets = out / "assets"
    assets.mkdir(exist_ok=True)
    for model in ["james", "mediapipe-canonical"]:
        shutil.copy2(root / "src" / "face" / "models" / model / f"{model}.jpg", assets / f"{model}.jpg")
    # The widget variants leave this model's curves out (feature
    # `mediapipe-model`); the element fetches them from here.
    shutil.copy2(root / "src/face/models/mediapipe-canonical/mediapipe-canonical.json", assets)
    for f in ["LICENSE"]:
        if (root / f).exists():
            shutil.copy2(root / f, out / f)
    for model in ["james", "mediapipe-canonical"]:
        shutil.copy2(root / "src" / "face" / "models" / model / "NOTICE", assets / f"{model}.NOTICE")
    shutil.copy2(root / "src" / "face" / "FORMAT.md", out / "FORMAT.md")
    (out / "README.md").write_text(package_readme((js / "README.md").read_text(), (root / "README.md").read_text()))
    return scripts


def section(text, heading, end):
    """The part of a Markdown `text` from the line `heading` to the next line
    that starts with one of `end` (headings), or to its end."""
    lines = text.split("\n")
    start = lines.index(heading)
    stop = next((k for k in range(start + 1, len(lines)) if lines[k].startswith(end)), len(lines))
    return "\n".join(lines[start:stop]).strip() + "\n"


def package_readme(intro, readme):
    """The package's README: its own introduction, then from the
    repository's README the element, its events, the Node API and the CSP
    (all of "On a web page"), the expression grammar and names, and the
    sizes' table, so that the two never disagree."""
    web = section(readme, "## On a web page: `<pde-face>`", ("### ", "## "))
    # How the repository builds the package is the repository's business.
    web = "\n\n".join(p for p in web.split("\n\n") if "tools/build.py" not in p)
    builds = section(readme, "### The wasm builds and their sizes", ("### ", "## "))
    table = "\n".join(l for l in builds.split("\n") if l.startswith("|"))
    grammar = section(readme, "## Expressions", ("## ",))
    grammar = grammar.split("\nIn code, a state is")[0].rstrip() + "\n"
    # The CLI's examples are the repository's; the package has no CLI.
    grammar = re.sub(r"\n```sh\n.*?\n```\n\n", "\n", grammar, flags=re.S)
    notices = (
        "## License\n\nMIT (`LICENSE`). The built-in faces are derived from third-party data, each "
        "under its own licence: `assets/james.NOTICE` (BSD-3-Clause, menpo3d's james scan) and "
        "`assets/mediapipe-canonical.NOTICE` (Apache-2.0, MediaPipe's canonical face mesh).\n"
    )
    sizes = "## Sizes\n\nBytes, wasm and its JS glue, gzip -9:\n\n" + table + "\n"
    intro = re.sub(r"<!--.*?-->\n", "", intro, flags=re.S)
    text = "\n".join([intro.rstrip() + "\n", web, grammar, sizes, notices])
    return text.replace("`src/face/FORMAT.md`", "`FORMAT.md`")


def measure(files):
    """The files' total size, raw and gzip -9."""
    return sum(f.stat().st_size for f in files), sum(gz(f) for f in files)


def report(out, built):
    rows, failed, notes = [], [], []
    for name in built:
        raw, zipped = measure([out / "wasm" / name / "pde_face_bg.wasm", out / "wasm" / name / "pde_face.js"])
        budget = variants[name]["budget-gzip"]
        rows.append({"variant": name, "raw": raw, "gzip": zipped, "budget_gzip": budget})
        if zipped > budget:
            failed.append(f"variant {name}: {zipped} bytes gzipped, over its budget of {budget}")
    first = config["first-load"]
    if "webgpu" in built:
        raw, zipped = measure([out / f for f in first["files"]])
        rows.append({"variant": "first load (WebGPU)", "raw": raw, "gzip": zipped, "budget_gzip": first["budget-gzip"]})
        if zipped > first["budget-gzip"]:
            failed.append(f"the WebGPU first load: {zipped} bytes gzipped, over its budget of {first['budget-gzip']}")
        target = first.get("target-gzip")
        if target and zipped > target:
            notes.append(f"build: note: the WebGPU first load is {zipped:,} bytes gzipped, {zipped - target:,} over the target of {target:,}")
    single = config["single-file"]
    if all((out / f).exists() for f in single["files"]):
        raw, zipped = measure([out / f for f in single["files"]])
        script = gz(out / single["files"][0])
        rows.append({"variant": "single file (WebGPU)", "raw": raw, "gzip": zipped, "budget_gzip": single["budget-gzip"], "script_gzip": script})
        if zipped > single["budget-gzip"]:
            failed.append(f"the single-file first load: {zipped} bytes gzipped, over its budget of {single['budget-gzip']}")
    print(f"\n{'variant':<22}{'raw':>12}{'gzip -9':>12}{'budget':>12}")
    for r in rows:
        print(f"{r['variant']:<22}{r['raw']:>12,}{r['gzip']:>12,}{r['budget_gzip']:>12,}")
    for n in notes:
        print(n)
    (out / "sizes.json").write_text(json.dumps(rows, indent=2) + "\n")
    if failed:
        sys.exit("build: " + "; ".join(failed))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--variants", default=",".join(variants), help="comma-separated (default: all)")
    parser.add_argument("--out", default=build["out"], help="the package folder (default: %(default)s)")
    parser.add_argument("--site", metavar="DIR", help="then write the demo as a static site there (tools/static_site.py)")
    args = parser.parse_args()
    chosen = [v for v in args.variants.split(",") if v]
    for v in chosen:
        if v not in variants:
            sys.exit(f"build: wasm-pack.toml has no variant {v!r}; it has {', '.join(variants)}")
    out = (root / args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    for v in chosen:
        build_variant(v, out)
    written = assemble(out) + [out / "wasm" / v / "pde_face.js" for v in chosen]
    # The single-file build bundles every build's glue: only when all are here.
    glue = [out / "wasm" / v / "pde_face.js" for v in variants]
    bundle = out / "pde-face.bundle.js"
    if all(g.exists() for g in glue):
        run(["node", root / "tools" / "bundle.mjs", out / "pde-face.js", bundle])
        written.append(bundle)
    else:
        bundle.unlink(missing_ok=True)
        print("build: note: not every variant is built, so no single-file build", flush=True)
    run(["node", root / "tools" / "minify.mjs", *written])
    report(out, chosen)
    if args.site:
        sys.path.insert(0, str(root / "tools"))
        from static_site import write_site  # noqa: E402 (tools/static_site.py, beside this)

        write_site((pathlib.Path.cwd() / args.site).resolve(), out)


if __name__ == "__main__":
    main()
