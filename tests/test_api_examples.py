"""The Examples sections of the Python API's docstrings run as doctests
against the shipped table: what the documentation shows is what the code
answers."""

import doctest

import pytest

import contactst._fit.api
import contactst._query.api


@pytest.mark.parametrize("module", [contactst._query.api, contactst._fit.api],
                         ids=lambda m: m.__name__)
def test_docstring_examples(module):
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0 and result.failed == 0, result
