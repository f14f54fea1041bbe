"""The package as installed by `cmake --install`: it imports from the prefix with nothing of
the build tree on the path, and synthesizes."""
import os
import subprocess
import sys

from conftest import SOURCE

BUILD = os.environ.get("EBCS_BUILD_DIR", os.path.join(SOURCE, "build", "release"))


def test_imports_from_an_installed_prefix(tmp_path):
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", BUILD, "--prefix", str(prefix)], check=True,
                   capture_output=True)
    site = prefix / "lib" / "python3" / "dist-packages"
    assert (site / "ebcs" / "__init__.py").exists()
    assert (site / "ebcs" / "__init__.pyi").exists()
    code = """
import os, sys, ebcs
assert ebcs.__file__.startswith(sys.argv[1]), ebcs.__file__
assert not any('build' in p and 'release' in p for p in sys.path), sys.path
share = os.path.join(sys.argv[2], 'share', 'ebcs')
r = ebcs.synthesize(os.path.join(share, 'examples', 'obj1.wkt'),
                    os.path.join(share, 'examples', 'parallel_jaw_fig5.wkt'), samples=3000,
                    threads=1, out='run')
print(r.best.escape_energy if r.best else 'none')
"""
    env = {"PATH": "/usr/bin:/bin", "PYTHONPATH": str(site), "HOME": str(tmp_path)}
    p = subprocess.run([sys.executable, "-c", code, str(site), str(prefix)], cwd=tmp_path,
                       env=env, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() != "none"
    # The installed renderer finds the installed package beside it (no PYTHONPATH at all).
    env.pop("PYTHONPATH")
    p = subprocess.run([str(prefix / "bin" / "ebcs-render"), "run", "--top", "1", "--no-slices"],
                       cwd=tmp_path, env=env, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "run" / "report.html").exists()
