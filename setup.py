"""Package discovery for the three source folders that install as one package.

``cvtsc_bench/`` is the code; ``scenarios/`` and ``baselines/`` (top-level folders of the
repository) install as ``cvtsc_bench.scenarios`` and ``cvtsc_bench.baselines``. Every
sub-package below them is found here, never listed by hand; everything else is in
``pyproject.toml``. ``tests/test_packaging.py`` checks the wheel against the tracked files.
"""

from setuptools import find_namespace_packages, setup

SOURCE_FOLDERS = {
    "cvtsc_bench": "cvtsc_bench",
    "cvtsc_bench.scenarios": "scenarios",
    "cvtsc_bench.baselines": "baselines",
}
SKIPPED = ["__pycache__", "*.__pycache__"]


def discovered_packages() -> list[str]:
    """Each mapped package and every folder below it, code or data (as namespace packages:
    a data folder listed so, setuptools does not warn that it would drop it)."""
    return [
        name
        for package, folder in SOURCE_FOLDERS.items()
        for name in [
            package,
            *(f"{package}.{sub}" for sub in find_namespace_packages(folder, exclude=SKIPPED)),
        ]
    ]


setup(packages=discovered_packages(), package_dir=SOURCE_FOLDERS)
