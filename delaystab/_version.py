"""The version, in one place: `delaystab.__init__`, pyproject.toml (setuptools' dynamic
version) and the subpackages (`lmi.certificate`, `report.build`) read it from here, so that
no subpackage imports the package root for it."""

__version__ = "0.1.0"
