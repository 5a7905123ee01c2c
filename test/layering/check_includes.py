#!/usr/bin/env python3
"""Checks that every #include of the library code points one way.

Layers (README, "Architecture"), each a folder of the same name under
include/vertebra/ and src/:

    common -> model -> splines -> terrain -> problem -> solver -> io -> ik -> job -> service

A file in layer X may include headers of X and of the layers ALLOWED[X] lists
(std, Eigen, Ceres and other third-party headers are not checked). tools/ and
test/ sit on top and are not checked.

    check_includes.py SOURCE_DIR     exit 1 listing every include that points the wrong way
    check_includes.py --self-test    shows that a wrong include is caught
"""
import os
import re
import sys
import tempfile

BELOW_PROBLEM = ["common", "model", "splines", "terrain"]
ALLOWED = {
    "common": [],
    "model": ["common"],
    "splines": ["common", "model"],
    "terrain": ["common", "model", "splines"],  # height maps use the Hermite basis
    "problem": BELOW_PROBLEM,
    "solver": BELOW_PROBLEM + ["problem"],
    "io": BELOW_PROBLEM + ["problem", "solver"],
    # The IK layer: leg IK, differential IK and the plan conversion, on the
    # robot model and the file formats only (model/motion_sample.h is the plan
    # as the IK sees it).
    "ik": ["common", "model", "io"],
    "job": BELOW_PROBLEM + ["problem", "solver", "io", "ik"],
    "service": BELOW_PROBLEM + ["problem", "solver", "io", "ik", "job"],
}
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]')
SUFFIXES = (".h", ".hpp", ".cpp", ".cc")


def layer_of_path(root, path):
    """Layer of a file under root/src/<layer> or root/include/vertebra/<layer>, else None."""
    rel = os.path.relpath(os.path.normpath(path), root).split(os.sep)
    if len(rel) >= 3 and rel[0] == "src" and rel[1] in ALLOWED:
        return rel[1]
    if len(rel) >= 4 and rel[0] == "include" and rel[1] == "vertebra" and rel[2] in ALLOWED:
        return rel[2]
    return None


def target_layer(root, including_file, target):
    """Layer an include refers to, or None for headers outside the layered tree."""
    parts = target.split("/")
    if len(parts) >= 2 and parts[0] == "vertebra":
        return parts[1] if parts[1] in ALLOWED else ("?" + parts[1] if len(parts) > 2 else None)
    local = os.path.join(os.path.dirname(including_file), target)  # "x.h", "../common/x.h"
    if os.path.exists(local):
        return layer_of_path(root, local)
    return None


def check(root):
    problems = []
    checked = 0
    for top in ("src", os.path.join("include", "vertebra")):
        for dirpath, _, files in os.walk(os.path.join(root, top)):
            for name in sorted(files):
                if not name.endswith(SUFFIXES):
                    continue
                path = os.path.join(dirpath, name)
                layer = layer_of_path(root, path)
                if layer is None:
                    if os.path.dirname(path) != os.path.join(root, top):
                        problems.append(f"{os.path.relpath(path, root)}: folder is not a layer (add it to ALLOWED)")
                    continue
                checked += 1
                with open(path, encoding="utf-8") as f:
                    for number, line in enumerate(f, 1):
                        m = INCLUDE.match(line)
                        if not m:
                            continue
                        to = target_layer(root, path, m.group(1))
                        if to is None or to == layer:
                            continue
                        if to.startswith("?") or to not in ALLOWED[layer]:
                            problems.append(f"{os.path.relpath(path, root)}:{number}: {layer}/ includes "
                                            f"\"{m.group(1)}\" ({to.lstrip('?')}/), allowed: "
                                            f"{', '.join(ALLOWED[layer]) or 'nothing'}")
    return checked, problems


def self_test():
    with tempfile.TemporaryDirectory() as root:
        def put(rel, text):
            path = os.path.join(root, rel)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
        put("include/vertebra/model/a.h", '#include "vertebra/common/b.h"\n#include <Eigen/Core>\n')
        put("include/vertebra/common/b.h", "\n")
        put("src/model/a.cpp", '#include "vertebra/model/a.h"\n#include "../common/c.h"\n')
        put("src/common/c.h", "\n")
        n, problems = check(root)
        assert n == 4 and not problems, problems
        put("include/vertebra/ik/d.h", '#include "vertebra/problem/trajectory.h"\n')  # ik -> problem: wrong
        put("src/common/e.cpp", '#include "../model/f.h"\n')                          # common -> model: wrong
        put("src/model/f.h", "\n")
        _, problems = check(root)
        assert len(problems) == 2, problems
        assert any("ik/d.h:1" in p for p in problems) and any("common/e.cpp:1" in p for p in problems), problems
    print("check_includes self-test: a wrong include is reported")
    return 0


def main(argv):
    if len(argv) == 2 and argv[1] == "--self-test":
        return self_test()
    if len(argv) != 2:
        print(__doc__)
        return 2
    checked, problems = check(os.path.abspath(argv[1]))
    for p in problems:
        print(p)
    print(f"check_includes: {checked} files, {len(problems)} includes pointing the wrong way")
    return 1 if problems or checked == 0 else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
