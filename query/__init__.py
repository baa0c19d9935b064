"""contactst._query: d and a for any (W, sigma, mu or E, R) from a sweep table.

`query` answers from the shipped table (or any sweep file); `Table` opens a
sweep file and exposes its marches, its provenance and the same query."""

from .api import March, OutsideTableError, QueryResult, Table, query

__all__ = ["query", "Table", "QueryResult", "OutsideTableError", "March"]
