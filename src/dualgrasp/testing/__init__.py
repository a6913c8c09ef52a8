"""Helpers for users' test suites: assertions, fixtures and hypothesis strategies."""
