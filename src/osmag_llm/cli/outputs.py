"""The Python tools' check of the files they will write, made before any work (the C++ tools have theirs in
src/tools/tool_outputs.h): an output is never one of the tool's inputs."""
import os


def refuse_inputs(outputs, inputs) -> None:
    """ValueError when an output path (option -> path or None) is one of the inputs (what -> path): the same path,
    or the same file through a symbolic or hard link."""
    for opt, out in outputs.items():
        if not out:
            continue
        for what, path in inputs.items():
            if path and os.path.exists(path) and (os.path.realpath(out) == os.path.realpath(path) or (
                    os.path.exists(out) and os.path.samefile(out, path))):
                raise ValueError("%s %s: is the %s (an input); refusing to overwrite it" % (opt, out, what))
