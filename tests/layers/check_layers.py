#!/usr/bin/python3
"""The include graph against the layer order (issue 30). The order is written once, in
common/CMakeLists.txt (`ebcs_add_layer(<layer> DEPS <layers below it>)`); this reads it from
there and fails, naming the file, the line and the include, on:
- a common/<layer> file that includes common/<other> where <other> is not <layer> or one of
  the layers its DEPS reach (the CMake target would link without it: an upward or undeclared
  include);
- a stages/<stage> file that includes another stage or any pipeline (stages depend on common/
  only);
- a pipelines/<tool> file that includes another tool, except where pipelines/CMakeLists.txt
  links that tool's library into it (PIPELINE_DEPS below, checked against that file);
- a unit test that is not grouped by layer: tests/unit/<layer>/test_*.cpp, <layer> a layer,
  and the test includes a header of its layer (what it tests; other includes make fixtures).
Usage: check_layers.py [SOURCE_DIR]
"""
import os
import re
import sys

ROOT = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else
                       os.path.join(os.path.dirname(__file__), "..", ".."))
INCLUDE = re.compile(r'^\s*#\s*include\s+"((common|stages|pipelines)/([^/"]+)/[^"]+)"')

# Which tools' libraries a tool links (pipelines/CMakeLists.txt): the driver's executable runs
# ebcs-verify's library (--verify), the Python package binds the driver and the verifier.
PIPELINE_DEPS = {"synthesize": {"verify"}, "python": {"synthesize", "verify"}}


def layer_order():
    text = open(os.path.join(ROOT, "common", "CMakeLists.txt")).read()
    deps = {}
    for m in re.finditer(r"^ebcs_add_layer\((\w+)([^)]*)\)", text, re.M):
        args = m.group(2).split()
        d = []
        if "DEPS" in args:
            for a in args[args.index("DEPS") + 1:]:
                if a.isupper():
                    break
                d.append(a)
        deps[m.group(1)] = d
    reach = {}

    def below(layer, seen=()):
        if layer in reach:
            return reach[layer]
        if layer in seen:
            raise SystemExit(f"common/CMakeLists.txt: the layers form a cycle through {layer}")
        r = set()
        for d in deps[layer]:
            if d not in deps:
                raise SystemExit(f"common/CMakeLists.txt: {layer} depends on unknown layer {d}")
            r |= {d} | below(d, seen + (layer,))
        reach[layer] = r
        return r
    for layer in deps:
        below(layer)
    return deps, reach


def sources(top):
    for dirpath, _, files in os.walk(os.path.join(ROOT, top)):
        for f in sorted(files):
            if f.endswith((".h", ".cpp", ".hpp")):
                yield os.path.join(dirpath, f)


def unit_test_groups(deps):
    problems = []
    unit = os.path.join(ROOT, "tests", "unit")
    for dirpath, _, files in os.walk(unit):
        for f in sorted(files):
            if not (f.startswith("test_") and f.endswith(".cpp")):
                continue
            rel = os.path.relpath(os.path.join(dirpath, f), ROOT)
            group = os.path.relpath(dirpath, unit)
            if group == "." or os.sep in group or group not in deps:
                problems.append(f"{rel}: a unit test lives in tests/unit/<layer>/, <layer> one of "
                                f"{', '.join(deps)}")
                continue
            text = open(os.path.join(dirpath, f), encoding="utf-8", errors="replace").read()
            if not re.search(rf'^\s*#\s*include\s+"common/{group}/', text, re.M):
                problems.append(f"{rel}: includes no common/{group} header: is it in the folder "
                                f"of the layer it tests?")
    return problems


def main():
    deps, reach = layer_order()
    problems = []
    for top in ("common", "stages", "pipelines"):
        for path in sources(top):
            rel = os.path.relpath(path, ROOT)
            own = rel.split(os.sep)[1]
            for n, line in enumerate(open(path, encoding="utf-8", errors="replace"), 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                inc, kind, unit = m.groups()
                where = f"{rel}:{n}: includes {inc}"
                if top == "common":
                    if kind != "common":
                        problems.append(f"{where}: common/ includes only common/")
                    elif own not in deps:
                        problems.append(f"{rel}: common/{own} is not a layer in common/CMakeLists.txt")
                    elif unit != own and unit not in reach[own]:
                        problems.append(f"{where}: {unit} is not below {own} "
                                        f"(common/CMakeLists.txt: {own} DEPS {' '.join(deps[own])})")
                elif top == "stages":
                    if kind == "pipelines" or (kind == "stages" and unit != own):
                        problems.append(f"{where}: a stage depends on common/ only")
                else:
                    if kind == "pipelines" and unit != own and unit not in PIPELINE_DEPS.get(own, ()):
                        problems.append(f"{where}: pipelines/{own} does not link pipelines/{unit}")
    problems += unit_test_groups(deps)
    # The pipeline rule above must be what pipelines/CMakeLists.txt links.
    cm = open(os.path.join(ROOT, "pipelines", "CMakeLists.txt")).read() + \
        open(os.path.join(ROOT, "pipelines", "python", "CMakeLists.txt")).read()
    if "target_link_libraries(ebcs-synthesize PRIVATE ebcs_pipeline_verify)" not in cm:
        problems.append("pipelines/CMakeLists.txt: ebcs-synthesize no longer links "
                        "ebcs_pipeline_verify; update PIPELINE_DEPS in tests/layers/check_layers.py")
    if not re.search(r"ebcs_python_extension PRIVATE ebcs_pipeline_synthesize ebcs_pipeline_verify", cm):
        problems.append("pipelines/python/CMakeLists.txt: the extension's links changed; update "
                        "PIPELINE_DEPS in tests/layers/check_layers.py")
    for p in problems:
        print(p)
    order = sorted(deps, key=lambda l: len(reach[l]))
    print(f"layers, bottom up: {', '.join(order)}; {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
