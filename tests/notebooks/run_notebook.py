"""Runs one notebook of examples/notebooks as CTest does (notebooks.*):

    run_notebook.py NOTEBOOK [TIMEOUT_S]

1. The notebook is stored without outputs: every code cell has no outputs and
   execution_count null (what is committed is the source, not a run of it).
2. It is executed top to bottom with nbclient in a 'python3' kernel, from the
   current directory (CTest: the repository root); any error, a failed assert
   included, fails the test with the cell's traceback.
PYTHONPATH (the build's package), HYDROARC_BIN and MPLBACKEND come from the
environment (tests/CMakeLists.txt) and reach the kernel.
"""

import sys
import time

import nbformat
from nbclient import NotebookClient
from nbclient.exceptions import CellExecutionError


def stored_outputs(nb) -> list[str]:
    bad = []
    for i, cell in enumerate(nb.cells):
        if cell.cell_type != "code":
            continue
        if cell.get("outputs") or cell.get("execution_count") is not None:
            bad.append(f"cell {i}: {len(cell.get('outputs', []))} outputs, "
                       f"execution_count {cell.get('execution_count')}")
    return bad


def main(argv: list[str]) -> int:
    if len(argv) not in (2, 3):
        print(__doc__, file=sys.stderr)
        return 2
    path = argv[1]
    timeout = int(argv[2]) if len(argv) == 3 else 120
    nb = nbformat.read(path, as_version=4)
    nbformat.validate(nb)
    bad = stored_outputs(nb)
    if bad:
        print(f"{path}: stored with outputs (clear them before committing):", *bad, sep="\n  ",
              file=sys.stderr)
        return 1
    print(f"ok   {path}: {len(nb.cells)} cells, stored without outputs")
    t0 = time.monotonic()
    client = NotebookClient(nb, timeout=timeout, kernel_name="python3", allow_errors=False,
                            resources={"metadata": {"path": "."}})
    try:
        client.execute()
    except CellExecutionError as e:
        print(f"FAIL {path}:\n{e}", file=sys.stderr)
        return 1
    n_code = sum(c.cell_type == "code" for c in nb.cells)
    print(f"ok   {path}: {n_code} code cells ran without error in {time.monotonic() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
