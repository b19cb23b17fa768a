"""Reading measured points and tables from files."""

from ._readers import Table, read_points, read_table

__all__ = ["read_points", "read_table", "Table"]
