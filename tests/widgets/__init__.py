"""Tests of the course (a package, so test modules import shared helpers as ``tests.…``)."""
