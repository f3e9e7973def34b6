#!/usr/bin/env python3
"""The engine's modules depend downward only, and nothing outside the engine reads its insides.

engine/src/ is layered as the pipeline runs, lowest first (docs/design.md):

    util -> image -> sampling -> environment -> scene -> lights -> reference -> walk -> vk -> render -> session

A file in one folder may include headers of its own folder and of the folders below it, never
above it (so no two folders include each other). The reference path tracer sits below the walk
and the GPU, so that a hash of it and the folders below it (engine/CMakeLists.txt) keys the
reference cache without a hand-kept list of files. The public headers (engine/include/irad/)
include only public headers. Every failure the engine reports carries an ErrorCode. Outside engine/, tests/ and shaders/ (the engine's GLSL), no file includes a header of
engine/src/ and no CMakeLists.txt names engine/src: programs use the public API alone.

Usage: check_layers.py REPOSITORY_ROOT. Prints each violation and exits 1 if there is any.
"""
import os
import re
import sys

LAYERS = ["util", "image", "sampling", "environment", "scene", "lights", "reference", "walk", "vk", "render", "session"]
RANK = {folder: rank for rank, folder in enumerate(LAYERS)}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
SOURCE_SUFFIXES = (".h", ".hpp", ".cpp", ".cc")


def includes(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        for number, line in enumerate(f, 1):
            m = INCLUDE.match(line)
            if m:
                yield number, m.group(1)


def sources_under(root):
    for folder, dirs, files in os.walk(root):
        dirs[:] = [d for d in dirs if not d.startswith(".") and d != "build" and not d.startswith("build-")]
        for name in files:
            yield os.path.join(folder, name)


def check_engine(repo, problems):
    src = os.path.join(repo, "engine", "src")
    present = {d for d in os.listdir(src) if os.path.isdir(os.path.join(src, d))}
    for unknown in sorted(present - RANK.keys()):
        problems.append(f"engine/src/{unknown}/: a folder with no place in the layer order (tests/check_layers.py)")
    for path in sources_under(src):
        if not path.endswith(SOURCE_SUFFIXES):
            continue
        rel = os.path.relpath(path, src)
        own = rel.split(os.sep)[0]
        for number, header in includes(path):
            target = header.split("/")[0]
            if target != own and target in RANK and own in RANK and RANK[target] > RANK[own]:
                problems.append(f"engine/src/{rel}:{number}: {own}/ includes {header}, a layer above it")
        with open(path, encoding="utf-8", errors="replace") as f:
            for number, line in enumerate(f, 1):
                if re.search(r"Status::failure\((?!ErrorCode::)", line):
                    problems.append(f"engine/src/{rel}:{number}: a failure without an ErrorCode (irad/result.h)")
    public = os.path.join(repo, "engine", "include")
    for path in sources_under(public):
        for number, header in includes(path):
            if header.split("/")[0] in present:
                problems.append(f"{os.path.relpath(path, repo)}:{number}: a public header includes private {header}")


def check_outside(repo, problems):
    src = os.path.join(repo, "engine", "src")
    private = {d for d in os.listdir(src) if os.path.isdir(os.path.join(src, d))}
    for top in sorted(os.listdir(repo)):
        if top in ("engine", "shaders", "tests") or top.startswith(".") or top == "build" or top.startswith("build-"):
            continue
        base = os.path.join(repo, top)
        for path in sources_under(base) if os.path.isdir(base) else [base]:
            rel = os.path.relpath(path, repo)
            if path.endswith(SOURCE_SUFFIXES):
                for number, header in includes(path):
                    first = header.split("/")[0]
                    if first in private and os.path.exists(os.path.join(src, header)):
                        problems.append(f"{rel}:{number}: includes the engine's private {header}")
            elif os.path.basename(path) == "CMakeLists.txt" or path.endswith(".cmake"):
                with open(path, encoding="utf-8") as f:
                    for number, line in enumerate(f, 1):
                        if "engine/src" in line and not line.lstrip().startswith("#"):
                            problems.append(f"{rel}:{number}: names engine/src")


def main():
    if len(sys.argv) != 2:
        print("usage: check_layers.py REPOSITORY_ROOT", file=sys.stderr)
        return 2
    problems = []
    check_engine(sys.argv[1], problems)
    check_outside(sys.argv[1], problems)
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} violation(s) of the engine's structure")
        return 1
    print("layers: every include goes downward; nothing outside engine/ and tests/ reads engine/src")
    return 0


if __name__ == "__main__":
    sys.exit(main())
