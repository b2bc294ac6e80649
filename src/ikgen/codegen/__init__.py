"""Backends: turn a solution plan into source files. Every symbolic-to-string step happens here,
before a template runs; templates only loop over prepared strings."""
