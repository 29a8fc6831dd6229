"""Packages are found, not listed: farsa/ and the folders beside it that install as
farsa.conf, farsa.components, farsa.robots and farsa.studies, with every package below them.
Everything else about the project is in pyproject.toml."""

from setuptools import find_packages, setup

FOLDERS = {"farsa": "farsa", "farsa.conf": "conf", "farsa.components": "components", "farsa.robots": "robots",
           "farsa.studies": "studies"}

setup(
    package_dir=FOLDERS,
    packages=[f"{name}.{sub}" if sub else name for name, folder in FOLDERS.items() for sub in ["", *find_packages(folder)]],
)
