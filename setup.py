"""Packages are found, not listed: farsa/ and the folders beside it that install as
farsa.conf, farsa.components, farsa.robots and farsa.studies, with every package below them
(conf's config groups, folders of YAML alone, as namespace packages, so that their data ships as
a package's own).
Everything else about the project is in pyproject.toml."""

from setuptools import find_namespace_packages, find_packages, setup

FOLDERS = {"farsa": "farsa", "farsa.conf": "conf", "farsa.components": "components", "farsa.robots": "robots",
           "farsa.studies": "studies"}


def below(folder: str) -> list[str]:
    if folder == "conf":
        return find_namespace_packages(folder, exclude=["*__pycache__*"])
    return find_packages(folder)


setup(
    package_dir=FOLDERS,
    packages=[f"{name}.{sub}" if sub else name for name, folder in FOLDERS.items() for sub in ["", *below(folder)]],
)
