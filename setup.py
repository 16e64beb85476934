"""Package discovery for the three source folders that install as one package.

``cvtsc_bench/`` is the code; ``scenarios/`` and ``baselines/`` (top-level folders of the
repository) install as ``cvtsc_bench.scenarios`` and ``cvtsc_bench.baselines``. Every
sub-package below them is found here, never listed by hand; everything else is in
``pyproject.toml``. ``tests/test_packaging.py`` checks the wheel against the tracked files.
"""

from setuptools import find_packages, setup

SOURCE_FOLDERS = {
    "cvtsc_bench": "cvtsc_bench",
    "cvtsc_bench.scenarios": "scenarios",
    "cvtsc_bench.baselines": "baselines",
}


def discovered_packages() -> list[str]:
    """Each mapped package and every package found below its folder."""
    return [
        name
        for package, folder in SOURCE_FOLDERS.items()
        for name in [package, *(f"{package}.{sub}" for sub in find_packages(folder))]
    ]


setup(packages=discovered_packages(), package_dir=SOURCE_FOLDERS)
