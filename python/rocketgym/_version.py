"""The package version; must equal the library's rg_version()."""

__version__ = "0.1.0"
