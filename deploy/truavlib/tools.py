"""The C++ programs of a build directory, found by one function (find_tool), and config fields
read through truav-config (never by parsing config files here).

As a program (python3 -m truavlib.tools NAME BUILD_DIR): prints the path of program NAME, for
shell scripts.
"""
import os
import subprocess
import sys


class ToolError(Exception):
    pass


def find_tool(build_dir, name):
    """Absolute path of the executable `name` in `build_dir`/bin (where a build puts every truav
    program, as an install does), or ToolError saying what to build."""
    build_dir = os.path.abspath(build_dir)
    if not os.path.isdir(build_dir):
        raise ToolError(f"{build_dir}: no such build directory (configure it: cmake -S . -B build)")
    p = os.path.join(build_dir, "bin", name)
    if os.path.isfile(p) and os.access(p, os.X_OK):
        return p
    raise ToolError(f"{name}: not built in {os.path.join(build_dir, 'bin')} "
                    f"(cmake --build {os.path.relpath(build_dir)} -j2 --target {name})")


def config_get(build_dir, config, fields):
    """Values of the dotted `fields` of `config` as truav-config prints them (strings, in order).
    ToolError with truav-config's own message (naming the file and field) when it refuses."""
    tool = find_tool(build_dir, "truav-config")
    cmd = [tool]
    for f in fields:
        cmd += ["--get", f]
    cmd.append(config)
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        msg = r.stderr.strip() or f"exit status {r.returncode}"
        raise ToolError(msg)
    values = r.stdout.split("\n")
    if values and values[-1] == "":
        values.pop()
    if len(values) != len(fields):
        raise ToolError(f"truav-config printed {len(values)} values for {len(fields)} fields "
                        f"of {config}: {r.stdout!r}")
    return values


def config_int(build_dir, config, field):
    """An integer field of a resolved config."""
    v = config_get(build_dir, config, [field])[0]
    try:
        return int(v)
    except ValueError:
        raise ToolError(f"{config}: {field} is {v!r}, not an integer") from None


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: python3 -m truavlib.tools NAME BUILD_DIR")
    try:
        print(find_tool(sys.argv[2], sys.argv[1]))
    except ToolError as e:
        sys.exit(f"truavlib.tools: {e}")
