"""Tests of lecture5.plotting."""
